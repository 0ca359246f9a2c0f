#include <float.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "ftanalyze/failure.h"
#include "ftanalyze/simulate.h"
#include "ftanalyze/workspace.h"
#include "workspace_impl.h"

static void pivot_distances(const ft_chain *c, int m, double *dlo, double *dhi);

/* The reduced chain's joints are the free ones, f_0 < f_1 < ...: link i
 * runs from joint f_i to joint f_(i+1) (the end effector after the last),
 * its mass that of the chain's links f_i .. f_(i+1) - 1, its angle the
 * direction of that chord relative to the previous one (the first from the
 * x axis: the base is fixed in the plane). */
ft_status ft_failure_lock_set(const ft_chain *c, const double *theta, const int *locked, int k, ft_locked *out)
{
	double pos[2 * FT_MAX_LINKS + 2], prev = 0, sum = 0, longest = 0;
	bool lock[FT_MAX_LINKS] = {false};
	int n = c->n, m = 0;

	if (k < 0 || k > n)
		return FT_EINVAL;
	for (int i = 0; i < k; i++) {
		if (locked[i] < 0 || locked[i] >= n || lock[locked[i]])
			return FT_EINVAL;
		lock[locked[i]] = true;
	}
	ft_chain_positions(c, theta, pos, NULL);
	memset(out, 0, sizeof *out);
	for (int j = 0; j < n; j++)
		if (!lock[j])
			out->joint[m++] = j;
	out->reduced.n = m;
	/* no free joint: the end effector is fixed, the base of an empty chain */
	out->cx = pos[2 * (m ? out->joint[0] : n)];
	out->cy = pos[2 * (m ? out->joint[0] : n) + 1];
	for (int i = 0; i < m; i++) {
		int from = out->joint[i], to = i + 1 < m ? out->joint[i + 1] : n;
		double dx = pos[2 * to] - pos[2 * from], dy = pos[2 * to + 1] - pos[2 * from + 1], a = atan2(dy, dx);
		out->reduced.length[i] = hypot(dx, dy);
		for (int l = from; l < to; l++)
			out->reduced.mass[i] += c->mass[l];
		out->theta[i] = i ? remainder(a - prev, 2 * FT_PI) : a;
		prev = a;
		sum += out->reduced.length[i];
		longest = fmax(longest, out->reduced.length[i]);
	}
	/* "NAME-locked1+3", cut short if it does not fit */
	int w = snprintf(out->reduced.name, sizeof out->reduced.name, "%.40s-locked", c->name);
	for (int j = 0, first = 1; j < n; j++) {
		if (!lock[j] || w >= (int)sizeof out->reduced.name)
			continue;
		w += snprintf(out->reduced.name + w, sizeof out->reduced.name - (size_t)w, "%s%d", first ? "" : "+", j + 1);
		first = 0;
	}
	ft_chain_default_rods(&out->reduced);
	out->rmax = sum;
	out->rmin = fmax(0, 2 * longest - sum);
	/* joint limits: reduced joint i is chain joint f_i turned by the
	 * locked links' constant offset, its limits likewise (lo into
	 * [-2 pi, 0), so that both ends stay within 2 pi); with a limit
	 * beyond the base, the radii are the extremes of the distance over
	 * the limits (their outer brackets) */
	bool beyond = false;
	for (int i = 0; i < m; i++) {
		int j = out->joint[i];
		if (!c->limited[j])
			continue;
		double off = out->theta[i] - theta[j], lo = c->lo[j] + off;
		lo -= 2 * FT_PI * ceil(lo / (2 * FT_PI));
		if (lo >= 0)
			lo -= 2 * FT_PI;
		out->reduced.limited[i] = true;
		out->reduced.lo[i] = lo;
		out->reduced.hi[i] = lo + (c->hi[j] - c->lo[j]);
		beyond = beyond || i > 0;
	}
	if (beyond) {
		ft_ranges box;
		ft_span dmin, dmax;
		bool exact;
		ft_ranges_physical(&out->reduced, &box);
		ft_status st = ft_ws_distance(&out->reduced, 0, m, &box, &dmin, &dmax, &exact);
		if (st == FT_ENOMEM)
			return st;
		out->rmin = dmin.lo;
		out->rmax = dmax.hi;
	}
	/* what reaches_local needs that does not depend on the point: the
	 * pivot (the base if it turns freely, else the first joint after it
	 * without a limit) and the distances its joints reach about it */
	out->pivot = 0;
	out->dlo = out->rmin;
	out->dhi = out->rmax;
	if (m > 0 && out->reduced.limited[0]) {
		while (++out->pivot < m && out->reduced.limited[out->pivot])
			;
		pivot_distances(&out->reduced, out->pivot, &out->dlo, &out->dhi);
	} else if (beyond) {
		pivot_distances(&out->reduced, 0, &out->dlo, &out->dhi);
	}
	return FT_OK;
}

