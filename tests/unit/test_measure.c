/* The measures of eqs. (3), (7), (9), (11) against independent derivations:
 * closed forms for the paper's arm, GSL's SVD and LU as a second algorithm,
 * brute-force enumeration of locked pairs, symmetry and scaling laws. */
#include <float.h>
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
	ft_eval *e = test_eval(c, k, want);
	assert_non_null(e);
	ft_measure_eval_set_lapack(e, use_lapack);
	return e;
}

static ft_result run(ft_eval *e, const double *theta)
{
	ft_result r;
	assert_int_equal(ft_measure_eval_run(e, theta, &r), FT_OK);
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
			assert_int_equal(ft_measure_eval_subset(e, f)[0], f);
			assert_rel(res.each[FT_KFM][f], s[1], 1e-12, s[0]);
			assert_rel(res.each[FT_DFM][f], d[1], 1e-9, d[0]);
			kmin = fmin(kmin, s[1]);
			dmin = fmin(dmin, d[1]);
		}
		assert_rel(res.value[FT_KFM], kmin, 1e-10, 1e-12);
		assert_rel(res.value[FT_DFM], dmin, 1e-9, 1e-12);
		assert_true(res.value[FT_KFM] == res.each[FT_KFM][res.worst[FT_KFM]]);
		assert_true(res.value[FT_DFM] == res.each[FT_DFM][res.worst[FT_DFM]]);
		ft_measure_eval_free(e);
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
		ft_measure_eval_free(e);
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
	ft_measure_eval_free(e);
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
	ft_measure_eval_free(e);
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
	ft_measure_eval_free(e);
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
	ft_measure_eval_free(e);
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
		ft_measure_eval_free(a);
		ft_measure_eval_free(b);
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
		assert_int_equal(ft_measure_eval_nsubsets(e), 6);
		int s = 0;
		double kmin = INFINITY, dmin = INFINITY;
		for (int a = 0; a < 4; a++)
			for (int b = a + 1; b < 4; b++, s++) {
				int p = -1, q = -1;
				for (int j = 0; j < 4; j++)
					if (j != a && j != b)
						(p < 0 ? (p = j) : (q = j));
				const int *lk = ft_measure_eval_subset(e, s);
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
		ft_measure_eval_free(e);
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
	assert_int_equal(ft_measure_eval_run(e, th, &res), FT_EINERTIA);
	assert_int_equal(res.bad_joint, 3);
	ft_measure_eval_free(e);
	/* the kinematic measures need no masses */
	e = new_eval(&c, 1, 1u << FT_KM | 1u << FT_KFM);
	assert_int_equal(ft_measure_eval_run(e, th, &res), FT_OK);
	ft_measure_eval_free(e);
}

static void test_subset_count(void **state)
{
	(void)state;
	assert_int_equal(ft_measure_subset_count(4, 2), 6);
	assert_int_equal(ft_measure_subset_count(32, 3), 4960);
	assert_int_equal(ft_measure_subset_count(32, 1), 32);
	assert_int_equal(ft_measure_subset_count(20, 10), 184756 > FT_MAX_SUBSETS ? -1 : 184756);
	assert_int_equal(ft_measure_subset_count(32, 16), -1);
	assert_int_equal(ft_measure_lookup("dfm"), FT_DFM);
	assert_int_equal(ft_measure_lookup("DFM"), -1);
}

#define WIDE (1u << FT_KM | 1u << FT_DM | 1u << FT_KFM | 1u << FT_DFM | 1u << FT_COND | 1u << FT_DCOND)

/* c with lengths and offsets times L, masses times W and given inertias
 * times W L^2 (formed in long double, whose range holds the intermediate
 * products); thin-rod inertias recomputed. */
static ft_chain scaled_chain(const ft_chain *c, double L, double W)
{
	ft_chain s = *c;
	for (int i = 0; i < c->n; i++) {
		s.length[i] = c->length[i] * L;
		s.com[i] = c->com[i] * L;
		s.mass[i] = c->mass[i] * W;
		if (c->inertia_given)
			s.inertia[i] = (double)((long double)c->inertia[i] * W * L * L);
	}
	ft_chain_default_rods(&s);
	return s;
}

