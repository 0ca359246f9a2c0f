/* sfm and sdfm, the free-swinging failure measures, against the full
 * dynamics at rest: the test builds J and M itself (M = sum over the links
 * of m_i Jc_i^T Jc_i + I_i w_i^T w_i, Jc_i the Jacobian of link i's centre
 * of mass, w_i its angular velocity's), solves M theta'' = tau by LU (GSL)
 * for unit torques on the healthy joints with tau_f = 0, and takes x'' =
 * J theta'' (zero velocity: no Coriolis or centrifugal term; no gravity).
 * Those x'' are the columns of D = (J M^-1)_a, whose sigma_min (dgesvd) is
 * sdfm's; the healthy accelerations they come with, A = (M^-1)_aa, give the
 * free-swinging Jacobian D A^-1, whose sigma_min is sfm's.  The same
 * matrices against the formulas J_a - J_f M_ff^-1 M_fa and its product
 * with the inverse Schur complement.  Random arms of 3 to 8 links, 1 to 3
 * failed joints, random and nearly singular configurations, both paths.
 * Then closed forms: a base joint whose link is very heavy does not move
 * when it swings free (sfm_1 -> kfm_1, sdfm_1 -> dfm_1); a last link
 * balanced on its joint (centre of mass at it) keeps its orientation, so
 * the tip moves as the joint does (sfm_n = km of the arm without it); a
 * massless last link with a point mass at its tip only pushes along
 * itself (sfm_n = 0).  And the units, and a singular M_ff.
 * FT_TEST_SCALE (default 1) scales the counts. */
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_linalg.h>
#include "testutil.h"
#include "testlapack.h"

#define MAXN 8
#define EPS 0x1p-52

/* sigma_min of the 2 x p matrix X (column-major), dgesvd's. */
static double smin(int p, const double *X)
{
	double a[2 * MAXN], s[2], sup[2];

	memcpy(a, X, sizeof(double) * (size_t)(2 * p));
	assert_int_equal(gesvd(LAPACK_COL_MAJOR, 'N', 'N', 2, p, a, 2, s, NULL, 1, NULL, 1, sup), 0);
	return s[1];
}

/* A random angle, or for a nearly singular J 0 or pi moved by as little
 * as 1e-12. */
static double angle(gsl_rng *r, bool near)
{
	if (!near)
		return uniform(r, -PI, PI);
	return (gsl_rng_uniform(r) < 0.5 ? 0 : PI) + (gsl_rng_uniform(r) < 0.5 ? -1 : 1) *
	       pow(10, uniform(r, -12, -2));
}

static double norm2(int p, const double *X)   /* Frobenius norm of 2 x p */
{
	double s = 0;
	for (int i = 0; i < 2 * p; i++)
		s += X[i] * X[i];
	return sqrt(s);
}

