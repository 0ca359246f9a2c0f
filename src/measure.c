#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "ftanalyze/measure.h"
#include "ftanalyze/jacobian.h"
#include "ftanalyze/inertia.h"
#include "ftanalyze/linalg.h"
#include "measure_impl.h"
#include "linalg_impl.h"

static const struct {
	const char *name, *title;
	bool dynamic, fault;
	ft_measure_id base;     /* an expected measure's fault measure, else 0 */
} measures[FT_NMEASURES] = {
	[FT_KM] = {"km", "worst-case kinematic dexterity sigma_min(J), eq. (3)", false, false},
	[FT_DM] = {"dm", "worst-case dynamic dexterity sigma_min(J M^-1), eq. (7)", true, false},
	[FT_KFM] = {"kfm", "kinematic fault tolerance min_F sigma_min(FJ), eq. (9)", false, true},
	[FT_DFM] = {"dfm", "dynamic fault tolerance min_F sigma_min(FJ FM^-1), eq. (11)", true, true},
	[FT_MANIP] = {"manip", "manipulability of J, sigma_1 sigma_2", false, false},
	[FT_DMANIP] = {"dmanip", "manipulability of J M^-1", true, false},
	[FT_COND] = {"cond", "condition number of J, sigma_1 / sigma_2", false, false},
	[FT_DCOND] = {"dcond", "condition number of J M^-1", true, false},
	[FT_KDET] = {"kdet", "min_F |det FJ| for square failure Jacobians (n - k = 2)", false, true},
	[FT_RFM] = {"rfm", "relative manipulability min_F sqrt(det FJ FJ^T / det J J^T)", false, true},
	[FT_SFM] = {"sfm", "free-swinging fault tolerance min_F sigma_min(J_a - J_f M_ff^-1 M_fa)", true, true},
	[FT_SDFM] = {"sdfm", "dynamic free-swinging fault tolerance min_F sigma_min((J M^-1)_a)", true, true},
	[FT_EKFM] = {"ekfm", "expected kinematic fault tolerance sum_F w_F sigma_min(FJ)", false, false, FT_KFM},
	[FT_EDFM] = {"edfm", "expected dynamic fault tolerance sum_F w_F sigma_min(FJ FM^-1)", true, false, FT_DFM},
	[FT_ERFM] = {"erfm", "expected relative manipulability sum_F w_F sqrt(det FJ FJ^T / det J J^T)", false, false,
	             FT_RFM},
	[FT_ESFM] = {"esfm", "expected free-swinging fault tolerance sum_F w_F sigma_min(SJ_F)", true, false, FT_SFM},
	[FT_ESDFM] = {"esdfm", "expected dynamic free-swinging fault tolerance sum_F w_F sigma_min((J M^-1)_a)", true,
	              false, FT_SDFM},
};

const char *ft_measure_name(ft_measure_id id) { return measures[id].name; }
const char *ft_measure_title(ft_measure_id id) { return measures[id].title; }
bool ft_measure_dynamic(ft_measure_id id) { return measures[id].dynamic; }
bool ft_measure_fault(ft_measure_id id) { return measures[id].fault; }
bool ft_measure_expected(ft_measure_id id) { return measures[id].base != 0; }
bool ft_measure_subsets(ft_measure_id id) { return measures[id].fault || measures[id].base != 0; }
ft_measure_id ft_measure_base(ft_measure_id id) { return measures[id].base ? measures[id].base : id; }

int ft_measure_lookup(const char *name)
{
	for (int i = 0; i < FT_NMEASURES; i++)
		if (strcmp(name, measures[i].name) == 0)
			return i;
	return -1;
}

long ft_measure_subset_count(int n, int k)
{
	long c = 1;

	if (k < 0 || k > n)
		return 0;
	if (k > n - k)
		k = n - k;
	for (int i = 1; i <= k; i++) {
		c = c * (n - k + i) / i;        /* exact: c * (n-k+i) is divisible by i */
		if (c > FT_MAX_SUBSETS)
			return -1;
	}
	return c;
}

bool ft_measure_next_subset(int *a, int k, int n)
{
	int i = k - 1;

	while (i >= 0 && a[i] == n - k + i)
		i--;
	if (i < 0)
		return false;
	a[i]++;
	for (int j = i + 1; j < k; j++)
		a[j] = a[j - 1] + 1;
	return true;
}

