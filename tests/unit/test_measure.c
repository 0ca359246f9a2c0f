/* The measures of eqs. (3), (7), (9), (11) against independent derivations:
 * closed forms for the paper's arm, GSL's SVD and LU as a second algorithm,
 * brute-force enumeration of locked pairs, symmetry and scaling laws. */
#include <string.h>
#include <gsl/gsl_linalg.h>
#include "testutil.h"
#include "ftanalyze/jacobian.h"
#include "ftanalyze/inertia.h"
#include "ftanalyze/measure.h"

#define ALL (((1u << FT_NMEASURES) - 1) & ~(1u << FT_KDET))
#define MAXN FT_MAX_LINKS

/* Every test runs twice: on the fast path and on the LAPACK path. */
static bool use_lapack;

static ft_eval *new_eval(const ft_chain *c, int k, unsigned want)
{
	ft_eval *e = ft_eval_alloc(c, k, want);
	assert_non_null(e);
	ft_eval_set_lapack(e, use_lapack);
	return e;
}

static ft_result run(ft_eval *e, const double *theta)
{
	ft_result r;
	assert_int_equal(ft_eval_run(e, theta, &r), FT_OK);
	return r;
}

/* sigma_2 of A (2 x p, column-major) M^-1 (M p x p, or NULL for I) by GSL:
 * M inverted by LU, the product formed, Jacobi SVD of its transpose. */
static void gsl_svals(const double *A, const double *M, int p, double s[2])
{
	gsl_matrix *P = gsl_matrix_alloc(p, 2), *V = gsl_matrix_alloc(2, 2);
	gsl_vector *S = gsl_vector_alloc(2);
	gsl_matrix *Minv = gsl_matrix_alloc(p, p);
	if (M) {
		gsl_matrix *G = gsl_matrix_alloc(p, p);
		gsl_permutation *perm = gsl_permutation_alloc(p);
		int sign;
		for (int i = 0; i < p; i++)
			for (int j = 0; j < p; j++)
				gsl_matrix_set(G, i, j, M[i + p * j]);
		gsl_linalg_LU_decomp(G, perm, &sign);
		gsl_linalg_LU_invert(G, perm, Minv);
		gsl_matrix_free(G);
		gsl_permutation_free(perm);
	} else {
		gsl_matrix_set_identity(Minv);
	}
	for (int j = 0; j < p; j++)         /* P = (A Minv)^T, P_ji = sum_k A_ik Minv_kj */
		for (int i = 0; i < 2; i++) {
			double s_ = 0;
			for (int k = 0; k < p; k++)
				s_ += A[i + 2 * k] * gsl_matrix_get(Minv, k, j);
			gsl_matrix_set(P, j, i, s_);
		}
	gsl_linalg_SV_decomp_jacobi(P, V, S);
	s[0] = gsl_vector_get(S, 0);
	s[1] = gsl_vector_get(S, 1);
	gsl_matrix_free(P);
	gsl_matrix_free(V);
	gsl_matrix_free(Minv);
	gsl_vector_free(S);
}

