#include <lapacke.h>
#include "ftanalyze/linalg.h"

int ft_svd_lwork(int m, int n)
{
	double q;
	double a = 0, s[2];

	/* Workspace query; dgesvd needs at least max(3 min + max, 5 min). */
	if (LAPACKE_dgesvd_work(LAPACK_COL_MAJOR, 'N', 'N', m, n, &a, m > 0 ? m : 1,
	                        s, NULL, 1, NULL, 1, &q, -1) != 0)
		return 5 * (m > n ? m : n) + 16;
	return (int)q + 1;
}

int ft_svd_values(int m, int n, double *A, int lda, double *s, double *work, int lwork)
{
	return LAPACKE_dgesvd_work(LAPACK_COL_MAJOR, 'N', 'N', m, n, A, lda, s,
	                           NULL, 1, NULL, 1, work, lwork);
}

int ft_chol_solve(int n, double *A, int nrhs, double *B)
{
	int info = LAPACKE_dpotrf_work(LAPACK_COL_MAJOR, 'L', n, A, n);

	if (info != 0)
		return info;
	return LAPACKE_dpotrs_work(LAPACK_COL_MAJOR, 'L', n, nrhs, A, n, B, n);
}

void ft_select_columns(int m, const double *A, int lda, const int *keep, int p, double *B)
{
	for (int j = 0; j < p; j++)
		for (int i = 0; i < m; i++)
			B[i + m * j] = A[i + lda * keep[j]];
}

void ft_principal_submatrix(const double *A, int lda, const int *keep, int p, double *B)
{
	for (int j = 0; j < p; j++)
		for (int i = 0; i < p; i++)
			B[i + p * j] = A[keep[i] + lda * keep[j]];
}
