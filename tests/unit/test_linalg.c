/* The LAPACK wrappers against closed forms and against GSL's own SVD and LU. */
#include <float.h>
#include <string.h>
#include <gsl/gsl_linalg.h>
#include "testutil.h"
#include "ftanalyze/linalg.h"
#include "testlapack.h"

/* dgesvd on a 2 x 2 against the closed form, on random matrices over twelve
 * decades of scale and on nearly singular ones (rank one plus 1e-16..1e-4). */
static void test_svd_2x2_closed_form(void **state)
{
	gsl_rng *r = test_rng(1);
	double work[256];
	int lwork = ft_linalg_svd_lwork(2, 2);
	(void)state;
	assert_true(lwork <= 256);
	for (int t = 0; t < 200000; t++) {
		double A[4], s[2], ref[2], scale = pow(10, uniform(r, -6, 6));
		if (t % 2) {
			double u0 = uniform(r, -1, 1), u1 = uniform(r, -1, 1);
			double v0 = uniform(r, -1, 1), v1 = uniform(r, -1, 1);
			double eps = pow(10, uniform(r, -16, -4));
			A[0] = u0 * v0 + eps * uniform(r, -1, 1);
			A[1] = u1 * v0 + eps * uniform(r, -1, 1);
			A[2] = u0 * v1 + eps * uniform(r, -1, 1);
			A[3] = u1 * v1 + eps * uniform(r, -1, 1);
		} else {
			for (int i = 0; i < 4; i++)
				A[i] = uniform(r, -1, 1);
		}
		for (int i = 0; i < 4; i++)
			A[i] *= scale;
		/* column-major [A0 A2; A1 A3] */
		svd2_closed(A[0], A[2], A[1], A[3], ref);
		double norm = sqrt(A[0] * A[0] + A[1] * A[1] + A[2] * A[2] + A[3] * A[3]);
		assert_int_equal(ft_linalg_svd_values(2, 2, A, 2, s, work, lwork), 0);
		assert_close(s[0], ref[0], 1e-14 * norm);
		assert_close(s[1], ref[1], 1e-14 * norm);
		assert_true(s[0] >= s[1] && s[1] >= 0);
	}
	gsl_rng_free(r);
}

/* 2 x n and n x 2 against GSL's one-sided Jacobi SVD, a second algorithm. */
static void test_svd_wide_vs_gsl(void **state)
{
	gsl_rng *r = test_rng(2);
	double work[256];
	(void)state;
	for (int n = 2; n <= 12; n++) {
		for (int t = 0; t < 200; t++) {
			double A[24], B[24], s[2], s2[2];
			gsl_matrix *G = gsl_matrix_alloc(n, 2);
			gsl_matrix *V = gsl_matrix_alloc(2, 2);
			gsl_vector *S = gsl_vector_alloc(2);
			for (int i = 0; i < 2 * n; i++)
				A[i] = uniform(r, -2, 2);
			memcpy(B, A, sizeof A);
			for (int j = 0; j < n; j++)     /* G = A^T */
				for (int i = 0; i < 2; i++)
					gsl_matrix_set(G, j, i, A[i + 2 * j]);
			assert_int_equal(gsl_linalg_SV_decomp_jacobi(G, V, S), 0);
			assert_int_equal(ft_linalg_svd_values(2, n, A, 2, s, work, ft_linalg_svd_lwork(2, n)), 0);
			assert_close(s[0], gsl_vector_get(S, 0), 1e-13);
			assert_close(s[1], gsl_vector_get(S, 1), 1e-13);
			/* the transpose, n x 2, has the same singular values */
			double T[24];
			for (int j = 0; j < n; j++)
				for (int i = 0; i < 2; i++)
					T[j + n * i] = B[i + 2 * j];
			assert_int_equal(ft_linalg_svd_values(n, 2, T, n, s2, work, ft_linalg_svd_lwork(n, 2)), 0);
			assert_close(s2[0], s[0], 1e-13);
			assert_close(s2[1], s[1], 1e-13);
			gsl_matrix_free(G);
			gsl_matrix_free(V);
			gsl_vector_free(S);
		}
	}
	gsl_rng_free(r);
}

/* The fast path against dgesvd on a million 2 x p matrices, p = 2..8, half
 * of them nearly singular (rank one plus a perturbation of 1e-16..1e-2),
 * over twelve decades of scale: within 1e-12 ||A||_F (they agree far
 * closer, which the tighter second bound records). */