void ft_failure_lock(const ft_chain *c, const double *theta, int j, ft_locked *out)
{
	(void)ft_failure_lock_set(c, theta, &j, 1, out);
}

#define REACH_TOL 1e-12         /* m */

/* ---- extremes of a distance over a box of joint angles ---- */

/* k links of lengths l[] from the origin, link i at the angle phi_0 + ..
 * + phi_i, phi_i in [lo_i, lo_i + w_i] (w_i = 0: fixed at lo_i; w_i <= 2
 * pi), and a point q: g(phi) = |tip(phi) - q|.  The joints var[0..d-1]
 * (ascending) vary; R[i] = l_i + .. + l_(k-1) bounds |tip - joint i|,
 * hence |d tip / d phi_i| and |d2 tip / d phi_i d phi_j| (j >= i). */
struct dbox {
	int k, d;
	const double *l;
	double lo[FT_MAX_LINKS], w[FT_MAX_LINKS], R[FT_MAX_LINKS + 1];
	int var[FT_MAX_LINKS];
	double qx, qy, margin;  /* margin: round-off in g */
};

static void dbox_init(struct dbox *b, int k, const double *l, const double *lo, const double *w, double qx, double qy)
{
	b->k = k;
	b->d = 0;
	b->l = l;
	b->qx = qx;
	b->qy = qy;
	b->R[k] = 0;
	for (int i = k - 1; i >= 0; i--)
		b->R[i] = b->R[i + 1] + l[i];
	for (int i = 0; i < k; i++) {
		b->lo[i] = lo[i];
		b->w[i] = w[i];
		if (w[i] > 0)
			b->var[b->d++] = i;
	}
	b->margin = 8 * (k + 2) * DBL_EPSILON * (b->R[0] + hypot(qx, qy));
}

/* The joints' positions less q, P_0 .. P_k: P_k - q is the tip's. */
static void dbox_positions(const struct dbox *b, const double *phi, double *px, double *py)
{
	double a = 0;

	px[0] = -b->qx;
	py[0] = -b->qy;
	for (int i = 0; i < b->k; i++) {
		a += phi[i];
		px[i + 1] = px[i] + b->l[i] * cos(a);
		py[i + 1] = py[i] + b->l[i] * sin(a);
	}
}

/* The distance from the origin to the zonotope Z = c + sum_a s_a g_a
 * (|s_a| <= 1), without trigonometry: 0 inside; outside, the least
 * distance to its edges.  An edge of Z is parallel to some g_a, its outward
 * normal n perpendicular to g_a: the points c + sum_b sign(n . g_b) g_b +
 * s g_a over the g_b not parallel to g_a, the parallel ones lengthening it;
 * the origin is outside exactly when some edge's line n . x = n . c + sum
 * |n . g_b| has it on its outer side. */
static double zono_dist(double cx, double cy, const double *gx, const double *gy, int d)
{
	double best = INFINITY;
	bool outside = false;

	for (int a = 0; a < d; a++) {
		double ga = hypot(gx[a], gy[a]);
		if (!(ga > 0))
			continue;
		double ex = gx[a] / ga, ey = gy[a] / ga;
		for (int side = -1; side <= 1; side += 2) {
			double nx = -side * ey, ny = side * ex, mx = cx, my = cy, half = 0;
			for (int b = 0; b < d; b++) {
				double dot = nx * gx[b] + ny * gy[b];
				if (b == a || fabs(dot) <= 1e-15 * hypot(gx[b], gy[b])) {
					half += fabs(ex * gx[b] + ey * gy[b]);
				} else {
					mx += dot > 0 ? gx[b] : -gx[b];
					my += dot > 0 ? gy[b] : -gy[b];
				}
			}
			if (nx * mx + ny * my < 0)
				outside = true;
			/* the origin's distance from the edge m +- half e */
			double f = fmin(half, fmax(-half, -(mx * ex + my * ey)));
			best = fmin(best, hypot(mx + f * ex, my + f * ey));
		}
	}
	if (best == INFINITY)           /* no generator: the point c */
		return hypot(cx, cy);
	return outside ? best : 0;
}