double ft_measure_rfm_bound(int n, int k)
{
	return sqrt((double)(n - k) * (n - k - 1) / ((double)n * (n - 1)));
}

/* The expected measures' bits. */
#define EXPECT_BITS (1u << FT_EKFM | 1u << FT_EDFM | 1u << FT_ERFM | 1u << FT_ESFM | 1u << FT_ESDFM)
/* The bits of the measures over the subsets: the fault measures and the expected ones. */
#define FAULT_BITS (1u << FT_KFM | 1u << FT_DFM | 1u << FT_KDET | 1u << FT_RFM | 1u << FT_SFM | 1u << FT_SDFM | \
                    EXPECT_BITS)
/* The free-swinging measures', done one configuration at a time. */
#define SWING_BITS (1u << FT_SFM | 1u << FT_SDFM)

/* want with the base measures of the expected ones in it: what a run computes. */
static unsigned calc_bits(unsigned want)
{
	for (int m = 0; m < FT_NMEASURES; m++)
		if ((want & 1u << m) && measures[m].base)
			want |= 1u << measures[m].base;
	return want;
}

/* One factor into a product kept as mantissa *m (in [0.5, 1) once
 * non-zero) and binary exponent *x. */
static void times(double *m, long *x, double f)
{
	int e;

	*m = frexp(*m * f, &e);
	*x += e;
}

ft_status ft_measure_weights(const ft_chain *c, int k, double *w)
{
	int n = c->n, a[MAXN];
	long nsub = ft_measure_subset_count(n, k), xmax = LONG_MIN, *xs;

	if (k < 1 || k > n || n > MAXN)
		return FT_EINVAL;
	if (nsub < 0)
		return FT_ELIMIT;
	if (!c->pfail_given) {
		for (long s = 0; s < nsub; s++)
			w[s] = 1.0 / (double)nsub;
		return FT_OK;
	}
	if (!(xs = malloc(sizeof *xs * (size_t)nsub)))
		return FT_ENOMEM;
	for (int i = 0; i < k; i++)
		a[i] = i;
	/* the product of p_i over F and 1 - p_j over the rest, as w[s] 2^xs[s] */
	for (long s = 0; s < nsub; s++) {
		double m = 1;
		long x = 0;
		for (int j = 0, q = 0; j < n; j++) {
			bool in = q < k && a[q] == j;
			q += in;
			times(&m, &x, in ? c->pfail[j] : 1 - c->pfail[j]);
		}
		w[s] = m;
		xs[s] = x;
		if (m != 0 && x > xmax)
			xmax = x;
		ft_measure_next_subset(a, k, n);
	}
	if (xmax == LONG_MIN) {         /* every product 0: k failures at once are impossible */
		free(xs);
		return FT_EINVAL;
	}
	double sum = 0;
	for (long s = 0; s < nsub; s++) {
		/* relative to the largest (|d| < 32 * 1100: an int); one that
		 * underflows is below 2^-1022 of it, nothing beside it */
		w[s] = w[s] == 0 ? 0 : ldexp(w[s], (int)(xs[s] - xmax));
		sum += w[s];
	}
	for (long s = 0; s < nsub; s++)
		w[s] /= sum;
	free(xs);
	return FT_OK;
}

static int max_exponent(int x, double v)
{
	return v != 0 && ilogb(v) > x ? ilogb(v) : x;
}

/* cs = c in units of length 2^a and mass 2^b (b even, so that the square
 * roots of the Cholesky factor scale exactly): its largest length or
 * centre-of-mass offset lies in [1, 2), its largest mass or inertia / 2^2a
 * in [1, 4).  Every value the evaluator computes is then far from under-
 * and overflow, and, being scaled by powers of two, is bit for bit the
 * value in c's units scaled, whenever that one does not under- or overflow
 * itself.  Thin-rod inertias (and offsets) are recomputed in the new
 * units, since m l^2 / 12 in c's may have underflowed or overflowed. */
