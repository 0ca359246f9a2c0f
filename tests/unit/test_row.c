/* The row kernel (ft_measure_eval_row: vector lanes, screened failure
 * sets) against one configuration at a time (ft_measure_eval_run, itself
 * checked against GSL in test_measure.c): the same status, the same index
 * of the first failure, and the same values bit for bit, on random arms of
 * 2 to 32 links, every k, random and nearly singular configurations
 * (aligned links, where many failure sets are singular at once and tie),
 * ill-conditioned and singular inertia, extreme units and non-finite
 * angles (rfm among the measures, and alone in test_rfm_rows; sfm and
 * sdfm in test_swing_rows); and the screened minima against the LAPACK path (dgesvd) to
 * 1e-12 of the matrix norms.  FT_TEST_SCALE (default 1) scales the counts. */
#include <float.h>
#include <stdlib.h>
#include <string.h>
#include "testutil.h"
#include "ftanalyze/measure.h"

#define MAXN FT_MAX_LINKS
#define MAXC 40

/* A random arm: sometimes thin rods, sometimes masses over nine decades,
 * sometimes massless links before a massive last one (M singular at some
 * configurations), sometimes lengths and masses far from 1. */
static ft_chain arm(gsl_rng *r, int n)
{
	ft_chain c = random_chain(r, n, gsl_rng_uniform_int(r, 2));
	int kind = (int)gsl_rng_uniform_int(r, 6);
	for (int i = 0; i < n; i++) {
		if (kind == 2)
			c.mass[i] = pow(10, uniform(r, -6, 3));
		if (kind == 3 && i < n - 1 && gsl_rng_uniform(r) < 0.4) {
			c.mass[i] = 0;
			c.inertia[i] = 0;
			c.inertia_given = c.com_given = true;
		}
		if (kind == 4) {
			c.length[i] *= 1e-100;
			c.com[i] *= 1e-100;
			c.mass[i] *= 1e120;
			c.inertia[i] *= 1e-80;
		}
	}
	if (kind != 3)
		ft_chain_default_rods(&c);
	return c;
}

/* An angle: random, a multiple of pi/2 (links aligned or folded), or one
 * of those moved by a tiny amount. */
static double angle(gsl_rng *r)
{
	double u = gsl_rng_uniform(r);
	if (u < 0.4)
		return uniform(r, -PI, PI);
	double a = (double)((int)gsl_rng_uniform_int(r, 5) - 2) * (PI / 2);
	if (u < 0.7)
		return a == 0 ? 0 : a;
	return a + (gsl_rng_uniform(r) < 0.5 ? -1 : 1) * pow(10, uniform(r, -15, -4));
}

/* Not sfm or sdfm, which take a row one configuration at a time (their
 * own test_swing_rows), and the same draws as before they came. */
static unsigned random_want(gsl_rng *r, int n, int k)
{
	unsigned want = 0;
	while (want == 0)
		for (int m = 0; m <= FT_RFM; m++)
			if (gsl_rng_uniform(r) < 0.4 && (m != FT_KDET || k == n - 2) &&
			    (!ft_measure_fault(m) || n >= 3))
				want |= 1u << m;
	return want;
}

static bool same_bits(double a, double b)
{
	return memcmp(&a, &b, sizeof a) == 0;
}

/* One row through both paths; returns the configurations compared. */
static long check_row(gsl_rng *r, const ft_chain *c, int k, unsigned want, long count, bool odd)
{
	int n = c->n, j = (int)gsl_rng_uniform_int(r, n);
	double theta[MAXN], t[MAXC], v[MAXC * FT_NMEASURES];
	ft_eval *row = test_eval(c, k, want), *one = test_eval(c, k, want);
	ft_result rr, ro;
	long done = -1;

	assert_non_null(row);
	assert_non_null(one);
	for (int i = 0; i < n; i++)
		theta[i] = gsl_rng_uniform(r) < 0.5 ? 0 : angle(r);
	for (long i = 0; i < count; i++)
		t[i] = angle(r);
	if (odd)
		t[gsl_rng_uniform_int(r, count)] = gsl_rng_uniform(r) < 0.5 ? NAN : INFINITY;
	ft_status st = ft_measure_eval_row(row, theta, j, t, count, v, &done, &rr);
	long i = 0;
	for (; i < count; i++) {
		theta[j] = t[i];
		ft_status so = ft_measure_eval_run(one, theta, &ro);
		if (so != FT_OK) {
			assert_int_equal(st, so);
			assert_int_equal(done, i);
			assert_int_equal(rr.bad_joint, ro.bad_joint);
			break;
		}
		for (int m = 0; m < FT_NMEASURES; m++)
			if (!(want & 1u << m))          /* the measures not requested: +0, as documented */
				assert_true(same_bits(v[i * FT_NMEASURES + m], 0.0));
			else if (!same_bits(v[i * FT_NMEASURES + m], ro.value[m])) {
				print_error("n %d k %d joint %d point %ld: %s %.17g in the row, %.17g alone\n",
				            n, k, j, i, ft_measure_name(m), v[i * FT_NMEASURES + m], ro.value[m]);
				for (int q = 0; q < n; q++)
					print_error("  link %d: l %.17g m %.17g com %.17g I %.17g theta %.17g\n", q + 1,
					            c->length[q], c->mass[q], c->com[q], c->inertia[q], theta[q]);
				fail();
			}
	}
	if (i == count) {
		assert_int_equal(st, FT_OK);
		assert_int_equal(done, count);
	}
	ft_measure_eval_free(row);
	ft_measure_eval_free(one);
	return i;
}

