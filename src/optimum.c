#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multimin.h>
#include <gsl/gsl_multiroots.h>
#include <gsl/gsl_qrng.h>
#include "ascent_impl.h"
#include "simplex_impl.h"
#include "ftanalyze/angle.h"
#include "ftanalyze/inertia.h"
#include "ftanalyze/jacobian.h"
#include "ftanalyze/linalg.h"
#include "ftanalyze/optimum.h"
#include "ftanalyze/sweep.h"

#define TWO_PI (2 * FT_PI)
#define MAX_CANDIDATES 20000
#define STATIONARY_EPS 1e-9    /* pieces this close (relative) to the minimum are active in the final test */
#define TOP_STARTS 200          /* the multistart refines the best this many starts, */
#define POOL_GLOBAL 4096        /* and the heads of clusters among the best this many */
#define POOL_LOCAL 16384        /* (with --local) */

typedef struct {
	ft_eval *e;
	ft_measure_id m;
	int n;
	ft_status st;           /* the first failure */
	double bad[FT_MAX_LINKS];
	int k;                  /* locked joints (fault measures) */
	int blocks;             /* sigma_min measures: subsets (1 for km, dm), else 0 */
	bool lapack;
	/* The variables x: by default x[i - 1] = theta[i], i = 1 .. n - 1.
	 * Within joint limits (limits_search) x[i - 1] = y, theta[i] = mid[i]
	 * + half[i] sin y on the limited joints (sine[i]), every y inside;
	 * for the test of a maximum on a limit face (kkt) the joints at a
	 * bound are held at fixed[] and the nv variables are the others,
	 * joints var[0 .. nv - 1]. */
	bool mapped;
	bool sine[FT_MAX_LINKS];
	double mid[FT_MAX_LINKS], half[FT_MAX_LINKS], fixed[FT_MAX_LINKS];
	int nv, var[FT_MAX_LINKS];
} objective;

/* theta (n angles, theta[0] = 0) at the variables x. */
static void to_theta(const objective *o, const double *x, double *theta)
{
	theta[0] = 0;
	if (!o->mapped) {
		for (int i = 1; i < o->n; i++)
			theta[i] = x[i - 1];
		return;
	}
	memcpy(theta, o->fixed, sizeof(double) * (size_t)o->n);
	for (int q = 0; q < o->nv; q++) {
		int i = o->var[q];
		theta[i] = o->sine[i] ? o->mid[i] + o->half[i] * sin(x[q]) : x[q];
	}
}

/* The measure at theta = (0, x[0], .., x[d-1]) (or as mapped). */
static double value(objective *o, const double *x, ft_result *r)
{
	double theta[FT_MAX_LINKS] = {0};
	ft_result tmp;
	ft_status st;

	to_theta(o, x, theta);
	if (!r)
		r = &tmp;
	if ((st = ft_measure_eval_run(o->e, theta, r)) != FT_OK) {
		if (o->st == FT_OK) {
			o->st = st;
			memcpy(o->bad, theta, sizeof theta);
		}
		return -INFINITY;
	}
	return r->value[o->m];
}

static double neg(const gsl_vector *v, void *p)
{
	objective *o = p;
	double f = value(o, v->data, NULL);
	return isfinite(f) ? -f : 1e300;
}

long ft_optimum_starts_default(int d)
{
	(void)d;
	return 32768;
}

long ft_optimum_scan_default(int d)
{
	if (d <= 2)
		return 360;
	long p = (long)floor(pow(2e6, 1.0 / d));
	return p < 4 ? 4 : p;
}

/* Nelder-Mead from x with initial step h, restarted rounds - 1 times with
 * steps h/100, h/1e4, .. from where it stopped, each round until the
 * simplex is smaller than tol or it stalls (simplex_impl.h); x receives
 * the best point. */
static double simplex_rounds(objective *o, int d, double *x, double h, int rounds, double tol)
{
	gsl_multimin_function fn = {neg, (size_t)d, o};
	gsl_multimin_fminimizer *s = gsl_multimin_fminimizer_alloc(gsl_multimin_fminimizer_nmsimplex2, (size_t)d);
	gsl_vector *v = gsl_vector_alloc((size_t)d), *step = gsl_vector_alloc((size_t)d);
	double best = -INFINITY;

	if (!s || !v || !step)
		goto out;
	for (int round = 0; round < rounds; round++, h /= 100) {
		for (int i = 0; i < d; i++)
			gsl_vector_set(v, (size_t)i, x[i]);
		gsl_vector_set_all(step, h);
		if (gsl_multimin_fminimizer_set(s, &fn, v, step) != GSL_SUCCESS)
			break;
		ft_simplex_round(s, 20000, tol);
		if (-s->fval >= best) {
			best = -s->fval;
			for (int i = 0; i < d; i++)
				x[i] = gsl_vector_get(s->x, (size_t)i);
		}
	}
out:
	gsl_multimin_fminimizer_free(s);
	gsl_vector_free(v);
	gsl_vector_free(step);
	return best;
}

/* The grid path's simplex: three rounds, down to 1e-13. */
static double simplex(objective *o, int d, double *x, double h)
{
	return simplex_rounds(o, d, x, h, 3, 1e-13);
}

/* A step that improves x, into y: along the axes and eight fixed oblique
 * directions, by 1e-4 and 1e-6 rad.  Returns true if one does. */
static bool improvable(objective *o, int d, const double *x, double f, double *y)
{
	static const double steps[2] = {1e-4, 1e-6};
	double tol = 1e-13 * (1 + fabs(f));
	unsigned seed = 12345;

	for (int si = 0; si < 2; si++) {
		for (int dir = 0; dir < 2 * d + 8; dir++) {
			double u[FT_MAX_LINKS], norm = 0;
			for (int i = 0; i < d; i++) {
				if (dir < 2 * d)
					u[i] = i == dir / 2 ? (dir % 2 ? -1 : 1) : 0;
				else {
					seed = seed * 1103515245u + 12345u;
					u[i] = (double)(seed >> 8) / 16777216.0 - 0.5;
				}
				norm += u[i] * u[i];
			}
			for (int i = 0; i < d; i++)
				y[i] = x[i] + steps[si] * u[i] / sqrt(norm);
			if (value(o, y, NULL) > f + tol)
				return true;
		}
	}
	return false;
}

