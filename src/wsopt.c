/* wsopt: the artificial joint limits that make the failure-tolerant area
 * largest (workspace.h), by a projected gradient ascent on the limits
 * themselves or by the earlier Nelder-Mead on sin^2 maps of them; and on
 * the certified cells (wsgrid.h), the same multistart and compass search
 * on area(IN), coarse to fine. */
#include <float.h>
#include <gsl/gsl_multimin.h>
#include <gsl/gsl_qrng.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include "ascent_impl.h"
#include "ftanalyze/angle.h"
#include "ftanalyze/workspace.h"
#include "ftanalyze/wsgrid.h"
#include "workspace_impl.h"

#define TWO_PI (2 * FT_PI)
#define TRIAL_TOL 1e-7          /* the trial areas' tolerance on the radii, relative to the reach */
#define EXPLORE_TOL 1e-5        /* the starts' where some joint 2..n is limited (gradient method) */
#define MAX_DIM (2 * FT_MAX_LINKS)

static bool is_free(const ft_ranges *r, int j) { return r->hi[j] - r->lo[j] >= TWO_PI * (1 - 1e-15); }

/* The search: x holds (lo_j, hi_j) for the joints j = jt[0 .. nj-1]
 * (dim = 2 nj), the others at their physical ranges; eval the figure
 * climbed at ranges r (score on the annuli,
 * cell_score on the cells). */
struct opt {
	const ft_chain *c;
	ft_ranges phys;
	int K, n, dim;
	double tol;
	ft_ws_cache *cache;
	ft_status st;
	long evals;
	int nj, jt[FT_MAX_LINKS];
	double (*eval)(struct opt *o, const ft_ranges *r);
	int depth;              /* the cells' depth */
	int iters;              /* a simplex's iterations at most (0: 150 dim) */
	double size;            /* the starts' simplices stop at this size */
	int screen;             /* > 0: the starts the first points of that many
	                         * whose figure is positive (multistart) */
	bool fine;              /* the last compass search to 1e-9 rad, pairs too */
};

/* The figure climbed: the middle of the trial area's bracket, or for an
 * empty set how far its bounds are from meeting (negative), so that a
 * climb finds its way to limits that leave one.  -inf on a failure (o->st). */
static double score(struct opt *o, const ft_ranges *r)
{
	ft_ws_set s;
	ft_ws_why why;
	int joint;

	if (o->st)
		return -INFINITY;
	o->evals++;
	ft_status st = ft_ws_tolerant_at(o->c, r, o->K, o->tol, o->cache, &s, NULL, &why, &joint);
	if (st && st != FT_ELIMIT) {
		o->st = st;
		return -INFINITY;
	}
	return s.area.hi > 0 ? (s.area.lo + s.area.hi) / 2 : fmin(s.slack, 0);
}

/* The joints not in mask hold (bit j: joint j) as the search's. */
static void opt_joints(struct opt *o, unsigned hold)
{
	o->nj = 0;
	for (int j = 0; j < o->n; j++)
		if (!(hold >> j & 1))
			o->jt[o->nj++] = j;
	o->dim = 2 * o->nj;
}

/* ---- the gradient method: x = (lo_j, hi_j) for j = jt[0], jt[1], .. ---- */

static void to_ranges(const struct opt *o, const double *x, ft_ranges *r)
{
	*r = o->phys;
	for (int v = 0; v < o->nj; v++) {
		r->lo[o->jt[v]] = x[2 * v];
		r->hi[o->jt[v]] = x[2 * v + 1];
	}
}

static double fx(struct opt *o, const double *x)
{
	ft_ranges r;

	to_ranges(o, x, &r);
	return o->eval(o, &r);
}

/* Is joint j's pair (lo, hi) allowed: a <= lo <= hi <= b for a limited
 * joint, 0 <= hi - lo <= 2 pi for a free one? */
static bool pair_ok(const struct opt *o, int j, double lo, double hi)
{
	if (is_free(&o->phys, j))
		return lo <= hi && hi - lo <= TWO_PI;
	return o->phys.lo[j] <= lo && lo <= hi && hi <= o->phys.hi[j];
}

/* The nearest allowed x (Euclidean, joint by joint): a free joint keeps
 * its centre; a limited one's pair goes to the nearest point of the
 * triangle a <= lo <= hi <= b, on one of its three sides. */
