#include <math.h>
#include <gsl/gsl_multimin.h>
#include <stdlib.h>
#include <string.h>
#include "ftanalyze/regions.h"

#define TWO_PI (2 * FT_PI)

struct ft_regions {
	ft_chain c;
	int a0, a1, nf;
	double theta[FT_MAX_LINKS];
	long P;
	int *id;                /* P * P */
	int count;
	ft_region *reg;         /* count + 1, [0] unused */
	signed char *signs;     /* (count + 1) * nf: the regions' signs */
	ft_eval *e;
	double lip;             /* 2 R^2: the scale of round-off in a determinant */
	double (*slope)[2];     /* nf: bounds on |d det / d theta[a0]| and [a1] */
	/* The limits of the two axes (w = 0 for a0, 1 for a1), as an interval
	 * of the coordinate u = (theta - lo) mod 2 pi, 0 <= u <= span: the
	 * grid's seam at +-180 may lie inside it (a range such as 170:190). */
	bool lim[2];
	double lo[2], span[2];
	long inside;            /* grid points within the limits */
};

/* Grid angles and limits from degrees agree to a few ulps: a grid point on
 * a limit is within it, and round-off never decides a join. */
#define LIMIT_TOL 1e-12

/* theta's coordinate along axis w's limited range: (theta - lo) mod 2 pi,
 * a point a round-off below lo taken as just below 0 rather than near 2 pi. */
static double unwrap(const ft_regions *g, int w, double t)
{
	double u = fmod(t - g->lo[w], TWO_PI);

	if (u < 0)
		u += TWO_PI;
	return u > TWO_PI - LIMIT_TOL ? u - TWO_PI : u;
}

/* Does the segment from angle t to t + d of axis w stay within its limits?
 * The range is an interval of u, so both ends within it suffice as long as
 * the segment is measured from t's own u (|d| is at most a few grid steps,
 * far less than a turn). */
static bool within(const ft_regions *g, int w, double t, double d)
{
	if (!g->lim[w])
		return true;
	double u = unwrap(g, w, t);
	return u >= -LIMIT_TOL && u <= g->span[w] + LIMIT_TOL && u + d >= -LIMIT_TOL &&
	       u + d <= g->span[w] + LIMIT_TOL;
}

double ft_regions_angle(const ft_regions *g, long i)
{
	return -TWO_PI / 2 + TWO_PI * (double)i / (double)g->P;
}

/* The failure determinants at angles (t0, t1). */
static const double *dets(ft_regions *g, double t0, double t1)
{
	ft_result r;

	g->theta[g->a0] = t0;
	g->theta[g->a1] = t1;
	ft_measure_eval_run(g->e, g->theta, &r);
	return r.each[FT_KDET];
}

/* True when no determinant vanishes on the segment from (u0, u1) to
 * (v0, v1), the angle differences given exactly: certified by bisection. */
static bool clear(ft_regions *g, double u0, double u1, double d0, double d1)
{
	double stack[64][2];    /* intervals of s in [0, 1] */
	int top = 0;
	/* round-off in a determinant is far below this margin */
	double margin = 1e-12 * g->lip;

	long budget = 4096;     /* a segment along a singular line would need 2^depth */

	/* A start within round-off of a singular line (the inverse's maxima at
	 * theta2 = pi) cannot be certified: the bisection would prove nothing
	 * (|d(0)| >= |d(m)| - lip m > margin for any interval it clears) and
	 * spend the whole budget getting there. */
	const double *d = dets(g, u0, u1);
	for (int f = 0; f < g->nf; f++)
		if (fabs(d[f]) <= margin)
			return false;
	stack[top][0] = 0;
	stack[top][1] = 1;
	top++;
	while (top > 0) {
		if (--budget < 0)
			return false;   /* so close to a singular line for so long: not joined */
		top--;
		double s0 = stack[top][0], s1 = stack[top][1], m = (s0 + s1) / 2;
		d = dets(g, u0 + m * d0, u1 + m * d1);
		bool ok = true;
		for (int f = 0; f < g->nf; f++) {
			double lip = g->slope[f][0] * fabs(d0) + g->slope[f][1] * fabs(d1);
			if (fabs(d[f]) <= lip * (s1 - s0) / 2 + margin) {
				ok = false;
				break;
			}
		}
		if (ok)
			continue;
		if (s1 - s0 < 1e-14 || top + 2 > 64)
			return false;   /* a determinant comes within round-off of 0 */
		for (int f = 0; f < g->nf; f++) {
			if (fabs(d[f]) <= margin)
				return false;
		}
		stack[top][0] = s0;
		stack[top][1] = m;
		top++;
		stack[top][0] = m;
		stack[top][1] = s1;
		top++;
	}
	return true;
}