static void test_second_algorithm(void **state)
{
	gsl_rng *r = test_rng(30);
	(void)state;
	for (int t = 0; t < 3000; t++) {
		int n = 3 + t % 8;
		ft_chain c = random_chain(r, n, t % 2);
		ft_eval *e = new_eval(&c, 1, ALL);
		double theta[MAXN], J[2 * MAXN], M[MAXN * MAXN], s[2], d[2];
		for (int i = 0; i < n; i++)
			theta[i] = uniform(r, -PI, PI);
		ft_result res = run(e, theta);
		ft_jacobian(&c, theta, J);
		ft_inertia(&c, theta, M);
		gsl_svals(J, NULL, n, s);
		gsl_svals(J, M, n, d);
		/* singular values carry absolute errors of order eps sigma_1 */
		assert_rel(res.value[FT_KM], s[1], 1e-12, s[0]);
		assert_rel(res.value[FT_MANIP], s[0] * s[1], 1e-10, 1e-12);
		assert_rel(res.value[FT_COND], s[0] / s[1], 1e-8, 1e-12);
		assert_rel(res.value[FT_DM], d[1], 1e-9, d[0]);
		assert_rel(res.value[FT_DMANIP], d[0] * d[1], 1e-9, 1e-12);
		assert_rel(res.value[FT_DCOND], d[0] / d[1], 1e-7, 1e-12);
		double kmin = INFINITY, dmin = INFINITY;
		for (int f = 0; f < n; f++) {
			int keep[MAXN], p = 0;
			double Jr[2 * MAXN], Mr[MAXN * MAXN];
			for (int j = 0; j < n; j++)
				if (j != f)
					keep[p++] = j;
			for (int a = 0; a < p; a++) {
				Jr[2 * a] = J[2 * keep[a]];
				Jr[2 * a + 1] = J[2 * keep[a] + 1];
				for (int b = 0; b < p; b++)
					Mr[a + p * b] = M[keep[a] + n * keep[b]];
			}
			gsl_svals(Jr, NULL, p, s);
			gsl_svals(Jr, Mr, p, d);
			assert_int_equal(ft_eval_subset(e, f)[0], f);
			assert_rel(res.each[FT_KFM][f], s[1], 1e-12, s[0]);
			assert_rel(res.each[FT_DFM][f], d[1], 1e-9, d[0]);
			kmin = fmin(kmin, s[1]);
			dmin = fmin(dmin, d[1]);
		}
		assert_rel(res.value[FT_KFM], kmin, 1e-10, 1e-12);
		assert_rel(res.value[FT_DFM], dmin, 1e-9, 1e-12);
		assert_true(res.value[FT_KFM] == res.each[FT_KFM][res.worst[FT_KFM]]);
		assert_true(res.value[FT_DFM] == res.each[FT_DFM][res.worst[FT_DFM]]);
		ft_eval_free(e);
	}
	gsl_rng_free(r);
}

static void test_theta1_independent(void **state)
{
	gsl_rng *r = test_rng(31);
	(void)state;
	for (int t = 0; t < 500; t++) {
		int n = 3 + t % 10;
		ft_chain c = random_chain(r, n, t % 2);
		ft_eval *e = new_eval(&c, 1, ALL);
		double theta[MAXN];
		for (int i = 0; i < n; i++)
			theta[i] = uniform(r, -PI, PI);
		ft_result a = run(e, theta);
		double base[FT_NMEASURES];
		memcpy(base, a.value, sizeof base);
		for (int q = 0; q < 5; q++) {
			theta[0] = uniform(r, -10, 10);
			ft_result b = run(e, theta);
			for (int m = 0; m < FT_NMEASURES; m++)
				assert_rel(b.value[m], base[m], 1e-9, 1e-12);
		}
		ft_eval_free(e);
	}
	gsl_rng_free(r);
}

/* sigma_2 of the 2 x 2 failure Jacobians of the paper's unit arm in closed
 * form, from the vectors r_i from joint i to the end effector:
 *   det 1J = sin t3,  det 2J = sin(t2 + t3) + sin t3,  det 3J = sin t2 + sin(t2 + t3),
 *   |r1|^2 = (1 + cos t2 + cos(t2+t3))^2 + (sin t2 + sin(t2+t3))^2,
 *   |r2|^2 = 2 + 2 cos t3,  |r3|^2 = 1,
 * and sigma_2^2 = 2 det^2 / (F + sqrt(F^2 - 4 det^2)) with F = ||fJ||_F^2. */
static void paper_failure_svals(double t2, double t3, double out[3])
{
	double r1 = pow(1 + cos(t2) + cos(t2 + t3), 2) + pow(sin(t2) + sin(t2 + t3), 2);
	double r2 = 2 + 2 * cos(t3), r3 = 1;
	double det[3] = {sin(t3), sin(t2 + t3) + sin(t3), sin(t2) + sin(t2 + t3)};
	double F[3] = {r2 + r3, r1 + r3, r1 + r2};
	for (int f = 0; f < 3; f++) {
		double disc = fmax(F[f] * F[f] - 4 * det[f] * det[f], 0);
		out[f] = sqrt(2 * det[f] * det[f] / (F[f] + sqrt(disc)));
	}
}

