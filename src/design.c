#include <gsl/gsl_qrng.h>
#include <limits.h>
#include <math.h>
#include "ftanalyze/design.h"
#include "ftanalyze/measure.h"
#include "ftanalyze/optimum.h"
#include "ftanalyze/wsgrid.h"

static const char *const names[FT_DESIGN_NFIGURES] = {"area", "kfm", "dfm", "mean-kfm"};

const char *ft_design_figure_name(ft_design_figure f) { return names[f]; }

/* C(a, b), or -1 beyond LONG_MAX */
static long binom(long a, long b)
{
	long r = 1;

	if (b < 0 || b > a)
		return 0;
	if (b > a - b)
		b = a - b;
	for (long i = 1; i <= b; i++) {
		if (r > LONG_MAX / (a - b + i))
			return -1;
		r = r * (a - b + i) / i;        /* exact: r * (a - b + i) is C(a - b + i, i) * i */
	}
	return r;
}

long ft_design_count(int n, int N)
{
	if (n < 1 || N < n)
		return -1;
	return binom(N - 1, n - 1);
}

/* The compositions with first part v of what is left (`left` into `parts`
 * parts) number C(left - v - 1, parts - 2); walk i down through them. */
void ft_design_candidate(int n, int N, long i, int *p)
{
	int left = N;

	for (int k = 0; k < n - 1; k++) {
		int parts = n - k;
		for (int v = 1;; v++) {
			long c = binom(left - v - 1, parts - 2);
			if (i < c) {
				p[k] = v;
				left -= v;
				break;
			}
			i -= c;
		}
	}
	p[n - 1] = left;
}

/* The mean of kfm over 2^14 Sobol points of theta2..thetan (theta1 does
 * not change it) on [-pi, pi). */
static ft_status mean_kfm(const ft_chain *c, int K, double *value)
{
	ft_eval *e;
	ft_status st = ft_measure_eval_create(c, K, 1u << FT_KFM, &e);
	int d = c->n - 1;
	const long N = 1L << 14;
	double sum = 0;

	if (st)
		return st;
	gsl_qrng *q = d <= 40 ? gsl_qrng_alloc(gsl_qrng_sobol, (unsigned)d) : gsl_qrng_alloc(gsl_qrng_halton, (unsigned)d);
	if (!q) {
		ft_measure_eval_free(e);
		return FT_ENOMEM;
	}
	for (long i = 0; i < N && !st; i++) {
		double u[FT_MAX_LINKS], th[FT_MAX_LINKS] = {0};
		ft_result r;
		gsl_qrng_get(q, u);
		for (int j = 1; j < c->n; j++)
			th[j] = -FT_PI + 2 * FT_PI * u[j - 1];
		st = ft_measure_eval_run(e, th, &r);
		sum += r.value[FT_KFM];
	}
	gsl_qrng_free(q);
	ft_measure_eval_free(e);
	*value = sum / (double)N;
	return st;
}

bool ft_design_area_cells(const ft_chain *c, int K)
{
	for (int j = 0; j <= K && j < c->n; j++)
		if (c->limited[j])
			return true;
	return false;
}

/* The area on the cells (ft_design_eval). */
static ft_status area_cells(const ft_chain *c, int K, int starts, int depth, double *value, ft_ranges *limits)
{
	ft_ranges best;
	ft_wsg_set s;
	ft_ws_why why;
	int joint;
	ft_ws_opt o = {.starts = starts, .method = FT_WS_OPT_GRADIENT, .threads = 1};
	ft_wsg_opts go = {depth, false};
	ft_wsg_search plan = {depth > 2 ? depth - 2 : 1, depth > 1 ? depth - 1 : 1, 0, NULL, 0, false};
	ft_status st = ft_wsg_optimize(c, K, &o, &go, &plan, &best, &s, &why, &joint);

	if (st)
		return st;
	*value = s.area.lo;
	if (limits)
		*limits = best;
	return FT_OK;
}

ft_status ft_design_eval(const ft_chain *c, ft_design_figure f, int K, int starts, int depth, double *value,
                         ft_ranges *limits)
{
	ft_status st;

	switch (f) {
	case FT_DESIGN_AREA: {
		if (ft_design_area_cells(c, K))
			return area_cells(c, K, starts, depth, value, limits);
		ft_ranges best;
		ft_ws_set s;
		ft_ws_why why;
		int joint;
		st = ft_ws_optimize(c, K, starts, &best, &s, &why, &joint);
		if (st && st != FT_ELIMIT)
			return st;
		*value = (s.area.lo + s.area.hi) / 2;
		if (limits)
			*limits = best;
		return FT_OK;
	}
	case FT_DESIGN_KFM:
	case FT_DESIGN_DFM: {
		ft_peaks pk;
		double bad[FT_MAX_LINKS];
		int d = c->n - 1;
		ft_optimum_opts o = {0};
		if (d <= FT_OPTIMUM_GRID_MAX)
			o.scan = ft_optimum_scan_default(d);
		else
			o.starts = ft_optimum_starts_default(d);
		st = ft_optimum_search(c, f == FT_DESIGN_KFM ? FT_KFM : FT_DFM, K, &o, &pk, bad);
		if (st)
			return st;
		*value = pk.count > 0 ? pk.peak[0].value : 0;
		ft_optimum_peaks_free(&pk);
		return FT_OK;
	}
	case FT_DESIGN_MEAN_KFM: return mean_kfm(c, K, value);
	default: return FT_EINVAL;
	}
}