/* The determinant of the kept columns a < b of a planar chain's Jacobian is
 * (p_e - p_a) x (p_e - p_b) = sum over links i >= a, j >= b of
 * l_i l_j sin(phi_j - phi_i), phi the links' absolute angles; joint k enters
 * phi_j - phi_i with coefficient [k <= j] - [k <= i], so sum l_i l_j over the
 * pairs where that is not 0 bounds |d det / d theta_k|.  Per subset and per
 * moving joint, the bound is tighter than the chain's 2 R^2 by the ratio of
 * the links involved (18 times on the paper's arm), and so is the bisection
 * in clear(). */
static void slopes(ft_regions *g)
{
	const ft_chain *c = &g->c;

	for (int f = 0; f < g->nf; f++) {
		const int *locked = ft_measure_eval_subset(g->e, f);
		int kept[2], nk = 0;
		for (int j = 0, s = 0; j < c->n; j++) {
			if (s < c->n - 2 && locked[s] == j)
				s++;
			else if (nk < 2)
				kept[nk++] = j;
		}
		for (int w = 0; w < 2; w++) {
			int k = w ? g->a1 : g->a0;
			double b = 0;
			for (int i = kept[0]; i < c->n; i++)
				for (int j = kept[1]; j < c->n; j++)
					if ((k <= j) != (k <= i))
						b += c->length[i] * c->length[j];
			g->slope[f][w] = b;
		}
	}
}

static long find(long *parent, long x)
{
	while (parent[x] != x) {
		parent[x] = parent[parent[x]];
		x = parent[x];
	}
	return x;
}


int ft_regions_components(long P, bool (*node)(void *ctx, long p),
                        bool (*join)(void *ctx, long p, long q, int di, int dj),
                        void *ctx, int *id)
{
	static const int step[4][2] = {{0, 1}, {1, 0}, {1, 1}, {1, -1}};
	long N = P * P, *parent = malloc(sizeof(long) * (size_t)N), *size = NULL, *first = NULL;
	int count = 0, *renum = NULL;

	if (!parent)
		return -1;
	for (long p = 0; p < N; p++)
		parent[p] = node(ctx, p) ? p : -1;
	/* joins to the neighbours east, north, north-east and north-west */
	for (long p = 0; p < N; p++) {
		long i = p / P, j = p % P;
		if (parent[p] < 0)
			continue;
		for (int s = 0; s < 4; s++) {
			long q = ((i + step[s][0]) % P) * P + (j + step[s][1] + P) % P;
			if (parent[q] < 0)
				continue;
			long rp = find(parent, p), rq = find(parent, q);
			if (rp != rq && join(ctx, p, q, step[s][0], step[s][1]))
				parent[rp > rq ? rp : rq] = rp < rq ? rp : rq;
		}
	}
	/* roots are the first points of their components (unions keep the smaller) */
	size = calloc((size_t)N, sizeof *size);
	if (!size)
		goto out;
	for (long p = 0; p < N; p++) {
		id[p] = 0;
		if (parent[p] >= 0)
			size[find(parent, p)]++;
	}
	for (long p = 0; p < N; p++)
		count += parent[p] == p;
	first = malloc(sizeof *first * (size_t)(count + 1));
	renum = malloc(sizeof *renum * (size_t)N);
	if (!first || !renum) {
		count = -1;
		goto out;
	}
	int c = 0;
	for (long p = 0; p < N; p++)
		if (parent[p] == p)
			first[c++] = p;
	/* order by size, then first point: insertion sort is fine for few regions,
	 * a shell sort keeps it fast for many */
	for (int gap = count / 2; gap > 0; gap /= 2)
		for (int a = gap; a < count; a++)
			for (int b = a; b >= gap && (size[first[b - gap]] < size[first[b]] ||
			     (size[first[b - gap]] == size[first[b]] && first[b - gap] > first[b])); b -= gap) {
				long t = first[b];
				first[b] = first[b - gap];
				first[b - gap] = t;
			}
	for (int r = 0; r < count; r++)
		renum[first[r]] = r + 1;
	for (long p = 0; p < N; p++)
		if (parent[p] >= 0)
			id[p] = renum[find(parent, p)];
out:
	free(parent);
	free(size);
	free(first);
	free(renum);
	return count;
}

struct label_ctx {
	ft_regions *g;
	signed char *sign;
	double h;
};

static bool in_box(const ft_regions *g, long p)
{
	return within(g, 0, ft_regions_angle(g, p / g->P), 0) && within(g, 1, ft_regions_angle(g, p % g->P), 0);
}

