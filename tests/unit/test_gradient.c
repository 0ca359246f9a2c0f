/* gradient: the analytic gradients against central differences of the
 * measures (ft_measure_eval_run, which shares no code with them but the
 * kinematics), the null-space direction against its defining properties:
 * orthogonal to the rows of J, an ascent direction of the measure (a
 * difference quotient of ft_measure_eval_run along it at least |d|^2), zero
 * at maxima known in closed form. */
#include <stdlib.h>
#include <string.h>
#include "testutil.h"
#include "ftanalyze/gradient.h"
#include "ftanalyze/jacobian.h"

static const ft_measure_id MEAS[] = {FT_KM, FT_DM, FT_KFM, FT_DFM};
/* issue 16's: rfm, the free-swinging measures, the expected values */
static const ft_measure_id NEWM[] = {FT_RFM, FT_SFM, FT_SDFM, FT_EKFM, FT_EDFM, FT_ERFM, FT_ESFM, FT_ESDFM};
#define NNEW ((int)(sizeof NEWM / sizeof NEWM[0]))

/* The measure, and piece s's value, at theta by the evaluator. */
static double measure_at(ft_eval *e, ft_measure_id m, const double *theta, int s)
{
	ft_result r;
	assert_int_equal(ft_measure_eval_run(e, theta, &r), FT_OK);
	return s < 0 || !ft_measure_fault(m) ? r.value[m] : r.each[m][s];
}

/* Random failure probabilities in [0.02, 0.6], on odd n joint 1's 0 (its
 * sets weigh 0 and are left out); equal ones (none given) for n = 4. */
static void random_pfail(gsl_rng *rng, ft_chain *c)
{
	c->pfail_given = c->n != 4;
	for (int i = 0; i < c->n; i++)
		c->pfail[i] = uniform(rng, 0.02, 0.6);
	if (c->n % 2)
		c->pfail[0] = 0;
}

/* The least value over the sets that enter expected measure m (weight
 * above 0) of its base, by the evaluator: the weighted sum is smooth
 * where every such set is (sigma_2 = |t|-like at 0). */
static double least_set(const ft_chain *c, ft_measure_id m, int k, const double *theta)
{
	ft_measure_id b = ft_measure_base(m);
	ft_eval *e = test_eval(c, k, 1u << b);
	ft_result r;
	double w[128], least = INFINITY;
	assert_int_equal(ft_measure_eval_run(e, theta, &r), FT_OK);
	assert_true(ft_measure_eval_nsubsets(e) <= 128);
	assert_int_equal(ft_measure_weights(c, k, w), FT_OK);
	for (int s = 0; s < ft_measure_eval_nsubsets(e); s++)
		if (w[s] > 0)
			least = fmin(least, r.each[b][s]);
	ft_measure_eval_free(e);
	return least;
}

/* ft_grad_direction at th, held to the end effector (free_: not): the
 * direction d is in J's null space when held, and a step of 1e-7 along
 * d / |d| raises the measure by |d|^2 to first order (the quotient is the
 * directional derivative of the minimum to O(1e-7)).  1 when d is not 0. */
static int direction_rises(const ft_chain *c, ft_grad *g, ft_eval *e, ft_measure_id m, const double *th, bool free_)
{
	int n = c->n, r;
	double t[FT_MAX_LINKS], J[2 * FT_MAX_LINKS], Q[2 * FT_MAX_LINKS], d[FT_MAX_LINKS], f;

	ft_jacobian(c, th, J);
	ft_grad_row_basis(n, J, Q, &r);
	assert_int_equal(r, 2);
	assert_int_equal(ft_grad_direction(g, th, Q, free_ ? 0 : 2, d, &f), FT_OK);
	double dd = 0, jd[2] = {0, 0}, jn = 0;
	for (int i = 0; i < n; i++) {
		dd += d[i] * d[i];
		jd[0] += J[2 * i] * d[i];
		jd[1] += J[2 * i + 1] * d[i];
		jn += J[2 * i] * J[2 * i] + J[2 * i + 1] * J[2 * i + 1];
	}
	if (!free_)
		assert_true(hypot(jd[0], jd[1]) <= 1e-13 * sqrt(jn * dd) + 1e-300);
	if (!(dd > 0))
		return 0;
	double h = 1e-7 / sqrt(dd);
	for (int i = 0; i < n; i++)
		t[i] = th[i] + h * d[i];
	double rise = (measure_at(e, m, t, -1) - f) / h;
	assert_true(rise >= (1 - 1e-3) * dd - 1e-6 * f);
	return 1;
}