static void test_full_dynamics(void **state)
{
	gsl_rng *r = test_rng(1998);
	long cases = (long)(1000 * test_scale());

	(void)state;
	if (!gesvd)
		skip();
	for (long t = 0; t < cases; t++) {
		int n = 3 + (int)gsl_rng_uniform_int(r, MAXN - 2);
		int k = 1 + (int)gsl_rng_uniform_int(r, n - 2 < 3 ? n - 2 : 3), p = n - k;
		bool near = gsl_rng_uniform(r) < 0.3;
		ft_chain c = random_chain(r, n, gsl_rng_uniform_int(r, 2));
		double theta[MAXN], J[2 * MAXN], M[MAXN * MAXN];
		ft_eval *e = test_eval(&c, k, 1u << FT_SFM | 1u << FT_SDFM | 1u << FT_KFM);
		ft_result res;

		for (int i = 0; i < n; i++)
			theta[i] = i == 0 ? uniform(r, -PI, PI) : angle(r, near);
		if (t % 4 == 3)         /* the LAPACK path as well */
			ft_measure_eval_set_lapack(e, true);
		assert_int_equal(ft_measure_eval_run(e, theta, &res), FT_OK);
		test_arm(&c, theta, J, M, NULL, NULL);
		double Mn = 0;
		for (int i = 0; i < n * n; i++)
			Mn = fmax(Mn, fabs(M[i]));
		double lo[2] = {INFINITY, INFINITY};
		for (int f = 0; f < ft_measure_eval_nsubsets(e); f++) {
			const int *F = ft_measure_eval_subset(e, f);
			int keep[MAXN], lock[MAXN];
			for (int j = 0, q = 0, b = 0; j < n; j++) {
				if (q < k && F[q] == j)
					lock[q++] = j;
				else
					keep[b++] = j;
			}
			/* the dynamics: unit torque on healthy joint keep[b], none on the others */
			double D[2 * MAXN], A[MAXN * MAXN], At[MAXN * MAXN], SJ[2 * MAXN];
			for (int b = 0; b < p; b++) {
				double acc[MAXN] = {0};
				acc[keep[b]] = 1;
				test_lu_solve(n, M, 1, acc);
				D[2 * b] = D[2 * b + 1] = 0;
				for (int q = 0; q < n; q++) {
					D[2 * b] += J[2 * q] * acc[q];
					D[2 * b + 1] += J[2 * q + 1] * acc[q];
				}
				for (int a = 0; a < p; a++)
					A[a + p * b] = acc[keep[a]];
			}
			/* SJ = D A^-1: SJ^T = A^-T D^T */
			for (int a = 0; a < p; a++)
				for (int b = 0; b < p; b++)
					At[a + p * b] = A[b + p * a];
			double Dt[2 * MAXN];
			for (int b = 0; b < p; b++) {
				Dt[b] = D[2 * b];
				Dt[b + p] = D[2 * b + 1];
			}
			test_lu_solve(p, At, 2, Dt);
			for (int b = 0; b < p; b++) {
				SJ[2 * b] = Dt[b];
				SJ[2 * b + 1] = Dt[b + p];
			}
			/* the formulas: J_a - J_f M_ff^-1 M_fa, and it times S^-1 */
			double Mff[MAXN * MAXN], Y[MAXN * MAXN], S[MAXN * MAXN], FS[2 * MAXN], St[2 * MAXN];
			for (int i = 0; i < k; i++)
				for (int j = 0; j < k; j++)
					Mff[i + k * j] = M[lock[i] + n * lock[j]];
			for (int i = 0; i < k; i++)
				for (int b = 0; b < p; b++)
					Y[i + k * b] = M[lock[i] + n * keep[b]];
			test_lu_solve(k, Mff, p, Y);         /* M_ff^-1 M_fa */
			for (int b = 0; b < p; b++) {
				for (int d = 0; d < 2; d++) {
					double v = J[2 * keep[b] + d];
					for (int i = 0; i < k; i++)
						v -= J[2 * lock[i] + d] * Y[i + k * b];
					FS[2 * b + d] = v;
				}
				for (int a = 0; a < p; a++) {
					double v = M[keep[a] + n * keep[b]];
					for (int i = 0; i < k; i++)
						v -= M[keep[a] + n * lock[i]] * Y[i + k * b];
					S[a + p * b] = v;
				}
			}
			/* (FS S^-1)^T = S^-1 FS^T, S symmetric */
			for (int b = 0; b < p; b++) {
				St[b] = FS[2 * b];
				St[b + p] = FS[2 * b + 1];
			}
			test_lu_solve(p, S, 2, St);
			/* M's conditioning enters through the solves */
			double tol = 1e-9 * (1 + norm2(p, FS)), tdyn = 1e-9 * (norm2(p, D) + norm2(n, J) / Mn);
			for (int b = 0; b < p; b++)
				for (int d = 0; d < 2; d++) {
					assert_close(SJ[2 * b + d], FS[2 * b + d], tol);
					assert_close(D[2 * b + d], St[b + p * d], tdyn);
				}
			double s1 = smin(p, SJ), s2 = smin(p, D);
			assert_close(res.each[FT_SFM][f], s1, tol);
			assert_close(res.each[FT_SDFM][f], s2, tdyn);
			lo[0] = fmin(lo[0], res.each[FT_SFM][f]);
			lo[1] = fmin(lo[1], res.each[FT_SDFM][f]);
		}
		assert_true(res.value[FT_SFM] == lo[0] && res.each[FT_SFM][res.worst[FT_SFM]] == lo[0]);
		assert_true(res.value[FT_SDFM] == lo[1] && res.each[FT_SDFM][res.worst[FT_SDFM]] == lo[1]);
		ft_measure_eval_free(e);
	}
	gsl_rng_free(r);
}