static void project(const struct opt *o, double *x)
{
	for (int v = 0; v < o->nj; v++) {
		int j = o->jt[v];
		double *p = x + 2 * v, lo = p[0], hi = p[1];
		if (pair_ok(o, j, lo, hi))
			continue;
		if (is_free(&o->phys, j)) {
			double m = (lo + hi) / 2, w = fmin(fmax(hi - lo, 0), TWO_PI);
			p[0] = m - w / 2;
			p[1] = w == 0 ? p[0] : m + w / 2;
			continue;
		}
		double a = o->phys.lo[j], b = o->phys.hi[j], t = fmin(fmax((lo + hi) / 2, a), b);
		double cand[3][2] = {{a, fmin(fmax(hi, a), b)}, {fmin(fmax(lo, a), b), b}, {t, t}}, best = INFINITY;
		for (int k = 0; k < 3; k++) {
			double d = hypot(cand[k][0] - lo, cand[k][1] - hi);
			if (d < best) {
				best = d;
				p[0] = cand[k][0];
				p[1] = cand[k][1];
			}
		}
	}
}

/* g projected onto the cone of directions that keep x allowed to first
 * order (the constraints within 1e-12 of binding): per joint, g itself,
 * or its projection onto one binding side, or 0, whichever is nearest. */
static void tangent(const struct opt *o, const double *x, double *g)
{
	for (int v = 0; v < o->nj; v++) {
		int j = o->jt[v];
		double lo = x[2 * v], hi = x[2 * v + 1], *d = g + 2 * v;
		double nrm[3][2];
		int na = 0;
		const double e = 1e-12;
		if (is_free(&o->phys, j)) {
			if (hi - lo <= e)
				nrm[na][0] = 1, nrm[na++][1] = -1;
			if (hi - lo >= TWO_PI - e)
				nrm[na][0] = -1, nrm[na++][1] = 1;
		} else {
			if (lo - o->phys.lo[j] <= e)
				nrm[na][0] = -1, nrm[na++][1] = 0;
			if (o->phys.hi[j] - hi <= e)
				nrm[na][0] = 0, nrm[na++][1] = 1;
			if (hi - lo <= e)
				nrm[na][0] = 1, nrm[na++][1] = -1;
		}
		double cand[4][2], bx = 0, by = 0, best = INFINITY;
		int nc = 0;
		cand[nc][0] = d[0], cand[nc++][1] = d[1];
		for (int k = 0; k < na; k++) {
			double s = (nrm[k][0] * d[0] + nrm[k][1] * d[1]) / (nrm[k][0] * nrm[k][0] + nrm[k][1] * nrm[k][1]);
			cand[nc][0] = d[0] - s * nrm[k][0];
			cand[nc++][1] = d[1] - s * nrm[k][1];
		}
		cand[nc][0] = cand[nc][1] = 0;
		nc++;
		for (int k = 0; k < nc; k++) {
			bool ok = true;
			for (int m = 0; m < na; m++)
				ok = ok && nrm[m][0] * cand[k][0] + nrm[m][1] * cand[k][1] <= 1e-14 * (fabs(d[0]) + fabs(d[1]));
			double dist = hypot(cand[k][0] - d[0], cand[k][1] - d[1]);
			if (ok && dist < best) {
				best = dist;
				bx = cand[k][0];
				by = cand[k][1];
			}
		}
		d[0] = bx;
		d[1] = by;
	}
}

/* Differences of step h in each coordinate at x (f = its score): the
 * one-sided slopes up (forward) and dn (backward), where the step stays
 * allowed (else NAN).  grad (may be NULL) receives, per coordinate, the
 * central difference, or the one-sided one where only it is allowed, or
 * 0; rule (may be NULL) the same but 0 where a one-sided slope alone
 * descends (an ascent direction inside the ranges).  *kinks: the
 * coordinates whose two slopes disagree by more than 2 % and round-off. */
static void slopes(struct opt *o, const double *x, double f, double h, double *rule, double *grad, int *kinks)
{
	double y[MAX_DIM];
	/* the slopes differ by more than the trial areas' round-off can make
	 * them: about 1e-9 of the area, over the step */
	double noise = 4e-9 * (1 + fabs(f)) / h;

	*kinks = 0;
	for (int i = 0; i < o->dim; i++) {
		int j = o->jt[i / 2];
		double up = NAN, dn = NAN;
		memcpy(y, x, sizeof(double) * (size_t)o->dim);
		y[i] = x[i] + h;
		if (pair_ok(o, j, y[i & ~1], y[i | 1]))
			up = (fx(o, y) - f) / h;
		y[i] = x[i] - h;
		if (pair_ok(o, j, y[i & ~1], y[i | 1]))
			dn = (f - fx(o, y)) / h;
		double r, g;
		if (!isnan(up) && !isnan(dn)) {
			r = g = (up + dn) / 2;
			if (fabs(up - dn) > 0.02 * (fabs(up) + fabs(dn)) + noise)
				++*kinks;
		} else if (!isnan(up)) {
			g = up;
			r = fmax(up, 0);
		} else if (!isnan(dn)) {
			g = dn;
			r = fmin(dn, 0);
		} else {
			g = r = 0;
		}
		if (rule)
			rule[i] = r;
		if (grad)
			grad[i] = g;
	}
}

