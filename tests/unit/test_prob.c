/* Failure probabilities: the weights P(F | exactly k failed) of
 * ft_measure_weights against a brute-force sum over all 2^n failure
 * patterns (long double, the patterns of k failures picked by their bits),
 * for n = 2 .. 8 and k = 1 .. 3, random probabilities with zeros, ones and
 * tiny ones among them; they sum to 1; equal probabilities give 1 / C(n, k);
 * the impossible cases are refused.  Then the expected measures ekfm,
 * edfm, erfm, esfm and esdfm against an independent computation: J and M
 * built here from the link angles, each set's sigma_min by LAPACK's
 * dgesvd of FJ, of FJ FM^-1 (FM^-1 by LU, GSL), of J_a - J_f M_ff^-1
 * M_fa and of (J M^-1)_a, rfm from dgesvd's singular values of FJ and J,
 * weighed by the brute-force weights; n = 3 .. 8, k = 1 .. 3 (k <= n - 2).
 * Equal probabilities give the plain mean; a probability 0 drops the
 * sets with that joint.  FT_TEST_SCALE (default 1) scales the counts. */
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_linalg.h>
#include "testutil.h"
#include "testlapack.h"
#include "ftanalyze/gradient.h"

#define MAXN 8
#define MAXSETS 70      /* C(8, 4) */

/* The k-sets of n joints in lexicographic order as bit masks: every mask
 * with k bits, ordered by their ascending index lists. */
static int lex_masks(int n, int k, unsigned *mask)
{
	int count = 0;

	for (unsigned m = 0; m < 1u << n; m++)
		if (__builtin_popcount(m) == k)
			mask[count++] = m;
	for (int a = 0; a < count; a++)         /* insertion sort by the index lists */
		for (int b = a; b > 0; b--) {
			unsigned x = mask[b - 1], y = mask[b];
			int i = 0;
			/* the first index where the lists differ: the lowest bit of x ^ y
			 * decides, the list holding it being the smaller */
			while (!((x ^ y) >> i & 1))
				i++;
			if (x >> i & 1)
				break;
			mask[b - 1] = y;
			mask[b] = x;
		}
	return count;
}

/* P(F | k failed) for the sets mask[0 .. count-1]: the probability of each
 * pattern with exactly the joints F failed, over the sum of all 2^n
 * patterns' that have k failed.  false if that sum is 0. */
static bool brute_weights(int n, int k, const double *p, const unsigned *mask, int count, double *w)
{
	long double z = 0, pm[1 << MAXN];

	for (unsigned m = 0; m < 1u << n; m++) {
		long double q = 1;
		for (int j = 0; j < n; j++)
			q *= m >> j & 1 ? (long double)p[j] : 1 - (long double)p[j];
		pm[m] = q;
		if (__builtin_popcount(m) == k)
			z += q;
	}
	if (z == 0)
		return false;
	for (int s = 0; s < count; s++)
		w[s] = (double)(pm[mask[s]] / z);
	return true;
}

static double random_p(gsl_rng *r)
{
	double u = gsl_rng_uniform(r);

	return u < 0.1 ? 0 : u < 0.15 ? 1 : u < 0.25 ? pow(10, uniform(r, -300, -1)) : uniform(r, 0, 1);
}