static void normalise(const ft_chain *c, ft_chain *cs, int *pa, int *pb)
{
	int a = INT_MIN, b = INT_MIN;

	for (int i = 0; i < c->n; i++)
		a = max_exponent(max_exponent(a, c->length[i]), c->com[i]);
	if (a == INT_MIN)
		a = 0;
	for (int i = 0; i < c->n; i++) {
		b = max_exponent(b, c->mass[i]);
		if (c->inertia_given && c->inertia[i] != 0 && ilogb(c->inertia[i]) - 2 * a > b)
			b = ilogb(c->inertia[i]) - 2 * a;
	}
	if (b == INT_MIN)
		b = 0;
	b -= b % 2 != 0;        /* down to even */
	*cs = *c;
	for (int i = 0; i < c->n; i++) {
		cs->length[i] = ldexp(c->length[i], -a);
		cs->com[i] = ldexp(c->com[i], -a);
		cs->mass[i] = ldexp(c->mass[i], -b);
		cs->inertia[i] = ldexp(c->inertia[i], -b - 2 * a);
	}
	ft_chain_default_rods(cs);
	*pa = a;
	*pb = b;
}

/* The exponents that take each measure from cs's units to c's: J ~ l,
 * M ~ m l^2, so J M^-1 ~ 1 / (m l). */
static void set_exponents(ft_eval *e, int a, int b)
{
	static const int len[FT_NMEASURES] = {
		[FT_KM] = 1, [FT_KFM] = 1, [FT_MANIP] = 2, [FT_KDET] = 2,
		[FT_DM] = -1, [FT_DFM] = -1, [FT_DMANIP] = -2,
		[FT_SFM] = 1, [FT_SDFM] = -1,   /* M_ff^-1 M_fa is a ratio of inertias */
	};
	static const int mass[FT_NMEASURES] = {
		[FT_DM] = -1, [FT_DFM] = -1, [FT_DMANIP] = -2, [FT_SDFM] = -1,
	};

	for (int m = 0; m < FT_NMEASURES; m++) {
		int q = ft_measure_base(m);     /* an expected measure scales as its base */
		long x = (long)len[q] * a + (long)mass[q] * b;
		e->ex[m] = (int)x;
		e->fx[m] = x >= DBL_MIN_EXP && x < DBL_MAX_EXP ? ldexp(1, (int)x) : 0;
	}
}

/* The arguments an evaluator needs: FT_OK, FT_EINVAL or FT_ELIMIT. */
static ft_status check_shape(const ft_chain *c, int k, unsigned want, ft_eval_problem *why)
{
	int n = c->n;
	bool fault = want & FAULT_BITS;

	if (n < FT_MIN_LINKS || n > FT_MAX_LINKS || (fault && (k < 1 || k > n - 2)))
		return *why = FT_EVAL_K_RANGE, FT_EINVAL;
	if ((want & 1u << FT_KDET) && k != n - 2)
		return *why = FT_EVAL_KDET_SQUARE, FT_EINVAL;
	if (fault && ft_measure_subset_count(n, k) < 0)
		return *why = FT_EVAL_SUBSETS, FT_ELIMIT;
	if (want & EXPECT_BITS) {
		double *w = malloc(sizeof(double) * (size_t)ft_measure_subset_count(n, k));
		ft_status st = w ? ft_measure_weights(c, k, w) : FT_ENOMEM;
		free(w);
		if (st == FT_EINVAL)
			return *why = FT_EVAL_IMPOSSIBLE, FT_EINVAL;
		if (st != FT_OK)
			return st;
	}
	return FT_OK;
}

ft_status ft_measure_eval_check(const ft_chain *c, int k, unsigned want, ft_eval_problem *why)
{
	int n = c->n;
	ft_status st = check_shape(c, k, want, why);

	if (st != FT_OK)
		return st;
	for (int m = 0; m < FT_NMEASURES; m++)
		if ((want & 1u << m) && ft_measure_dynamic(m) && ft_chain_last_massive(c) < n - 1)
			return *why = FT_EVAL_MASSLESS, FT_EINERTIA;
	return FT_OK;
}