static double norm(const double *v, int d)
{
	double s = 0;
	for (int i = 0; i < d; i++)
		s += v[i] * v[i];
	return sqrt(s);
}

/* Along the arc P(x + t d) from t = *t (halved down to a step of
 * min_step): the first point where f rises by at least c (g . (x_t - x))
 * (g = d; the Armijo condition) and, with gs (gradient sampling), by
 * c t |d|^2 at least.  x, *f and *t updated on success (t doubled for the
 * next search). */
static bool line_search(struct opt *o, double *x, double *f, const double *d, double *t, double min_step, bool gs)
{
	double y[MAX_DIM], dn = norm(d, o->dim);

	for (double s = *t; s * dn >= min_step; s /= 2) {
		double dot = 0, moved = 0;
		for (int i = 0; i < o->dim; i++)
			y[i] = x[i] + s * d[i];
		project(o, y);
		for (int i = 0; i < o->dim; i++) {
			dot += d[i] * (y[i] - x[i]);
			moved = fmax(moved, fabs(y[i] - x[i]));
		}
		if (moved == 0)
			return false;
		double fy = fx(o, y), need = gs ? 1e-4 * s * dn * dn : 1e-4 * dot;
		if (o->st)
			return false;
		if (fy > *f + fmax(need, 0) && fy > *f + 1e-12 * (1 + fabs(*f))) {
			memcpy(x, y, sizeof(double) * (size_t)o->dim);
			*f = fy;
			*t = 2 * s;
			return true;
		}
	}
	return false;
}

/* A gradient-sampling step at radius eps: the gradients at x and at
 * dim + 1 points sampled in the box of half-width eps about it (Halton,
 * deterministic), each projected onto x's tangent cone; the least-norm
 * point p of their hull (Wolfe); a line search along p from a step of eps.
 * Returns 1 on a rise, 0 if p is 0 to tolerance or no step rises, -1 if
 * the dimension is beyond the hull solver. */
static int sample_step(struct opt *o, double *x, double *f, double eps, double h, gsl_qrng *q)
{
	int d = o->dim, m = d + 2, kinks;
	double G[(MAX_DIM + 2) * MAX_DIM], lambda[MAX_DIM + 2], p[MAX_DIM], y[MAX_DIM], u[MAX_DIM];

	if (d > 32 || m > FT_ASCENT_MAX_PIECES)
		return -1;
	slopes(o, x, *f, h, NULL, G, &kinks);
	tangent(o, x, G);
	for (int k = 1; k < m; k++) {
		gsl_qrng_get(q, u);
		for (int i = 0; i < d; i++)
			y[i] = x[i] + eps * (2 * u[i] - 1);
		project(o, y);
		slopes(o, y, fx(o, y), h, NULL, G + k * d, &kinks);
		tangent(o, x, G + k * d);
		if (o->st)
			return 0;
	}
	if (!ft_ascent_min_norm(G, m, d, lambda, p))
		return -1;
	double pn = norm(p, d);
	if (!(pn > 1e-9 * (1 + fabs(*f))))
		return 0;
	double t = eps / pn;
	return line_search(o, x, f, p, &t, 1e-3 * eps, true);
}

/* x moved by di along limit i and dk along limit k (dk 0: i alone), if
 * the limits stay allowed and the figure rises: true, x and *f updated. */
static bool compass_try(struct opt *o, double *x, double *f, int i, double di, int k, double dk)
{
	double y[MAX_DIM];

	memcpy(y, x, sizeof(double) * (size_t)o->dim);
	y[i] += di;
	y[k] += dk;
	if (!pair_ok(o, o->jt[i / 2], y[i & ~1], y[i | 1]) || !pair_ok(o, o->jt[k / 2], y[k & ~1], y[k | 1]))
		return false;
	double fy = fx(o, y);
	if (!(fy > *f + 1e-12 * (1 + fabs(*f))))
		return false;
	memcpy(x, y, sizeof(double) * (size_t)o->dim);
	*f = fy;
	return true;
}

/* A compass search from x (f its figure): steps of step0, tenfold smaller
 * down to step_min, each taking the rises it finds until none is left;
 * one limit at a time, and where none rises and o->fine, two together (on
 * arms of up to 5 links: the ridges where two radii tie, as at the paper
 * arm's optimum, rise only along a diagonal).  x updated; returns f. */