static void test_weights(void **state)
{
	gsl_rng *r = test_rng(16);
	int trials = (int)(40 * test_scale());
	unsigned mask[MAXSETS];
	double w[MAXSETS], ref[MAXSETS];

	(void)state;
	for (int n = 2; n <= MAXN; n++)
		for (int k = 1; k <= 3 && k <= n; k++)
			for (int t = 0; t < trials; t++) {
				ft_chain c = random_chain(r, n, 1);
				int count = lex_masks(n, k, mask);
				c.pfail_given = true;
				for (int j = 0; j < n; j++)
					c.pfail[j] = t == 0 ? 1e-300 : random_p(r);     /* the first: every product underflows a double */
				bool possible = brute_weights(n, k, c.pfail, mask, count, ref);
				ft_status st = ft_measure_weights(&c, k, w);
				if (!possible) {
					assert_int_equal(st, FT_EINVAL);
					continue;
				}
				assert_int_equal(st, FT_OK);
				assert_int_equal(count, ft_measure_subset_count(n, k));
				long double sum = 0;
				for (int s = 0; s < count; s++) {
					assert_rel(w[s], ref[s], 1e-14, 1e-300);
					if (ref[s] == 0)
						assert_true(w[s] == 0);
					sum += w[s];
				}
				assert_close((double)sum, 1, 4 * count * 0x1p-52);
				/* equal probabilities, and none given: 1 / C(n, k) */
				double eq = 1.0 / count;
				for (int j = 0; j < n; j++)
					c.pfail[j] = 0.3;
				assert_int_equal(ft_measure_weights(&c, k, w), FT_OK);
				for (int s = 0; s < count; s++)
					assert_rel(w[s], eq, 1e-14, 0);
				c.pfail_given = false;
				assert_int_equal(ft_measure_weights(&c, k, w), FT_OK);
				for (int s = 0; s < count; s++)
					assert_true(w[s] == eq);
			}
	/* the impossible: fewer than k joints can fail, more than k must */
	ft_chain c = random_chain(r, 4, 1);
	ft_eval_problem why;
	c.pfail_given = true;
	double none[4] = {0, 0.5, 0, 0}, three_sure[4] = {1, 1, 1, 0.5}, two_sure[4] = {1, 0, 1, 0.5};
	memcpy(c.pfail, none, sizeof none);
	assert_int_equal(ft_measure_weights(&c, 2, w), FT_EINVAL);
	assert_int_equal(ft_measure_eval_check(&c, 2, 1u << FT_EKFM, &why), FT_EINVAL);
	assert_int_equal(why, FT_EVAL_IMPOSSIBLE);
	assert_int_equal(ft_measure_eval_check(&c, 2, 1u << FT_KFM, &why), FT_OK);   /* kfm needs no weights */
	assert_int_equal(ft_measure_weights(&c, 1, w), FT_OK);                        /* joint 2 alone */
	assert_true(w[0] == 0 && w[1] == 1 && w[2] == 0 && w[3] == 0);
	memcpy(c.pfail, three_sure, sizeof three_sure);
	assert_int_equal(ft_measure_weights(&c, 2, w), FT_EINVAL);
	memcpy(c.pfail, two_sure, sizeof two_sure);
	assert_int_equal(ft_measure_weights(&c, 2, w), FT_OK);  /* {1, 3}, the 2nd of 12 13 14 23 24 34 */
	for (int s = 0; s < 6; s++)
		assert_true(w[s] == (s == 1));
	gsl_rng_free(r);
}

/* Singular values of the 2 x p matrix X (column-major), dgesvd's. */
static void svals(int p, const double *X, double s[2])
{
	double a[2 * MAXN], sup[2];

	memcpy(a, X, sizeof(double) * (size_t)(2 * p));
	assert_int_equal(gesvd(LAPACK_COL_MAJOR, 'N', 'N', 2, p, a, 2, s, NULL, 1, NULL, 1, sup), 0);
}

static double smin(int p, const double *X)
{
	double s[2];

	svals(p, X, s);
	return s[1];
}

/* The five per-set values of the failed set mask: kfm, dfm, rfm, sfm, sdfm. */
static void per_set(int n, const double *J, const double *M, unsigned mask, double v[5])
{
	int a[MAXN], f[MAXN], p = 0, k = 0;
	double FJ[2 * MAXN], B[2 * MAXN], Mi[MAXN * MAXN], s[2], sall[2];

	for (int j = 0; j < n; j++)
		if (mask >> j & 1)
			f[k++] = j;
		else
			a[p++] = j;
	for (int q = 0; q < p; q++) {
		FJ[2 * q] = J[2 * a[q]];
		FJ[2 * q + 1] = J[2 * a[q] + 1];
	}
	svals(p, FJ, s);
	svals(n, J, sall);
	v[0] = s[1];
	v[2] = s[0] * s[1] / (sall[0] * sall[1]);       /* sqrt(det FJ FJ^T / det J J^T) */
	/* dfm: (FJ FM^-1)^T = FM^-1 FJ^T */
	double FM[MAXN * MAXN];
	for (int q = 0; q < p; q++) {
		B[q] = FJ[2 * q];
		B[q + p] = FJ[2 * q + 1];
		for (int r = 0; r < p; r++)
			FM[r + p * q] = M[a[r] + n * a[q]];
	}
	test_lu_solve(p, FM, 2, B);
	double X[2 * MAXN];
	for (int q = 0; q < p; q++) {
		X[2 * q] = B[q];
		X[2 * q + 1] = B[q + p];
	}
	v[1] = smin(p, X);
	/* sfm: J_a - J_f M_ff^-1 M_fa, M_ff^-1 M_fa by LU with p right-hand sides */
	double Mff[MAXN * MAXN], H[MAXN * MAXN];
	for (int r = 0; r < k; r++) {
		for (int q = 0; q < k; q++)
			Mff[r + k * q] = M[f[r] + n * f[q]];
		for (int q = 0; q < p; q++)
			H[r + k * q] = M[f[r] + n * a[q]];
	}
	test_lu_solve(k, Mff, p, H);
	for (int q = 0; q < p; q++)
		for (int c = 0; c < 2; c++) {
			double y = J[2 * a[q] + c];
			for (int r = 0; r < k; r++)
				y -= J[2 * f[r] + c] * H[r + k * q];
			X[2 * q + c] = y;
		}
	v[3] = smin(p, X);
	/* sdfm: the columns a of J M^-1, from M^-1 by LU */
	for (int i = 0; i < n * n; i++)
		Mi[i] = i % (n + 1) == 0;
	test_lu_solve(n, M, n, Mi);
	for (int q = 0; q < p; q++)
		for (int c = 0; c < 2; c++) {
			double y = 0;
			for (int i = 0; i < n; i++)
				y += J[2 * i + c] * Mi[i + n * a[q]];
			X[2 * q + c] = y;
		}
	v[4] = smin(p, X);
}