/* Arms of every size, every k, every measure: about a million
 * configurations at scale 1, most of them on the small arms. */
static void test_bit_identical(void **state)
{
	gsl_rng *r = test_rng(71);
	long total = 0, goal = (long)(1e6 * test_scale());
	(void)state;
	while (total < goal) {
		double u = gsl_rng_uniform(r);
		bool big = u >= 0.99;
		int n = u < 0.7 ? 3 + (int)gsl_rng_uniform_int(r, 2) : !big ? 2 + (int)gsl_rng_uniform_int(r, 9)
		      : 11 + (int)gsl_rng_uniform_int(r, MAXN - 10);
		int kmax = big ? 1 : n - 2 < 3 ? n - 2 : 3;
		int k = kmax >= 1 ? 1 + (int)gsl_rng_uniform_int(r, kmax) : 1;
		ft_chain c = arm(r, n);
		unsigned want = random_want(r, n, k);
		long count = 1 + (long)gsl_rng_uniform_int(r, big ? 8 : MAXC);
		total += check_row(r, &c, k, want, count, gsl_rng_uniform(r) < 0.02);
	}
	gsl_rng_free(r);
}

/* The screened minima (8 links, k = 2: 28 sets; 6 links, k = 3: 20) on
 * nearly singular rows, against the LAPACK path: kfm and dfm to 1e-12 of
 * the norms of J and J M^-1. */
static void test_screened_against_lapack(void **state)
{
	gsl_rng *r = test_rng(72);
	const unsigned want = 1u << FT_KFM | 1u << FT_DFM | 1u << FT_KM | 1u << FT_DM | 1u << FT_MANIP | 1u << FT_DMANIP;
	(void)state;
	for (int trial = 0; trial < (int)(2000 * test_scale()); trial++) {
		int n = trial % 2 ? 8 : 6, k = trial % 2 ? 2 : 3;
		ft_chain c = random_chain(r, n, trial % 3 == 0);
		ft_eval *row = test_eval(&c, k, want), *lap = test_eval(&c, k, want);
		double theta[MAXN], t[MAXC], v[MAXC * FT_NMEASURES];
		long done;
		ft_result rr, rl;
		int j = (int)gsl_rng_uniform_int(r, n);
		ft_measure_eval_set_lapack(lap, true);
		for (int i = 0; i < n; i++)
			theta[i] = gsl_rng_uniform(r) < 0.6 ? 0 : angle(r);
		for (int i = 0; i < MAXC; i++)
			t[i] = angle(r);
		assert_int_equal(ft_measure_eval_row(row, theta, j, t, MAXC, v, &done, &rr), FT_OK);
		for (int i = 0; i < MAXC; i++) {
			theta[j] = t[i];
			assert_int_equal(ft_measure_eval_run(lap, theta, &rl), FT_OK);
			double nj = sqrt(rl.value[FT_MANIP] / rl.value[FT_KM]);          /* sigma_1(J) */
			double nd = sqrt(rl.value[FT_DMANIP] / rl.value[FT_DM]);         /* sigma_1(J M^-1) */
			if (!(rl.value[FT_KM] > 0))
				nj = 2 * n * n;
			if (!(rl.value[FT_DM] > 0))
				nd = 1e300;
			assert_close(v[i * FT_NMEASURES + FT_KFM], rl.value[FT_KFM], 1e-12 * nj);
			if (nd < 1e300)
				assert_close(v[i * FT_NMEASURES + FT_DFM], rl.value[FT_DFM], 1e-12 * nd);
		}
		ft_measure_eval_free(row);
		ft_measure_eval_free(lap);
	}
	gsl_rng_free(r);
}

/* Every configuration of a row at once and in pieces: the same values. */
static void test_row_pieces(void **state)
{
	gsl_rng *r = test_rng(73);
	(void)state;
	for (int trial = 0; trial < 200; trial++) {
		int n = 3 + trial % 6, k = 1 + trial % (n - 2);
		ft_chain c = random_chain(r, n, trial % 2);
		unsigned want = random_want(r, n, k);
		ft_eval *e = test_eval(&c, k, want);
		double theta[MAXN] = {0}, t[MAXC], whole[MAXC * FT_NMEASURES], part[MAXC * FT_NMEASURES];
		long done;
		ft_result res;
		for (int i = 0; i < MAXC; i++)
			t[i] = angle(r);
		assert_int_equal(ft_measure_eval_row(e, theta, 1, t, MAXC, whole, &done, &res), FT_OK);
		for (long i0 = 0; i0 < MAXC; i0 += 7) {
			long cnt = MAXC - i0 < 7 ? MAXC - i0 : 7;
			assert_int_equal(ft_measure_eval_row(e, theta, 1, t + i0, cnt, part + i0 * FT_NMEASURES,
			                                     &done, &res), FT_OK);
		}
		assert_memory_equal(whole, part, sizeof whole);
		ft_measure_eval_free(e);
	}
	gsl_rng_free(r);
}