/* The base joint swinging free with its link I times heavier in rotation:
 * theta''_1 = -M_11^-1 M_1a theta''_a -> 0, as M_11 grows and M_1a (the
 * links beyond) stays, so the free joint stays put and sfm_1 -> kfm_1,
 * the locked arm's, sdfm_1 -> dfm_1, with errors of order 1 / I.  At an
 * ordinary inertia the two differ: the limit is not a coincidence. */
static void test_heavy_base(void **state)
{
	gsl_rng *r = test_rng(14);
	const unsigned want = 1u << FT_SFM | 1u << FT_SDFM | 1u << FT_KFM | 1u << FT_DFM;

	(void)state;
	for (int t = 0; t < 40; t++) {
		int n = 3 + t % 6;
		ft_chain c = random_chain(r, n, 0);
		double theta[MAXN], err[3];
		for (int i = 0; i < n; i++)
			theta[i] = uniform(r, -PI, PI);
		for (int h = 0; h < 3; h++) {
			ft_chain ch = c;
			ft_result res;
			ch.inertia[0] = c.inertia[0] + (h == 0 ? 0 : h == 1 ? 1e6 : 1e10);
			ft_eval *e = test_eval(&ch, 1, want);
			assert_int_equal(ft_measure_eval_run(e, theta, &res), FT_OK);
			/* subset 0 is joint 1 */
			assert_int_equal(ft_measure_eval_subset(e, 0)[0], 0);
			double dk = fabs(res.each[FT_SFM][0] - res.each[FT_KFM][0]) / res.each[FT_KFM][0];
			double dd = fabs(res.each[FT_SDFM][0] - res.each[FT_DFM][0]) / res.each[FT_DFM][0];
			err[h] = fmax(dk, dd);
			ft_measure_eval_free(e);
		}
		assert_true(err[0] > 1e-6);
		assert_true(err[1] < 1e-1);
		assert_true(err[2] < 1e-5);
		assert_true(err[2] < 1e-3 * err[1]);    /* 1 / I: 1e-4 for 1e4 times the inertia */
	}
	gsl_rng_free(r);
}

/* The last link balanced on its joint (centre of mass at it, any mass,
 * inertia I > 0): M_na = M_nn = I for every a, so theta''_n = -sum_a
 * theta''_a and the link keeps its orientation; the tip then moves as
 * joint n does, and SJ_n is the Jacobian of the arm without link n: sfm_n
 * = that arm's km.  A massless last link with a point mass at its tip
 * (com at the tip, I = 0) pushes on the mass only along itself: x'' is
 * along the link, SJ_n has rank one and sfm_n = 0. */
static void test_last_link(void **state)
{
	gsl_rng *r = test_rng(4);

	(void)state;
	for (int t = 0; t < 40; t++) {
		int n = 3 + t % 6;
		ft_chain c = random_chain(r, n, 0), shorter = c;
		double theta[MAXN];
		ft_result res, rs;
		for (int i = 0; i < n; i++)
			theta[i] = uniform(r, -PI, PI);
		c.com[n - 1] = 0;
		c.inertia[n - 1] = uniform(r, 0.01, 2);
		shorter.n = n - 1;
		ft_eval *e = test_eval(&c, 1, 1u << FT_SFM);
		ft_eval *es = test_eval(&shorter, 1, 1u << FT_KM);
		assert_int_equal(ft_measure_eval_run(e, theta, &res), FT_OK);
		assert_int_equal(ft_measure_eval_run(es, theta, &rs), FT_OK);
		assert_int_equal(ft_measure_eval_subset(e, n - 1)[0], n - 1);
		assert_rel(res.each[FT_SFM][n - 1], rs.value[FT_KM], 1e-12, 1);
		ft_measure_eval_free(e);
		ft_measure_eval_free(es);

		c.com[n - 1] = c.length[n - 1];
		c.inertia[n - 1] = 0;
		e = test_eval(&c, 1, 1u << FT_SFM | 1u << FT_KFM);
		assert_int_equal(ft_measure_eval_run(e, theta, &res), FT_OK);
		assert_close(res.each[FT_SFM][n - 1], 0, 1e-12);
		assert_true(res.each[FT_KFM][n - 1] > 1e-6);    /* locked, the tip still goes both ways */
		assert_int_equal(res.worst[FT_SFM], n - 1);
		ft_measure_eval_free(e);
	}
	gsl_rng_free(r);
}