static ft_eval *eval_alloc(const ft_chain *c, int k, unsigned want)
{
	int n = c->n;
	bool fault = want & FAULT_BITS;
	long nsub = fault ? ft_measure_subset_count(n, k) : 0;
	ft_eval *e;

	if (!fault)
		k = 0;
	e = calloc(1, sizeof *e);
	if (!e)
		return NULL;
	e->c = *c;
	int a, b;
	normalise(c, &e->cs, &a, &b);
	set_exponents(e, a, b);
	e->k = k;
	e->want = want;
	e->calc = calc_bits(want);
	e->nsub = (int)nsub;
	for (int j = 0; j < n; j++)
		e->all[j] = j;
	e->locked = malloc(sizeof(int) * (nsub * k + 1));
	e->keep = malloc(sizeof(int) * (nsub * (n - k) + 1));
	for (int m = 0; m < FT_NMEASURES; m++)
		if (measures[m].fault && !(e->each[m] = malloc(sizeof(double) * (nsub + 1))))
			nsub = -1;
	if (nsub >= FT_SCREEN_MIN && !(e->screen = aligned_alloc(64, sizeof(double) * FT_ROW_LANES * 2 * (size_t)nsub)))
		nsub = -1;
	if ((want & EXPECT_BITS) && nsub >= 0 &&
	    (!(e->weight = malloc(sizeof(double) * (size_t)nsub)) || ft_measure_weights(c, k, e->weight) != FT_OK))
		nsub = -1;      /* ft_measure_eval_create's check_shape has made sure of the weights */
	if (!e->locked || !e->keep || nsub < 0) {
		ft_measure_eval_free(e);
		return NULL;
	}
	/* The k-subsets of {0..n-1} in lexicographic order, and their complements. */
	int sub[MAXN];
	for (int i = 0; i < k; i++)
		sub[i] = i;
	for (int s = 0; s < e->nsub && k > 0; s++) {
		int p = 0, q = 0;
		for (int j = 0; j < n; j++) {
			if (q < k && sub[q] == j)
				e->locked[s * k + q++] = j;
			else
				e->keep[s * (n - k) + p++] = j;
		}
		if (!ft_measure_next_subset(sub, k, n))
			break;
	}
	return e;
}

ft_status ft_measure_row_generic(ft_eval *e, const double *theta, int j, const double *t,
                                 long count, double *values, long *done, ft_result *r);
#ifdef FT_ROW_AVX2
ft_status ft_measure_row_avx2(ft_eval *e, const double *theta, int j, const double *t,
                              long count, double *values, long *done, ft_result *r);
#endif

/* The row kernel for this processor: the AVX2 one where it runs. */
static ft_row_kernel row_kernel(void)
{
#ifdef FT_ROW_AVX2
	if (__builtin_cpu_supports("avx2"))
		return ft_measure_row_avx2;
#endif
	return ft_measure_row_generic;
}

ft_status ft_measure_eval_create(const ft_chain *c, int k, unsigned want, ft_eval **out)
{
	ft_eval_problem why;
	ft_status st = check_shape(c, k, want, &why);    /* a massless last link fails each run */

	*out = NULL;
	if (st != FT_OK)
		return st;
	if (!(*out = eval_alloc(c, k, want)))
		return FT_ENOMEM;
	(*out)->row = row_kernel();
	/* the row kernel multiplies by each measure's power of two: one that
	 * is not a normal double leaves the row to one configuration at a time */
	for (int m = 0; m < FT_NMEASURES; m++)
		if ((want & 1u << m) && (*out)->ex[m] != 0 && (*out)->fx[m] == 0)
			(*out)->row = NULL;
	/* the free-swinging measures have no vector form: one configuration at
	 * a time is the same bits by construction (sweeps of them are slower) */
	if (want & SWING_BITS)
		(*out)->row = NULL;
	/* nor the expected ones: every set, no screening, one at a time */
	if (want & EXPECT_BITS)
		(*out)->row = NULL;
	return FT_OK;
}

void ft_measure_eval_free(ft_eval *e)
{
	if (!e)
		return;
	free(e->locked);
	free(e->keep);
	for (int m = 0; m < FT_NMEASURES; m++)
		free(e->each[m]);
	free(e->work);
	free(e->screen);
	free(e->weight);
	free(e->trig);
	free(e);
}

const ft_chain *ft_measure_eval_chain(const ft_eval *e) { return &e->c; }
int ft_measure_eval_nsubsets(const ft_eval *e) { return e->nsub; }
const int *ft_measure_eval_subset(const ft_eval *e, int s) { return e->locked + s * e->k; }

void ft_measure_eval_set_lapack(ft_eval *e, bool lapack) { e->lapack = lapack; }

/* LAPACK's workspace, made on the LAPACK path's first use (which loads
 * LAPACK): false if it cannot be. */