/* The polish, for d = 2 (3-link arms): the first-order conditions of the
 * maximum, solved by GSL's hybrid multiroot solver from the simplex's
 * point.  Which conditions depends on the pieces of the measure that are
 * active there (within 1e-6):
 *   one smooth piece f:          grad f = 0
 *   two pieces f, g (a ridge):   f = g, grad f x grad g = 0
 *   three or more (a vertex):    f = g = h
 *   km with sigma1 = sigma2:     J J^T isotropic, (JJ^T)_11 = (JJ^T)_22, (JJ^T)_12 = 0
 * Gradients are central differences.  The polished point is kept only if it
 * moved less than 1e-4 rad and the measure did not fall. */
typedef struct {
	objective *o;
	int kind, a, b, c;      /* 0 smooth, 1 ridge, 2 vertex, 3 isotropic */
} polish_t;

static double piece(objective *o, const double *x, int s)
{
	ft_result r;
	double f = value(o, x, &r);

	return s < 0 || !r.each[o->m] ? f : r.each[o->m][s];
}

static void grad(objective *o, const double *x, int s, double g[2])
{
	const double h = 1e-6;

	for (int i = 0; i < 2; i++) {
		double xp[2] = {x[0], x[1]}, xm[2] = {x[0], x[1]};
		xp[i] += h;
		xm[i] -= h;
		g[i] = (piece(o, xp, s) - piece(o, xm, s)) / (2 * h);
	}
}

static int conditions(const gsl_vector *v, void *p, gsl_vector *out)
{
	polish_t *q = p;
	double x[2] = {gsl_vector_get(v, 0), gsl_vector_get(v, 1)}, ga[2], gb[2], F[2];

	switch (q->kind) {
	case 0:
		grad(q->o, x, q->a, F);
		break;
	case 1:
		grad(q->o, x, q->a, ga);
		grad(q->o, x, q->b, gb);
		F[0] = piece(q->o, x, q->a) - piece(q->o, x, q->b);
		F[1] = ga[0] * gb[1] - ga[1] * gb[0];
		break;
	case 2:
		F[0] = piece(q->o, x, q->a) - piece(q->o, x, q->b);
		F[1] = piece(q->o, x, q->a) - piece(q->o, x, q->c);
		break;
	default: {
		double theta[FT_MAX_LINKS] = {0}, J[2 * FT_MAX_LINKS], G[3] = {0};
		const ft_chain *c = ft_measure_eval_chain(q->o->e);
		to_theta(q->o, x, theta);
		ft_jacobian(c, theta, J);
		for (int j = 0; j < c->n; j++) {
			G[0] += J[2 * j] * J[2 * j];
			G[1] += J[2 * j] * J[2 * j + 1];
			G[2] += J[2 * j + 1] * J[2 * j + 1];
		}
		F[0] = G[0] - G[2];
		F[1] = G[1];
	}
	}
	gsl_vector_set(out, 0, F[0]);
	gsl_vector_set(out, 1, F[1]);
	return isfinite(F[0]) && isfinite(F[1]) ? GSL_SUCCESS : GSL_EDOM;
}

static void polish(objective *o, double *x, double *f)
{
	polish_t q = {o, 0, -1, -1, -1};
	ft_result r;
	int active[FT_MAX_LINKS], na = 0;

	value(o, x, &r);
	if (r.each[o->m]) {
		for (int s = 0; s < ft_measure_eval_nsubsets(o->e) && na < FT_MAX_LINKS; s++)
			if (fabs(r.each[o->m][s]) <= *f + 1e-6 * *f)
				active[na++] = s;
		q.kind = na >= 3 ? 2 : na == 2 ? 1 : 0;
		q.a = active[0];
		q.b = na > 1 ? active[1] : -1;
		q.c = na > 2 ? active[2] : -1;
	} else if (o->m == FT_KM) {
		ft_eval *e;
		ft_measure_eval_create(ft_measure_eval_chain(o->e), 1, 1u << FT_COND, &e);
		double theta[FT_MAX_LINKS] = {0};
		ft_result rc;
		to_theta(o, x, theta);
		if (!e)
			return;
		ft_measure_eval_run(e, theta, &rc);
		q.kind = rc.value[FT_COND] < 1 + 1e-5 ? 3 : 0;
		ft_measure_eval_free(e);
	} else if (o->m != FT_DM && o->m != FT_MANIP && o->m != FT_DMANIP) {
		return;         /* cond, dcond: minima of interest, not maxima */
	}
	gsl_multiroot_function fn = {conditions, 2, &q};
	gsl_multiroot_fsolver *s = gsl_multiroot_fsolver_alloc(gsl_multiroot_fsolver_hybrids, 2);
	gsl_vector *v = gsl_vector_alloc(2);
	if (!s || !v)
		goto out;
	gsl_vector_set(v, 0, x[0]);
	gsl_vector_set(v, 1, x[1]);
	if (gsl_multiroot_fsolver_set(s, &fn, v) != GSL_SUCCESS)
		goto out;
	for (int it = 0; it < 100; it++) {
		if (gsl_multiroot_fsolver_iterate(s) != GSL_SUCCESS)
			break;
		if (gsl_multiroot_test_delta(s->dx, s->x, 1e-15, 1e-15) == GSL_SUCCESS)
			break;
	}
	double y[2] = {gsl_vector_get(s->x, 0), gsl_vector_get(s->x, 1)};
	double fy = value(o, y, NULL);
	if (fabs(y[0] - x[0]) < 1e-4 && fabs(y[1] - x[1]) < 1e-4 && fy >= *f - 1e-14 * (1 + *f)) {
		x[0] = y[0];
		x[1] = y[1];
		*f = fy;
	}
out:
	gsl_multiroot_fsolver_free(s);
	gsl_vector_free(v);
}

static double torus_distance(int d, const double *a, const double *b)
{
	double m = 0;

	for (int i = 0; i < d; i++)
		m = fmax(m, fabs(ft_angle_wrap(a[i] - b[i])));
	return m;
}