static double compass(struct opt *o, double *x, double f, double step0, double step_min)
{
	bool pairs = o->fine && o->dim <= 8;

	for (double step = step0; step >= step_min && !o->st; step /= 10)
		for (bool moved = true; moved && !o->st;) {
			moved = false;
			for (int i = 0; i < o->dim; i++)
				for (int sg = -1; sg <= 1; sg += 2)
					moved |= compass_try(o, x, &f, i, sg * step, i, 0);
			bool single = moved;
			for (int i = 0; pairs && !single && i < o->dim; i++)
				for (int k = i + 1; k < o->dim; k++)
					for (int sg = 0; sg < 4; sg++)
						moved |= compass_try(o, x, &f, i, (sg & 1 ? 1 : -1) * step, k,
						                     (sg & 2 ? 1 : -1) * step);
		}
	return f;
}

/* Climb from x: projected gradient steps (central differences) where no
 * coordinate shows a kink (one-sided differences that disagree), else, or
 * where the line search finds no rise, gradient-sampling steps, whose
 * radius doubles after a rise (to eps0 at most) and shrinks tenfold after
 * a failure, down to eps_min; at most max_iter steps; then the compass
 * search.  (Stepping along the one-sided ascents at kinks, coordinate by
 * coordinate, zigzagged along the ridges where radii tie: on four unit
 * links, K = 2, it ended at a third less area.)  Returns f. */
static double climb_gradient(struct opt *o, double *x, double eps0, double eps_min, int max_iter)
{
	double f = fx(o, x), r[MAX_DIM], t = INFINITY, eps = eps0;
	gsl_qrng *q = gsl_qrng_alloc(gsl_qrng_halton, (unsigned)o->dim);
	int kinks;

	if (!q) {
		o->st = FT_ENOMEM;
		return -INFINITY;
	}
	for (int it = 0; it < max_iter && !o->st; it++) {
		double h = fmin(1e-5, eps / 10);
		slopes(o, x, f, h, r, NULL, &kinks);
		tangent(o, x, r);
		double rn = norm(r, o->dim);
		if (rn > 1e-9 * (1 + fabs(f)) && kinks == 0) {
			if (!(t * rn <= 0.5))
				t = 0.1 / rn;   /* a first step of 0.1 rad, and never more than 0.5 */
			if (line_search(o, x, &f, r, &t, 1e-9, false))
				continue;
		}
		int s = sample_step(o, x, &f, eps, h, q);
		if (s > 0) {
			t = INFINITY;
			eps = fmin(2 * eps, eps0);
			continue;
		}
		if (s < 0 || (eps /= 10) < eps_min)
			break;
	}
	gsl_qrng_free(q);
	/* first-order stationary is not a maximum where the area has a
	 * plateau or a convex kink: a compass search over single limits, steps
	 * 1e-2 down to 1e-5 rad, takes the rises that remain, on areas at
	 * the full tolerance (the trial one's error can hide them) where no
	 * joint 2..n has physical limits (else a full area takes seconds: at
	 * the trial tolerance) */
	double keep = o->tol;
	bool limited = false;
	for (int j = 1; j < o->n; j++)
		limited = limited || !is_free(&o->phys, j);
	if (!limited) {
		o->tol = 1e-10;
		f = fx(o, x);
	}
	f = compass(o, x, f, 1e-2, o->fine && !limited ? 1e-9 : 1e-5);
	o->tol = keep;
	return f;
}

/* ---- the simplex method: joints 1 .. n-1, two parameters each, mapped
 * onto ranges inside the physical ones: a free joint gets centre u and
 * width 2 pi sin^2 v, a limited one [a, b] gets lo = a + (b - a) sin^2 u,
 * hi = lo + (b - lo) sin^2 v ---- */

/* sin^2 x, with what is within 1e-14 of 0 or 1 made so: a limit the
 * simplex drove onto a bound is that bound, not 1e-30 degrees off it. */
static double sin2(double x)
{
	double s = sin(x) * sin(x);

	return s < 1e-14 ? 0 : s > 1 - 1e-14 ? 1 : s;
}

static void decode(const struct opt *o, const double *x, ft_ranges *r)
{
	*r = o->phys;
	for (int k = 0; k < o->nj; k++) {
		int j = o->jt[k];
		double u = x[2 * k], v = x[2 * k + 1], s = sin2(v);
		if (is_free(&o->phys, j)) {
			double w = TWO_PI * s, cen = ft_angle_wrap(u);
			r->lo[j] = cen - w / 2;
			r->hi[j] = cen + w / 2;
		} else {
			double a = o->phys.lo[j], b = o->phys.hi[j];
			r->lo[j] = a + (b - a) * sin2(u);
			r->hi[j] = r->lo[j] + (b - r->lo[j]) * s;
		}
	}
}

static double neg_area(const gsl_vector *v, void *ctx)
{
	struct opt *o = ctx;
	ft_ranges r;

	decode(o, v->data, &r);
	double f = o->eval(o, &r);
	return o->st ? INFINITY : -f;
}