static bool lapack_work(ft_eval *e)
{
	int n = e->cs.n, a, b;

	if (e->work)
		return true;
	if (!ft_linalg_lapack(NULL))
		return false;
	a = ft_linalg_svd_lwork(n, 2);
	b = ft_linalg_svd_lwork(2, n);
	e->lwork = a > b ? a : b;
	return (e->work = malloc(sizeof(double) * (size_t)e->lwork)) != NULL;
}

/* Singular values s[0] >= s[1] of the 2 x p matrix A (column-major, lda 2). */
static int svals_2xp(ft_eval *e, const double *A, int p, double s[2])
{
	double sv[MAXN];
	int info;

	if (!e->lapack) {
		sv2_small(p, A, A + 1, 2, s);
		return 0;
	}
	if (!lapack_work(e))
		return -1;
	memcpy(e->A, A, sizeof(double) * 2 * p);
	info = ft_linalg_svd_values(2, p, e->A, 2, sv, e->work, e->lwork);
	s[0] = sv[0];
	s[1] = sv[1];
	return info;
}

/* Singular values of (FJ FM^-1)^T = FM^-1 FJ^T, FJ and FM the columns and
 * the principal submatrix of e->J and e->M on the p joints keep[]: a
 * Cholesky solve, never an inverse.  On a failed factorization *minor is
 * its order. */
static ft_status svals_dyn(ft_eval *e, const int *keep, int p, double s[2], int *minor)
{
	int n = e->cs.n, info;
	double sv[MAXN];

	for (int b = 0; b < p; b++) {
		int kb = keep[b];
		e->X[b] = e->J[2 * kb];
		e->X[b + p] = e->J[2 * kb + 1];
		for (int a = 0; a < p; a++)
			e->A[a + p * b] = e->M[keep[a] + n * kb];
	}
	if (e->lapack && !lapack_work(e))
		return FT_ELAPACK;
	info = e->lapack ? ft_linalg_chol_solve(p, e->A, 2, e->X) : chol_solve2_small(p, e->A, e->X);
	/* A pivot L_jj^2 below 1e-12 M_jj means column j of M is a combination
	 * of the earlier ones to working precision: M is singular, whatever the
	 * sign its round-off took.  Physical arms are far from this. */
	for (int j = 0; info == 0 && j < p; j++)
		if (e->A[j + p * j] * e->A[j + p * j] <= FT_PIVOT_MIN * e->M[keep[j] * (n + 1)])
			info = j + 1;
	if (info > 0) {
		*minor = info;
		return FT_EINERTIA;
	}
	if (!e->lapack) {
		sv2_small(p, e->X, e->X + p, 1, s);
		return FT_OK;
	}
	if (info < 0 || ft_linalg_svd_values(p, 2, e->X, p, sv, e->work, e->lwork) != 0)
		return FT_ELAPACK;
	s[0] = sv[0];
	s[1] = sv[1];
	return FT_OK;
}

static void set_whole(ft_result *r, unsigned want, ft_measure_id sm, ft_measure_id manip,
                      ft_measure_id cond, const double s[2])
{
	if (want & (1u << sm))
		r->value[sm] = s[1];
	if (want & (1u << manip))
		r->value[manip] = s[0] * s[1];
	if (want & (1u << cond))
		r->value[cond] = s[1] > 0 ? s[0] / s[1] : INFINITY;
}

/* The value of fault measure m: the minimum over the subsets, the first
 * subset attaining it as the worst. */
static void set_min(ft_result *r, int m, const double *v, int n)
{
	int best = 0;

	for (int i = 1; i < n; i++)
		if (v[i] < v[best])
			best = i;
	r->each[m] = v;
	r->worst[m] = best;
	r->value[m] = v[best];
}

static void set_min_abs(ft_result *r, int m, const double *v, int n)
{
	int best = 0;

	for (int i = 1; i < n; i++)
		if (fabs(v[i]) < fabs(v[best]))
			best = i;
	r->each[m] = v;
	r->worst[m] = best;
	r->value[m] = fabs(v[best]);
}

/* *v times 2^x (f = 2^x, or 0 to use ldexp); false if a finite non-zero
 * *v leaves the range of a double: overflows, or underflows to zero. */