/* rfm in every shape the row kernel specializes (n = 3 and 4 with one
 * joint locked, any other n and k, k = n - 2 where one column pair is
 * kept) and with the measures it shares J with; many configurations at
 * aligned or folded links (angle()), where J is singular and rfm NaN. */
static void test_rfm_rows(void **state)
{
	gsl_rng *r = test_rng(16);
	long total = 0, goal = (long)(2e4 * test_scale());
	(void)state;
	while (total < goal) {
		int n = 3 + (int)gsl_rng_uniform_int(r, gsl_rng_uniform(r) < 0.8 ? 6 : MAXN - 2);
		int k = gsl_rng_uniform(r) < 0.3 ? n - 2 : 1 + (int)gsl_rng_uniform_int(r, n - 2 < 3 ? n - 2 : 3);
		ft_chain c = arm(r, n);
		unsigned want = 1u << FT_RFM | (gsl_rng_uniform(r) < 0.5 ? 1u << FT_KM | 1u << FT_KFM : 0);
		total += check_row(r, &c, k, want, 1 + (long)gsl_rng_uniform_int(r, MAXC), gsl_rng_uniform(r) < 0.05);
	}
	gsl_rng_free(r);
}

/* sfm and sdfm with the measures they share J and M with, on the arms
 * of arm(): singular inertia (failing with the same status, index and
 * joint), extreme units, aligned links, non-finite angles.  A row with
 * them is one configuration at a time today; this keeps it bit for bit
 * if it is vectorised. */
static void test_swing_rows(void **state)
{
	gsl_rng *r = test_rng(98);
	long total = 0, goal = (long)(4e3 * test_scale());
	(void)state;
	while (total < goal) {
		int n = 3 + (int)gsl_rng_uniform_int(r, 6);
		int k = 1 + (int)gsl_rng_uniform_int(r, n - 2 < 3 ? n - 2 : 3);
		ft_chain c = arm(r, n);
		unsigned want = (gsl_rng_uniform(r) < 0.7 ? 1u << FT_SFM : 0) | 1u << FT_SDFM |
		                (gsl_rng_uniform(r) < 0.5 ? 1u << FT_KFM | 1u << FT_DFM | 1u << FT_DM : 0);
		total += check_row(r, &c, k, want, 1 + (long)gsl_rng_uniform_int(r, MAXC), gsl_rng_uniform(r) < 0.05);
	}
	gsl_rng_free(r);
}

/* kfm and dfm over few failure sets (one joint locked, 3 to 5 links),
 * where the row kernel computes exactly only the sets that can attain the
 * minimum, one vector pass for each lane's likeliest set, more where
 * another set is left: equal links and masses (sets that tie, exactly or
 * to rounding, at symmetric configurations, every pass count), arm()'s
 * arms (massless links: singular inertia, each Cholesky failing), aligned
 * and folded links and angles near them (near-singular, nearly equal
 * sets), with km and dm beside them or alone. */
static void test_few_sets(void **state)
{
	gsl_rng *r = test_rng(74);
	long total = 0, goal = (long)(2e5 * test_scale());
	(void)state;
	while (total < goal) {
		int n = 3 + (int)gsl_rng_uniform_int(r, gsl_rng_uniform(r) < 0.6 ? 1 : 3);
		ft_chain c = gsl_rng_uniform(r) < 0.5 ? arm(r, n) : random_chain(r, n, gsl_rng_uniform_int(r, 2));
		if (gsl_rng_uniform(r) < 0.4) {         /* equal links */
			for (int i = 1; i < n; i++) {
				c.length[i] = c.length[0];
				c.mass[i] = c.mass[0];
				c.com[i] = c.com[0];
				c.inertia[i] = c.inertia[0];
			}
		}
		unsigned want = 1u << FT_KFM | 1u << FT_DFM;
		double u = gsl_rng_uniform(r);
		if (u < 0.3)
			want = u < 0.15 ? 1u << FT_KFM : 1u << FT_DFM;
		else if (u < 0.5)
			want |= 1u << FT_KM | 1u << FT_DM;
		total += check_row(r, &c, 1, want, 1 + (long)gsl_rng_uniform_int(r, MAXC), gsl_rng_uniform(r) < 0.02);
	}
	gsl_rng_free(r);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_bit_identical),
		cmocka_unit_test(test_screened_against_lapack),
		cmocka_unit_test(test_row_pieces),
		cmocka_unit_test(test_rfm_rows),
		cmocka_unit_test(test_swing_rows),
		cmocka_unit_test(test_few_sets),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