static double climb_simplex(struct opt *o, double *x, double step, double size)
{
	int dim = o->dim;
	gsl_multimin_function fn = {neg_area, (size_t)dim, o};
	gsl_multimin_fminimizer *m = gsl_multimin_fminimizer_alloc(gsl_multimin_fminimizer_nmsimplex2, (size_t)dim);
	gsl_vector *v = gsl_vector_alloc((size_t)dim), *ss = gsl_vector_alloc((size_t)dim);
	double f = INFINITY;

	if (!m || !v || !ss) {
		o->st = FT_ENOMEM;
		goto out;
	}
	for (int i = 0; i < dim; i++)
		gsl_vector_set(v, (size_t)i, x[i]);
	gsl_vector_set_all(ss, step);
	gsl_multimin_fminimizer_set(m, &fn, v, ss);
	for (int it = 0; it < (o->iters ? o->iters : 150 * dim); it++) {
		if (gsl_multimin_fminimizer_iterate(m))
			break;
		if (gsl_multimin_fminimizer_size(m) < size)
			break;
	}
	f = m->fval;
	for (int i = 0; i < dim; i++)
		x[i] = gsl_vector_get(m->x, (size_t)i);
out:
	gsl_multimin_fminimizer_free(m);
	gsl_vector_free(v);
	gsl_vector_free(ss);
	return -f;
}

/* ---- the multistart ---- */

/* Start k's parameters from Halton point p: u in [-pi, pi], v in [0, 0.6]
 * (widths up to 2 pi sin^2 0.6, 115 degrees). */
static void start_point(const struct opt *o, const double *p, double *x)
{
	for (int i = 0; i < o->dim; i++)
		x[i] = (i % 2 ? 0.6 : TWO_PI) * p[i] - (i % 2 ? 0 : FT_PI);
}

/* The simplex's parameters x as the gradient method's limits. */
static void to_limits(const struct opt *o, const double *x, double *lim)
{
	ft_ranges r;

	decode(o, x, &r);
	for (int v = 0; v < o->nj; v++) {
		lim[2 * v] = r.lo[o->jt[v]];
		lim[2 * v + 1] = r.hi[o->jt[v]];
	}
	project(o, lim);
}

/* The limits as ranges, a free joint's about a centre in [-pi, pi). */
static void limits_ranges(const struct opt *o, const double *lim, ft_ranges *r)
{
	to_ranges(o, lim, r);
	for (int v = 0; v < o->nj; v++) {
		int j = o->jt[v];
		if (is_free(&o->phys, j) && !is_free(r, j)) {
			double cen = (r->lo[j] + r->hi[j]) / 2, w = r->hi[j] - r->lo[j], c2 = ft_angle_wrap(cen);
			if (c2 != cen) {
				r->lo[j] = c2 - w / 2;
				r->hi[j] = w == 0 ? r->lo[j] : c2 + w / 2;
			}
		}
	}
}

/* The starts, shared by the threads: each takes the next index, climbs
 * with its own state (cache, counters) and files the result under the
 * index, so that the best (the first of the largest) does not depend on
 * the number of threads. */
struct starts {
	const struct opt *proto;
	const double *points;   /* count x dim Halton points */
	int count, next;
	double *x, *f;          /* count x dim, count */
	long evals, sets;
	ft_status st;
	pthread_mutex_t lock;
	bool screen;            /* f: the figure at the points, no climb */
};

static void *start_worker(void *arg)
{
	struct starts *S = arg;
	struct opt o = *S->proto;
	long hits = 0, misses = 0;

	o.cache = ft_ws_cache_new();
	if (!o.cache)
		o.st = FT_ENOMEM;
	for (;;) {
		pthread_mutex_lock(&S->lock);
		int k = S->st || o.st ? S->count : S->next++;
		pthread_mutex_unlock(&S->lock);
		if (k >= S->count)
			break;
		double *x = S->x + (size_t)k * (size_t)o.dim;
		start_point(&o, S->points + (size_t)k * (size_t)o.dim, x);
		if (S->screen) {
			ft_ranges r;
			decode(&o, x, &r);
			S->f[k] = o.eval(&o, &r);
		} else {
			S->f[k] = climb_simplex(&o, x, 0.3, o.size);
		}
	}
	if (o.cache)
		ft_ws_cache_stats(o.cache, &hits, &misses);
	ft_ws_cache_free(o.cache);
	pthread_mutex_lock(&S->lock);
	S->evals += o.evals;
	S->sets += misses;
	if (o.st && !S->st)
		S->st = o.st;
	pthread_mutex_unlock(&S->lock);
	return NULL;
}