/* The units of a robot do not matter: lengths times L and masses times W,
 * L and W anywhere in 10^-300..10^300 (and the inertias, m l^2, too),
 * against the robot in units near 1 and the scaling laws km, kfm ~ L,
 * dm, dfm ~ 1 / (W L), cond, dcond unchanged; exactly (bit for bit) for
 * L a power of two and W a power of four (M ~ W L^2 has an even exponent,
 * so that its Cholesky factor scales exactly).
 * And the other path on the scaled robot. */
static void test_unit_scaling(void **state)
{
	gsl_rng *r = test_rng(36);
	(void)state;
	for (int t = 0; t < 3000; t++) {
		int n = 3 + t % 6;
		ft_chain c = random_chain(r, n, t % 2);
		double u = uniform(r, -300, 300);
		double vlo = fmax(-300, fmax(-300 - u, -300 - 2 * u)), vhi = fmin(300, fmin(300 - u, 300 - 2 * u));
		double v = uniform(r, vlo, vhi), th[MAXN];
		bool pow2 = t % 4 == 0;
		double L = pow2 ? ldexp(1, (int)(u * 3.32)) : pow(10, u);
		double W = pow2 ? ldexp(1, 2 * (int)(v * 1.66)) : pow(10, v);
		if (pow2 && (fabs(log10(L) + log10(W)) > 300 || fabs(log10(W) + 2 * log10(L)) > 300))
			continue;
		ft_chain cs = scaled_chain(&c, L, W);
		int link;
		ft_chain_field what;
		assert_int_equal(ft_chain_check(&cs, &link, &what), FT_OK);
		for (int i = 0; i < n; i++)
			th[i] = uniform(r, -PI, PI);
		ft_eval *a = new_eval(&c, 1, WIDE), *b = new_eval(&cs, 1, WIDE);
		ft_eval *o = new_eval(&cs, 1, WIDE);
		ft_measure_eval_set_lapack(o, !use_lapack);
		ft_result ra = run(a, th), rb = run(b, th), ro = run(o, th);
		double dl = 1 / W / L;
		if (pow2) {
			assert_true(rb.value[FT_KM] == ra.value[FT_KM] * L);
			assert_true(rb.value[FT_KFM] == ra.value[FT_KFM] * L);
			assert_true(rb.value[FT_DM] == ra.value[FT_DM] * dl);
			assert_true(rb.value[FT_DFM] == ra.value[FT_DFM] * dl);
			for (int f = 0; f < n; f++)
				assert_true(rb.each[FT_DFM][f] == ra.each[FT_DFM][f] * dl);
		}
		/* relative perturbations of 1e-16 in the scaled lengths and masses */
		assert_rel(rb.value[FT_KM], ra.value[FT_KM] * L, 1e-14, L);
		assert_rel(rb.value[FT_KFM], ra.value[FT_KFM] * L, 1e-14, L);
		assert_rel(rb.value[FT_DM], ra.value[FT_DM] * dl, 1e-11, dl);
		assert_rel(rb.value[FT_DFM], ra.value[FT_DFM] * dl, 1e-11, dl);
		assert_rel(rb.value[FT_COND], ra.value[FT_COND], 1e-10, 1);
		assert_rel(rb.value[FT_DCOND], ra.value[FT_DCOND], 1e-8, 1);
		for (int m = 0; m < FT_NMEASURES; m++)
			if (WIDE & 1u << m)
				assert_rel(ro.value[m], rb.value[m], 1e-9,
				           m == FT_KM || m == FT_KFM ? L : m == FT_DM || m == FT_DFM ? dl : 1);
		ft_measure_eval_free(a);
		ft_measure_eval_free(b);
		ft_measure_eval_free(o);
	}
	gsl_rng_free(r);
}

/* manip and kdet scale as L^2, dmanip as 1 / (W L)^2, over the ranges
 * where these fit. */