static int by_value(const void *pa, const void *pb)
{
	const ft_peak *a = pa, *b = pb;
	double tol = 1e-12 * fmax(fabs(a->value), fabs(b->value));

	if (fabs(a->value - b->value) > tol)
		return a->value > b->value ? -1 : 1;
	for (int i = 1; i < FT_MAX_LINKS; i++)
		if (a->theta[i] != b->theta[i])
			return a->theta[i] > b->theta[i] ? -1 : 1;
	return 0;
}

/* Is grid point p a local maximum?  Neighbours on the torus. */
static bool grid_peak(const double *v, long P, int d, long p, const long *stride)
{
	long idx[FT_MAX_LINKS];
	int full = d <= 3;

	for (int i = 0; i < d; i++)
		idx[i] = (p / stride[i]) % P;
	/* the neighbours along the axes first: most points fall there, before
	 * the 3^d - 1 of the whole cube */
	for (int i = 0; i < d; i++) {
		for (int s = -1; s <= 1; s += 2) {
			long q = p + (((idx[i] + s + P) % P) - idx[i]) * stride[i];
			if (v[q] > v[p])
				return false;
		}
	}
	if (full) {
		long nb = 1;
		for (int i = 0; i < d; i++)
			nb *= 3;
		for (long c = 0; c < nb; c++) {
			long q = 0, t = c;
			bool self = true;
			for (int i = 0; i < d; i++, t /= 3) {
				long off = t % 3 - 1;
				self &= off == 0;
				q += ((idx[i] + off + P) % P) * stride[i];
			}
			if (!self && v[q] > v[p])
				return false;
		}
	}
	return true;
}

/* The grid's local maxima above 1e-9 of its highest: at most
 * MAX_CANDIDATES, the highest kept.  v holds the grid's values. */
static int grid_candidates(const double *v, long total, long P, int d, const long *stride, long *cand)
{
	double vmax = -INFINITY;
	int ncand = 0;

	for (long p = 0; p < total; p++)
		vmax = fmax(vmax, v[p]);
	for (long p = 0; p < total; p++) {
		if (!(v[p] > 1e-9 * vmax && grid_peak(v, P, d, p, stride)))
			continue;
		if (ncand < MAX_CANDIDATES) {
			cand[ncand++] = p;
			continue;
		}
		int low = 0;
		for (int i = 1; i < ncand; i++)
			if (v[cand[i]] < v[cand[low]])
				low = i;
		if (v[p] > v[cand[low]])
			cand[low] = p;
	}
	return ncand;
}

static bool verify(const ft_ascent *a, double *x, double *f);

/* Climb from x (2 angles: the 3-link grid) to a true maximum, as it
 * always did: the simplex, kept if no step of improvable() helps (else on
 * from there, six rounds at most), then the polish; then, where that is not
 * first-order stationary, epsilon-steepest ascent (verify) and the polish
 * again.  Returns false if it did not get there; else x and *f are the
 * maximum, wrapped. */
static bool climb(objective *o, const ft_ascent *a, int d, double *x, double h, double *f)
{
	double y[FT_MAX_LINKS];
	bool done = false;

	for (int attempt = 0; attempt < 6 && !done; attempt++) {
		*f = simplex(o, d, x, attempt ? 1e-3 : h / 2);
		if (improvable(o, d, x, *f, y))
			memcpy(x, y, sizeof(double) * (size_t)d);
		else
			done = true;
	}
	if (done && d == 2)
		polish(o, x, f);
	if (!done || !ft_ascent_stationary(a, x, *f, STATIONARY_EPS, NULL)) {
		if (!verify(a, x, f))
			return false;
		if (d == 2)
			polish(o, x, f);
	}
	for (int i = 0; i < d; i++)
		x[i] = ft_angle_wrap(x[i]);
	return true;
}

/* The measure's pieces for ascent_impl.h.  For kdet, manip and the rest:
 * the per-subset values (|det| for kdet) or the measure itself.  For the
 * sigma_min measures (km, dm, kfm, dfm), a family (ascent_impl.h) for each
 * sigma_2 of a 2 x p matrix X: J, J M^-1, or per locked subset FJ, FJ
 * FM^-1; sigma_2 from the evaluator, the members |X^T u| at 0, 45 and 90
 * degrees from X computed here (FM^-1 FJ^T by ft_linalg_chol_solve2). */
static int iso_pieces(objective *o, const double *x, const ft_result *r, double *out)
{
	const ft_chain *c = ft_measure_eval_chain(o->e);
	int n = o->n;
	bool dyn = ft_measure_dynamic(o->m);
	double theta[FT_MAX_LINKS] = {0}, pos[2 * FT_MAX_LINKS + 2], dir[2 * FT_MAX_LINKS];
	double J[2 * FT_MAX_LINKS], M[FT_MAX_LINKS * FT_MAX_LINKS];

	to_theta(o, x, theta);
	ft_chain_positions(c, theta, pos, dir);
	ft_jacobian_from(c, pos, J);
	if (dyn)
		ft_inertia_from(c, pos, dir, M);
	double f = r->value[o->m], near = f + 0.05 * (1 + fabs(f));
	for (int b = 0; b < o->blocks; b++) {
		int keep[FT_MAX_LINKS], p = 0;
		const int *locked = ft_measure_fault(o->m) ? ft_measure_eval_subset(o->e, b) : NULL;
		double *blk = out + 4 * b;
		blk[0] = locked ? r->each[o->m][b] : r->value[o->m];
		if (!(blk[0] <= near)) {        /* never active (eps0 is 1e-2): the members unused */
			blk[1] = blk[2] = blk[3] = blk[0];
			continue;
		}
		for (int j = 0, q = 0; j < n; j++) {
			if (locked && q < o->k && locked[q] == j) {
				q++;
				continue;
			}
			keep[p++] = j;
		}
		double X[2 * FT_MAX_LINKS];      /* X^T, p x 2 column-major */
		for (int i = 0; i < p; i++) {
			X[i] = J[2 * keep[i]];
			X[p + i] = J[2 * keep[i] + 1];
		}
		if (dyn) {
			double A[FT_MAX_LINKS * FT_MAX_LINKS];
			for (int i = 0; i < p; i++)
				for (int j = 0; j < p; j++)
					A[j * p + i] = M[keep[j] * n + keep[i]];
			if (ft_linalg_chol_solve2(p, A, X) != 0)
				return 1;
		}
		double a = 0, bb = 0, cc = 0;
		for (int i = 0; i < p; i++) {
			a += X[i] * X[i];
			bb += X[i] * X[p + i];
			cc += X[p + i] * X[p + i];
		}
		blk[1] = sqrt(a);                               /* u = (1, 0) */
		blk[2] = sqrt(fmax((a + cc) / 2 + bb, 0));      /* u = (1, 1) / sqrt 2 */
		blk[3] = sqrt(cc);                              /* u = (0, 1) */
	}
	return 0;
}