/* g at phi (the box's centre: its varying joints c[], half-widths h[])
 * and a bound on sense * g over the box (sense +1: g's greatest value,
 * -1: minus its least), the best of three: Lipschitz, |g(phi) - g(c)| <=
 * sum R_a h_a (first); second order in f = g^2, whose Hessian is bounded
 * by 2 (R_a R_b + |P|max R_max(a,b)) (d f / d phi_a = 2 P x (P - P_a)
 * turned, P the tip less q); and, for the least g, second order in the
 * tip: P(phi) = P(c) + J s + r with |r| <= rr = 1/2 sum_ab R_max(a,b) h_a
 * h_b, so g >= u.P(c) - sum |u.J_a| h_a - rr along u = P(c) / |P(c)|
 * (cheap), and g is at least the zonotope P(c) + J box's distance from 0
 * less rr (exact for the linear part).  Stops at the first bound below
 * cut.  split:
 * the side whose share of the bound is largest (-1 if every side is
 * tiny, or if the Lipschitz bound sufficed).  px, py: the positions at c. */
static double dbox_bound(const struct dbox *b, int sense, double cut, double *phi, const double *c, const double *h,
                         double *bound, int *split, double *px, double *py)
{
	double gx[FT_MAX_LINKS], gy[FT_MAX_LINKS], first = 0, rr = 0, lin = 0, most = -1;
	int k = b->k, d = b->d;

	for (int v = 0; v < d; v++)
		phi[b->var[v]] = c[v];
	dbox_positions(b, phi, px, py);
	double x = px[k], y = py[k], g = hypot(x, y);
	*split = -1;
	for (int v = 0; v < d; v++)
		first += b->R[b->var[v]] * h[v];
	*bound = sense > 0 ? g + first + b->margin : -fmax(0, g - first - b->margin);
	if (*bound < cut)
		return g;
	for (int v = 0; v < d; v++) {
		int a = b->var[v];
		double second = 0;
		gx[v] = -(y - py[a]) * h[v];
		gy[v] = (x - px[a]) * h[v];
		lin += 2 * fabs(x * py[a] - y * px[a]) * h[v];
		for (int u = 0; u < d; u++)
			second += b->R[b->var[u > v ? u : v]] * h[u];
		rr += 0.5 * second * h[v];
		double share = hypot(gx[v], gy[v]) + second * h[v];
		if (share > most && h[v] > 1e-15) {
			most = share;
			*split = v;
		}
	}
	double quad = first * first + 2 * (g + first) * rr, fm = 2 * (g + first) * b->margin;
	if (sense > 0)
		*bound = fmin(*bound, sqrt(g * g + lin + quad + fm) + b->margin);
	else
		*bound = fmin(*bound, -sqrt(fmax(0, g * g - lin - quad - fm)));
	if (sense < 0 && *bound >= cut && g > 0) {
		*bound = fmin(*bound, -fmax(0, g - lin / (2 * g) - rr - b->margin));
	}
	if (sense < 0 && *bound >= cut && rr < g) {
		double z = zono_dist(x, y, gx, gy, d);
		*bound = fmin(*bound, -fmax(0, z - rr - b->margin));
	}
	return g;
}

/* From phi (inside the box), Gauss-Newton steps on the tip towards q,
 * kept inside the box, each halved until it brings the tip nearer: where
 * the least of g is 0 (or small) it is found to round-off, which the
 * bounds alone would reach only through many tiny boxes.  Returns g at the
 * end, phi updated. */