static void test_sv2_vs_lapack(void **state)
{
	gsl_rng *r = test_rng(4);
	double work[512], worst = 0;
	(void)state;
	for (int t = 0; t < 1000000; t++) {
		int p = 2 + t % 7;
		double A[16], B[16], s[2], ref[2], norm = 0, scale = pow(10, uniform(r, -6, 6));
		double u0 = uniform(r, -1, 1), u1 = uniform(r, -1, 1);
		double eps = t % 2 ? pow(10, uniform(r, -16, -2)) : 1;
		for (int j = 0; j < p; j++) {
			double v = uniform(r, -1, 1);
			A[2 * j] = (t % 2 ? u0 * v : 0) + eps * uniform(r, -1, 1);
			A[2 * j + 1] = (t % 2 ? u1 * v : 0) + eps * uniform(r, -1, 1);
		}
		if (t % 1000 == 7)      /* exactly rank one, and a zero row */
			for (int j = 0; j < p; j++)
				A[2 * j + 1] = t % 2000 == 7 ? 2 * A[2 * j] : 0;
		for (int j = 0; j < 2 * p; j++) {
			A[j] *= scale;
			B[j] = A[j];
			norm += A[j] * A[j];
		}
		norm = sqrt(norm);
		ft_linalg_sv2(p, A, A + 1, 2, s);
		assert_int_equal(ft_linalg_svd_values(2, p, B, 2, ref, work, ft_linalg_svd_lwork(2, p)), 0);
		assert_close(s[0], ref[0], 1e-12 * norm);
		assert_close(s[1], ref[1], 1e-12 * norm);
		worst = fmax(worst, fmax(fabs(s[0] - ref[0]), fabs(s[1] - ref[1])) / norm);
	}
	assert_true(worst < 1e-14);
	gsl_rng_free(r);
}

/* The fast path at any scale: the matrices of test_sv2_vs_lapack times
 * 10^-300..10^300 (and the largest and smallest doubles, subnormals
 * included), where squares of entries under- or overflow, against dgesvd
 * on the same matrix (which scales itself) within 1e-14 ||A||, and against
 * the scaling law sigma(2^k A) = 2^k sigma(A), exact for powers of two
 * while no singular value leaves the doubles.  Rows of very different size
 * too: one row 10^-300 of the other. */
static void test_sv2_extreme_scale(void **state)
{
	gsl_rng *r = test_rng(6);
	double work[512];
	(void)state;
	for (int t = 0; t < 200000; t++) {
		int p = 2 + t % 7, k = (int)uniform(r, -1070, 1020);
		double A[16], B[16], C[16], s[2], ref[2], norm = 0;
		double u0 = uniform(r, -1, 1), u1 = uniform(r, -1, 1);
		double eps = t % 2 ? pow(10, uniform(r, -16, -2)) : 1;
		double scale = t % 3 ? pow(10, uniform(r, -300, 300)) : 1;
		double lopsided = t % 5 == 1 ? pow(10, uniform(r, -300, 0)) : 1;
		for (int j = 0; j < p; j++) {
			double v = uniform(r, -1, 1);
			A[2 * j] = (t % 2 ? u0 * v : 0) + eps * uniform(r, -1, 1);
			A[2 * j + 1] = ((t % 2 ? u1 * v : 0) + eps * uniform(r, -1, 1)) * lopsided;
		}
		for (int j = 0; j < 2 * p; j++)
			norm = fmax(norm, fabs(A[j] *= scale));
		for (int j = 0; j < 2 * p; j++) {
			B[j] = A[j];
			C[j] = ldexp(A[j], -ilogb(norm));
		}
		double cn = 0;          /* ||A||_F = 2^ilogb(norm) ||C||_F, formed safely */
		for (int j = 0; j < 2 * p; j++)
			cn += C[j] * C[j];
		norm = ldexp(sqrt(cn), ilogb(norm));
		ft_linalg_sv2(p, A, A + 1, 2, s);
		assert_int_equal(ft_linalg_svd_values(2, p, B, 2, ref, work, ft_linalg_svd_lwork(2, p)), 0);
		assert_close(s[0], ref[0], 1e-14 * norm);
		assert_close(s[1], ref[1], 1e-14 * norm);
		/* the scaling law: C = A / 2^e, e the exponent of its largest entry,
		 * against D = 2^k C wherever that is exact */
		double D[16], cs[2], ds[2];
		bool exact = true;
		for (int j = 0; j < 2 * p; j++) {
			D[j] = ldexp(C[j], k);
			exact = exact && ldexp(D[j], -k) == C[j];
		}
		ft_linalg_sv2(p, C, C + 1, 2, cs);
		ft_linalg_sv2(p, D, D + 1, 2, ds);
		if (exact && k < 1020) {
			double cnorm = sqrt(cn);
			assert_close(ds[0], ldexp(cs[0], k), ldexp(1e-15 * cnorm, k));
			assert_close(ds[1], ldexp(cs[1], k), ldexp(1e-15 * cnorm, k));
		}
	}
	/* the extremes: the largest doubles, whose singular values overflow or
	 * not, and the smallest subnormals */
	double big[4] = {DBL_MAX, 0, 0, DBL_MAX / 2}, tiny[4] = {0x1p-1074, 0, 0, 0x1p-1074};
	double half[4] = {DBL_MAX / 4, DBL_MAX / 4, -DBL_MAX / 4, DBL_MAX / 4}, s[2];
	ft_linalg_sv2(2, big, big + 1, 2, s);
	assert_rel(s[0], DBL_MAX, 1e-15, 0);
	assert_rel(s[1], DBL_MAX / 2, 1e-15, 0);
	ft_linalg_sv2(2, tiny, tiny + 1, 2, s);
	assert_true(s[0] == 0x1p-1074 && s[1] == 0x1p-1074);
	ft_linalg_sv2(2, half, half + 1, 2, s);       /* an orthogonal matrix times DBL_MAX / 4 */
	assert_rel(s[0], sqrt(2) * (DBL_MAX / 4), 1e-15, 0);
	assert_rel(s[1], sqrt(2) * (DBL_MAX / 4), 1e-15, 0);
	double over[4] = {DBL_MAX, DBL_MAX, -DBL_MAX, DBL_MAX};
	ft_linalg_sv2(2, over, over + 1, 2, s);
	assert_true(isinf(s[0]) && isinf(s[1]));
	gsl_rng_free(r);
}