static int pieces(void *ctx, const double *x, double *out, double *f)
{
	objective *o = ctx;
	ft_result r;
	double v = value(o, x, &r);

	if (isnan(v) || v == -INFINITY)
		return 1;
	if (o->blocks) {
		if (iso_pieces(o, x, &r, out))
			return 1;
	} else if (ft_measure_fault(o->m)) {
		for (int s = 0; s < ft_measure_eval_nsubsets(o->e); s++)
			out[s] = fabs(r.each[o->m][s]);
	} else {
		out[0] = v;
	}
	*f = v;
	return 0;
}

static void ascent_init(objective *o, int d, ft_ascent *a)
{
	int np = ft_measure_fault(o->m) ? ft_measure_eval_nsubsets(o->e) : 1;

	o->blocks = 0;
	if (o->m == FT_KM || o->m == FT_DM || o->m == FT_KFM || o->m == FT_DFM) {
		o->blocks = np;
		np *= 4;
	}
	ft_ascent_defaults(a, d, np, pieces, o);
	a->families = o->blocks;
	a->eps_min = 1e-12;     /* ties to 1e-12: values exact to about that */
	a->max_iter = 500;      /* more only on the flat ridges of non-isolated maxima */
}

/* Climb on from x by epsilon-steepest ascent until ft_ascent_stationary
 * (pieces within STATIONARY_EPS active) agrees, three rounds at most; where
 * it does not, the step along its ascent direction that raises f is taken
 * first.  Returns false if no round ends stationary; x and *f are the
 * highest point reached. */
static bool verify(const ft_ascent *a, double *x, double *f)
{
	int d = a->d;
	double dir[FT_MAX_LINKS], y[FT_MAX_LINKS];

	for (int round = 0; round < 3; round++) {
		if (ft_ascent_stationary(a, x, *f, STATIONARY_EPS, dir))
			return true;
		double gn = 0, scale = 1 + fabs(*f);
		for (int i = 0; i < d; i++)
			gn += dir[i] * dir[i];
		gn = sqrt(gn);
		if (!(gn > 0))
			return false;           /* outside the domain */
		for (double len = fmin(a->step_max, 4 * STATIONARY_EPS * scale / gn); len >= 1e-12; len /= 2) {
			for (int i = 0; i < d; i++)
				y[i] = x[i] + len * dir[i] / gn;
			double fy = value(a->ctx, y, NULL);
			if (fy > *f + 1e-13 * scale) {
				memcpy(x, y, sizeof(double) * (size_t)d);
				*f = fy;
				break;
			}
		}
		ft_ascent_climb(a, x, f);
	}
	return ft_ascent_stationary(a, x, *f, STATIONARY_EPS, NULL);
}

/* Two maxima are one: within 1e-4 rad, or within 0.05 rad at values equal
 * to 1e-6 (a flat ridge along which the simplex stops anywhere). */
static bool same_peak(int d, const double *x, double f, const ft_peak *q)
{
	double dist = torus_distance(d, x, q->theta + 1);

	return dist < 1e-4 || (dist < 0.05 && fabs(f - q->value) <= 1e-6 * fabs(f));
}

/* Add the maximum (x, f) to out, or let it replace a lower duplicate. */
static void add_peak(ft_peaks *out, int d, const double *x, double f)
{
	int dup = -1;

	for (int q = 0; q < out->count && dup < 0; q++)
		if (same_peak(d, x, f, &out->peak[q]))
			dup = q;
	if (dup >= 0 && out->peak[dup].value >= f)
		return;
	ft_peak *pk = &out->peak[dup >= 0 ? dup : out->count++];
	memset(pk, 0, sizeof *pk);
	pk->value = f;
	for (int i = 0; i < d; i++)
		pk->theta[i + 1] = x[i];
}

/* add_peak at the angles of the variables x (as mapped). */
static void keep_peak(const objective *o, ft_peaks *out, int d, const double *x, double f)
{
	double theta[FT_MAX_LINKS];

	if (!o->mapped) {
		add_peak(out, d, x, f);
		return;
	}
	to_theta(o, x, theta);
	for (int i = 1; i <= d; i++)
		theta[i] = ft_angle_wrap(theta[i]);
	add_peak(out, d, theta + 1, f);
}

/* Ties among the locked subsets, the order, then mirror images. */
static void finish_peaks(objective *o, int d, ft_peaks *out)
{
	for (int q = 0; q < out->count; q++) {
		ft_peak *pk = &out->peak[q];
		ft_result r;
		pk->value = value(o, pk->theta + 1, &r);       /* at the wrapped angles */
		if (ft_measure_fault(o->m))
			for (int s = 0; s < ft_measure_eval_nsubsets(o->e) && pk->nties < FT_MAX_LINKS; s++)
				if (fabs(r.each[o->m][s]) <= pk->value + 1e-7 * fmax(pk->value, 1e-300))
					pk->ties[pk->nties++] = s;
	}
	qsort(out->peak, (size_t)out->count, sizeof *out->peak, by_value);
	if (d > 2) {            /* the mirrors made exact may have moved onto lower duplicates */
		int kept = 0;
		for (int q = 0; q < out->count; q++) {
			bool dup = false;
			for (int r = 0; r < kept && !dup; r++)
				dup = same_peak(d, out->peak[q].theta + 1, out->peak[q].value, &out->peak[r]);
			if (!dup)
				out->peak[kept++] = out->peak[q];
		}
		out->count = kept;
	}
	for (int q = 0; q < out->count; q++) {
		double mx[FT_MAX_LINKS], best = 1e9;
		out->peak[q].mirror = -1;
		for (int i = 0; i < d; i++)
			mx[i] = ft_angle_wrap(-out->peak[q].theta[i + 1]);
		for (int r = 0; r < out->count; r++) {
			double dist = torus_distance(d, mx, out->peak[r].theta + 1);
			if (same_peak(d, mx, out->peak[q].value, &out->peak[r]) && dist < best) {
				best = dist;
				out->peak[q].mirror = r;
			}
		}
	}
}

