/* linalg: thin wrappers over LAPACK for the small matrices of planar arms.
 * All matrices are column-major. */
#ifndef FTANALYZE_LINALG_H
#define FTANALYZE_LINALG_H

#include <stdbool.h>
#include <stddef.h>

/* LAPACK is loaded on first use (dlopen of liblapacke.so.3), so that a run
 * that needs none never loads it.  ft_linalg_lapack says whether it could
 * be, and if not *why (dlerror's message); the LAPACK functions below then
 * return FT_LINALG_NO_LAPACK.  Thread-safe. */
#define FT_LINALG_NO_LAPACK (-1000)
bool ft_linalg_lapack(const char **why);
bool ft_linalg_lapack_version(int *major, int *minor, int *patch);

/* The minimum-norm solution of J x = b for the 2 x n J (n >= 2;
 * destroyed), by dgels's algorithm (an LQ factorization by Householder
 * reflections) without LAPACK: b holds n values, the right-hand side in its
 * first two on entry, x on return.  dgels's info: 0, 1 or 2 if the
 * triangular factor's diagonal element of that row is exactly 0 (J rank
 * deficient), -1 if n < 2. */
int ft_linalg_min_norm(int n, double *J, double *b);

/* Singular values, descending, of the m x n matrix A (lda >= m) by dgesvd.
 * A is destroyed.  work holds lwork doubles; ft_linalg_svd_lwork(m, n) is enough.
 * Returns LAPACK's info (0 on success). */
int ft_linalg_svd_values(int m, int n, double *A, int lda, double *s, double *work, int lwork);
int ft_linalg_svd_lwork(int m, int n);

/* Solve A X = B for symmetric positive definite A (n x n, destroyed: it
 * receives its Cholesky factor) and B (n x nrhs, overwritten by X), by
 * dpotrf and dpotrs.  Returns 0, or k > 0 if the leading minor of order k is
 * not positive definite, or < 0 for a bad argument. */
int ft_linalg_chol_solve(int n, double *A, int nrhs, double *B);

/* Copy the columns keep[0..p-1] of the m x n matrix A into the m x p matrix B. */
void ft_linalg_select_columns(int m, const double *A, int lda, const int *keep, int p, double *B);



/* The fast path for the 2-row matrices of planar arms (LAPACK's call
 * overhead dominates at this size).  Singular values s[0] >= s[1] of the
 * 2 x p matrix whose rows are r0[0], r0[stride], ... and r1[0], r1[stride],
 * ...: the larger row is taken first, Gram-Schmidt gives the 2 x 2 lower
 * triangle L = [n0 0; d n1] of an LQ factorization, and its singular values
 * are s0 = (hypot(n0 + n1, d) + hypot(n0 - n1, d)) / 2 and s1 = n0 n1 / s0,
 * with no cancellation: absolute errors of a few ulps of ||A||, for any
 * finite entries (p <= 32): a matrix whose squares would under- or
 * overflow is scaled by a power of two first, exactly, and a singular value
 * beyond DBL_MAX comes out as inf.  Checked against dgesvd in
 * tests/unit/test_linalg.c. */
void ft_linalg_sv2(int p, const double *r0, const double *r1, int stride, double s[2]);

/* Solve A X = B for s.p.d. A (p x p, p <= 32, column-major, lower triangle
 * read, destroyed) and B (p x 2, overwritten), by Cholesky.  Returns 0 or
 * the order k of the first leading minor that is not positive definite, as
 * dpotrf does.  Written by hand for the same reason as ft_linalg_sv2. */
int ft_linalg_chol_solve2(int p, double *A, double *B);

/* Its two halves, for one factor and several solves: the factor L of A
 * (as above, 0 or the order of the failing minor), then L L^T X = B for
 * the nrhs columns of B (p x nrhs). */
int ft_linalg_chol_factor(int p, double *A);
void ft_linalg_chol_subst(int p, const double *L, int nrhs, double *B);

#endif