/* Units: lengths 2^40 and masses 2^-30 times: sfm 2^40, sdfm 2^-10 times,
 * bit for bit.  A failed joint whose links beyond have all their mass on
 * its axis (M_ff = 0): FT_EINERTIA naming it.  The arms refused. */
static void test_units_and_singular(void **state)
{
	gsl_rng *r = test_rng(40);
	const unsigned want = 1u << FT_SFM | 1u << FT_SDFM;

	(void)state;
	for (int t = 0; t < 20; t++) {
		int n = 3 + t % 6, k = 1 + t % (n - 2 < 3 ? n - 2 : 3);
		ft_chain c = random_chain(r, n, t % 2), big = c;
		double theta[MAXN];
		ft_result a, b;
		for (int i = 0; i < n; i++) {
			theta[i] = uniform(r, -PI, PI);
			big.length[i] = ldexp(c.length[i], 40);
			big.com[i] = ldexp(c.com[i], 40);
			big.mass[i] = ldexp(c.mass[i], -30);
			big.inertia[i] = ldexp(c.inertia[i], 50);
		}
		ft_eval *e = test_eval(&c, k, want), *eb = test_eval(&big, k, want);
		assert_int_equal(ft_measure_eval_run(e, theta, &a), FT_OK);
		assert_int_equal(ft_measure_eval_run(eb, theta, &b), FT_OK);
		assert_true(ldexp(a.value[FT_SFM], 40) == b.value[FT_SFM]);
		assert_true(ldexp(a.value[FT_SDFM], -10) == b.value[FT_SDFM]);
		ft_measure_eval_free(e);
		ft_measure_eval_free(eb);
	}
	ft_chain c = paper_arm(1);
	c.com[2] = 0;
	c.inertia[2] = 0;
	c.com_given = c.inertia_given = true;
	double theta[3] = {0.1, 0.7, -0.4};
	ft_result res;
	ft_eval *e = test_eval(&c, 1, 1u << FT_SFM);
	assert_int_equal(ft_measure_eval_run(e, theta, &res), FT_EINERTIA);
	assert_int_equal(res.bad_joint, 3);
	ft_measure_eval_free(e);
	/* no failure leaves a 2-link arm its end effector; a massless last link
	 * makes M singular everywhere */
	ft_chain two = {.n = 2, .length = {1, 1}, .mass = {1, 1}};
	ft_eval_problem why;
	ft_chain_default_rods(&two);
	assert_int_equal(ft_measure_eval_check(&two, 1, 1u << FT_SFM, &why), FT_EINVAL);
	assert_int_equal(why, FT_EVAL_K_RANGE);
	c = paper_arm(1);
	c.mass[2] = 0;
	ft_chain_default_rods(&c);
	assert_int_equal(ft_measure_eval_check(&c, 1, 1u << FT_SDFM, &why), FT_EINERTIA);
	assert_int_equal(why, FT_EVAL_MASSLESS);
	gsl_rng_free(r);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_full_dynamics),
		cmocka_unit_test(test_heavy_base),
		cmocka_unit_test(test_last_link),
		cmocka_unit_test(test_units_and_singular),
	};
	return cmocka_run_group_tests(tests, setup, NULL);
}