/* issue 16's measures, every piece, n = 2 .. 8 and K = 1 .. 3 where
 * defined (K <= n - 2: none for n = 2), random chains, random
 * configurations, random failure probabilities: the analytic gradient
 * against central differences of ft_measure_eval_run, step 1e-6 (rfm's
 * per-set value from Cauchy-Binet's minors, sfm's from SJ_F by a solve of
 * M_ff, sdfm's from M^-1 J^T, the expected ones as weighted sums there:
 * no code shared with gradient.c's derivatives). */
static void test_new_against_differences(void **state)
{
	(void)state;
	gsl_rng *rng = test_rng(16);
	int checked = 0, combos = 0;

	for (int n = 2; n <= 8; n++)
		for (int mi = 0; mi < NNEW; mi++)
			for (int k = 1; k <= 3; k++) {
				ft_measure_id m = NEWM[mi];
				if (k > n - 2) {
					ft_grad *g = (ft_grad *)&n;
					ft_chain c = random_chain(rng, n, 0);
					assert_int_equal(ft_grad_create(&c, m, k, &g), FT_EINVAL);
					assert_null(g);
					continue;
				}
				ft_chain c = random_chain(rng, n, n % 2);
				random_pfail(rng, &c);
				ft_grad *g;
				ft_eval *e;
				assert_int_equal(ft_grad_create(&c, m, k, &g), FT_OK);
				assert_int_equal(ft_measure_eval_create(&c, k, 1u << m, &e), FT_OK);
				int np = ft_grad_npieces(g);
				assert_int_equal(np, ft_measure_expected(m) ? 1 : ft_measure_subset_count(n, k));
				double *val = malloc(sizeof(double) * np), *grad = malloc(sizeof(double) * np * n);
				combos++;
				for (int trial = 0; trial < 3; trial++) {
					double th[FT_MAX_LINKS], t[FT_MAX_LINKS], f;
					for (int i = 0; i < n; i++)
						th[i] = uniform(rng, -PI, PI);
					assert_int_equal(ft_grad_pieces(g, th, &f, val, grad), FT_OK);
					assert_true(f == measure_at(e, m, th, -1));
					bool smooth = !ft_measure_expected(m) || least_set(&c, m, k, th) > 1e-3;
					for (int s = 0; s < np; s++) {
						assert_true(val[s] == measure_at(e, m, th, ft_measure_expected(m) ? -1 : s));
						if (!(val[s] > 1e-3) || !smooth)
							continue;
						for (int i = 0; i < n; i++) {
							const double h = 1e-6;
							memcpy(t, th, sizeof t);
							t[i] = th[i] + h;
							double up = measure_at(e, m, t, s);
							t[i] = th[i] - h;
							double dn = measure_at(e, m, t, s);
							double fd = (up - dn) / (2 * h);
							/* the differences' own error, estimated by the
							 * step 2h's: the values' round-off over h (large
							 * where M is ill-conditioned or sigma_2 <<
							 * sigma_1: some 1e-14 of the value, 1e-8 per
							 * radian) and the h^2 term */
							t[i] = th[i] + 2 * h;
							up = measure_at(e, m, t, s);
							t[i] = th[i] - 2 * h;
							dn = measure_at(e, m, t, s);
							double fd2 = (up - dn) / (4 * h), a = grad[s * n + i];
							double tol = 1e-6 * fmax(fmax(fabs(a), fabs(fd)), val[s]) + 2 * fabs(fd - fd2);
							if (!(fabs(a - fd) <= tol))
								fprintf(stderr, "%s n %d k %d set %d joint %d: %.17g, differences %.17g\n",
								        ft_measure_name(m), n, k, s, i + 1, a, fd);
							assert_true(fabs(a - fd) <= tol);
							checked++;
						}
					}
				}
				free(val);
				free(grad);
				ft_grad_free(g);
				ft_measure_eval_free(e);
			}
	assert_int_equal(combos, NNEW * 15);
	assert_true(checked > 12000);
	gsl_rng_free(rng);
}