static bool unscale(double *v, int x, double f)
{
	double s = *v;

	*v = f != 0 ? s * f : ldexp(s, x);
	return !(isinf(*v) && !isinf(s)) && !(*v == 0 && s != 0);
}

/* Every requested measure and its per-subset values from cs's units to c's. */
static ft_status unscale_all(const ft_eval *e, ft_result *r)
{
	bool ok = true;

	for (int m = 0; m < FT_NMEASURES; m++) {
		if (!(e->want & 1u << m) || e->ex[m] == 0)
			continue;
		ok &= unscale(&r->value[m], e->ex[m], e->fx[m]);
		if (measures[m].fault)
			for (int f = 0; f < e->nsub; f++)
				ok &= unscale(&e->each[m][f], e->ex[m], e->fx[m]);
	}
	return ok ? FT_OK : FT_ERANGE;
}

/* rfm by Cauchy-Binet: det(J J^T) is the sum of the squared 2 x 2 minors
 * of J over the column pairs i < j in order, det(FJ FJ^T) the same sum
 * over the kept pairs; a sum of squares, never the cancelling a c - b^2
 * of the Gram matrix.  NaN where J is singular (0/0, without a limit:
 * the ratios depend on the direction of approach) or within round-off of
 * it (FT_RFM_SINGULAR), a positive NaN as ft_measure_mark_outside's, with
 * no worst subset.  measure_row.c does
 * the same operations in the same order. */
static void rfm_run(ft_eval *e, int n, int p, ft_result *r)
{
	double m2[MAXN * MAXN], all = 0, tr = 0, floor;

	for (int q = 0; q < n; q++)
		tr += e->J[2 * q] * e->J[2 * q] + e->J[2 * q + 1] * e->J[2 * q + 1];
	floor = FT_RFM_SINGULAR * n * DBL_EPSILON * tr;
	for (int i = 0; i < n; i++)
		for (int j = i + 1; j < n; j++) {
			double d = e->J[2 * i] * e->J[2 * j + 1] - e->J[2 * j] * e->J[2 * i + 1];
			m2[i * n + j] = d * d;
			all += m2[i * n + j];
		}
	for (int f = 0; f < e->nsub; f++) {
		const int *keep = e->keep + f * p;
		double kept = 0;
		for (int a = 0; a < p; a++)
			for (int b = a + 1; b < p; b++)
				kept += m2[keep[a] * n + keep[b]];
		e->each[FT_RFM][f] = all > floor * floor ? sqrt(kept / all) : NAN;
	}
	set_min(r, FT_RFM, e->each[FT_RFM], e->nsub);
	if (!(all > floor * floor))
		r->worst[FT_RFM] = -1;  /* no worst subset where none has a value */
}

/* B := P^-1 B for the q x q principal submatrix P of e->M on the joints
 * idx[] and B q x 2 (column-major): svals_dyn's Cholesky solve and its
 * pivot test.  FT_OK; FT_EINERTIA with *minor the order of the failing
 * leading minor; FT_ELAPACK. */
static ft_status solve_sub(ft_eval *e, const int *idx, int q, double *B, int *minor)
{
	int n = e->cs.n, info;

	for (int b = 0; b < q; b++)
		for (int a = 0; a < q; a++)
			e->A[a + q * b] = e->M[idx[a] + n * idx[b]];
	if (e->lapack && !lapack_work(e))
		return FT_ELAPACK;
	info = e->lapack ? ft_linalg_chol_solve(q, e->A, 2, B) : chol_solve2_small(q, e->A, B);
	for (int j = 0; info == 0 && j < q; j++)
		if (e->A[j + q * j] * e->A[j + q * j] <= FT_PIVOT_MIN * e->M[idx[j] * (n + 1)])
			info = j + 1;
	if (info > 0) {
		*minor = info;
		return FT_EINERTIA;
	}
	return info < 0 ? FT_ELAPACK : FT_OK;
}

/* Singular values of the p x 2 matrix X (column-major, the transpose of a
 * 2 x p one). */
static ft_status svals_px2(ft_eval *e, double *X, int p, double s[2])
{
	double sv[MAXN];

	if (!e->lapack) {
		sv2_small(p, X, X + p, 1, s);
		return FT_OK;
	}
	if (!lapack_work(e) || ft_linalg_svd_values(p, 2, X, p, sv, e->work, e->lwork) != 0)
		return FT_ELAPACK;
	s[0] = sv[0];
	s[1] = sv[1];
	return FT_OK;
}