#define MAX_THREADS 64

/* The simplex from `starts` Halton points (or given[], starts x dim) on
 * `threads` threads, as proto climbs: the best's parameters into bx (the
 * first of the largest figures) and its figure into *bf, the trial figures
 * evaluated added to *evals, the failure sets' radii computed to *sets. */
static ft_status run_starts(struct starts *S, int threads)
{
	threads = threads < 1 ? 1 : threads > MAX_THREADS ? MAX_THREADS : threads;
	int started = 0;
	pthread_t tid[MAX_THREADS];
	for (int t = 1; t < threads && t < S->count - S->next; t++)
		if (pthread_create(&tid[started], NULL, start_worker, S) == 0)
			started++;
	start_worker(S);
	for (int t = 0; t < started; t++)
		pthread_join(tid[t], NULL);
	return S->st;
}

static ft_status multistart(const struct opt *proto, int starts, int threads, const double *given, double *bx,
                            double *bf, long *evals, long *sets);

/* multistart from the first `starts` of proto->screen Halton points whose
 * figure is positive, screened in index order (rounds of max(starts, 16)
 * points; the others, in order, where too few are), so that a climb does
 * not start on a plateau of empty sets, and the choice does not depend on
 * the number of threads. */
static ft_status screened(const struct opt *proto, int starts, int threads, double *bx, double *bf, long *evals,
                          long *sets)
{
	int dim = proto->dim, cap = proto->screen > starts ? proto->screen : starts, done = 0, live = 0;
	int round = starts > 16 ? starts : 16;
	struct starts S = {proto, NULL, 0, 0, NULL, NULL, 0, 0, FT_OK, PTHREAD_MUTEX_INITIALIZER, true};
	double *pts = malloc(sizeof(double) * (size_t)cap * (size_t)dim);
	int *pick = malloc(sizeof(int) * (size_t)cap);
	S.x = malloc(sizeof(double) * (size_t)cap * (size_t)dim);
	S.f = malloc(sizeof(double) * (size_t)cap);
	gsl_qrng *q = gsl_qrng_alloc(gsl_qrng_halton, (unsigned)dim);
	ft_status st = FT_OK;

	if (!pts || !pick || !S.x || !S.f || !q) {
		st = FT_ENOMEM;
		goto out;
	}
	for (int k = 0; k < cap; k++)
		gsl_qrng_get(q, pts + (size_t)k * (size_t)dim);
	S.points = pts;
	while (done < cap && live < starts && !st) {
		S.next = done;
		S.count = done + round < cap ? done + round : cap;
		st = run_starts(&S, threads);
		for (int k = done; k < S.count; k++)
			live += S.f[k] > 0;
		done = S.count;
	}
	*evals += S.evals;
	*sets += S.sets;
	if (st)
		goto out;
	int n = 0;
	for (int pass = 0; pass < 2; pass++)
		for (int k = 0; k < cap && n < starts; k++)
			if ((k < done && S.f[k] > 0) == (pass == 0))
				pick[n++] = k;
	for (int i = 0; i < n; i++)   /* S.x holds the picked points now */
		memcpy(S.x + (size_t)i * (size_t)dim, pts + (size_t)pick[i] * (size_t)dim, sizeof(double) * (size_t)dim);
	struct opt climb = *proto;
	climb.screen = 0;
	st = multistart(&climb, starts, threads, S.x, bx, bf, evals, sets);
out:
	free(pts);
	free(pick);
	free(S.x);
	free(S.f);
	gsl_qrng_free(q);
	return st;
}

static ft_status multistart(const struct opt *proto, int starts, int threads, const double *given, double *bx,
                            double *bf, long *evals, long *sets)
{
	if (proto->screen > 0)
		return screened(proto, starts, threads, bx, bf, evals, sets);
	int dim = proto->dim;
	struct starts S = {proto, NULL, starts, 0, NULL, NULL, 0, 0, FT_OK, PTHREAD_MUTEX_INITIALIZER, false};
	double *pts = given ? NULL : malloc(sizeof(double) * (size_t)starts * (size_t)dim);
	S.x = malloc(sizeof(double) * (size_t)starts * (size_t)dim);
	S.f = malloc(sizeof(double) * (size_t)starts);
	gsl_qrng *q = given ? NULL : gsl_qrng_alloc(gsl_qrng_halton, (unsigned)dim);
	if ((!given && (!pts || !q)) || !S.x || !S.f) {
		free(pts);
		free(S.x);
		free(S.f);
		gsl_qrng_free(q);
		return FT_ENOMEM;
	}
	for (int k = 0; k < starts && !given; k++)
		gsl_qrng_get(q, pts + (size_t)k * (size_t)dim);
	gsl_qrng_free(q);
	S.points = given ? given : pts;
	run_starts(&S, threads);
	*bf = -INFINITY;
	for (int k = 0; k < starts && !S.st; k++)
		if (S.f[k] > *bf) {
			*bf = S.f[k];
			memcpy(bx, S.x + (size_t)k * (size_t)dim, sizeof(double) * (size_t)dim);
		}
	free(pts);
	free(S.x);
	free(S.f);
	*evals += S.evals;
	*sets += S.sets;
	return S.st;
}