/* The small Cholesky solve against dpotrf/dpotrs, and its failure order. */
static void test_chol_small(void **state)
{
	gsl_rng *r = test_rng(5);
	(void)state;
	for (int t = 0; t < 20000; t++) {
		int p = 1 + t % 12;
		double Bm[144], A[144], A2[144], X[24], X2[24];
		for (int i = 0; i < p * p; i++)
			Bm[i] = uniform(r, -1, 1);
		for (int i = 0; i < p; i++)
			for (int j = 0; j < p; j++) {
				double s = i == j ? 1e-3 : 0;
				for (int k = 0; k < p; k++)
					s += Bm[i + p * k] * Bm[j + p * k];
				A[i + p * j] = A2[i + p * j] = s;
			}
		for (int i = 0; i < 2 * p; i++)
			X[i] = X2[i] = uniform(r, -1, 1);
		assert_int_equal(ft_linalg_chol_solve2(p, A, X), 0);
		assert_int_equal(ft_linalg_chol_solve(p, A2, 2, X2), 0);
		for (int i = 0; i < 2 * p; i++)
			assert_rel(X[i], X2[i], 1e-8, 1);
	}
	double D[9] = {1, 0, 0, 0, 2, 0, 0, 0, -1}, Y[6] = {0};
	assert_int_equal(ft_linalg_chol_solve2(3, D, Y), 3);
	gsl_rng_free(r);
}

/* dpotrf/dpotrs against GSL's LU solve on random s.p.d. matrices. */
static void test_chol_solve(void **state)
{
	gsl_rng *r = test_rng(3);
	(void)state;
	for (int n = 1; n <= 12; n++) {
		double A[144], B[144], X[24], rhs[24];
		for (int i = 0; i < n * n; i++)
			B[i] = uniform(r, -1, 1);
		for (int i = 0; i < n; i++)     /* A = B B^T + I/10 */
			for (int j = 0; j < n; j++) {
				double s = i == j ? 0.1 : 0;
				for (int k = 0; k < n; k++)
					s += B[i + n * k] * B[j + n * k];
				A[i + n * j] = s;
			}
		for (int i = 0; i < 2 * n; i++)
			X[i] = rhs[i] = uniform(r, -1, 1);
		gsl_matrix *G = gsl_matrix_alloc(n, n);
		gsl_permutation *p = gsl_permutation_alloc(n);
		gsl_vector *b = gsl_vector_alloc(n), *x = gsl_vector_alloc(n);
		int sign;
		for (int i = 0; i < n; i++)
			for (int j = 0; j < n; j++)
				gsl_matrix_set(G, i, j, A[i + n * j]);
		gsl_linalg_LU_decomp(G, p, &sign);
		double Acopy[144];
		memcpy(Acopy, A, sizeof A);
		assert_int_equal(ft_linalg_chol_solve(n, Acopy, 2, X), 0);
		for (int col = 0; col < 2; col++) {
			for (int i = 0; i < n; i++)
				gsl_vector_set(b, i, rhs[i + n * col]);
			gsl_linalg_LU_solve(G, p, b, x);
			for (int i = 0; i < n; i++)
				assert_rel(X[i + n * col], gsl_vector_get(x, i), 1e-9, 1);
		}
		gsl_matrix_free(G);
		gsl_permutation_free(p);
		gsl_vector_free(b);
		gsl_vector_free(x);
	}
	gsl_rng_free(r);
}