/* Mirror images.  The measures are even in theta (the reflected arm has
 * the same singular values), so the mirror (-theta2, ..) of a maximum is a
 * maximum of the same value.  Where the search found it (a peak that
 * same_peak takes for it), beyond 3 links its angles are made the exact
 * mirror's (on a flat ridge two searches may stop 0.05 rad apart; the
 * 3-link grid pairs them to 1e-8 rad as it always did); where it did not,
 * the mirror is added if it is stationary too. */
static void add_mirrors(objective *o, const ft_ascent *a, int d, ft_peaks *out)
{
	int count = out->count;
	bool *done = calloc((size_t)count + 1, sizeof *done);

	if (!done)
		return;
	for (int q = 0; q < count; q++) {
		double mx[FT_MAX_LINKS], best = INFINITY;
		int found = -1;
		if (done[q])
			continue;
		done[q] = true;
		for (int i = 0; i < d; i++)
			mx[i] = ft_angle_wrap(-out->peak[q].theta[i + 1]);
		for (int r = 0; r < out->count; r++) {
			double dist = torus_distance(d, mx, out->peak[r].theta + 1);
			if ((r == q || r >= count || !done[r]) && dist < best &&
			    same_peak(d, mx, out->peak[q].value, &out->peak[r])) {
				best = dist;
				found = r;
			}
		}
		double f = value(o, mx, NULL);
		if (found == q || !(fabs(f - out->peak[q].value) <= 1e-9 * fabs(f)))
			continue;               /* its own mirror */
		if (found >= 0 && found < count) {
			done[found] = true;
			if (d > 2) {
				for (int i = 0; i < d; i++)
					out->peak[found].theta[i + 1] = mx[i];
				out->peak[found].value = f;
			}
		} else if (found < 0 && ft_ascent_stationary(a, mx, f, STATIONARY_EPS, NULL)) {
			add_peak(out, d, mx, f);
		}
	}
	free(done);
}

/* The critical distance of multi-level single linkage (Rinnooy Kan and
 * Timmer 1987) for N uniform points on the torus of volume (2 pi)^d:
 * (Gamma(1 + d/2) V sigma log N / N)^(1/d) / sqrt(pi), sigma = 4. */
static double mlsl_radius(int d, long N)
{
	double sigma = 4;
	double lv = lgamma(1 + d / 2.0) + d * log(TWO_PI) + log(sigma * log((double)N) / (double)N);
	return exp(lv / d) / sqrt(FT_PI);
}

/* The climb from x beyond the grid of 3-link arms: one Nelder-Mead round
 * of initial step h / 2 down to a simplex of 1e-3 rad (it needs no
 * derivatives and may cross into a better basin), then epsilon-steepest
 * ascent until verified stationary.  x and *f receive the maximum,
 * wrapped. */
enum { WHOLE, FIRST, REST };   /* a whole refinement, or its two stages */
#define FIRST_ITER 60           /* the first stage's ascent: line searches at most */
#define FIRST_MARGIN 1e-4       /* relative: the first stages' results the rest refines */

static bool refine(objective *o, const ft_ascent *a, int d, double *x, double h, double *f, int stage)
{
	bool ok;

	if (stage != REST)
		*f = simplex_rounds(o, d, x, h / 2, 1, 1e-3);
	if (stage == FIRST) {
		ft_ascent a1 = *a;
		a1.max_iter = FIRST_ITER;
		ft_ascent_climb(&a1, x, f);
		ok = isfinite(*f);
	} else {
		ft_ascent_climb(a, x, f);
		ok = isfinite(*f) && verify(a, x, f);
	}
	for (int i = 0; i < d; i++)
		x[i] = ft_angle_wrap(x[i]);
	return ok;
}

/* The refinements, shared by the threads: each takes the next index. */
typedef struct {
	const objective *proto;
	int count, d;
	double h;
	double *res;            /* count rows of d angles and the value */
	bool *ok;
	int stage;
	int next;
	pthread_mutex_t lock;
} refine_job;

static void refine_run(refine_job *j, objective *o, const ft_ascent *a)
{
	for (;;) {
		pthread_mutex_lock(&j->lock);
		int c = j->next++;
		pthread_mutex_unlock(&j->lock);
		if (c >= j->count)
			return;
		double *x = j->res + (size_t)c * (size_t)(j->d + 1);
		j->ok[c] = j->d <= 2 ? climb(o, a, j->d, x, j->h, &x[j->d])
		                     : refine(o, a, j->d, x, j->h, &x[j->d], j->stage);
	}
}

/* A worker: its own evaluator (they keep state), the same chain and options. */
static void *refine_worker(void *arg)
{
	refine_job *j = arg;
	objective o = *j->proto;
	ft_ascent a;

	o.e = NULL;
	if (ft_measure_eval_create(ft_measure_eval_chain(j->proto->e), o.k, 1u << o.m, &o.e) != FT_OK)
		return NULL;
	ft_measure_eval_set_lapack(o.e, o.lapack);
	ascent_init(&o, j->d, &a);
	refine_run(j, &o, &a);
	ft_measure_eval_free(o.e);
	return NULL;
}

/* Refine the count points in res (rows of d + 1: the angles, then the
 * value) on up to threads threads, stage as refine() takes it; ok[c] as
 * refine() returns.  Each result depends on its start alone: the same
 * whatever the threads. */
