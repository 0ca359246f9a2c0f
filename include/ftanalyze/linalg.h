/* linalg: thin wrappers over LAPACK for the small matrices of planar arms.
 * All matrices are column-major. */
#ifndef FTANALYZE_LINALG_H
#define FTANALYZE_LINALG_H

#include <stddef.h>

/* Singular values, descending, of the m x n matrix A (lda >= m) by dgesvd.
 * A is destroyed.  work holds lwork doubles; ft_svd_lwork(m, n) is enough.
 * Returns LAPACK's info (0 on success). */
int ft_svd_values(int m, int n, double *A, int lda, double *s, double *work, int lwork);
int ft_svd_lwork(int m, int n);

/* Solve A X = B for symmetric positive definite A (n x n, destroyed: it
 * receives its Cholesky factor) and B (n x nrhs, overwritten by X), by
 * dpotrf and dpotrs.  Returns 0, or k > 0 if the leading minor of order k is
 * not positive definite, or < 0 for a bad argument. */
int ft_chol_solve(int n, double *A, int nrhs, double *B);

/* Copy the columns keep[0..p-1] of the m x n matrix A into the m x p matrix B. */
void ft_select_columns(int m, const double *A, int lda, const int *keep, int p, double *B);

/* Copy the principal submatrix of the n x n matrix A on rows and columns
 * keep[0..p-1] into the p x p matrix B. */
void ft_principal_submatrix(const double *A, int lda, const int *keep, int p, double *B);

#endif