/* sfm: per failed set f, SJ^T = J_a^T - M_af (M_ff^-1 J_f^T), a solve with
 * the two right-hand sides J_f^T (k x k, never M_ff^-1 M_fa with p); then
 * its singular values.  On a singular M_ff, r->bad_joint names the joint. */
static ft_status sfm_run(ft_eval *e, int n, int k, int p, ft_result *r)
{
	double Z[2 * MAXN], Y[2 * MAXN], s[2];

	for (int f = 0; f < e->nsub; f++) {
		const int *lock = e->locked + f * k, *keep = e->keep + f * p;
		int minor = 0;
		for (int i = 0; i < k; i++) {
			Z[i] = e->J[2 * lock[i]];
			Z[i + k] = e->J[2 * lock[i] + 1];
		}
		ft_status st = solve_sub(e, lock, k, Z, &minor);
		if (st) {
			r->bad_joint = st == FT_EINERTIA ? lock[minor - 1] + 1 : 0;
			return st;
		}
		for (int b = 0; b < p; b++)
			for (int c = 0; c < 2; c++) {
				double y = e->J[2 * keep[b] + c];
				for (int i = 0; i < k; i++)
					y -= e->M[keep[b] + n * lock[i]] * Z[i + k * c];
				Y[b + p * c] = y;
			}
		if ((st = svals_px2(e, Y, p, s)) != FT_OK)
			return st;
		e->each[FT_SFM][f] = s[1];
	}
	set_min(r, FT_SFM, e->each[FT_SFM], e->nsub);
	return FT_OK;
}

/* sdfm: X = M^-1 J^T once (n x 2, the transpose of J M^-1), then per
 * failed set its rows a: the healthy torques' columns of J M^-1. */
static ft_status sdfm_run(ft_eval *e, int n, int p, ft_result *r)
{
	double X[2 * MAXN], Y[2 * MAXN], s[2];
	int minor = 0;

	for (int q = 0; q < n; q++) {
		X[q] = e->J[2 * q];
		X[q + n] = e->J[2 * q + 1];
	}
	ft_status st = solve_sub(e, e->all, n, X, &minor);
	if (st) {
		r->bad_joint = st == FT_EINERTIA ? minor : 0;
		return st;
	}
	for (int f = 0; f < e->nsub; f++) {
		const int *keep = e->keep + f * p;
		for (int b = 0; b < p; b++) {
			Y[b] = X[keep[b]];
			Y[b + p] = X[keep[b] + n];
		}
		if ((st = svals_px2(e, Y, p, s)) != FT_OK)
			return st;
		e->each[FT_SDFM][f] = s[1];
	}
	set_min(r, FT_SDFM, e->each[FT_SDFM], e->nsub);
	return FT_OK;
}

/* The expected measures wanted: the weighted sums of their bases'
 * per-set values (in cs's units, as those), in subset order, the sets of
 * weight 0 left out; then the bases not wanted themselves forgotten. */
static void expect_all(ft_eval *e, ft_result *r)
{
	for (int m = 0; m < FT_NMEASURES; m++) {
		if (!(e->want & 1u << m) || !measures[m].base)
			continue;
		const double *v = e->each[measures[m].base];
		double sum = 0;
		for (int f = 0; f < e->nsub; f++)
			if (e->weight[f] != 0)
				sum += e->weight[f] * v[f];
		r->value[m] = sum;
	}
	for (int m = 0; m < FT_NMEASURES; m++)
		if ((e->calc & ~e->want) & 1u << m) {
			r->each[m] = NULL;
			r->worst[m] = -1;
		}
}