static void test_paper_failure_closed_form(void **state)
{
	ft_chain c = paper_arm(1.0 / 3);
	ft_eval *e = new_eval(&c, 1, 1u << FT_KFM);
	gsl_rng *r = test_rng(32);
	(void)state;
	for (int t = 0; t < 100000; t++) {
		double th[3] = {uniform(r, -PI, PI), uniform(r, -PI, PI), uniform(r, -PI, PI)}, ref[3];
		ft_result res = run(e, th);
		paper_failure_svals(th[1], th[2], ref);
		for (int f = 0; f < 3; f++)
			assert_close(res.each[FT_KFM][f], ref[f], 1e-13);
	}
	ft_eval_free(e);
	gsl_rng_free(r);
}

/* Section IV: the zero lines of kfm, all of them, and the same lines bound dfm.
 *   joint 1 locked: t3 = 0 or 180 (links 2 and 3 aligned, the paper's t3 = 0)
 *   joint 2 locked: t2 = -2 t3 (mod 360) or t2 = 180 (end effector on the line of link 3)
 *   joint 3 locked: t3 = -2 t2 (mod 360, the paper's) or t3 = 180 (end effector on the line of link 1) */
static void test_zero_lines(void **state)
{
	ft_chain c = paper_arm(1.0 / 3);
	ft_eval *e = new_eval(&c, 1, 1u << FT_KFM | 1u << FT_DFM);
	(void)state;
	for (double u = -179; u <= 179; u += 0.5) {
		struct { double t2, t3; int f; } on[] = {
			{u, 0, 0}, {u, 180, 0}, {u, -180, 0},
			{-2 * u, u, 1}, {180, u, 1}, {-180, u, 1},
			{u, -2 * u, 2}, {u, 180, 2},
		};
		for (size_t i = 0; i < sizeof on / sizeof on[0]; i++) {
			double th[3] = {0.3, on[i].t2 * DEG, on[i].t3 * DEG};
			ft_result res = run(e, th);
			assert_close(res.each[FT_KFM][on[i].f], 0, 1e-13);
			assert_close(res.each[FT_DFM][on[i].f], 0, 1e-12);
			assert_close(res.value[FT_KFM], 0, 1e-13);
			/* 0.7 degrees off the line (never onto another zero line of
			 * the same joint, since u is a multiple of 0.5) it is regular;
			 * where two zero lines of one joint cross, sigma_2 grows only
			 * as the product of the distances to both: 1e-6 bounds it. */
			double t2 = on[i].t2 + (on[i].f == 1 ? 0.7 : 0);
			double t3 = on[i].t3 + (on[i].f == 1 ? 0 : 0.7);
			double off[3] = {0.3, t2 * DEG, t3 * DEG}, ref[3];
			res = run(e, off);
			paper_failure_svals(off[1], off[2], ref);
			assert_true(ref[on[i].f] > 1e-6);
			assert_close(res.each[FT_KFM][on[i].f], ref[on[i].f], 1e-13);
			assert_true(res.each[FT_DFM][on[i].f] > 1e-7);
		}
	}
	ft_eval_free(e);
}

static void test_reach_singularity(void **state)
{
	ft_chain c = paper_arm(1.0 / 3);
	ft_eval *e = new_eval(&c, 1, ALL);
	(void)state;
	for (double t1 = -PI; t1 <= PI; t1 += 0.1) {
		double th[3] = {t1, 0, 0};
		ft_result res = run(e, th);
		assert_close(res.value[FT_KM], 0, 1e-14);
		assert_close(res.value[FT_DM], 0, 1e-13);
		assert_close(res.value[FT_KFM], 0, 1e-14);
		assert_close(res.value[FT_DFM], 0, 1e-13);
		assert_close(res.value[FT_MANIP], 0, 1e-13);
		assert_true(res.value[FT_COND] > 1e13);
	}
	ft_eval_free(e);
}

/* The isotropic configuration of the unit arm, derived: with r = |x| = 1 the
 * joints and end effector form a rhombus; sum_i r_i r_i^T = s^2 I needs its
 * angle at the end effector to be 120 degrees, so (t2, t3) = +-(60, 120), and
 * then s^2 = (|r1|^2 + |r2|^2 + |r3|^2) / 2 = 3/2.  Every pair of the r_i is
 * then 60 or 120 degrees apart with unit lengths, so each failure leaves
 * sigma_2^2 = 1 - cos 60 = 1/2: kfm = sqrt(1/2) with all three joints tied. */
