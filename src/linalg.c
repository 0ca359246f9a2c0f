#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <math.h>
#include <pthread.h>
#include <gsl/gsl_cblas.h>
#include <lapacke.h>    /* the prototypes: LAPACK itself is loaded on first use */
#include "ftanalyze/linalg.h"
#include "linalg_impl.h"

/* LAPACK is opened the first time it is needed, not when the program
 * starts: the fast path, every sweep among them, never needs it, and
 * Debian's OpenBLAS (behind liblapack.so.3) starts a thread per processor
 * as it loads, each spinning for about a tenth of a second, which takes a
 * processor from a short sweep's workers. */
static struct {
	lapack_int (*gesvd)(int, char, char, lapack_int, lapack_int, double *, lapack_int, double *,
	                    double *, lapack_int, double *, lapack_int, double *, lapack_int);
	lapack_int (*potrf)(int, char, lapack_int, double *, lapack_int);
	lapack_int (*potrs)(int, char, lapack_int, lapack_int, const double *, lapack_int, double *,
	                    lapack_int);
	void (*ilaver)(lapack_int *, lapack_int *, lapack_int *);
	char why[256];
	bool ok;
} lapack;
static pthread_once_t lapack_once = PTHREAD_ONCE_INIT;

#define FT_LAPACKE_SONAME "liblapacke.so.3"

/* *(void **)&f = dlsym(...): POSIX's way to a function pointer */
static bool sym(void *h, const char *name, void *fp)
{
	return (*(void **)fp = dlsym(h, name)) != NULL;
}

/* FTANALYZE_LAPACKE, if set, names another LAPACKE library (a path, or a
 * name the dynamic loader finds), say reference LAPACK beside OpenBLAS. */
static void lapack_load(void)
{
	const char *name = getenv("FTANALYZE_LAPACKE"), *e;
	void *h = dlopen(name && *name ? name : FT_LAPACKE_SONAME, RTLD_NOW | RTLD_LOCAL);

	if (!h) {
		e = dlerror();
		snprintf(lapack.why, sizeof lapack.why, "%s", e ? e : FT_LAPACKE_SONAME ": cannot be opened");
		return;
	}
	lapack.ok = sym(h, "LAPACKE_dgesvd_work", &lapack.gesvd) && sym(h, "LAPACKE_dpotrf_work", &lapack.potrf) &&
	            sym(h, "LAPACKE_dpotrs_work", &lapack.potrs) && sym(h, "LAPACKE_ilaver", &lapack.ilaver);
	if (!lapack.ok) {
		e = dlerror();
		snprintf(lapack.why, sizeof lapack.why, "%s", e ? e : FT_LAPACKE_SONAME ": a symbol is missing");
	}
}

bool ft_linalg_lapack(const char **why)
{
	pthread_once(&lapack_once, lapack_load);
	if (why)
		*why = lapack.ok ? NULL : lapack.why;
	return lapack.ok;
}

bool ft_linalg_lapack_version(int *major, int *minor, int *patch)
{
	if (!ft_linalg_lapack(NULL))
		return false;
	lapack.ilaver(major, minor, patch);
	return true;
}

int ft_linalg_svd_lwork(int m, int n)
{
	double q;
	double a = 0, s[2];

	/* Workspace query; dgesvd needs at least max(3 min + max, 5 min). */
	if (!ft_linalg_lapack(NULL) ||
	    lapack.gesvd(LAPACK_COL_MAJOR, 'N', 'N', m, n, &a, m > 0 ? m : 1, s, NULL, 1, NULL, 1, &q, -1) != 0)
		return 5 * (m > n ? m : n) + 16;
	return (int)q + 1;
}

int ft_linalg_svd_values(int m, int n, double *A, int lda, double *s, double *work, int lwork)
{
	if (!ft_linalg_lapack(NULL))
		return FT_LINALG_NO_LAPACK;
	return lapack.gesvd(LAPACK_COL_MAJOR, 'N', 'N', m, n, A, lda, s, NULL, 1, NULL, 1, work, lwork);
}