static bool robot_node(void *ctx, long p)
{
	struct label_ctx *x = ctx;

	if (!in_box(x->g, p))
		return false;
	for (int f = 0; f < x->g->nf; f++)
		if (!x->sign[p * x->g->nf + f])
			return false;
	return true;
}

static bool robot_join(void *ctx, long p, long q, int di, int dj)
{
	struct label_ctx *x = ctx;
	ft_regions *g = x->g;

	double t0 = ft_regions_angle(g, p / g->P), t1 = ft_regions_angle(g, p % g->P);

	if (memcmp(x->sign + p * g->nf, x->sign + q * g->nf, (size_t)g->nf))
		return false;   /* a determinant changes sign on the way */
	if (!within(g, 0, t0, di * x->h) || !within(g, 1, t1, dj * x->h))
		return false;   /* through the gap of a limited joint, across the seam or not */
	return clear(g, t0, t1, di * x->h, dj * x->h);
}

ft_regions *ft_regions_label(const ft_chain *c, int a0, int a1, const double *theta, long P)
{
	ft_regions *g = calloc(1, sizeof *g);
	long N = P * P;
	double *depth = NULL, reach = 0;
	struct label_ctx x = {g, NULL, TWO_PI / (double)P};

	if (!g)
		return NULL;
	g->c = *c;
	g->a0 = a0;
	g->a1 = a1;
	g->P = P;
	memcpy(g->theta, theta, sizeof(double) * c->n);
	for (int w = 0; w < 2; w++) {
		int a = w ? a1 : a0;
		g->lim[w] = c->limited[a];
		g->lo[w] = c->limited[a] ? c->lo[a] : 0;
		g->span[w] = c->limited[a] ? c->hi[a] - c->lo[a] : TWO_PI;
	}
	reach = ft_chain_reach(c);
	g->lip = 2 * reach * reach;
	ft_measure_eval_create(c, c->n - 2, 1u << FT_KDET, &g->e);
	g->id = calloc((size_t)N, sizeof *g->id);
	depth = malloc(sizeof *depth * (size_t)N);
	if (!g->e || !g->id || !depth)
		goto fail;
	g->nf = ft_measure_eval_nsubsets(g->e);
	if (!(x.sign = malloc((size_t)N * (size_t)g->nf)) || !(g->slope = malloc(sizeof *g->slope * (size_t)g->nf)))
		goto fail;
	slopes(g);
	/* the signs at the points: 0 where a determinant is round-off */
	for (long p = 0; p < N; p++) {
		const double *d = dets(g, ft_regions_angle(g, p / P), ft_regions_angle(g, p % P));
		depth[p] = INFINITY;
		for (int f = 0; f < g->nf; f++) {
			x.sign[p * g->nf + f] = fabs(d[f]) <= 1e-12 * g->lip ? 0 : d[f] > 0 ? 1 : -1;
			depth[p] = fmin(depth[p], fabs(d[f]));
		}
	}
	if ((g->count = ft_regions_components(P, robot_node, robot_join, &x, g->id)) < 0)
		goto fail;
	if (!(g->reg = calloc((size_t)g->count + 1, sizeof *g->reg)) ||
	    !(g->signs = calloc((size_t)(g->count + 1) * (size_t)g->nf, 1)))
		goto fail;
	for (int r = 0; r <= g->count; r++)
		g->reg[r].sign = g->signs + (size_t)r * (size_t)g->nf;
	for (long p = N - 1; p >= 0; p--) {
		if (!in_box(g, p)) {
			g->id[p] = -1;
			continue;
		}
		g->inside++;
		ft_region *rg = &g->reg[g->id[p]];
		if (!g->id[p])
			continue;
		if (!rg->points || depth[p] >= depth[rg->deepest])
			rg->deepest = p;
		rg->points++;
		rg->first = p;
		memcpy(g->signs + (size_t)g->id[p] * (size_t)g->nf, x.sign + p * g->nf, (size_t)g->nf);
	}
	for (int r = 1; r <= g->count; r++)
		g->reg[r].fraction = (double)g->reg[r].points / (double)N;
	free(x.sign);
	free(depth);
	return g;
fail:
	free(x.sign);
	free(depth);
	ft_regions_free(g);
	return NULL;
}

void ft_regions_free(ft_regions *g)
{
	if (!g)
		return;
	ft_measure_eval_free(g->e);
	free(g->id);
	free(g->reg);
	free(g->signs);
	free(g->slope);
	free(g);
}

