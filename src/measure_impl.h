/* The evaluator's insides, shared by measure.c (one configuration) and
 * measure_row.c (a row of configurations, several at a time).  Private to
 * the core. */
#ifndef FTANALYZE_MEASURE_IMPL_H
#define FTANALYZE_MEASURE_IMPL_H

#include "ftanalyze/measure.h"

#define MAXN FT_MAX_LINKS
#define FT_PIVOT_MIN 1e-12
#define FT_ROW_LANES 8          /* configurations per step of measure_row.c (two vectors of 4) */
/* rfm is NaN where sqrt(det J J^T) <= FT_RFM_SINGULAR n eps ||J||_F^2: J
 * singular to the minors' own round-off (a few eps ||J||^2 each), where
 * their ratios are noise, e.g. at links aligned by angles of 180 degrees,
 * whose sines are 1e-16, not 0 */
#define FT_RFM_SINGULAR 4.0
#define FT_SCREEN_MIN 6         /* failure sets from which the row kernel screens them */
#define FT_TRIG_BITS 15         /* the row kernel's cache of sines and cosines: 2^15 entries */

/* One entry of that cache: libm's cos and sin of the double whose bits are key. */
struct ft_trig {
	unsigned long long key;
	double c, s;
};

/* A row kernel: ft_measure_eval_row's work for one instruction set. */
typedef ft_status (*ft_row_kernel)(ft_eval *e, const double *theta, int j, const double *t,
                                   long count, double *values, long *done, ft_result *r);

struct ft_eval {
	ft_chain c;
	ft_chain cs;            /* c in units of 2^a m and 2^b kg, see normalise() */
	int ex[FT_NMEASURES];   /* measure m in c's units = 2^ex[m] times in cs's */
	double fx[FT_NMEASURES]; /* 2^ex[m] if a normal double, else 0 */
	int k;
	unsigned want;
	unsigned calc;          /* want and the base measures of the expected ones wanted */
	int nsub;
	int *locked;            /* nsub rows of k locked joints */
	int *keep;              /* nsub rows of n-k working joints */
	int all[MAXN];          /* 0 .. n-1 */
	double *each[FT_NMEASURES];
	double J[2 * MAXN], M[MAXN * MAXN];
	double A[MAXN * MAXN], X[2 * MAXN];
	double *work;
	int lwork;
	bool lapack;            /* the general LAPACK path instead of the fast one */
	ft_row_kernel row;      /* the row kernel for this machine, or NULL: one configuration at a time */
	double *screen;         /* the row kernel's bounds: 2 nsub vectors (aligned to 64 bytes) */
	double *weight;         /* nsub: ft_measure_weights, with an expected measure wanted */
	struct ft_trig *trig;   /* the row kernel's cache, made on its first row, or NULL */
};

#endif