static double dbox_descend(const struct dbox *b, double *phi, double g)
{
	double px[FT_MAX_LINKS + 1], py[FT_MAX_LINKS + 1], t[FT_MAX_LINKS], step[FT_MAX_LINKS];

	for (int it = 0; it < 12 && g > 0; it++) {
		bool hold[FT_MAX_LINKS] = {false};
		dbox_positions(b, phi, px, py);
		double x = px[b->k], y = py[b->k];
		/* the least-norm step of the joints not held; a joint it would
		 * take out of the box is held where it is, and the step taken
		 * again without it */
		for (int left = b->d; left > 0;) {
			double a = 0, bb = 0, c = 0, w0, w1;
			for (int v = 0; v < b->d; v++) {
				int j = b->var[v];
				if (hold[v])
					continue;
				double u0 = -(y - py[j]), u1 = x - px[j];
				a += u0 * u0;
				bb += u0 * u1;
				c += u1 * u1;
			}
			double det = a * c - bb * bb, tr = a + c;
			if (!(tr > 0)) {
				left = 0;
				break;
			}
			if (det > 1e-20 * tr * tr) {    /* J^T (J J^T)^-1 P */
				w0 = (c * x - bb * y) / det;
				w1 = (a * y - bb * x) / det;
			} else {                        /* rank 1 */
				w0 = (a * x + bb * y) / (tr * tr);
				w1 = (bb * x + c * y) / (tr * tr);
			}
			bool out = false;
			for (int v = 0; v < b->d; v++) {
				int j = b->var[v];
				step[v] = hold[v] ? 0 : -(y - py[j]) * w0 + (x - px[j]) * w1;
				double tj = phi[j] - step[v];
				if (!hold[v] && (tj < b->lo[j] || tj > b->lo[j] + b->w[j])) {
					hold[v] = true;
					left--;
					out = true;
				}
			}
			if (!out)
				break;
		}
		for (int v = 0; v < b->d; v++)
			if (hold[v])
				step[v] = 0;
		double r = INFINITY, lam = 1;
		for (int half = 0; half < 8 && !(r < g); half++, lam /= 2) {
			memcpy(t, phi, sizeof(double) * (size_t)b->k);
			for (int v = 0; v < b->d; v++)
				t[b->var[v]] = phi[b->var[v]] - lam * step[v];
			double qx[FT_MAX_LINKS + 1], qy[FT_MAX_LINKS + 1];
			dbox_positions(b, t, qx, qy);
			r = hypot(qx[b->k], qy[b->k]);
		}
		if (!(r < g))
			break;
		g = r;
		memcpy(phi, t, sizeof(double) * (size_t)b->k);
	}
	return g;
}

#define DBOX_STEPS 20000L       /* boxes split at most by one search */

enum { DB_BUDGET = -1, DB_MISS = 0, DB_HIT = 1, DB_VALUE = 2 };

/* The greatest value of F = sense * g over the box (sense +1: g's
 * greatest, -1: minus its least), best first: DB_HIT as soon as a point
 * has F >= hit, DB_MISS once every box left is bounded below miss (miss >=
 * hit: then F < miss everywhere), DB_VALUE once the best point found is
 * within tol of the least upper bound; DB_BUDGET after DBOX_STEPS splits
 * (or out of memory).  *best: the best F found (-inf if none), *bound: an
 * upper bound of F over the box (valid whatever the return). */