static void test_isotropic(void **state)
{
	ft_chain c = paper_arm(1.0 / 3);
	ft_eval *e = new_eval(&c, 1, ALL);
	(void)state;
	for (int sign = -1; sign <= 1; sign += 2) {
		double th[3] = {0.4, sign * 60 * DEG, sign * 120 * DEG}, x[2];
		ft_result res = run(e, th);
		assert_close(res.value[FT_KM], sqrt(1.5), 1e-14);
		assert_close(res.value[FT_COND], 1, 1e-7);
		assert_close(res.value[FT_MANIP], 1.5, 1e-14);
		assert_close(res.value[FT_KFM], sqrt(0.5), 1e-14);
		for (int f = 0; f < 3; f++)
			assert_close(res.each[FT_KFM][f], sqrt(0.5), 1e-14);
		ft_chain_end(&c, th, x);
		assert_close(hypot(x[0], x[1]), 1, 1e-15);
	}
	/* and both are global maxima (section IV): a 1-degree scan of the plane */
	double kmax = 0, kfmax = 0;
	for (int a = -180; a < 180; a++)
		for (int b = -180; b < 180; b++) {
			double th[3] = {0, a * DEG, b * DEG};
			ft_result res = run(e, th);
			kmax = fmax(kmax, res.value[FT_KM]);
			kfmax = fmax(kfmax, res.value[FT_KFM]);
		}
	assert_close(kmax, sqrt(1.5), 1e-12);
	assert_close(kfmax, sqrt(0.5), 1e-12);
	ft_eval_free(e);
}

/* M scales with the masses (and thin-rod inertias), so J M^-1 scales as 1/c. */
static void test_mass_scaling(void **state)
{
	gsl_rng *r = test_rng(33);
	(void)state;
	for (int t = 0; t < 300; t++) {
		int n = 3 + t % 6;
		ft_chain c = random_chain(r, n, 1), cs = c;
		double k = pow(10, uniform(r, -2, 2)), th[MAXN];
		for (int i = 0; i < n; i++) {
			cs.mass[i] = c.mass[i] * k;
			th[i] = uniform(r, -PI, PI);
		}
		ft_chain_default_rods(&cs);
		ft_eval *a = new_eval(&c, 1, ALL), *b = new_eval(&cs, 1, ALL);
		ft_result ra = run(a, th), rb = run(b, th);
		assert_rel(rb.value[FT_DM], ra.value[FT_DM] / k, 1e-10, 1e-14);
		assert_rel(rb.value[FT_DFM], ra.value[FT_DFM] / k, 1e-10, 1e-14);
		assert_rel(rb.value[FT_DMANIP], ra.value[FT_DMANIP] / (k * k), 1e-10, 1e-14);
		assert_rel(rb.value[FT_DCOND], ra.value[FT_DCOND], 1e-8, 1e-14);
		assert_true(rb.value[FT_KM] == ra.value[FT_KM]);
		assert_true(rb.value[FT_KFM] == ra.value[FT_KFM]);
		ft_eval_free(a);
		ft_eval_free(b);
	}
	gsl_rng_free(r);
}

/* k = 2 on a 4-link arm: every locked pair leaves a 2 x 2 system, enumerated
 * here by brute force with closed-form singular values and a closed-form
 * 2 x 2 inverse of the reduced inertia matrix. */