static const ft_measure_id expected[5] = {FT_EKFM, FT_EDFM, FT_ERFM, FT_ESFM, FT_ESDFM};

static void test_expected(void **state)
{
	gsl_rng *r = test_rng(1616);
	int trials = (int)(12 * test_scale());
	unsigned mask[MAXSETS], want = 0;
	double w[MAXSETS], theta[MAXN], J[2 * MAXN], M[MAXN * MAXN], v[MAXSETS][5];

	(void)state;
	if (!gesvd)
		skip();
	for (int i = 0; i < 5; i++) {
		want |= 1u << expected[i];
		assert_true(ft_measure_expected(expected[i]) && ft_measure_subsets(expected[i]));
		assert_false(ft_measure_fault(expected[i]));
	}
	for (int n = 3; n <= MAXN; n++)
		for (int k = 1; k <= 3 && k <= n - 2; k++)
			for (int t = 0; t < trials; t++) {
				ft_chain c = random_chain(r, n, t % 2);
				int count = lex_masks(n, k, mask);
				c.pfail_given = true;
				do
					for (int j = 0; j < n; j++)
						c.pfail[j] = t % 3 == 2 && j == 0 ? 0 : random_p(r);
				while (!brute_weights(n, k, c.pfail, mask, count, w));
				for (int j = 0; j < n; j++)
					theta[j] = uniform(r, -PI, PI);
				test_arm(&c, theta, J, M, NULL, NULL);
				double ref[5] = {0}, mean[5] = {0}, scale[5] = {0};
				for (int s = 0; s < count; s++) {
					per_set(n, J, M, mask[s], v[s]);
					for (int i = 0; i < 5; i++) {
						ref[i] += w[s] * v[s][i];
						mean[i] += v[s][i] / count;
						scale[i] = fmax(scale[i], v[s][i]);
					}
				}
				ft_eval *e = test_eval(&c, k, want);
				ft_result res;
				assert_int_equal(ft_measure_eval_run(e, theta, &res), FT_OK);
				for (int i = 0; i < 5; i++) {
					assert_rel(res.value[expected[i]], ref[i], 1e-9, scale[i]);
					assert_null(res.each[expected[i]]);
				}
				ft_measure_eval_free(e);
				/* a joint of probability 0: its sets weigh nothing */
				if (t % 3 == 2)
					for (int s = 0; s < count; s++)
						assert_true(!(mask[s] & 1) || w[s] == 0);
				/* equal probabilities, given or not: the plain mean */
				for (int g = 0; g < 2; g++) {
					c.pfail_given = g;
					for (int j = 0; j < n; j++)
						c.pfail[j] = 0.25;
					e = test_eval(&c, k, want);
					assert_int_equal(ft_measure_eval_run(e, theta, &res), FT_OK);
					for (int i = 0; i < 5; i++)
						assert_rel(res.value[expected[i]], mean[i], 1e-9, scale[i]);
					ft_measure_eval_free(e);
				}
			}
	gsl_rng_free(r);
}