static int dbox_search(const struct dbox *b, int sense, double hit, double miss, double tol, double *best,
                       double *bound)
{
	int d = b->d, ret = DB_BUDGET;
	long cap = 0, nh = 0, nfree = 0, used = 0, steps = 0;
	double *pool = NULL, phi[FT_MAX_LINKS], px[FT_MAX_LINKS + 1], py[FT_MAX_LINKS + 1], stuck = -INFINITY;
	ft_bb_node *heap = NULL;
	int *free_slot = NULL;

	*best = -INFINITY;
	*bound = INFINITY;
	for (int i = 0; i < b->k; i++)
		phi[i] = b->lo[i];
	/* the root box in slot 0 of a pool of 2 d doubles a box */
	cap = 64;
	pool = malloc(sizeof(double) * 2 * (size_t)(d ? d : 1) * (size_t)cap);
	heap = malloc(sizeof *heap * (size_t)cap);
	free_slot = malloc(sizeof *free_slot * (size_t)cap);
	if (!pool || !heap || !free_slot)
		goto out;
	for (int v = 0; v < d; v++) {
		pool[v] = b->lo[b->var[v]] + b->w[b->var[v]] / 2;
		pool[d + v] = b->w[b->var[v]] / 2;
	}
	used = 1;
	ft_bb_push(heap, &nh, (ft_bb_node){INFINITY, 0});
	while (nh > 0) {
		ft_bb_node nd = ft_bb_pop(heap, &nh);
		double *c = pool + (size_t)nd.slot * 2 * (size_t)d, *h = c + d, ub;
		if (fmax(nd.ub, stuck) < miss) {
			ft_bb_push(heap, &nh, nd);
			ret = DB_MISS;
			break;
		}
		if (fmax(nd.ub, stuck) - *best <= tol) {
			ft_bb_push(heap, &nh, nd);
			ret = DB_VALUE;
			break;
		}
		if (++steps > DBOX_STEPS) {
			ft_bb_push(heap, &nh, nd);
			break;
		}
		int split;
		double g = dbox_bound(b, sense, fmax(miss, *best), phi, c, h, &ub, &split, px, py);
		if (sense * g > *best) {
			*best = sense * g;
			/* descend where the box may hold a point nearer than hit */
			if (sense < 0 && *best < hit && ub >= hit)
				*best = fmax(*best, -dbox_descend(b, phi, g));
		}
		if (*best >= hit) {
			ret = DB_HIT;
			break;
		}
		if (ub < miss || ub <= *best) {
			free_slot[nfree++] = nd.slot;
			continue;
		}
		if (split < 0) {        /* no narrower box to try */
			stuck = fmax(stuck, ub);
			free_slot[nfree++] = nd.slot;
			continue;
		}
		if (nfree == 0 && used == cap) {
			double *p2 = realloc(pool, sizeof(double) * 2 * (size_t)d * (size_t)cap * 2);
			if (p2)
				pool = p2;
			ft_bb_node *h2 = p2 ? realloc(heap, sizeof *heap * (size_t)cap * 2) : NULL;
			if (h2)
				heap = h2;
			int *f2 = h2 ? realloc(free_slot, sizeof *free_slot * (size_t)cap * 2) : NULL;
			if (f2)
				free_slot = f2;
			if (!f2) {
				ft_bb_push(heap, &nh, (ft_bb_node){ub, nd.slot});
				break;
			}
			cap *= 2;
			c = pool + (size_t)nd.slot * 2 * (size_t)d;
			h = c + d;
		}
		int slot2 = nfree > 0 ? free_slot[--nfree] : (int)used++;
		ft_bb_split(pool, d, nd.slot, slot2, split);
		ft_bb_push(heap, &nh, (ft_bb_node){ub, nd.slot});
		ft_bb_push(heap, &nh, (ft_bb_node){ub, slot2});
	}
	if (nh == 0 && ret == DB_BUDGET)        /* every box bounded or stuck */
		ret = stuck < miss ? DB_MISS : stuck - *best <= tol ? DB_VALUE : DB_BUDGET;
	*bound = stuck;
	for (long i = 0; i < nh; i++)
		*bound = fmax(*bound, heap[i].ub);
	*bound = fmax(*bound, *best);
out:
	free(pool);
	free(heap);
	free(free_slot);
	return ret;
}

/* The distances from joint m of the reduced chain c to its end effector,
 * joint m's turn aside (link m along the x axis) and joints m + 1 .. on in
 * their ranges: [*dlo, *dhi] holds them all, each end within a tolerance
 * far below REACH_TOL of the extreme (closed form when none of them has a
 * limit; an outer bracket if the search ran out of its budget). */