/* The direction for issue 16's measures, n = 3 .. 8, K = 1 .. 3: J d = 0
 * on the null space, and the measure rises along d at least |d|^2 to
 * first order (a difference quotient of ft_measure_eval_run). */
static void test_new_direction(void **state)
{
	(void)state;
	gsl_rng *rng = test_rng(161);
	int rose = 0;

	for (int n = 3; n <= 8; n++)
		for (int mi = 0; mi < NNEW; mi++) {
			ft_measure_id m = NEWM[mi];
			int k = 1 + (n + mi) % 3;
			if (k > n - 2)
				k = n - 2;
			ft_chain c = random_chain(rng, n, 0);
			random_pfail(rng, &c);
			ft_grad *g;
			ft_eval *e;
			assert_int_equal(ft_grad_create(&c, m, k, &g), FT_OK);
			assert_int_equal(ft_measure_eval_create(&c, k, 1u << m, &e), FT_OK);
			for (int trial = 0; trial < 4; trial++) {
				double th[FT_MAX_LINKS];
				for (int i = 0; i < n; i++)
					th[i] = uniform(rng, -PI, PI);
				rose += direction_rises(&c, g, e, m, th, trial % 4 == 3);
			}
			ft_grad_free(g);
			ft_measure_eval_free(e);
		}
	assert_true(rose > 150);
	gsl_rng_free(rng);
}

/* Every piece of every measure, n = 2 .. 8 (k = 1, 2 where allowed),
 * random chains with offsets and inertias and random configurations: the
 * analytic gradient against central differences, step 1e-6 (error of
 * order h^2 |sigma'''| + eps / h, some 1e-9 relative). */
static void test_against_differences(void **state)
{
	(void)state;
	gsl_rng *rng = test_rng(14);
	int checked = 0;

	for (int n = 2; n <= 8; n++)
		for (int mi = 0; mi < 4; mi++)
			for (int k = 1; k <= 2; k++) {
				ft_measure_id m = MEAS[mi];
				if (ft_measure_fault(m) ? k > n - 2 : k > 1)
					continue;
				ft_chain c = random_chain(rng, n, n % 2);
				ft_grad *g;
				ft_eval *e;
				assert_int_equal(ft_grad_create(&c, m, k, &g), FT_OK);
				assert_int_equal(ft_measure_eval_create(&c, k, 1u << m, &e), FT_OK);
				int np = ft_grad_npieces(g);
				double *val = malloc(sizeof(double) * np), *grad = malloc(sizeof(double) * np * n);
				for (int trial = 0; trial < 6; trial++) {
					double th[FT_MAX_LINKS], t[FT_MAX_LINKS], f;
					for (int i = 0; i < n; i++)
						th[i] = uniform(rng, -PI, PI);
					assert_int_equal(ft_grad_pieces(g, th, &f, val, grad), FT_OK);
					assert_close(f, measure_at(e, m, th, -1), 0);
					for (int s = 0; s < np; s++) {
						assert_close(val[s], measure_at(e, m, th, s), 0);
						if (!(val[s] > 1e-3))   /* sigma_2 = |t|-like at 0 */
							continue;
						for (int i = 0; i < n; i++) {
							const double h = 1e-6;
							memcpy(t, th, sizeof t);
							t[i] = th[i] + h;
							double up = measure_at(e, m, t, s);
							t[i] = th[i] - h;
							double dn = measure_at(e, m, t, s);
							double fd = (up - dn) / (2 * h);
							assert_rel(grad[s * n + i], fd, 1e-6, val[s]);
							checked++;
						}
					}
				}
				free(val);
				free(grad);
				ft_grad_free(g);
				ft_measure_eval_free(e);
			}
	assert_true(checked > 2000);
	gsl_rng_free(rng);
}