static void test_unit_scaling_squares(void **state)
{
	gsl_rng *r = test_rng(37);
	(void)state;
	for (int t = 0; t < 500; t++) {
		ft_chain c = random_chain(r, 3, t % 2);
		double u = uniform(r, -150, 150), v = uniform(r, -150 - u, 150 - u);
		double L = pow(10, u), W = pow(10, v), th[3], dl = 1 / W / L;
		ft_chain cs = scaled_chain(&c, L, W);
		for (int i = 0; i < 3; i++)
			th[i] = uniform(r, -PI, PI);
		unsigned want = 1u << FT_MANIP | 1u << FT_DMANIP | 1u << FT_KDET;
		ft_eval *a = new_eval(&c, 1, want), *b = new_eval(&cs, 1, want);
		ft_result ra = run(a, th), rb = run(b, th);
		assert_rel(rb.value[FT_MANIP], ra.value[FT_MANIP] * L * L, 1e-13, L * L);
		assert_rel(rb.value[FT_KDET], ra.value[FT_KDET] * L * L, 1e-13, L * L);
		assert_rel(rb.value[FT_DMANIP], ra.value[FT_DMANIP] * dl * dl, 1e-10, dl * dl);
		ft_measure_eval_free(a);
		ft_measure_eval_free(b);
	}
	gsl_rng_free(r);
}

/* The paper's arm at the isotropic configuration (0, 60, 120) at extreme
 * scales: km = sqrt(3/2) l and kfm = sqrt(1/2) l (test_isotropic), dm and
 * dfm 1 / (m l) times their values for unit lengths and masses; links of
 * 1e200 whose inertia products m l^2 overflow inside M; and FT_ERANGE
 * where a measure itself does not fit in a double. */
static void test_extreme_robots(void **state)
{
	double th[3] = {0, 60 * DEG, 120 * DEG};
	ft_chain unit = paper_arm(1);
	ft_eval *e = new_eval(&unit, 1, WIDE);
	ft_result ru = run(e, th), rr;
	static const double ls[] = {1e-300, 1e-160, 1, 1e160, 1e200, 1e300, 1e308};
	static const double ms[] = {1e-300, 1e-200, 1e-160, 1e-100, 1, 1e100, 1e160, 1e200, 1e300};
	(void)state;
	ft_measure_eval_free(e);
	for (size_t i = 0; i < sizeof ls / sizeof *ls; i++) {
		for (size_t j = 0; j < sizeof ms / sizeof *ms; j++) {
			double l = ls[i], m = ms[j];
			long double dl = 1.0L / m / l, dmw = ru.value[FT_DM] * dl, dfw = ru.value[FT_DFM] * dl;
			ft_chain c = {.n = 3};
			for (int q = 0; q < 3; q++) {
				c.length[q] = l;
				c.mass[q] = m;
			}
			ft_chain_default_rods(&c);      /* inertia may overflow: the evaluator recomputes it */
			e = new_eval(&c, 1, WIDE);
			ft_status st = ft_measure_eval_run(e, th, &rr);
			if (dmw > DBL_MAX || dfw > DBL_MAX || dmw < 0x1p-1075L || dfw < 0x1p-1075L) {
				if (st != FT_ERANGE)
					print_error("l = %g, m = %g\n", l, m);
				assert_int_equal(st, FT_ERANGE);
				ft_measure_eval_free(e);
				continue;
			}
			if (st != FT_OK)
				print_error("l = %g, m = %g\n", l, m);
			assert_int_equal(st, FT_OK);
			assert_rel(rr.value[FT_KM], sqrt(1.5) * l, 1e-15, 0);
			assert_rel(rr.value[FT_KFM], sqrt(0.5) * l, 1e-15, 0);
			/* full precision (a few ulps: l and m are rounded decimals), or that of a subnormal */
			assert_close(rr.value[FT_DM], (double)dmw, fmax(2e-15 * (double)dmw, 0x1p-1074));
			assert_close(rr.value[FT_DFM], (double)dfw, fmax(2e-15 * (double)dfw, 0x1p-1074));
			assert_rel(rr.value[FT_DCOND], ru.value[FT_DCOND], 1e-14, 0);
			ft_measure_eval_free(e);
		}
	}
	/* km beyond DBL_MAX, and dm with lengths of 1e200 and masses 1 given
	 * as point masses (inertia 0), M ~ 1e400: right */
	ft_chain c = paper_arm(1);
	for (int q = 0; q < 3; q++)
		c.length[q] = 1.7e308;
	e = new_eval(&c, 1, 1u << FT_KM);
	assert_int_equal(ft_measure_eval_run(e, th, &rr), FT_ERANGE);
	ft_measure_eval_free(e);
	ft_chain pm = paper_arm(1), pmb;
	pm.inertia_given = pm.com_given = true;
	for (int q = 0; q < 3; q++)
		pm.inertia[q] = 0;
	pmb = pm;
	for (int q = 0; q < 3; q++) {
		pmb.length[q] = 1e200;
		pmb.com[q] = 0.5e200;
	}
	ft_eval *a = new_eval(&pm, 1, WIDE), *b = new_eval(&pmb, 1, WIDE);
	ft_result ra = run(a, th), rb = run(b, th);
	/* (a few ulps: 1e-200 is no power of 2, so the two robots' matrices
	 * are scaled copies only to round-off, and the LAPACK path's last
	 * bits depend on the machine's BLAS kernel: OpenBLAS's AMD Zen
	 * kernels gave 4.7 ulps here where the Intel Haswell ones gave less
	 * than 4.5) */
	assert_rel(rb.value[FT_DM], ra.value[FT_DM] * 1e-200, 4e-15, 0);
	assert_rel(rb.value[FT_DFM], ra.value[FT_DFM] * 1e-200, 4e-15, 0);
	assert_rel(rb.value[FT_KM], sqrt(1.5) * 1e200, 1e-15, 0);
	ft_measure_eval_free(a);
	ft_measure_eval_free(b);
}