static void test_chol_not_spd(void **state)
{
	double A[9] = {1, 0, 0, 0, 2, 0, 0, 0, 0};  /* diag(1, 2, 0) */
	double X[6] = {1, 1, 1, 1, 1, 1};
	(void)state;
	assert_int_equal(ft_linalg_chol_solve(3, A, 2, X), 3);
}

static void test_select(void **state)
{
	double A[8] = {1, 2, 3, 4, 5, 6, 7, 8}, B[4];   /* 2 x 4 */
	int keep[2] = {1, 3};
	(void)state;
	ft_linalg_select_columns(2, A, 2, keep, 2, B);
	assert_true(B[0] == 3 && B[1] == 4 && B[2] == 7 && B[3] == 8);
}

/* ft_linalg_min_norm (by hand) on random 2 x n matrices, n = 2..32, over
 * twelve decades of scale, half of them nearly rank one (1e-16..1e-2 off):
 * against LAPACK's dgels on the same system, within 1e-13 times the
 * condition number sigma1 / sigma2 (dgesvd's), and independently of
 * LAPACK: the residual J x - b within 1e-14 ||J|| ||x|| + 1e-14 ||b||
 * (backward stability), and x in the row space of J (a minimum-norm
 * solution is J^T lambda: its part orthogonal to both rows, by
 * Gram-Schmidt in long double, within 1e-13 cond ||x||, the plane of the
 * rows itself known to about 1e-16 cond).  Exactly rank-deficient systems
 * give dgels's info. */