static void pivot_distances(const ft_chain *c, int m, double *dlo, double *dhi)
{
	double lo[FT_MAX_LINKS], w[FT_MAX_LINKS], sum = 0, big = 0, best, bound;
	bool limited = false;

	for (int i = m; i < c->n; i++) {
		sum += c->length[i];
		big = fmax(big, c->length[i]);
		limited = limited || (i > m && c->limited[i]);
	}
	if (m == c->n || !limited) {
		*dlo = fmax(0, 2 * big - sum);
		*dhi = sum;
		return;
	}
	for (int i = m; i < c->n; i++) {
		lo[i - m] = i == m ? 0 : c->limited[i] ? c->lo[i] : -FT_PI;
		w[i - m] = i == m ? 0 : c->limited[i] ? c->hi[i] - c->lo[i] : 2 * FT_PI;
	}
	struct dbox b;
	dbox_init(&b, c->n - m, c->length + m, lo, w, 0, 0);
	double tol = fmax(REACH_TOL / 16, 4 * b.margin);
	(void)dbox_search(&b, -1, INFINITY, -INFINITY, tol, &best, &bound);
	*dlo = fmax(0, -bound);
	(void)dbox_search(&b, 1, INFINITY, -INFINITY, tol, &best, &bound);
	*dhi = bound;
}

/* Is angle a within joint j's limits of chain c, to eps radians? */
static bool within_eps(const ft_chain *c, int j, double a, double eps)
{
	if (!c->limited[j])
		return true;
	double w = fmod(a - c->lo[j], 2 * FT_PI);
	if (w < 0)
		w += 2 * FT_PI;
	return w <= c->hi[j] - c->lo[j] + eps || w >= 2 * FT_PI - eps;
}

/* The reach of a locked arm with three free joints or more whose base
 * joint has a limit, at (x, y) about its base.  The joints from the pivot
 * m (the first after the base without a limit) on reach the annulus
 * [dlo, dhi] about it wherever it is, so the point is reached when g =
 * |p - pivot| takes a value in [dlo, dhi] over the box of the joints
 * before m; g's values form an interval (the box is connected), so that
 * is g_min <= dhi and g_max >= dlo.  With m = 1 the pivot runs along an
 * arc and g grows with the angle from the point's direction: closed form.
 * Otherwise two searches (dbox_search), to tol = REACH_TOL: the least of
 * g, a point with g <= dhi + 2 tol or a proof that g > dhi + tol
 * everywhere; then, if that point has g < dlo - 2 tol, the greatest, a
 * point with g >= dlo - 2 tol or a proof that g < dlo - tol everywhere.
 * Two points below and above [dlo - 2 tol, dhi + 2 tol] have one inside
 * between them.  So every point within tol of the reach counts reached,
 * and none farther than 2 tol; a search out of its budget counts it
 * reached (the outer bound). */
static int reaches_pivot(const ft_locked *l, double x, double y)
{
	const ft_chain *c = &l->reduced;
	const double tol = REACH_TOL;
	int m = l->pivot;

	if (m == 1) {
		double a = c->length[0], r = hypot(x, y), psi = atan2(y, x), gmin, gmax;
		double e0 = hypot(x - a * cos(c->lo[0]), y - a * sin(c->lo[0]));
		double e1 = hypot(x - a * cos(c->hi[0]), y - a * sin(c->hi[0]));
		gmin = within_eps(c, 0, psi, 0) ? fabs(r - a) : fmin(e0, e1);
		gmax = within_eps(c, 0, psi + FT_PI, 0) ? r + a : fmax(e0, e1);
		return gmin <= l->dhi + tol && gmax >= l->dlo - tol;
	}
	double lo[FT_MAX_LINKS], w[FT_MAX_LINKS], best, bound;
	for (int i = 0; i < m; i++) {
		lo[i] = c->lo[i];
		w[i] = c->hi[i] - c->lo[i];
	}
	struct dbox b;
	dbox_init(&b, m, c->length, lo, w, x, y);
	int s = dbox_search(&b, -1, -(l->dhi + 2 * tol), -(l->dhi + tol), -1, &best, &bound);
	if (s != DB_HIT)
		return s == DB_BUDGET;
	if (-best >= l->dlo - 2 * tol || l->dlo - 2 * tol <= 0)
		return 1;
	s = dbox_search(&b, 1, l->dlo - 2 * tol, l->dlo - tol, -1, &best, &bound);
	return s != DB_MISS;
}