static void refine_all(objective *o, const ft_ascent *a, int count, double h, int threads, int stage,
                       double *res, bool *ok)
{
	refine_job j = {o, count, o->n - 1, h, res, ok, stage, 0, PTHREAD_MUTEX_INITIALIZER};
	pthread_t tid[FT_OPTIMUM_MAX_THREADS];
	int started = 0;

	if (threads > FT_OPTIMUM_MAX_THREADS)
		threads = FT_OPTIMUM_MAX_THREADS;
	for (int t = 1; t < threads && t < count; t++)
		if (pthread_create(&tid[started], NULL, refine_worker, &j) == 0)
			started++;
	refine_run(&j, o, a);
	for (int t = 0; t < started; t++)
		pthread_join(tid[t], NULL);
}

/* The grid path: P points per angle scanned a row at a time, every grid
 * peak climbed. */
static ft_status grid_search(objective *o, const ft_ascent *a, long P, int threads, ft_peaks *out,
                             double *bad)
{
	int n = o->n, d = n - 1;
	bool *ok = NULL;
	double *res = NULL, *v = NULL, *tv = NULL, *row = NULL, h = TWO_PI / (double)P;
	long total = 1, stride[FT_MAX_LINKS], *cand = NULL;
	ft_status st = FT_ENOMEM;

	out->scan = P;
	for (int i = d - 1; i >= 0; i--) {
		stride[i] = total;
		total *= P;
	}
	v = malloc(sizeof *v * (size_t)total);
	cand = malloc(sizeof *cand * MAX_CANDIDATES);
	tv = malloc(sizeof *tv * (size_t)P);
	row = malloc(sizeof *row * (size_t)P * FT_NMEASURES);
	if (!v || !cand || !tv || !row)
		goto out;
	/* the scan a row of the last joint at a time, by the row kernel: the
	 * values of value() at the same points, bit for bit */
	for (long j = 0; j < P; j++) {
		tv[j] = -TWO_PI / 2 + h * (double)j;
		if (o->mapped && o->sine[n - 1])
			tv[j] = o->mid[n - 1] + o->half[n - 1] * sin(tv[j]);
	}
	for (long p0 = 0; p0 < total; p0 += P) {
		double theta[FT_MAX_LINKS] = {0}, x[FT_MAX_LINKS] = {0};
		long done;
		ft_result r;
		for (int i = 0; i < d - 1; i++)
			x[i] = -TWO_PI / 2 + h * (double)((p0 / stride[i]) % P);
		to_theta(o, x, theta);
		ft_status rs = ft_measure_eval_row(o->e, theta, n - 1, tv, P, row, &done, &r);
		for (long j = 0; j < done; j++)
			v[p0 + j] = row[j * FT_NMEASURES + o->m];
		if (rs != FT_OK) {
			theta[n - 1] = tv[done];
			o->st = rs;
			memcpy(o->bad, theta, sizeof theta);
			break;
		}
	}
	if (o->st != FT_OK) {
		st = o->st;
		memcpy(bad, o->bad, sizeof o->bad);
		goto out;
	}
	int ncand = grid_candidates(v, total, P, d, stride, cand);
	out->candidates = ncand;
	if (!(out->peak = calloc(2 * (size_t)ncand + 1, sizeof *out->peak)))
		goto out;
	res = malloc(sizeof *res * ((size_t)ncand + 1) * (size_t)(d + 1));
	ok = malloc(sizeof *ok * ((size_t)ncand + 1));
	if (!res || !ok)
		goto out;
	for (int ci = 0; ci < ncand; ci++)
		for (int i = 0; i < d; i++)
			res[(size_t)ci * (size_t)(d + 1) + (size_t)i] = -TWO_PI / 2 + h * (double)((cand[ci] / stride[i]) % P);
	refine_all(o, a, ncand, h, threads, WHOLE, res, ok);
	for (int ci = 0; ci < ncand; ci++) {
		double *x = res + (size_t)ci * (size_t)(d + 1);
		if (ok[ci])
			keep_peak(o, out, d, x, x[d]);
		else
			out->dropped++;
	}
	st = FT_OK;
out:
	free(res);
	free(ok);
	free(v);
	free(tv);
	free(row);
	free(cand);
	return st;
}

typedef struct {
	double f;
	long i;
} start_t;

static int by_start(const void *pa, const void *pb)
{
	const start_t *a = pa, *b = pb;

	if (a->f != b->f)
		return a->f > b->f ? -1 : 1;
	return a->i < b->i ? -1 : a->i > b->i;
}

/* The multistart path (optimum.h): N Sobol points, the best 200 and the
 * heads of clusters among the best 4096 (16384 if local) refined. */