/* Angles: degrees within +-360 convert exactly as deg * (pi / 180) did
 * before; beyond, 360 k + x (|k| >= 2, |x| < 180) gives what x gives, bit
 * for bit; the
 * reductions of 1e17 (280), -1e17, 1.2345678925e18 (160) and +-1e300 (0)
 * are from integer arithmetic; those of radians from 700-digit pi (mpmath). */
static void test_angle_reduction(void **state)
{
	gsl_rng *r = test_rng(38);
	static const double x[] = {-179.75, -120, -90, -0.5, 0, 45.25, 60, 90, 179.5};
	static const double k[] = {2, -2, 7, -1000, 123456789, -123456789, 1e12, -1e12};
	(void)state;
	for (int i = -1440; i <= 1440; i++)
		assert_true(ft_angle_from_deg(i / 4.0) == i / 4.0 * (PI / 180));
	for (int t = 0; t < 100000; t++) {
		double d = uniform(r, -360, 360);
		assert_true(ft_angle_from_deg(d) == d * (PI / 180));
	}
	for (size_t i = 0; i < sizeof x / sizeof *x; i++)
		for (size_t j = 0; j < sizeof k / sizeof *k; j++)
			assert_true(ft_angle_from_deg(360 * k[j] + x[i]) == ft_angle_from_deg(x[i]));
	assert_true(ft_angle_from_deg(1e17) == ft_angle_from_deg(280 - 360));
	assert_true(ft_angle_from_deg(-1e17) == ft_angle_from_deg(360 - 280));
	assert_true(ft_angle_from_deg(1.2345678925e18) == ft_angle_from_deg(160));
	assert_true(ft_angle_from_deg(1e300) == 0 && ft_angle_from_deg(-1e300) == 0);
	assert_close(ft_angle_reduce(1e17), -2.6584887370946804251, 4e-16);
	assert_close(ft_angle_reduce(1e300), -2.1838724841522326117, 4e-16);
	assert_close(ft_angle_reduce(-1e300), 2.1838724841522326117, 4e-16);
	assert_close(ft_angle_reduce(1e9), 0.57739542350138516941, 4e-16);
	assert_close(ft_angle_reduce(1.2345678925e18), -3.0739183821218012047, 4e-16);
	for (int t = 0; t < 10000; t++) {
		double a = uniform(r, -2 * PI, 2 * PI);
		assert_true(ft_angle_reduce(a) == a && ft_angle_to_rad(a, true) == a);
		assert_true(ft_angle_to_rad(a * 50, false) == ft_angle_from_deg(a * 50));
	}
	gsl_rng_free(r);
}

/* ft_torus_near against the distance by remainder (the definition): the
 * same verdict on random pairs in boxes up to 2 pi wide, 1 to 31
 * dimensions, radii about the distance itself (within 1e-9 of it too, where
 * the early stop must not decide), and differences of exactly +-pi. */