/* The gradient method takes them as one piece (test_gradient checks its
 * gradients), and refuses probabilities with which no joint can fail; an
 * expected measure with its base asked for too leaves the base as it was. */
static void test_refusals_and_base(void **state)
{
	ft_chain c = paper_arm(1.0 / 3);
	ft_grad *g = NULL;
	double theta[3] = {0.3, 1.1, -0.7};
	ft_result a, b;

	(void)state;
	c.pfail_given = true;
	assert_int_equal(ft_grad_create(&c, FT_EKFM, 1, &g), FT_EINVAL);   /* every p 0 */
	assert_null(g);
	c.pfail[0] = 0.1, c.pfail[1] = 0.2, c.pfail[2] = 0.3;
	assert_int_equal(ft_grad_create(&c, FT_EKFM, 1, &g), FT_OK);
	assert_int_equal(ft_grad_npieces(g), 1);
	ft_eval *e1 = test_eval(&c, 1, 1u << FT_KFM), *e2 = test_eval(&c, 1, 1u << FT_KFM | 1u << FT_EKFM);
	assert_int_equal(ft_measure_eval_run(e1, theta, &a), FT_OK);
	assert_int_equal(ft_measure_eval_run(e2, theta, &b), FT_OK);
	assert_true(a.value[FT_KFM] == b.value[FT_KFM] && a.worst[FT_KFM] == b.worst[FT_KFM]);
	for (int s = 0; s < 3; s++)
		assert_true(a.each[FT_KFM][s] == b.each[FT_KFM][s]);
	/* p = (0.1, 0.2, 0.3): the products 0.056, 0.126, 0.216 over 0.398 */
	double ref = (0.056 * a.each[FT_KFM][0] + 0.126 * a.each[FT_KFM][1] + 0.216 * a.each[FT_KFM][2]) / 0.398;
	assert_rel(b.value[FT_EKFM], ref, 1e-14, 0);
	double f, v;
	assert_int_equal(ft_grad_pieces(g, theta, &f, &v, NULL), FT_OK);
	assert_true(f == v);
	assert_rel(f, ref, 1e-14, 0);
	ft_grad_free(g);
	ft_measure_eval_free(e1);
	ft_measure_eval_free(e2);
}

/* A row (the sweeps' path) gives ft_measure_eval_run's values bit for
 * bit, and the base measure beside an expected one is the row kernel's. */
static void test_row(void **state)
{
	gsl_rng *r = test_rng(7);
	ft_chain c = random_chain(r, 5, 0);
	double theta[5] = {0.1, 0.7, -1.2, 2.0, 0.4}, t[9], v[9 * FT_NMEASURES], vk[9 * FT_NMEASURES];
	unsigned want = 1u << FT_KFM | 1u << FT_EKFM | 1u << FT_EDFM | 1u << FT_ERFM;
	ft_result res;
	long done;

	(void)state;
	c.pfail_given = true;
	for (int j = 0; j < 5; j++)
		c.pfail[j] = uniform(r, 0, 1);
	for (int i = 0; i < 9; i++)
		t[i] = uniform(r, -PI, PI);
	ft_eval *e = test_eval(&c, 2, want), *ek = test_eval(&c, 2, 1u << FT_KFM);
	assert_int_equal(ft_measure_eval_row(e, theta, 2, t, 9, v, &done, &res), FT_OK);
	assert_int_equal(ft_measure_eval_row(ek, theta, 2, t, 9, vk, &done, &res), FT_OK);
	for (int i = 0; i < 9; i++) {
		theta[2] = t[i];
		assert_int_equal(ft_measure_eval_run(e, theta, &res), FT_OK);
		for (int m = 0; m < FT_NMEASURES; m++)
			if (want & 1u << m)
				assert_true(memcmp(&v[i * FT_NMEASURES + m], &res.value[m], sizeof(double)) == 0);
		assert_true(v[i * FT_NMEASURES + FT_KFM] == vk[i * FT_NMEASURES + FT_KFM]);
	}
	ft_measure_eval_free(e);
	ft_measure_eval_free(ek);
	gsl_rng_free(r);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_weights),
		cmocka_unit_test(test_expected),
		cmocka_unit_test(test_refusals_and_base),
		cmocka_unit_test(test_row),
	};
	return cmocka_run_group_tests(tests, setup, NULL);
}