static void test_two_failures_brute_force(void **state)
{
	gsl_rng *r = test_rng(34);
	(void)state;
	for (int t = 0; t < 20000; t++) {
		ft_chain c = random_chain(r, 4, t % 2);
		ft_eval *e = new_eval(&c, 2, ALL);
		double th[4], J[8], M[16];
		for (int i = 0; i < 4; i++)
			th[i] = uniform(r, -PI, PI);
		ft_result res = run(e, th);
		ft_jacobian(&c, th, J);
		ft_inertia(&c, th, M);
		assert_int_equal(ft_eval_nsubsets(e), 6);
		int s = 0;
		double kmin = INFINITY, dmin = INFINITY;
		for (int a = 0; a < 4; a++)
			for (int b = a + 1; b < 4; b++, s++) {
				int p = -1, q = -1;
				for (int j = 0; j < 4; j++)
					if (j != a && j != b)
						(p < 0 ? (p = j) : (q = j));
				const int *lk = ft_eval_subset(e, s);
				assert_true(lk[0] == a && lk[1] == b);
				double sv[2];
				/* fJ = [J_p J_q] */
				svd2_closed(J[2 * p], J[2 * q], J[2 * p + 1], J[2 * q + 1], sv);
				assert_close(res.each[FT_KFM][s], sv[1], 1e-12);
				kmin = fmin(kmin, sv[1]);
				/* fM^-1 = [Mqq -Mpq; -Mpq Mpp] / det */
				double mpp = M[p + 4 * p], mqq = M[q + 4 * q], mpq = M[p + 4 * q];
				double det = mpp * mqq - mpq * mpq;
				double i00 = mqq / det, i01 = -mpq / det, i11 = mpp / det;
				double a00 = J[2 * p] * i00 + J[2 * q] * i01, a01 = J[2 * p] * i01 + J[2 * q] * i11;
				double a10 = J[2 * p + 1] * i00 + J[2 * q + 1] * i01, a11 = J[2 * p + 1] * i01 + J[2 * q + 1] * i11;
				svd2_closed(a00, a01, a10, a11, sv);
				assert_rel(res.each[FT_DFM][s], sv[1], 1e-10, sv[0]);
				dmin = fmin(dmin, sv[1]);
			}
		assert_close(res.value[FT_KFM], kmin, 1e-12);
		assert_true(res.value[FT_KFM] == res.each[FT_KFM][res.worst[FT_KFM]]);
		assert_true(res.value[FT_DFM] == res.each[FT_DFM][res.worst[FT_DFM]]);
		assert_rel(res.value[FT_DFM], dmin, 1e-9, 1e-5);
		ft_eval_free(e);
	}
	gsl_rng_free(r);
}

static void test_singular_inertia(void **state)
{
	ft_chain c = {.n = 3, .length = {1, 1, 1}, .mass = {1, 1, 0}};
	double th[3] = {0, 0.5, 0.5};
	ft_result res;
	(void)state;
	ft_chain_default_rods(&c);
	assert_int_equal(ft_chain_last_massive(&c), 1);
	ft_eval *e = new_eval(&c, 1, ALL);
	assert_int_equal(ft_eval_run(e, th, &res), FT_EINERTIA);
	assert_int_equal(res.bad_joint, 3);
	ft_eval_free(e);
	/* the kinematic measures need no masses */
	e = new_eval(&c, 1, 1u << FT_KM | 1u << FT_KFM);
	assert_int_equal(ft_eval_run(e, th, &res), FT_OK);
	ft_eval_free(e);
}

static void test_subset_count(void **state)
{
	(void)state;
	assert_int_equal(ft_subset_count(4, 2), 6);
	assert_int_equal(ft_subset_count(32, 3), 4960);
	assert_int_equal(ft_subset_count(32, 1), 32);
	assert_int_equal(ft_subset_count(20, 10), 184756 > FT_MAX_SUBSETS ? -1 : 184756);
	assert_int_equal(ft_subset_count(32, 16), -1);
	assert_int_equal(ft_measure_lookup("dfm"), FT_DFM);
	assert_int_equal(ft_measure_lookup("DFM"), -1);
}

static int set_fast(void **state) { (void)state; use_lapack = false; return 0; }
static int set_lapack(void **state) { (void)state; use_lapack = true; return 0; }
#define BOTH(f) {#f " (fast path)", f, set_fast, NULL, NULL}, \
	{#f " (LAPACK path)", f, set_lapack, NULL, NULL}

int main(void)
{
	const struct CMUnitTest tests[] = {
		BOTH(test_second_algorithm),
		BOTH(test_theta1_independent),
		BOTH(test_paper_failure_closed_form),
		BOTH(test_zero_lines),
		BOTH(test_reach_singularity),
		BOTH(test_isotropic),
		BOTH(test_mass_scaling),
		BOTH(test_two_failures_brute_force),
		BOTH(test_singular_inertia),
		BOTH(test_subset_count),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