static void test_torus_near(void **state)
{
	gsl_rng *r = test_rng(39);
	(void)state;
	for (int t = 0; t < 200000; t++) {
		int d = 1 + t % 31;
		double a[32], b[32], s = 0, lo = uniform(r, -2 * PI, 0), w = uniform(r, 0, 2 * PI);
		for (int i = 0; i < d; i++) {
			a[i] = lo + w * gsl_rng_uniform(r);
			b[i] = t % 97 == 0 && i == 0 ? a[i] + (t % 2 ? PI : -PI) : lo + w * gsl_rng_uniform(r);
			double u = remainder(a[i] - b[i], 2 * PI);
			s += u * u;
		}
		double dist = sqrt(s), rad = t % 3 == 0 ? dist * (1 + uniform(r, -1e-9, 1e-9)) : dist * uniform(r, 0.2, 2);
		if (t % 5 == 0)
			rad = dist;     /* not nearer than its own distance */
		assert_int_equal(ft_torus_near(d, a, b, rad), dist < rad);
	}
	gsl_rng_free(r);
}

/* Tolerances relative to the matrix norms (here about 1) for measures at
 * two angles that are equal mod 360 degrees but round differently: the
 * measures to 2e-15 (the rounding of a rotated arm's Jacobian is a few
 * ulps, and dgesvd's backward error too), the products of singular values
 * to 1e-14, the condition numbers (ratios with a small sigma_min) to 1e-13. */
static double angle_tol(int m)
{
	return m == FT_COND || m == FT_DCOND ? 1e-13 : m == FT_MANIP || m == FT_DMANIP ? 1e-14 : 2e-15;
}

static void assert_same_measures(ft_eval *e, const double *a, const double *b, double scale)
{
	ft_result ra = run(e, a), rb = run(e, b);
	for (int m = 0; m < FT_NMEASURES; m++)
		if (ALL & 1u << m)
			assert_rel(ra.value[m], rb.value[m], scale * angle_tol(m), 1);
}

/* Measures at huge angles against those at the reduced angles, in
 * [-180, 180] (1e17 = 360 * 277777777777777 + 280, by integer arithmetic):
 * the same to 1e-15 (they are bit for bit); and against equivalent angles
 * that round differently (280 for -80; theta1 = 0 for theta1 = 1e9, since
 * no measure depends on theta1) to angle_tol: no false singularity at 1e17
 * degrees (kfm as at 280), theta1 independence at 1e9 degrees, +-1e300,
 * 360 k + x, and 1e17 radians against its 700-digit reduction. */
static void test_huge_angles(void **state)
{
	static const double cases[][9] = {      /* degrees: huge, reduced, equivalent */
		{0, 1e17, 4, 0, -80, 4, 0, 280, 4},
		{1e9, 60, 120, -80, 60, 120, 0, 60, 120},
		{1e9, 30, -100, -80, 30, -100, 0, 30, -100},
		{0, 60, 1e300, 0, 60, 0, 0, 60, 0},
		{-1e300, 1e17, -1e17, 0, -80, 80, 0, 280, 80},
		{360e12 + 30, -360e12 + 45, 3600 + 170, 30, 45, 170, 30, 45, 170},
		{720 + 30, -720 + 45, -360 - 170, 30, 45, -170, 30, 45, 190},
	};
	ft_chain c = paper_arm(1.0 / 3);
	ft_eval *e = new_eval(&c, 1, ALL);
	(void)state;
	for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
		double a[3], b[3], d[3];
		for (int q = 0; q < 3; q++) {
			a[q] = ft_angle_from_deg(cases[i][q]);
			b[q] = cases[i][q + 3] * DEG;
			d[q] = cases[i][q + 6] * DEG;
		}
		assert_same_measures(e, a, b, 0.5);
		assert_same_measures(e, a, d, 1);
	}
	double ra[3] = {ft_angle_reduce(0), ft_angle_reduce(1e17), ft_angle_reduce(4)};
	double rb[3] = {0, -2.6584887370946804251, 4};
	assert_same_measures(e, ra, rb, 1);
	ft_measure_eval_free(e);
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
		BOTH(test_unit_scaling),
		BOTH(test_unit_scaling_squares),
		BOTH(test_extreme_robots),
		BOTH(test_angle_reduction),
		cmocka_unit_test(test_torus_near),
		BOTH(test_huge_angles),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