ft_status ft_measure_eval_run(ft_eval *e, const double *theta, ft_result *r)
{
	const unsigned kin = 1u << FT_KM | 1u << FT_MANIP | 1u << FT_COND;
	const unsigned dyn = 1u << FT_DM | 1u << FT_DMANIP | 1u << FT_DCOND;
	int n = e->cs.n, p = n - e->k;
	double s[2], Jr[2 * MAXN];
	ft_status st;

	for (int m = 0; m < FT_NMEASURES; m++) {
		r->value[m] = 0;        /* the measures not requested: 0, as in a row */
		r->each[m] = NULL;
		r->worst[m] = -1;
	}
	r->bad_joint = 0;
	double pos[2 * MAXN + 2], dir[2 * MAXN];
	ft_chain_positions(&e->cs, theta, pos, dir);
	ft_jacobian_from(&e->cs, pos, e->J);
	if (e->calc & (dyn | 1u << FT_DFM | SWING_BITS))
		ft_inertia_from(&e->cs, pos, dir, e->M);

	if (e->want & kin) {
		if (svals_2xp(e, e->J, n, s) != 0)
			return FT_ELAPACK;
		set_whole(r, e->want, FT_KM, FT_MANIP, FT_COND, s);
	}
	if (e->want & dyn) {
		st = svals_dyn(e, e->all, n, s, &r->bad_joint);
		if (st)
			return st;
		set_whole(r, e->want, FT_DM, FT_DMANIP, FT_DCOND, s);
	}
	if (e->calc & 1u << FT_KFM) {
		for (int f = 0; f < e->nsub; f++) {
			ft_linalg_select_columns(2, e->J, 2, e->keep + f * p, p, Jr);
			if (svals_2xp(e, Jr, p, s) != 0)
				return FT_ELAPACK;
			e->each[FT_KFM][f] = s[1];
		}
		set_min(r, FT_KFM, e->each[FT_KFM], e->nsub);
	}
	if (e->want & 1u << FT_KDET) {
		for (int f = 0; f < e->nsub; f++) {
			const int *keep = e->keep + f * p;
			const double *u = e->J + 2 * keep[0], *v = e->J + 2 * keep[1];
			e->each[FT_KDET][f] = u[0] * v[1] - v[0] * u[1];
		}
		set_min_abs(r, FT_KDET, e->each[FT_KDET], e->nsub);
	}
	if (e->calc & 1u << FT_RFM)
		rfm_run(e, n, p, r);
	if (e->calc & 1u << FT_DFM) {
		for (int f = 0; f < e->nsub; f++) {
			const int *keep = e->keep + f * p;
			int minor = 0;
			st = svals_dyn(e, keep, p, s, &minor);
			if (st) {
				r->bad_joint = st == FT_EINERTIA ? keep[minor - 1] + 1 : 0;
				return st;
			}
			e->each[FT_DFM][f] = s[1];
		}
		set_min(r, FT_DFM, e->each[FT_DFM], e->nsub);
	}
	if ((e->calc & 1u << FT_SFM) && (st = sfm_run(e, n, e->k, p, r)) != FT_OK)
		return st;
	if ((e->calc & 1u << FT_SDFM) && (st = sdfm_run(e, n, p, r)) != FT_OK)
		return st;
	if (e->want & EXPECT_BITS)
		expect_all(e, r);
	return unscale_all(e, r);
}

void ft_measure_mark_outside(ft_eval *e, ft_result *r)
{
	for (int m = 0; m < FT_NMEASURES; m++) {
		r->value[m] = NAN;
		r->worst[m] = -1;
		r->each[m] = NULL;
		if (measures[m].fault && (e->want & 1u << m)) {
			for (int f = 0; f < e->nsub; f++)
				e->each[m][f] = NAN;
			r->each[m] = e->each[m];
		}
	}
}

/* One configuration at a time: the LAPACK path, and an evaluator without
 * a row kernel (see ft_measure_eval_create). */
static ft_status row_by_points(ft_eval *e, const double *theta, int j, const double *t, long count,
                               double *values, long *done, ft_result *r)
{
	double th[MAXN];

	memcpy(th, theta, sizeof(double) * (size_t)e->cs.n);
	for (long i = 0; i < count; i++) {
		th[j] = t[i];
		ft_status st = ft_measure_eval_run(e, th, r);
		if (st != FT_OK) {
			*done = i;
			return st;
		}
		for (int m = 0; m < FT_NMEASURES; m++)
			values[i * FT_NMEASURES + m] = e->want & 1u << m ? r->value[m] : 0;
	}
	*done = count;
	return FT_OK;
}

ft_status ft_measure_eval_row(ft_eval *e, const double *theta, int j, const double *t, long count,
                              double *values, long *done, ft_result *r)
{
	r->bad_joint = 0;
	return (e->lapack || !e->row ? row_by_points : e->row)(e, theta, j, t, count, values, done, r);
}