static ft_status multistart(objective *o, const ft_ascent *a, long N, bool local, int threads,
                            ft_peaks *out, double *bad)
{
	int d = o->n - 1;
	double *X = malloc(sizeof(double) * (size_t)N * (size_t)d);
	start_t *S = malloc(sizeof *S * (size_t)N);
	long *chosen = NULL;
	double *res = NULL;
	bool *okv = NULL;
	gsl_qrng *q = gsl_qrng_alloc(gsl_qrng_sobol, (unsigned)d);
	ft_status st = FT_ENOMEM;

	out->starts = N;
	if (!X || !S || !q)
		goto out;
	for (long i = 0; i < N; i++) {
		double u[FT_MAX_LINKS];
		gsl_qrng_get(q, u);
		for (int j = 0; j < d; j++)
			X[i * d + j] = -TWO_PI / 2 + TWO_PI * u[j];
		S[i].f = value(o, X + i * d, NULL);
		S[i].i = i;
		if (o->st != FT_OK) {
			st = o->st;
			memcpy(bad, o->bad, sizeof o->bad);
			goto out;
		}
	}
	qsort(S, (size_t)N, sizeof *S, by_start);
	double vmax = S[0].f;
	/* the pool: the starts above 1e-9 of the best, the highest POOL of
	 * them (all for --local); refined: the best TOP, and every start of
	 * the pool that no higher one lies near (multi-level single linkage) */
	long pool = 0;
	while (pool < N && S[pool].f > 1e-9 * vmax && isfinite(S[pool].f))
		pool++;
	long cap = local ? POOL_LOCAL : POOL_GLOBAL;
	if (pool > cap)
		pool = cap;
	long top = TOP_STARTS;
	double r = mlsl_radius(d, N);
	if (!(chosen = malloc(sizeof *chosen * (size_t)(pool + 1))))
		goto out;
	int nchosen = 0;
	for (long p = 0; p < pool && nchosen < MAX_CANDIDATES; p++) {
		bool head = p < top;
		if (!head) {
			head = true;
			for (long p2 = 0; p2 < p && head; p2++)
				head = !ft_torus_near(d, X + S[p].i * d, X + S[p2].i * d, r);
		}
		if (head)
			chosen[nchosen++] = S[p].i;
	}
	out->candidates = nchosen;
	res = malloc(sizeof *res * (size_t)(nchosen + 1) * (size_t)(d + 1));
	okv = malloc(sizeof *okv * (size_t)(nchosen + 1));
	if (!res || !okv || !(out->peak = calloc(2 * (size_t)nchosen + 1, sizeof *out->peak)))
		goto out;
	for (int c = 0; c < nchosen; c++)
		memcpy(res + (size_t)c * (size_t)(d + 1), X + chosen[c] * d, sizeof(double) * (size_t)d);
	double h = TWO_PI / pow((double)N, 1.0 / d);
	if (local) {
		refine_all(o, a, nchosen, h, threads, WHOLE, res, okv);
	} else {
		/* for the global maximum only: a first stage for all, the rest for
		 * those within FIRST_MARGIN of the best (the others are dropped
		 * unverified, and not counted) */
		refine_all(o, a, nchosen, h, threads, FIRST, res, okv);
		double top = -INFINITY;
		for (int c = 0; c < nchosen; c++)
			if (okv[c])
				top = fmax(top, res[(size_t)c * (size_t)(d + 1) + (size_t)d]);
		int kept = 0;
		for (int c = 0; c < nchosen; c++) {
			double *x = res + (size_t)c * (size_t)(d + 1);
			if (okv[c] && x[d] >= top - FIRST_MARGIN * fabs(top))
				memmove(res + (size_t)kept++ * (size_t)(d + 1), x, sizeof(double) * (size_t)(d + 1));
		}
		nchosen = kept;
		refine_all(o, a, nchosen, h, threads, REST, res, okv);
	}
	out->finished = nchosen;
	double best = -INFINITY;
	for (int c = 0; c < nchosen; c++)
		if (okv[c])
			best = fmax(best, res[(size_t)c * (size_t)(d + 1) + (size_t)d]);
	for (int c = 0; c < nchosen; c++) {
		double *x = res + (size_t)c * (size_t)(d + 1);
		if (!okv[c]) {
			out->dropped++;
			continue;
		}
		if (x[d] >= best - 1e-9 * fabs(best))
			out->reached++;
		keep_peak(o, out, d, x, x[d]);
	}
	st = FT_OK;
out:
	gsl_qrng_free(q);
	free(X);
	free(S);
	free(chosen);
	free(res);
	free(okv);
	return st;
}

#define SNAP 1e-8               /* rad: a limited joint this near a bound is at it */

/* Joints 1 .. n - 1 of theta within their limits? */
static bool inside(const ft_chain *c, const double *theta)
{
	for (int i = 1; i < c->n; i++)
		if (!ft_chain_joint_within(c, i, theta[i]))
			return false;
	return true;
}

/* A bound b of joint i as the angle reported: wrapped into (-pi, pi] if
 * that is within the limits to the last bit, else b itself. */
static double bound_angle(const ft_chain *c, int i, double b)
{
	double w = ft_angle_wrap(b);

	return ft_chain_joint_within(c, i, w) ? w : b;
}

/* Put the limited joints of theta within SNAP of a bound on it, into the
 * masks; false if a joint is outside its limits beyond that. */
static bool snap(const ft_chain *c, double *theta, unsigned *at_lo, unsigned *at_hi)
{
	*at_lo = *at_hi = 0;
	for (int i = 1; i < c->n; i++) {
		if (!c->limited[i])
			continue;
		if (fabs(ft_angle_wrap(theta[i] - c->lo[i])) <= SNAP) {
			theta[i] = bound_angle(c, i, c->lo[i]);
			*at_lo |= 1u << i;
		} else if (fabs(ft_angle_wrap(theta[i] - c->hi[i])) <= SNAP) {
			theta[i] = bound_angle(c, i, c->hi[i]);
			*at_hi |= 1u << i;
		} else if (!ft_chain_joint_within(c, i, theta[i])) {
			return false;
		}
	}
	return true;
}

/* Is theta (n angles, on the unmapped objective o) a constrained maximum
 * (optimum.h: KKT)?  Snapped first; *f receives the value there. */
static bool kkt(objective *o, const ft_chain *c, double *theta, double *f, unsigned *at_lo, unsigned *at_hi)
{
	int n = o->n;
	objective r = *o;

	theta[0] = 0;
	if (!snap(c, theta, at_lo, at_hi))
		return false;
	*f = value(o, theta + 1, NULL);
	if (!isfinite(*f))
		return false;
	double scale = 1 + fabs(*f);
	unsigned at = *at_lo | *at_hi;
	r.mapped = true;
	r.nv = 0;
	memset(r.sine, 0, sizeof r.sine);
	memcpy(r.fixed, theta, sizeof(double) * (size_t)n);
	double x[FT_MAX_LINKS];
	for (int i = 1; i < n; i++)
		if (!(at >> i & 1)) {
			x[r.nv] = theta[i];
			r.var[r.nv++] = i;
		}
	if (r.nv > 0) {
		ft_ascent a;
		ascent_init(&r, r.nv, &a);
		bool ok = ft_ascent_stationary(&a, x, *f, STATIONARY_EPS, NULL);
		if (r.st != FT_OK && o->st == FT_OK) {
			o->st = r.st;
			memcpy(o->bad, r.bad, sizeof r.bad);
		}
		if (!ok)
			return false;
	}
	for (int i = 1; i < n; i++) {
		if (!(at >> i & 1))
			continue;
		for (double delta = 1e-6; delta >= 1e-8; delta /= 100) {
			double y[FT_MAX_LINKS];
			memcpy(y, theta, sizeof y);
			y[i] += *at_lo >> i & 1 ? delta : -delta;
			if (value(o, y + 1, NULL) > *f + 1e-12 * scale)
				return false;
		}
	}
	return true;
}