static void test_min_norm(void **state)
{
	gsl_rng *r = test_rng(9);
	double work[1024];
	int cases = (int)(200000 * test_scale());
	(void)state;
	setup(NULL);
	for (int t = 0; t < cases; t++) {
		int n = 2 + t % 31;
		/* (zeroed: dgels reads b's n entries, and LAPACKE's NaN check
		 * failed it with -8 on uninitialized ones under ASan) */
		double J[64] = {0}, A[64], B[64], x[32] = {0}, y[32], s[2], scale = pow(10, uniform(r, -6, 6));
		double u0 = uniform(r, -1, 1), u1 = uniform(r, -1, 1);
		double eps = t % 2 ? pow(10, uniform(r, -16, -2)) : 1;
		for (int j = 0; j < n; j++) {
			double v = uniform(r, -1, 1);
			J[2 * j] = scale * ((t % 2 ? u0 * v : 0) + eps * uniform(r, -1, 1));
			J[2 * j + 1] = scale * ((t % 2 ? u1 * v : 0) + eps * uniform(r, -1, 1));
		}
		x[0] = uniform(r, -1, 1);
		x[1] = uniform(r, -1, 1);
		memcpy(y, x, sizeof y);
		memcpy(A, J, sizeof A);
		memcpy(B, J, sizeof B);
		assert_int_equal(ft_linalg_svd_values(2, n, B, 2, s, work, ft_linalg_svd_lwork(2, n)), 0);
		if (!(s[1] > 1e-15 * s[0]))
			continue;       /* numerically rank one: dgels's answer is noise too */
		double cond = s[0] / s[1], b[2] = {x[0], x[1]};
		assert_int_equal(ft_linalg_min_norm(n, A, x), 0);
		double xn = 0, res = 0;
		for (int j = 0; j < n; j++)
			xn += x[j] * x[j];
		xn = sqrt(xn);
		for (int i = 0; i < 2; i++) {
			double v = -b[i];
			for (int j = 0; j < n; j++)
				v += J[2 * j + i] * x[j];
			res = fmax(res, fabs(v));
		}
		assert_true(res <= 1e-14 * s[0] * xn + 1e-14 * hypot(b[0], b[1]));
		/* Gram-Schmidt of the rows, then x minus its projection */
		long double q0[32], q1[32], n0 = 0, d = 0, n1 = 0, p0 = 0, p1 = 0, perp = 0;
		for (int j = 0; j < n; j++)
			n0 += (long double)J[2 * j] * J[2 * j];
		for (int j = 0; j < n; j++)
			q0[j] = J[2 * j] / sqrtl(n0);
		for (int j = 0; j < n; j++)
			d += q0[j] * J[2 * j + 1];
		for (int j = 0; j < n; j++)
			q1[j] = J[2 * j + 1] - d * q0[j];
		for (int j = 0; j < n; j++)
			n1 += q1[j] * q1[j];
		for (int j = 0; j < n; j++)
			q1[j] /= sqrtl(n1);
		for (int j = 0; j < n; j++) {
			p0 += q0[j] * x[j];
			p1 += q1[j] * x[j];
		}
		for (int j = 0; j < n; j++) {
			long double e = x[j] - p0 * q0[j] - p1 * q1[j];
			perp += e * e;
		}
		assert_true(sqrtl(perp) <= 1e-13L * cond * xn);
		if (gels) {
			memcpy(A, J, sizeof A);
			assert_int_equal(gels(LAPACK_COL_MAJOR, 'N', 2, n, 1, A, 2, y, n), 0);
			for (int j = 0; j < n; j++)
				if (!(fabs(x[j] - y[j]) <= 1e-13 * cond * xn)) {
					print_error("case %d, n %d, cond %.3g: x[%d] %.17g, dgels %.17g\n", t, n, cond, j, x[j], y[j]);
					fail();
				}
		}
	}
	/* rank deficient: a zero first row (info 1), a second row a multiple of
	 * the first (info 2, the reflection leaves exactly 0 for a power of
	 * two), and the largest and smallest scales against the scaling law
	 * x(2^k J, 2^k b) = x(J, b) */
	double Z[6] = {0, 1, 0, 2, 0, 3}, w[3] = {1, 1, 0};
	assert_int_equal(ft_linalg_min_norm(3, Z, w), 1);
	double R[6] = {1, 2, 0, 0, 0, 0}, v[3] = {1, 1, 0};
	assert_int_equal(ft_linalg_min_norm(3, R, v), 2);
	if (gels) {
		double Z2[6] = {0, 1, 0, 2, 0, 3}, R2[6] = {1, 2, 0, 0, 0, 0}, w2[3] = {1, 1, 0}, v2[3] = {1, 1, 0};
		assert_int_equal(gels(LAPACK_COL_MAJOR, 'N', 2, 3, 1, Z2, 2, w2, 3), 1);
		assert_int_equal(gels(LAPACK_COL_MAJOR, 'N', 2, 3, 1, R2, 2, v2, 3), 2);
	}
	for (int k = -1000; k <= 1000; k += 250) {
		double S[6] = {1, 0.5, -2, 3, 0.25, 1}, T[6], bs[3] = {1, -2, 0}, bt[3];
		for (int i = 0; i < 6; i++)
			T[i] = ldexp(S[i], k);
		bt[0] = ldexp(bs[0], k);
		bt[1] = ldexp(bs[1], k);
		assert_int_equal(ft_linalg_min_norm(3, S, bs), 0);
		assert_int_equal(ft_linalg_min_norm(3, T, bt), 0);
		for (int j = 0; j < 3; j++)
			assert_true(fabs(bt[j] - bs[j]) <= 1e-15 * fabs(bs[j]) + 1e-300);
	}
	double one[2] = {1, 1}, ob[2] = {1, 0};
	assert_int_equal(ft_linalg_min_norm(1, one, ob), -1);
	gsl_rng_free(r);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_svd_2x2_closed_form),
		cmocka_unit_test(test_svd_wide_vs_gsl),
		cmocka_unit_test(test_sv2_vs_lapack),
		cmocka_unit_test(test_sv2_extreme_scale),
		cmocka_unit_test(test_chol_small),
		cmocka_unit_test(test_chol_solve),
		cmocka_unit_test(test_chol_not_spd),
		cmocka_unit_test(test_select),
		cmocka_unit_test(test_min_norm),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
