#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multimin.h>
#include <gsl/gsl_multiroots.h>
#include "ftanalyze/jacobian.h"
#include "ftanalyze/optimum.h"

#define TWO_PI (2 * FT_PI)
#define MAX_CANDIDATES 20000

typedef struct {
	ft_eval *e;
	ft_measure_id m;
	int n;
	ft_status st;           /* the first failure */
	double bad[FT_MAX_LINKS];
} objective;

/* The measure at theta = (0, x[0], .., x[d-1]). */
static double value(objective *o, const double *x, ft_result *r)
{
	double theta[FT_MAX_LINKS] = {0};
	ft_result tmp;
	ft_status st;

	for (int i = 1; i < o->n; i++)
		theta[i] = x[i - 1];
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

long ft_optimum_scan_default(int d)
{
	if (d <= 2)
		return 360;
	long p = (long)floor(pow(2e6, 1.0 / d));
	return p < 4 ? 4 : p;
}

/* Nelder-Mead from x with initial step h, restarted with steps h/100 and
 * h/1e4 from where it stopped; x receives the best point. */
static double simplex(objective *o, int d, double *x, double h)
{
	gsl_multimin_function fn = {neg, (size_t)d, o};
	gsl_multimin_fminimizer *s = gsl_multimin_fminimizer_alloc(gsl_multimin_fminimizer_nmsimplex2, (size_t)d);
	gsl_vector *v = gsl_vector_alloc((size_t)d), *step = gsl_vector_alloc((size_t)d);
	double best = -INFINITY;

	if (!s || !v || !step)
		goto out;
	for (int round = 0; round < 3; round++, h /= 100) {
		for (int i = 0; i < d; i++)
			gsl_vector_set(v, (size_t)i, x[i]);
		gsl_vector_set_all(step, h);
		if (gsl_multimin_fminimizer_set(s, &fn, v, step) != GSL_SUCCESS)
			break;
		for (int it = 0; it < 20000; it++) {
			if (gsl_multimin_fminimizer_iterate(s) != GSL_SUCCESS)
				break;
			if (gsl_multimin_test_size(gsl_multimin_fminimizer_size(s), 1e-13) == GSL_SUCCESS)
				break;
		}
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
		theta[1] = x[0];
		theta[2] = x[1];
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
		double theta[FT_MAX_LINKS] = {0, x[0], x[1]};
		ft_result rc;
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
		return true;
	}
	for (int i = 0; i < d; i++) {
		for (int s = -1; s <= 1; s += 2) {
			long q = p + (((idx[i] + s + P) % P) - idx[i]) * stride[i];
			if (v[q] > v[p])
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

/* Climb from x (d angles) to a true maximum: the simplex, then the tests of
 * optimum.h, six rounds at most.  Returns false if it did not get there;
 * else x and *f are the maximum, wrapped and polished. */
static bool climb(objective *o, int d, double *x, double h, double *f)
{
	double y[FT_MAX_LINKS];
	bool done = false;

	for (int attempt = 0; attempt < 6 && !done; attempt++) {
		*f = simplex(o, d, x, attempt ? 1e-3 : h / 2);
		if (improvable(o, d, x, *f, y)) {
			memcpy(x, y, sizeof(double) * (size_t)d);
			continue;
		}
		/* a simplex can stall on a ridge that runs obliquely to every
		 * test direction: a fresh one, 0.02 rad wide, climbs on */
		memcpy(y, x, sizeof(double) * (size_t)d);
		if (d > 2 && simplex(o, d, y, 0.02) > *f + 1e-9 * fabs(*f))
			memcpy(x, y, sizeof(double) * (size_t)d);
		else
			done = true;
	}
	if (!done)
		return false;
	if (d == 2)
		polish(o, x, f);
	for (int i = 0; i < d; i++)
		x[i] = ft_angle_wrap(x[i]);
	return true;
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

ft_status ft_optimum_find(const ft_chain *c, ft_measure_id m, int k, long P, bool lapack,
                          ft_peaks *out, double *bad)
{
	int n = c->n, d = n - 1;
	objective o = {NULL, m, n, FT_OK, {0}};
	double *v = NULL, *tv = NULL, *row = NULL, h;
	long total = 1, stride[FT_MAX_LINKS], *cand = NULL;
	ft_status st = FT_ENOMEM;

	memset(out, 0, sizeof *out);
	if (P <= 0)
		P = ft_optimum_scan_default(d);
	h = TWO_PI / (double)P;
	out->scan = P;
	for (int i = d - 1; i >= 0; i--) {
		stride[i] = total;
		total *= P;
	}
	if ((st = ft_measure_eval_create(c, k, 1u << m, &o.e)) != FT_OK)
		goto out;
	st = FT_ENOMEM;
	v = malloc(sizeof *v * (size_t)total);
	cand = malloc(sizeof *cand * MAX_CANDIDATES);
	tv = malloc(sizeof *tv * (size_t)P);
	row = malloc(sizeof *row * (size_t)P * FT_NMEASURES);
	if (!o.e || !v || !cand || !tv || !row)
		goto out;
	ft_measure_eval_set_lapack(o.e, lapack);
	/* the scan a row of the last joint at a time, by the row kernel: the
	 * values of value() at the same points, bit for bit */
	for (long j = 0; j < P; j++)
		tv[j] = -TWO_PI / 2 + h * (double)j;
	for (long p0 = 0; p0 < total; p0 += P) {
		double theta[FT_MAX_LINKS] = {0};
		long done;
		ft_result r;
		for (int i = 0; i < d - 1; i++)
			theta[i + 1] = -TWO_PI / 2 + h * (double)((p0 / stride[i]) % P);
		ft_status rs = ft_measure_eval_row(o.e, theta, n - 1, tv, P, row, &done, &r);
		for (long j = 0; j < done; j++)
			v[p0 + j] = row[j * FT_NMEASURES + m];
		if (rs != FT_OK) {
			theta[n - 1] = tv[done];
			o.st = rs;
			memcpy(o.bad, theta, sizeof theta);
			break;
		}
	}
	if (o.st != FT_OK) {
		st = o.st;
		memcpy(bad, o.bad, sizeof o.bad);
		goto out;
	}
	int ncand = grid_candidates(v, total, P, d, stride, cand);
	out->candidates = ncand;
	if (!(out->peak = calloc((size_t)ncand + 1, sizeof *out->peak)))
		goto out;
	for (int ci = 0; ci < ncand; ci++) {
		double x[FT_MAX_LINKS], f;
		for (int i = 0; i < d; i++)
			x[i] = -TWO_PI / 2 + h * (double)((cand[ci] / stride[i]) % P);
		if (climb(&o, d, x, h, &f))
			add_peak(out, d, x, f);
		else
			out->dropped++;
	}
	finish_peaks(&o, d, out);
	st = FT_OK;
out:
	ft_measure_eval_free(o.e);
	free(v);
	free(tv);
	free(row);
	free(cand);
	return st;
}

void ft_optimum_peaks_free(ft_peaks *p)
{
	free(p->peak);
	p->peak = NULL;
	p->count = 0;
}