/* Is a peak near theta (value f) in out already? */
static bool is_dup(const ft_peaks *out, int d, const double *theta, double f)
{
	for (int q = 0; q < out->count; q++)
		if (same_peak(d, theta + 1, f, &out->peak[q]))
			return true;
	return false;
}

/* Append theta (value f, masks) to out; room for it is the caller's. */
static void put_peak(ft_peaks *out, const double *theta, double f, unsigned at_lo, unsigned at_hi)
{
	ft_peak *pk = &out->peak[out->count++];
	memset(pk, 0, sizeof *pk);
	memcpy(pk->theta, theta, sizeof pk->theta);
	pk->value = f;
	pk->at_lo = at_lo;
	pk->at_hi = at_hi;
}

/* The search within the limits (optimum.h) after the search without them,
 * whose maxima are in *out: out receives those inside, then the
 * constrained maxima of the search in y, and their mirrors. */
static ft_status limits_search(objective *o, const ft_chain *c, long P, long N, const ft_optimum_opts *opt,
                               ft_peaks *out, double *bad)
{
	int n = c->n, d = n - 1;
	ft_peaks u = *out, box = {0};
	ft_peak *merged = NULL;
	ft_status st = FT_OK;

	out->peak = NULL;
	out->count = 0;
	out->boxed = opt->local || u.count == 0 || !inside(c, u.peak[0].theta);
	if (out->boxed) {
		objective b = *o;
		ft_ascent ab;
		b.mapped = true;
		b.nv = d;
		for (int i = 1; i < n; i++) {
			b.var[i - 1] = i;
			b.sine[i] = c->limited[i];
			b.mid[i] = (c->lo[i] + c->hi[i]) / 2;
			b.half[i] = (c->hi[i] - c->lo[i]) / 2;
		}
		ascent_init(&b, d, &ab);
		st = P > 0 ? grid_search(&b, &ab, P, opt->threads, &box, bad)
		           : multistart(&b, &ab, N, opt->local, opt->threads, &box, bad);
		if (st != FT_OK)
			goto out;
		out->box_candidates = box.candidates;
		out->box_dropped = box.dropped;
	}
	if (!(merged = calloc((size_t)u.count + 2 * (size_t)box.count + 1, sizeof *merged))) {
		st = FT_ENOMEM;
		goto out;
	}
	out->peak = merged;
	for (int q = 0; q < u.count; q++)
		if (inside(c, u.peak[q].theta)) {
			out->peak[out->count] = u.peak[q];
			out->peak[out->count].theta[0] = 0;
			out->count++;
		}
	out->inside = out->count;
	for (int q = 0; q < box.count; q++) {
		double theta[FT_MAX_LINKS], f;
		unsigned lo, hi;
		memcpy(theta, box.peak[q].theta, sizeof theta);
		if (!kkt(o, c, theta, &f, &lo, &hi)) {
			out->box_dropped++;
			continue;
		}
		/* with its mirror, exact, where that is inside and one too: both
		 * new, or neither (the mirror near a maximum in already is its
		 * pair, and this one near that one's) */
		double mx[FT_MAX_LINKS], fm;
		unsigned mlo, mhi;
		mx[0] = 0;
		for (int i = 1; i < n; i++)
			mx[i] = ft_angle_wrap(-theta[i]);
		bool pair = inside(c, mx) && kkt(o, c, mx, &fm, &mlo, &mhi);
		if (is_dup(out, d, theta, f) || (pair && is_dup(out, d, mx, fm)))
			continue;
		put_peak(out, theta, f, lo, hi);
		if (pair && !is_dup(out, d, mx, fm))
			put_peak(out, mx, fm, mlo, mhi);
	}
	if (o->st != FT_OK) {
		st = o->st;
		memcpy(bad, o->bad, sizeof o->bad);
		goto out;
	}
	for (int q = 0; q < out->count; q++)
		out->peak[q].nties = 0;
	finish_peaks(o, d, out);
out:
	ft_optimum_peaks_free(&u);
	ft_optimum_peaks_free(&box);
	return st;
}

ft_status ft_optimum_search(const ft_chain *c, ft_measure_id m, int k, const ft_optimum_opts *opt,
                            ft_peaks *out, double *bad)
{
	int n = c->n, d = n - 1;
	objective o = {NULL, m, n, FT_OK, {0}, k, 0, opt->lapack, .mapped = false};
	ft_ascent a;
	ft_status st;

	memset(out, 0, sizeof *out);
	if ((st = ft_measure_eval_create(c, k, 1u << m, &o.e)) != FT_OK)
		return st;
	ft_measure_eval_set_lapack(o.e, opt->lapack);
	ascent_init(&o, d, &a);
	long P = opt->scan, N = opt->starts;
	if (P <= 0 && N <= 0) {
		if (d <= FT_OPTIMUM_GRID_MAX)
			P = ft_optimum_scan_default(d);
		else
			N = ft_optimum_starts_default(d);
	}
	st = P > 0 ? grid_search(&o, &a, P, opt->threads, out, bad) : multistart(&o, &a, N, opt->local, opt->threads, out, bad);
	if (st == FT_OK) {
		add_mirrors(&o, &a, d, out);
		finish_peaks(&o, d, out);
	}
	bool limited = false;
	for (int i = 1; i < n; i++)
		limited |= c->limited[i];
	if (st == FT_OK && limited)
		st = limits_search(&o, c, P, N, opt, out, bad);
	if (st == FT_OK && c->limited[0])
		for (int q = 0; q < out->count; q++)
			out->peak[q].theta[0] = ft_chain_joint_within(c, 0, 0) ? 0 : bound_angle(c, 0, (c->lo[0] + c->hi[0]) / 2);
	ft_measure_eval_free(o.e);
	if (st != FT_OK)
		ft_optimum_peaks_free(out);
	return st;
}

ft_status ft_optimum_find(const ft_chain *c, ft_measure_id m, int k, long P, bool lapack,
                          ft_peaks *out, double *bad)
{
	ft_optimum_opts opt = {P, 0, true, lapack, ft_sweep_processors()};

	return ft_optimum_search(c, m, k, &opt, out, bad);
}

void ft_optimum_peaks_free(ft_peaks *p)
{
	free(p->peak);
	p->peak = NULL;
	p->count = 0;
}