int ft_linalg_chol_solve(int n, double *A, int nrhs, double *B)
{
	if (!ft_linalg_lapack(NULL))
		return FT_LINALG_NO_LAPACK;
	int info = lapack.potrf(LAPACK_COL_MAJOR, 'L', n, A, n);

	if (info != 0)
		return info;
	return lapack.potrs(LAPACK_COL_MAJOR, 'L', n, nrhs, A, n, B, n);
}

/* A Householder reflection as dlarfg makes it: for (alpha, x) (k values of
 * x at stride), H (alpha, x) = (beta, 0) with H = I - tau v v^T, v = (1,
 * x / (alpha - beta)); x receives v's tail, the return is beta, *tau tau
 * (0: H = I, when x is 0). */
static double reflect(double alpha, int k, double *x, int stride, double *tau)
{
	double xn = cblas_dnrm2(k, x, stride);     /* GSL's CBLAS, scaled against overflow */

	if (xn == 0) {
		*tau = 0;
		return alpha;
	}
	double beta = -copysign(hypot(alpha, xn), alpha), scale = 1 / (alpha - beta);
	*tau = (beta - alpha) / beta;
	for (int i = 0; i < k; i++)
		x[i * stride] *= scale;
	return beta;
}

/* Written here, not called from LAPACK: dgels on a 2 x 3 matrix spends
 * about 30,000 instructions in its dispatch (ilaenv, lsame, the workspace
 * query) around some 100 of arithmetic, and simulate, failure and survival
 * call it at every step of their integrators (82 % of a survival run).
 * The algorithm is dgels's for 2 x n: the LQ factorization J = [L 0] Q by
 * two Householder reflections from the right (dgelqf), L y = b (dtrtrs,
 * which reports an exactly zero diagonal element), x = Q^T [y; 0]. */
int ft_linalg_min_norm(int n, double *J, double *b)
{
	double t1, t2;

	if (n < 2)
		return -1;
	/* row 0 (J[0], J[2], ..) to (l00, 0, ..): v1 = (1, J[2], J[4], ..) */
	double l00 = reflect(J[0], n - 1, J + 2, 2, &t1);
	/* row 1 times H1 */
	double w = J[1];
	for (int j = 1; j < n; j++)
		w += J[2 * j + 1] * J[2 * j];
	w *= t1;
	J[1] -= w;
	for (int j = 1; j < n; j++)
		J[2 * j + 1] -= w * J[2 * j];
	/* its tail (J[3], J[5], ..) to (l11, 0, ..): v2 = (1, J[5], J[7], ..) */
	double l10 = J[1], l11 = reflect(J[3], n - 2, J + 5, 2, &t2);
	if (l00 == 0)
		return 1;
	if (l11 == 0)
		return 2;
	double y0 = b[0] / l00, y1 = (b[1] - l10 * y0) / l11;
	/* x = H1 H2 (y0, y1, 0, ..) */
	b[0] = y0;
	b[1] = y1 * (1 - t2);
	for (int j = 2; j < n; j++)
		b[j] = -t2 * y1 * J[2 * j + 1];
	double d = b[0];
	for (int j = 1; j < n; j++)
		d += J[2 * j] * b[j];
	d *= t1;
	b[0] -= d;
	for (int j = 1; j < n; j++)
		b[j] -= d * J[2 * j];
	return 0;
}

void ft_linalg_select_columns(int m, const double *A, int lda, const int *keep, int p, double *B)
{
	for (int j = 0; j < p; j++)
		for (int i = 0; i < m; i++)
			B[i + m * j] = A[i + lda * keep[j]];
}



void ft_linalg_sv2(int p, const double *r0, const double *r1, int stride, double s[2])
{
	sv2_small(p, r0, r1, stride, s);
}

int ft_linalg_chol_solve2(int p, double *A, double *B)
{
	return chol_solve2_small(p, A, B);
}

int ft_linalg_chol_factor(int p, double *A)
{
	return chol_factor(p, A);
}

void ft_linalg_chol_subst(int p, const double *L, int nrhs, double *B)
{
	chol_subst(p, L, nrhs, B);
}