ft_status ft_ws_optimize_with(const ft_chain *c, int K, ft_ws_opt *opt, ft_ranges *best, ft_ws_set *out,
                              ft_ws_why *why, int *joint)
{
	struct opt o = {.c = c, .K = K, .n = c->n, .tol = TRIAL_TOL, .eval = score, .size = 1e-5, .fine = opt->fine};
	double bx[MAX_DIM];
	bool grad = opt->method == FT_WS_OPT_GRADIENT;
	ft_ws_set s;
	ft_status st;
	long hits = 0, misses = 0, sets = 0;

	*why = FT_WS_OK;
	opt->evals = opt->set_evals = 0;
	ft_ranges_physical(c, &o.phys);
	opt_joints(&o, 1);
	/* the arm's own checks first, on its physical ranges */
	if ((st = ft_ws_tolerant_at(c, &o.phys, K, 1e-6, NULL, &s, NULL, why, joint)) && st != FT_ELIMIT)
		return st;
	if (opt->starts < 1 || (!grad && opt->method != FT_WS_OPT_SIMPLEX))
		return FT_EINVAL;
	/* the starts: the simplex to a size of 1e-5 (it explores: a local
	 * climb from each start finds smaller areas on the arms tried); for
	 * the gradient method where some joint 2..n is limited, whose trial
	 * areas (a branch and bound over the lock angles around one over the
	 * joints) cost tens of milliseconds, at a tolerance of 1e-5 */
	bool limited = false;
	for (int j = 1; j < o.n; j++)
		limited = limited || !is_free(&o.phys, j);
	struct opt explore = o;
	if (grad && limited)
		explore.tol = EXPLORE_TOL;
	o.cache = ft_ws_cache_new();
	if (!o.cache)
		return FT_ENOMEM;
	double bf;
	o.st = multistart(&explore, opt->starts, opt->threads, NULL, bx, &bf, &o.evals, &sets);
	/* the best polished by the simplex, restarted with shrinking steps */
	for (int round = 0; round < 3 && !o.st; round++)
		climb_simplex(&o, bx, 0.05 / (1 << round * 2), 1e-10);
	decode(&o, bx, best);
	if (grad && !o.st) {
		/* then by the gradient method, on the limits themselves; kept
		 * if its area, evaluated in full, is larger */
		double lim[MAX_DIM];
		ft_ranges r;
		to_limits(&o, bx, lim);
		climb_gradient(&o, lim, 1e-3, 1e-6, 400 * o.dim);
		limits_ranges(&o, lim, &r);
		if (!o.st && (st = ft_ws_tolerant(c, best, K, out, NULL, why, joint)) && st != FT_ELIMIT)
			o.st = st;
		ft_ws_set t;
		if (!o.st && (st = ft_ws_tolerant(c, &r, K, &t, NULL, why, joint)) && st != FT_ELIMIT)
			o.st = st;
		if (!o.st && t.area.lo + t.area.hi > out->area.lo + out->area.hi)
			*best = r;
	}
	ft_ws_cache_stats(o.cache, &hits, &misses);
	ft_ws_cache_free(o.cache);
	opt->evals = o.evals;
	opt->set_evals = misses + sets;
	if (o.st)
		return o.st;
	return ft_ws_tolerant(c, best, K, out, NULL, why, joint);
}

ft_status ft_ws_optimize(const ft_chain *c, int K, int starts, ft_ranges *best, ft_ws_set *out, ft_ws_why *why,
                         int *joint)
{
	ft_ws_opt o = {.starts = starts, .method = FT_WS_OPT_GRADIENT, .threads = 1};
	return ft_ws_optimize_with(c, K, &o, best, out, why, joint);
}

/* ---- on the cells (wsgrid.h) ---- */

/* The figure on the cells at o->depth: the certified lower bound area(IN)
 * (the bracket's middle rewards UNKNOWN cells: climbing it from coarse
 * depths led to wide limits with no IN cell at depth 8); -inf on a
 * failure (o->st). */
static double cell_score(struct opt *o, const ft_ranges *r)
{
	ft_wsg_opts go = {o->depth, false};
	ft_wsg_set s;
	ft_ws_why why;
	int joint;

	if (o->st)
		return -INFINITY;
	o->evals++;
	ft_status st = ft_wsg_tolerant(o->c, r, o->K, &go, &s, &why, &joint);
	if (st) {
		o->st = st;
		return -INFINITY;
	}
	return s.area.lo;
}