/* Near ties the pieces stay differentiable each: close to the paper's
 * optimum (60, 120), where all three kfm and dfm pieces tie, and close to
 * the km optimum's isotropy (sigma_1 / sigma_2 = 1.05 .. 1.5), each
 * piece's gradient against differences. */
static void test_near_ties(void **state)
{
	(void)state;
	ft_chain c = paper_arm(1);
	const ft_measure_id ms[] = {FT_KM, FT_KFM, FT_DFM};

	for (int q = 0; q < 3; q++) {
		ft_grad *g;
		ft_eval *e;
		assert_int_equal(ft_grad_create(&c, ms[q], 1, &g), FT_OK);
		assert_int_equal(ft_measure_eval_create(&c, 1, 1u << ms[q], &e), FT_OK);
		int np = ft_grad_npieces(g);
		for (int o = 0; o < 3; o++) {
			double off = (o + 1) * 1e-3 * (o % 2 ? -1 : 1);
			double th[3] = {0.3, (60 + 40 * off) * DEG, (120 - 25 * off) * DEG}, t[3], val[3], grad[9], f;
			if (ms[q] == FT_KM)     /* away from isotropy by 2 .. 6 degrees */
				th[1] = (60 + 2 * (o + 1)) * DEG;
			assert_int_equal(ft_grad_pieces(g, th, &f, val, grad), FT_OK);
			for (int s = 0; s < np; s++)
				for (int i = 0; i < 3; i++) {
					const double h = 1e-6;
					memcpy(t, th, sizeof t);
					t[i] += h;
					double up = measure_at(e, ms[q], t, s);
					t[i] -= 2 * h;
					double fd = (up - measure_at(e, ms[q], t, s)) / (2 * h);
					assert_rel(grad[s * 3 + i], fd, 1e-6, 1);
				}
		}
		ft_grad_free(g);
		ft_measure_eval_free(e);
	}
}

/* The direction: with the row space of J as constraint, J d = 0 to
 * round-off; the measure rises along it, a difference quotient at least
 * |d|^2 less a small allowance for pieces offset from the minimum; without
 * constraint the same over c-space.  Random chains, n = 3 .. 14 (from 9
 * links equal lengths, near-isotropic pieces in number). */
static void test_direction(void **state)
{
	(void)state;
	gsl_rng *rng = test_rng(141);
	int rose = 0;

	for (int n = 3; n <= 14; n++)
		for (int mi = 0; mi < 4; mi++) {
			ft_measure_id m = MEAS[mi];
			int k = ft_measure_fault(m) && n >= 5 && n <= 8 ? 2 : 1;
			ft_chain c = random_chain(rng, n, 0);
			/* beyond 8 links, equal links: near isotropy every piece
			 * brings its members, more candidates than one hull takes */
			for (int i = 0; n > 8 && i < n; i++)
				c.length[i] = 2.0 / n;
			ft_grad *g;
			ft_eval *e;
			assert_int_equal(ft_grad_create(&c, m, k, &g), FT_OK);
			assert_int_equal(ft_measure_eval_create(&c, k, 1u << m, &e), FT_OK);
			for (int trial = 0; trial < 8; trial++) {
				double th[FT_MAX_LINKS];
				for (int i = 0; i < n; i++)
					th[i] = uniform(rng, -PI, PI);
				rose += direction_rises(&c, g, e, m, th, trial % 4 == 3);
			}
			ft_grad_free(g);
			ft_measure_eval_free(e);
		}
	assert_true(rose > 150);
	gsl_rng_free(rng);
}

/* Zero at maxima known in closed form: the km optimum (any, 60, 120) of
 * the paper's arm over c-space, isotropic (sigma_1 = sigma_2: the family
 * case); the isotropic configuration (30, 60, 120) of section IV, where
 * all three kfm pieces tie, on the self-motion manifold of (0, 1); and off
 * them, in the direction of the maximum. */