long ft_regions_size(const ft_regions *g) { return g->P; }
long ft_regions_inside(const ft_regions *g) { return g->inside; }
int ft_regions_count(const ft_regions *g) { return g->count; }
const ft_region *ft_regions_get(const ft_regions *g, int id) { return &g->reg[id]; }
int ft_regions_id(const ft_regions *g, long i, long j) { return g->id[i * g->P + j]; }

int ft_regions_locate(const ft_regions *g, double t0, double t1)
{
	ft_regions *m = (ft_regions *)g;       /* the evaluator's workspace changes */
	double h = TWO_PI / (double)g->P;
	long i0 = (long)floor((ft_angle_wrap(t0) + TWO_PI / 2) / h), j0 = (long)floor((ft_angle_wrap(t1) + TWO_PI / 2) / h);

	if (!within(g, 0, t0, 0) || !within(g, 1, t1, 0))
		return -1;
	for (int ring = 0; ring <= 2; ring++) {
		for (long di = -ring; di <= ring + 1; di++) {
			for (long dj = -ring; dj <= ring + 1; dj++) {
				long i = ((i0 + di) % g->P + g->P) % g->P, j = ((j0 + dj) % g->P + g->P) % g->P;
				int id = g->id[i * g->P + j];
				if (id <= 0)
					continue;
				double d0 = ft_angle_wrap(ft_regions_angle(g, i) - t0), d1 = ft_angle_wrap(ft_regions_angle(g, j) - t1);
				if (within(g, 0, t0, d0) && within(g, 1, t1, d1) && clear(m, t0, t1, d0, d1))
					return id;
			}
		}
	}
	return 0;
}

/* Refinement inside region id: minus the measure, +inf outside it.  The
 * simplex moves in variables y: y itself along an axis without limits, and
 * theta = mid + half sin y along a limited one, which maps every y into the
 * limits and makes a maximum on a limit an ordinary stationary point in y
 * (d/dy = m' half cos y = 0 there), so that the simplex converges onto it
 * rather than stalling against refused points. */
struct inside {
	ft_regions *g;
	ft_eval *e;
	ft_measure_id m;
	int id;
	bool strict;            /* a trial point must also be located in the region */
	ft_status st;
};

static double to_theta(const ft_regions *g, int w, double y)
{
	if (!g->lim[w])
		return ft_angle_wrap(y);
	return g->lo[w] + g->span[w] / 2 * (1 + sin(y));
}

static double to_y(const ft_regions *g, int w, double t)
{
	if (!g->lim[w])
		return t;
	double s = 2 * unwrap(g, w, t) / g->span[w] - 1;
	return asin(fmax(-1, fmin(1, s)));      /* a grid point on a limit may be a round-off past it */
}

/* Minus the measure at (t0, t1) in region q->id, +inf outside it. */
static double neg_at(struct inside *q, double t0, double t1)
{
	ft_regions *g = q->g;
	const double *d = dets(g, t0, t1);
	const signed char *want = g->reg[q->id].sign;
	ft_result r;

	for (int s = 0; s < g->nf; s++)
		if ((d[s] > 0) != (want[s] > 0) || d[s] == 0)
			return INFINITY;
	if (q->strict && ft_regions_locate(g, t0, t1) != q->id)
		return INFINITY;
	g->theta[g->a0] = t0;
	g->theta[g->a1] = t1;
	ft_status st = ft_measure_eval_run(q->e, g->theta, &r);
	if (st != FT_OK) {
		q->st = st;
		return INFINITY;
	}
	return -r.value[q->m];
}

static double neg_inside(const gsl_vector *v, void *ctx)
{
	struct inside *q = ctx;

	return neg_at(q, to_theta(q->g, 0, gsl_vector_get(v, 0)), to_theta(q->g, 1, gsl_vector_get(v, 1)));
}

/* A maximum within LIMIT_SNAP of a limit is put on it, if the measure there
 * is as high to round-off: the simplex in y comes to a limit only as
 * half (1 - sin y), and a maximum on a limit is to be reported on it. */
#define LIMIT_SNAP 1e-9

static void snap(struct inside *q, ft_region_max *mx)
{
	ft_regions *g = q->g;
	double t[2] = {mx->theta[0], mx->theta[1]};
	signed char bound[2] = {0, 0};

	for (int w = 0; w < 2; w++) {
		if (!g->lim[w])
			continue;
		double u = unwrap(g, w, t[w]);
		if (u <= LIMIT_SNAP)
			t[w] = g->lo[w], bound[w] = -1;
		else if (u >= g->span[w] - LIMIT_SNAP)
			t[w] = g->lo[w] + g->span[w], bound[w] = 1;
	}
	if (!bound[0] && !bound[1])
		return;
	double v = -neg_at(q, t[0], t[1]);
	if (!(v >= mx->value - 1e-12 * fmax(1, fabs(mx->value))))
		return;
	mx->value = v;
	for (int w = 0; w < 2; w++) {
		mx->theta[w] = ft_angle_wrap(t[w]);
		mx->bound[w] = bound[w];
	}
}