ft_status ft_wsg_optimize(const ft_chain *c, int K, ft_ws_opt *opt, const ft_wsg_opts *go, ft_wsg_search *plan,
                          ft_ranges *best, ft_wsg_set *out, ft_ws_why *why, int *joint)
{
	struct opt o = {.c = c, .K = K, .n = c->n, .eval = cell_score};
	ft_wsg_opts check = {1, false};
	double bx[MAX_DIM], lim[MAX_DIM];
	long sets = 0;
	ft_status st;

	*why = FT_WS_OK;
	memset(out, 0, sizeof *out);
	opt->evals = opt->set_evals = 0;
	ft_ranges_physical(c, &o.phys);
	opt_joints(&o, plan->hold);
	plan->kept_start = false;
	if ((st = ft_wsg_tolerant(c, plan->start ? plan->start : &o.phys, K, &check, out, why, joint)))
		return st;
	if (plan->start)
		for (int j = 0; j < c->n; j++)
			if ((plan->hold >> j & 1) && (plan->start->lo[j] != o.phys.lo[j] || plan->start->hi[j] != o.phys.hi[j]))
				return FT_EINVAL;
	if (opt->starts < 1 || (opt->method != FT_WS_OPT_GRADIENT && opt->method != FT_WS_OPT_SIMPLEX) ||
	    go->depth < 1 || go->depth > FT_WSG_DEPTH_MAX || plan->explore < 1 || plan->explore > FT_WSG_DEPTH_MAX ||
	    plan->polish < 1 || plan->polish > FT_WSG_DEPTH_MAX || o.nj == 0)
		return FT_EINVAL;
	/* the starts: the simplex on area(IN) at the coarse depth, from the
	 * first points with IN cells, 5 dim iterations at most (10 dim cost
	 * 1.2 to 1.7 times as much for the same bounds to 2 %, on three arms)
	 * and to a size of 1e-2 (a finer polish is the next depth's); starts
	 * wider than the annuli's would be costlier (more UNKNOWN cells) */
	struct opt explore = o;
	explore.iters = 5 * o.dim;
	explore.size = 1e-2;
	explore.screen = opt->starts > 8 ? 8 * opt->starts : 64;
	/* no start with an IN cell: again a level finer, to the polish's */
	double bf = 0;
	for (plan->explored = plan->explore;; plan->explored++) {
		explore.depth = plan->explored;
		st = multistart(&explore, opt->starts, opt->threads, NULL, bx, &bf, &o.evals, &sets);
		if (st || bf > 0 || plan->explored >= plan->polish)
			break;
	}
	if (!st) {
		/* the best polished at the finer depth: two restarted simplices
		 * (5 dim iterations each), then the compass search, steps 0.1 and
		 * 0.01 rad */
		o.depth = plan->polish;
		o.iters = explore.iters;
		for (int round = 0; round < 2 && !o.st; round++)
			climb_simplex(&o, bx, 0.1 / (1 << round * 2), 1e-3);
		to_limits(&o, bx, lim);
		double f = fx(&o, lim);
		if (opt->method == FT_WS_OPT_GRADIENT && !o.st)
			f = compass(&o, lim, f, 0.1, 0.01);
		if (plan->start && !o.st) {
			/* the caller's start, polished by the compass search alone */
			double sl[MAX_DIM];
			for (int v = 0; v < o.nj; v++) {
				sl[2 * v] = plan->start->lo[o.jt[v]];
				sl[2 * v + 1] = plan->start->hi[o.jt[v]];
			}
			double fs = fx(&o, sl);
			if (opt->method == FT_WS_OPT_GRADIENT && !o.st)
				fs = compass(&o, sl, fs, 0.1, 0.01);
			if (fs > f)
				memcpy(lim, sl, sizeof(double) * (size_t)o.dim);
		}
		limits_ranges(&o, lim, best);
		st = o.st;
	}
	opt->evals = o.evals;
	if (st)
		return st;
	if ((st = ft_wsg_tolerant(c, best, K, go, out, why, joint)) || !plan->start)
		return st;
	/* never less certified than the start, at the rows' depth */
	ft_wsg_set t;
	if ((st = ft_wsg_tolerant(c, plan->start, K, go, &t, why, joint))) {
		ft_wsg_set_free(out);
		return st;
	}
	if (t.area.lo > out->area.lo) {
		ft_wsg_set_free(out);
		*out = t;
		*best = *plan->start;
		plan->kept_start = true;
	} else {
		ft_wsg_set_free(&t);
	}
	return FT_OK;
}