/* Does the locked arm reach (x, y), given relative to its base, to
 * REACH_TOL?  Its reach is the annulus unless its base joint has a limit
 * (the annulus's radii, with limits beyond the base, within REACH_TOL / 16
 * of the extremes: dlo, dhi); then, with one or two free joints, the
 * configurations at the point's distance are found in closed form (the
 * elbow angle +-q from the law of cosines, the base angle from the point's
 * direction) and checked against the limits, each angle to the tolerance
 * its lever arm gives; with more, reaches_pivot decides. */
static int reaches_local(const ft_locked *l, double x, double y)
{
	const ft_chain *c = &l->reduced;
	double r = hypot(x, y);

	if (r < l->rmin - REACH_TOL || r > l->rmax + REACH_TOL)
		return 0;
	if (c->n == 0)
		return 1;
	if (!c->limited[0])
		return r >= l->dlo - REACH_TOL && r <= l->dhi + REACH_TOL;
	if (c->n > 2)
		return reaches_pivot(l, x, y);
	double psi = atan2(y, x), e0 = REACH_TOL / fmax(r, REACH_TOL);
	double a = c->length[0], b = c->n > 1 ? c->length[1] : 0;
	if (c->n == 1 || b == 0)
		return within_eps(c, 0, psi, e0);
	if (a == 0) {           /* the tip turns by the sum of both angles */
		double w = (c->limited[1] ? c->hi[1] - c->lo[1] : 2 * FT_PI) + (c->hi[0] - c->lo[0]);
		if (w >= 2 * FT_PI)
			return 1;
		double d = fmod(psi - c->lo[0] - (c->limited[1] ? c->lo[1] : 0), 2 * FT_PI);
		if (d < 0)
			d += 2 * FT_PI;
		return d <= w + e0 || d >= 2 * FT_PI - e0;
	}
	double cq = (r * r - a * a - b * b) / (2 * a * b), q = acos(fmax(-1, fmin(1, cq)));
	for (int s = 0; s < 2; s++) {
		double qs = s ? -q : q, beta = atan2(b * sin(qs), a + b * cos(qs));
		if (within_eps(c, 0, psi - beta, e0) && within_eps(c, 1, qs, REACH_TOL / b))
			return 1;
	}
	return 0;
}

int ft_failure_reaches(const ft_locked *l, double x, double y)
{
	return reaches_local(l, x - l->cx, y - l->cy);
}

/* Does reaches_local search (a limited base, three free joints or more,
 * a pivot beyond joint 1)? */
static bool searches(const ft_locked *l)
{
	return l->reduced.n > 2 && l->reduced.limited[0] && l->pivot > 1;
}

/* The arms that decide in closed form first, the searches last: a point
 * outside some annulus needs none. */
int ft_failure_guaranteed(const ft_locked *lk, int n, double x, double y)
{
	for (int pass = 0; pass < 2; pass++)
		for (int j = 0; j < n; j++)
			if (searches(&lk[j]) == (pass == 1) && !ft_failure_reaches(&lk[j], x, y))
				return 0;
	return 1;
}

ft_status ft_failure_guaranteed_area(const ft_locked *lk, int n, double half, int grid, double *area)
{
	if (grid < 2 || n < 1 || !(half > 0 && isfinite(half)))
		return FT_EINVAL;
	long inside = 0;
	double h = 2 * half / (grid - 1);

	for (int a = 0; a < grid; a++)
		for (int b = 0; b < grid; b++)
			inside += ft_failure_guaranteed(lk, n, -half + a * h, -half + b * h);
	*area = (double)inside * h * h;
	return FT_OK;
}

struct last {
	int n;
	double *theta;
};

/* ft_simulate_pinv's rows: keep the last configuration. */
static int keep_theta(void *ctx, const ft_sim_row *row)
{
	struct last *k = ctx;

	memcpy(k->theta, row->theta, sizeof(double) * (size_t)k->n);
	return 0;
}

/* The head of the path, p->t[0] to at, simulated: its last row is at at. */
ft_status ft_failure_pinv_config(const ft_chain *c, const ft_path *p, const double *theta0, double at, double dt,
                                 double tol, double *theta, double *when)
{
	ft_path *head;
	ft_status st = at > p->t[0] ? ft_path_sub(p, p->t[0], at, 0, 0, &head) : FT_EINVAL;
	struct last k = {c->n, theta};

	if (st)
		return st;
	ft_sim_opts o = {.gain = 0, .dt = dt, .tol = tol, .max_steps = FT_SIM_MAX_STEPS, .progress = NULL};
	ft_sim_fail fail;
	st = ft_simulate_pinv(c, head, theta0, &o, keep_theta, &k, &fail);
	ft_path_free(head);
	*when = fail.t;
	return st;
}