static void refine_inside(struct inside *q, ft_region_max *mx)
{
	gsl_multimin_function fn = {neg_inside, 2, q};
	gsl_multimin_fminimizer *s = gsl_multimin_fminimizer_alloc(gsl_multimin_fminimizer_nmsimplex2, 2);
	gsl_vector *x = gsl_vector_alloc(2), *step = gsl_vector_alloc(2);
	ft_regions *g = q->g;
	double h = TWO_PI / (double)g->P;

	if (!s || !x || !step)
		goto out;
	for (int restart = 0; restart < 20; restart++) {
		double before = mx->value;
		for (int w = 0; w < 2; w++) {
			/* a step in y moves theta by up to span / 2 times it */
			double dy = restart ? 1e-3 : h / 4;
			gsl_vector_set(x, w, to_y(g, w, mx->theta[w]));
			gsl_vector_set(step, w, g->lim[w] ? fmin(1, dy / (g->span[w] / 2)) : dy);
		}
		if (gsl_multimin_fminimizer_set(s, &fn, x, step) != GSL_SUCCESS)
			break;
		for (int it = 0; it < 2000; it++)
			if (gsl_multimin_fminimizer_iterate(s) != GSL_SUCCESS ||
			    gsl_multimin_test_size(gsl_multimin_fminimizer_size(s), 1e-14) == GSL_SUCCESS)
				break;
		if (-s->fval > mx->value) {
			mx->value = -s->fval;
			for (int w = 0; w < 2; w++) {
				double y = gsl_vector_get(s->x, w);
				mx->theta[w] = ft_angle_wrap(g->lim[w] ? to_theta(g, w, y) : y);
			}
		}
		if (!(mx->value > before))
			break;
	}
	snap(q, mx);
out:
	gsl_multimin_fminimizer_free(s);
	gsl_vector_free(x);
	gsl_vector_free(step);
}

ft_status ft_regions_maxima(ft_regions *g, ft_eval *e, ft_measure_id m, ft_region_max *out,
                            void (*progress)(void *ctx, long done), void *ctx, double bad[2])
{
	long P = g->P;
	ft_result r;

	for (int id = 0; id <= g->count; id++)
		out[id] = (ft_region_max){-INFINITY, {0, 0}, -1, {0, 0}};
	/* the grid's best point of each region */
	for (long p = 0; p < P * P; p++) {
		int id = g->id[p];
		if (progress && p % 4096 == 0)
			progress(ctx, p);
		if (id <= 0)
			continue;
		g->theta[g->a0] = ft_regions_angle(g, p / P);
		g->theta[g->a1] = ft_regions_angle(g, p % P);
		ft_status st = ft_measure_eval_run(e, g->theta, &r);
		if (st != FT_OK) {
			bad[0] = g->theta[g->a0];
			bad[1] = g->theta[g->a1];
			return st;
		}
		if (r.value[m] > out[id].value) {
			out[id].value = r.value[m];
			out[id].grid = p;
			out[id].theta[0] = g->theta[g->a0];
			out[id].theta[1] = g->theta[g->a1];
		}
	}
	for (int id = 1; id <= g->count; id++) {
		struct inside q = {g, e, m, id, false, FT_OK};
		ft_region_max start = out[id];
		refine_inside(&q, &out[id]);
		/* the signs are the region's, but another region may have the same
		 * ones (a region the limits cut in two, or a sliver near a crossing
		 * of singular lines): a simplex that jumped into it found that
		 * region's maximum, so search again taking only the points
		 * ft_regions_locate places in this one (slower, and seldom needed) */
		if (q.st == FT_OK && ft_regions_locate(g, out[id].theta[0], out[id].theta[1]) != id) {
			out[id] = start;
			q.strict = true;
			refine_inside(&q, &out[id]);
		}
		if (q.st == FT_ENOMEM)
			return FT_ENOMEM;
	}
	return FT_OK;
}

ft_regions *ft_regions_arm(const ft_chain *c)
{
	double theta[FT_MAX_LINKS] = {0};
	ft_chain free = *c;

	memset(free.limited, 0, sizeof free.limited);
	return ft_regions_label(&free, 1, 2, theta, FT_REGIONS_ARM_GRID);
}