static void test_zero_at_maxima(void **state)
{
	(void)state;
	ft_chain c = paper_arm(1);
	ft_grad *g;
	double d[3], f, J[6], Q[6];
	int r;

	assert_int_equal(ft_grad_create(&c, FT_KM, 1, &g), FT_OK);
	/* on the self-motion manifold of (1, 0), r = 1, through the
	 * isotropic (-60, 60, 120): the sampled members' hull holds 0 */
	double km[3] = {-60 * DEG, 60 * DEG, 120 * DEG};
	ft_jacobian(&c, km, J);
	ft_grad_row_basis(3, J, Q, &r);
	assert_int_equal(ft_grad_direction(g, km, Q, r, d, &f), FT_OK);
	assert_close(f, sqrt(1.5), 1e-15);
	assert_true(fabs(d[0]) + fabs(d[1]) + fabs(d[2]) <= 1e-9);
	km[1] = 70 * DEG;       /* theta2 above 60: d lowers it */
	assert_int_equal(ft_grad_direction(g, km, NULL, 0, d, &f), FT_OK);
	assert_true(d[1] < 0);
	ft_grad_free(g);

	assert_int_equal(ft_grad_create(&c, FT_KFM, 1, &g), FT_OK);
	double iso[3] = {30 * DEG, 60 * DEG, 120 * DEG};
	ft_jacobian(&c, iso, J);
	ft_grad_row_basis(3, J, Q, &r);
	assert_int_equal(ft_grad_direction(g, iso, Q, r, d, &f), FT_OK);
	assert_close(f, sqrt(0.5), 1e-15);
	assert_true(fabs(d[0]) + fabs(d[1]) + fabs(d[2]) <= 1e-12);
	/* the manifold of (0, 1) through (0, 90, 90): the direction climbs
	 * towards theta1 = 30 degrees */
	double start[3] = {0, 90 * DEG, 90 * DEG};
	ft_jacobian(&c, start, J);
	ft_grad_row_basis(3, J, Q, &r);
	assert_int_equal(ft_grad_direction(g, start, Q, r, d, &f), FT_OK);
	assert_true(d[0] > 0);
	ft_grad_free(g);
}

static void test_refusals(void **state)
{
	(void)state;
	ft_chain c = paper_arm(1), light = paper_arm(1);
	ft_grad *g = (ft_grad *)&c;

	assert_int_equal(ft_grad_create(&c, FT_MANIP, 1, &g), FT_EINVAL);
	assert_null(g);
	assert_int_equal(ft_grad_create(&c, FT_KDET, 1, &g), FT_EINVAL);
	assert_int_equal(ft_grad_create(&c, FT_DCOND, 1, &g), FT_EINVAL);
	assert_int_equal(ft_grad_create(&c, FT_NMEASURES, 1, &g), FT_EINVAL);
	/* an expected measure no k joints can fail together for */
	ft_chain sure = paper_arm(1);
	sure.pfail_given = true;
	sure.pfail[0] = sure.pfail[1] = sure.pfail[2] = 0;
	assert_int_equal(ft_grad_create(&sure, FT_EKFM, 1, &g), FT_EINVAL);
	assert_null(g);
	assert_int_equal(ft_grad_create(&c, FT_KFM, 2, &g), FT_EINVAL);
	light.mass[2] = light.inertia[2] = 0;
	assert_int_equal(ft_grad_create(&light, FT_SFM, 1, &g), FT_EINERTIA);
	assert_int_equal(ft_grad_create(&light, FT_ESDFM, 1, &g), FT_EINERTIA);
	assert_int_equal(ft_grad_create(&light, FT_DFM, 1, &g), FT_EINERTIA);
	assert_int_equal(ft_grad_create(&light, FT_KFM, 1, &g), FT_OK);
	ft_grad_free(g);
	/* at a singular configuration the direction has no gradient */
	double th[3] = {0, 0, 0}, d[3], f;
	assert_int_equal(ft_grad_create(&c, FT_KM, 1, &g), FT_OK);
	assert_int_equal(ft_grad_direction(g, th, NULL, 0, d, &f), FT_ESINGULAR);
	assert_true(d[0] == 0 && d[1] == 0 && d[2] == 0);
	ft_grad_free(g);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_against_differences),
		cmocka_unit_test(test_new_against_differences),
		cmocka_unit_test(test_new_direction),
		cmocka_unit_test(test_near_ties),
		cmocka_unit_test(test_direction),
		cmocka_unit_test(test_zero_at_maxima),
		cmocka_unit_test(test_refusals),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