/* The samples are at + (end - at) s / steps (so the last is the end), the
 * chord from each sample to the next counted by the later one. */
ft_status ft_failure_outside(const ft_locked *k, const ft_path *p, double at, int steps, ft_outside *out)
{
	double t1 = p->t[p->n - 1], len_out = 0, len = 0, prev[2], v[2];

	if (!(at >= p->t[0] && at < t1) || steps < 1)
		return FT_EINVAL;
	*out = (ft_outside){0, 0, 0};
	ft_path_on(p, ft_path_segment(p, at), at, prev, v);
	for (int s = 1; s <= steps; s++) {
		double t = at + (t1 - at) * s / steps, x[2];
		ft_path_on(p, ft_path_segment(p, t), t, x, v);
		double dl = hypot(x[0] - prev[0], x[1] - prev[1]);
		len += dl;
		if (!ft_failure_reaches(k, x[0], x[1])) {
			len_out += dl;
			if (!out->leaves) {
				out->leaves = 1;
				out->first = t;
			}
		}
		prev[0] = x[0];
		prev[1] = x[1];
	}
	out->fraction = len_out / len;
	return FT_OK;
}

struct track {
	const ft_locked *k;
	ft_track *v;
};

/* A row of the locked arm's run: the path is in the reduced chain's base
 * frame, so its reach is about 0. */
static int track_row(void *ctx, const ft_sim_row *row)
{
	struct track *u = ctx;
	double x[2];

	ft_chain_end(&u->k->reduced, row->theta, x);
	double e = hypot(x[0] - row->xd[0], x[1] - row->xd[1]);
	u->v->err = fmax(u->v->err, e);
	if (!reaches_local(u->k, row->xd[0], row->xd[1]))
		u->v->end = FT_TRACK_UNREACHABLE;
	else if (e > FT_TRACK_MAX_ERROR)
		u->v->end = FT_TRACK_OFF_PATH;
	else
		return 0;
	u->v->t = row->t;
	return 1;
}

/* With no free joint nothing moves: the rows of the schedule, checked. */
struct still {
	struct track u;
	const ft_path *p;
};

static int still_row(void *ctx, double t, int seg)
{
	struct still *v = ctx;
	ft_sim_row row;

	memset(&row, 0, sizeof row);
	row.t = t;
	row.segment = seg;
	ft_path_on(v->p, seg, t, row.xd, row.vd);
	return track_row(&v->u, &row);
}

ft_status ft_failure_track(const ft_locked *k, const ft_path *p, double at, double dt, double tol, ft_track *out)
{
	ft_path *rest;
	ft_status st = at >= p->t[0] ? ft_path_sub(p, at, p->t[p->n - 1], k->cx, k->cy, &rest) : FT_EINVAL;
	struct track u = {k, out};
	ft_sim_opts o = {.gain = 0, .dt = dt, .tol = tol, .max_steps = FT_SIM_MAX_STEPS, .progress = NULL};
	ft_sim_fail fail;

	if (st)
		return st;
	*out = (ft_track){FT_TRACK_COMPLETES, at, 0};
	if (k->reduced.n == 0) {
		struct still v = {u, rest};
		(void)ft_simulate_schedule(rest, dt, still_row, &v);       /* still_row says how it ended */
		ft_path_free(rest);
		return FT_OK;
	}
	st = ft_simulate_pinv(&k->reduced, rest, k->theta, &o, track_row, &u, &fail);
	ft_path_free(rest);
	if (st == FT_ESINGULAR || st == FT_EMAXITER) {  /* the locked arm cannot follow on */
		out->end = FT_TRACK_SINGULAR;
		out->t = fail.t;
	} else if (st == FT_EDOM && fail.lost == FT_SIM_LIMIT) {
		out->end = FT_TRACK_LIMIT;
		out->t = fail.t;
		st = FT_OK;
	}
	return st == FT_ENOMEM ? st : FT_OK;
}
