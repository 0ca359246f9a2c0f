#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "ftanalyze/measure.h"
#include "ftanalyze/workspace.h"
#include "workspace_impl.h"

#define TWO_PI (2 * FT_PI)

static bool is_free(const ft_ranges *r, int j) { return r->hi[j] - r->lo[j] >= TWO_PI * (1 - 1e-15); }
static bool is_locked(const ft_ranges *r, int j) { return r->hi[j] == r->lo[j]; }

void ft_ranges_physical(const ft_chain *c, ft_ranges *r)
{
	for (int j = 0; j < c->n; j++) {
		r->lo[j] = c->limited[j] ? c->lo[j] : -FT_PI;
		r->hi[j] = c->limited[j] ? c->hi[j] : FT_PI;
	}
}

bool ft_ranges_inside(const ft_ranges *a, const ft_ranges *b, int n, int *joint)
{
	const double tol = 1e-12 * TWO_PI;

	for (int j = 0; j < n; j++) {
		if (is_free(b, j))
			continue;
		/* a's lower end turned into [b.lo - tol, b.lo - tol + 2 pi) */
		double lo = b->lo[j] - tol + fmod(fmod(a->lo[j] - b->lo[j] + tol, TWO_PI) + TWO_PI, TWO_PI);
		if (is_free(a, j) || lo + (a->hi[j] - a->lo[j]) > b->hi[j] + tol) {
			if (joint)
				*joint = j;
			return false;
		}
	}
	return true;
}

/* ---- the distance between two joints over a box: branch and bound ---- */

/* The chain from joint `from` to `to` with link `from` along the x axis:
 * g = |p_to|^2 at the angles th[from + 1 .. to - 1], and its derivatives in
 * the joints var[0..d-1]: d g / d theta_a = 2 p_to x p_a (p_a the position
 * of joint a), since d p_to / d theta_a is p_to - p_a turned by 90 degrees. */
struct dist {
	const double *l;
	int from, to, d;
	int var[FT_MAX_LINKS];
	double hb[FT_MAX_LINKS * FT_MAX_LINKS];  /* bounds on |d2 g / d theta_a d theta_b| */
	double hp[FT_MAX_LINKS * FT_MAX_LINKS];  /* bounds on |d2 p_to / d theta_a d theta_b| */
	double margin, pmargin;                 /* round-off in g and in p_to */
	double R[FT_MAX_LINKS + 1];             /* the links beyond each joint */
};

static void dist_positions(const struct dist *s, const double *th, double *px, double *py)
{
	double phi = 0;

	px[s->from] = py[s->from] = 0;
	for (int i = s->from; i < s->to; i++) {
		if (i > s->from)
			phi += th[i];
		px[i + 1] = px[i] + s->l[i] * cos(phi);
		py[i + 1] = py[i] + s->l[i] * sin(phi);
	}
}

/* g and its gradient from the joint positions. */
static double dist_grad(const struct dist *s, const double *px, const double *py, double *grad)
{
	double x = px[s->to], y = py[s->to];

	if (grad)
		for (int v = 0; v < s->d; v++) {
			int a = s->var[v];
			grad[v] = 2 * (x * py[a] - y * px[a]);
		}
	return x * x + y * y;
}

static double dist_eval(const struct dist *s, const double *th, double *grad)
{
	double px[FT_MAX_LINKS + 1], py[FT_MAX_LINKS + 1];

	dist_positions(s, th, px, py);
	return dist_grad(s, px, py, grad);
}

static void dist_setup(struct dist *s, const double *l, int from, int to, const ft_ranges *box)
{
	double R[FT_MAX_LINKS + 1] = {0}, L;

	s->l = l;
	s->from = from;
	s->to = to;
	s->d = 0;
	for (int a = from + 1; a < to; a++)
		if (!is_locked(box, a))
			s->var[s->d++] = a;
	for (int i = to - 1; i >= from; i--)
		R[i] = R[i + 1] + l[i];
	L = R[from];
	memcpy(s->R, R, sizeof s->R);
	/* d2 g = 2 (dp/da . dp/db + p . d2p/da db), |dp/da| <= R_a and
	 * |d2p/da db| <= R_max(a, b) */
	for (int u = 0; u < s->d; u++)
		for (int v = 0; v < s->d; v++) {
			int a = s->var[u], b = s->var[v];
			s->hb[u * s->d + v] = 2 * (R[a] * R[b] + L * R[a > b ? a : b]);
			s->hp[u * s->d + v] = R[a > b ? a : b];
		}
	s->margin = 8 * (to - from + 2) * DBL_EPSILON * L * L;
	s->pmargin = 8 * (to - from + 2) * DBL_EPSILON * L;
}

/* The rigid segments between the joints that are not locked: links start
 * .. end - 1 (the locked joints between at their angles), the vector
 * (x, y) from joint start to joint end with link start along x, and psi,
 * the angle of link end - 1 to link start.  Returns their count. */
struct seg {
	int start, end;
	double x, y, psi;
};

static int segments(const double *l, int from, int to, const ft_ranges *box, struct seg *sg)
{
	double vx = l[from], vy = 0, psi = 0;
	int start = from, ns = 0;

	for (int a = from + 1; a <= to; a++) {
		if (a < to && is_locked(box, a)) {
			psi += box->lo[a];
			vx += l[a] * cos(psi);
			vy += l[a] * sin(psi);
			continue;
		}
		sg[ns++] = (struct seg){start, a, vx, vy, psi};
		start = a;
		if (a < to) {
			vx = l[a];
			vy = 0;
			psi = 0;
		}
	}
	return ns;
}

/* The segments, m_s long, reach [max(0, 2 max m - sum m), sum m] with the
 * joints between them free: the closed form where they are (dist_closed),
 * else bounds (limits only narrow it). */
static void dist_free(const struct seg *sg, int ns, double *dmin, double *dmax)
{
	double sum = 0, big = 0;

	for (int k = 0; k < ns; k++) {
		double m = hypot(sg[k].x, sg[k].y);
		sum += m;
		big = fmax(big, m);
	}
	*dmax = sum;
	*dmin = fmax(0, 2 * big - sum);
}

static bool dist_closed(int from, int to, const ft_ranges *box, const struct seg *sg, int ns, double *dmin,
                        double *dmax)
{
	for (int a = from + 1; a < to; a++)
		if (!is_locked(box, a) && !is_free(box, a))
			return false;
	dist_free(sg, ns, dmin, dmax);
	return true;
}

/* The greatest distance in closed form where the joints that move can line
 * the rigid segments between them up: the triangle inequality bounds |p_to|
 * by the sum of the segments' lengths m_s, and it is reached when each
 * moving joint's range holds the angle that puts its segment in line with
 * the one before.  (A segment: the links from one moving joint to the next,
 * the locked joints between at their angles; none folded to length 0,
 * which unfold removes first.)  False, for the branch and bound, where some
 * range excludes that angle. */
static bool dist_aligned(const ft_ranges *box, const struct seg *sg, int ns, ft_span *dmax)
{
	double sum = 0, prev_dir = 0;

	for (int k = 0; k < ns; k++) {
		double dir = atan2(sg[k].y, sg[k].x);
		if (k > 0) {
			/* the angle of the joint between that turns this segment
			 * into line with the last: prev_dir = psi_prev + theta + dir */
			int a = sg[k].start;
			double w = fmin(box->hi[a] - box->lo[a], TWO_PI);
			double t = prev_dir - sg[k - 1].psi - dir - box->lo[a];
			t -= TWO_PI * floor(t / TWO_PI);
			if (!(t <= w + 1e-12 || t >= TWO_PI - 1e-12))
				return false;
		}
		sum += hypot(sg[k].x, sg[k].y);
		prev_dir = dir;
	}
	dmax->lo = dmax->hi = sum;
	return true;
}

/* From th (inside the box), Gauss-Newton steps th -= J^+ p_to, kept
 * inside the box: where the least distance is 0 it is then found to
 * round-off (the branch and bound alone would bound it only by
 * sqrt(margin)).  J is 2 x d, of rank 1 when d = 1; (J J^T)^+ is its
 * inverse at rank 2 and M / trace(M)^2 at rank 1.  px0, py0: the joint
 * positions at th.  Returns |p_to| at the end point, th updated. */
static double dist_zero(const struct dist *s, const ft_ranges *box, double *th, const double *px0, const double *py0)
{
	double px[FT_MAX_LINKS + 1], py[FT_MAX_LINKS + 1], t[FT_MAX_LINKS];

	memcpy(px, px0, sizeof px);
	memcpy(py, py0, sizeof py);
	double rho = hypot(px[s->to], py[s->to]);
	for (int it = 0; it < 12 && rho > 0; it++) {
		double x = px[s->to], y = py[s->to], a = 0, b = 0, c = 0, w0, w1;
		/* columns (-(y - y_a), x - x_a) */
		for (int v = 0; v < s->d; v++) {
			int j = s->var[v];
			double u0 = -(y - py[j]), u1 = x - px[j];
			a += u0 * u0;
			b += u0 * u1;
			c += u1 * u1;
		}
		double det = a * c - b * b, tr = a + c;
		if (!(tr > 0))
			break;
		if (det > 1e-20 * tr * tr) {
			w0 = (c * x - b * y) / det;
			w1 = (a * y - b * x) / det;
		} else {
			w0 = (a * x + b * y) / (tr * tr);
			w1 = (b * x + c * y) / (tr * tr);
		}
		/* the Gauss-Newton step, halved until it stays in the box and
		 * brings the end nearer */
		double qx[FT_MAX_LINKS + 1], qy[FT_MAX_LINKS + 1], r = INFINITY, lam = 1;
		for (int half = 0; half < 30; half++, lam /= 2) {
			bool inside = true;
			memcpy(t, th, sizeof t);
			for (int v = 0; v < s->d; v++) {
				int j = s->var[v];
				t[j] = th[j] - lam * (-(y - py[j]) * w0 + (x - px[j]) * w1);
				inside = inside && t[j] >= box->lo[j] &&
				         t[j] <= box->lo[j] + fmin(box->hi[j] - box->lo[j], TWO_PI);
			}
			if (!inside)
				continue;
			dist_positions(s, t, qx, qy);
			r = hypot(qx[s->to], qy[s->to]);
			if (r < rho)
				break;
		}
		if (!(r < rho))
			break;
		rho = r;
		memcpy(th, t, sizeof t);
		memcpy(px, qx, sizeof px);
		memcpy(py, qy, sizeof py);
	}
	return rho;
}

/* For the zonotope c + sum_a s_a g_a (|s_a| <= 1): sense -1, its distance
 * from the origin, by duality max(0, max over unit u of u.c - sum |u.g_a|);
 * sense +1, its greatest norm, max over u of u.c + sum |u.g_a|.  Between
 * the directions where some u.g_a changes sign either is u.w for one w,
 * greatest at w / |w| or at the arc's ends (workspace_impl.h). */
/* A monotone stand-in for the angle of (x, y), in [0, 4) (the "diamond
 * angle"): orders directions as atan2 would, without its cost. */
static double pseudo_angle(double x, double y)
{
	double t = x / (fabs(x) + fabs(y));

	return y >= 0 ? 1 - t : 3 + t;
}

double ft_ws_zonotope_extreme(double cx, double cy, const double *gx, const double *gy, int d, int sense)
{
	/* the unit normals +-perp(g_a) / |g_a|, sorted by angle: the arcs'
	 * ends (no trigonometry: this runs at every box of the branch and
	 * bounds, where atan2, cos and sin took a third of the time) */
	double ux[2 * FT_WS_ZONO_MAX], uy[2 * FT_WS_ZONO_MAX], key[2 * FT_WS_ZONO_MAX], best = 0;
	int na = 0;

	for (int a = 0; a < d; a++) {
		double n = hypot(gx[a], gy[a]);
		if (n == 0)
			continue;
		for (int sg = 1; sg >= -1; sg -= 2) {
			double x = -sg * gy[a] / n, y = sg * gx[a] / n, k = pseudo_angle(x, y);
			int j = na++;
			for (; j > 0 && key[j - 1] > k; j--) {  /* insertion: at most 2 FT_WS_ZONO_MAX */
				key[j] = key[j - 1];
				ux[j] = ux[j - 1];
				uy[j] = uy[j - 1];
			}
			key[j] = k;
			ux[j] = x;
			uy[j] = y;
		}
	}
	if (na == 0)
		return hypot(cx, cy);
	for (int i = 0; i < na; i++) {
		int i1 = i + 1 < na ? i + 1 : 0;
		double x0 = ux[i], y0 = uy[i], x1 = ux[i1], y1 = uy[i1];
		double cr = x0 * y1 - y0 * x1, dt = x0 * x1 + y0 * y1, mx, my;
		/* the arc's middle direction: the ends' sum (an arc under half
		 * the circle, of no length included), or the normal of a half
		 * circle (the generators all of one direction) */
		if (cr > 0 || dt > 0) {
			mx = x0 + x1;
			my = y0 + y1;
		} else {
			mx = -y0;
			my = x0;
		}
		double wx = cx, wy = cy;
		for (int a = 0; a < d; a++) {
			double sg = mx * gx[a] + my * gy[a] >= 0 ? 1 : -1;
			wx += sense * sg * gx[a];
			wy += sense * sg * gy[a];
		}
		/* u.w on the arc: at w / |w| if it lies inside, else at an end
		 * (the support function is continuous: the arc's far end is the
		 * next one's near end, with the same value there) */
		bool inside = x0 * wy - y0 * wx >= 0 && ((cr <= 0 && dt <= 0) || wx * y1 - wy * x1 >= 0);
		if (inside)
			best = fmax(best, hypot(wx, wy));
		best = fmax(best, x0 * wx + y0 * wy);
	}
	return best;
}

/* A second bound on max over the box of sense (g(c + s) - g(c)), from
 * g's own Hessian H at the centre and a bound on its third derivatives:
 * where the hb bound charges every second-order term at its worst, this
 * one is exact to third order, and so prunes the boxes about a maximum
 * inside the box or on a face.  With G = sense grad g, Q = sense H:
 * - the joints I whose one-dimensional maximum of G_v s + Q_vv s^2 / 2
 *   lies inside their side, and which make -Q_II positive definite, get
 *   the unconstrained maximum G_I^T (-Q_II)^-1 G_I / 2 (no less than the
 *   box's); the others B each their one-dimensional maximum;
 * - the cross terms between them, |Q_vw| h_v h_w;
 * - the third-order remainder, |d3 g / du dv dw| <= 2 (R_m(uv) R_w +
 *   R_m(uw) R_v + R_m(vw) R_u + L R_m(uvw)) (R_m: the links beyond the
 *   latest joint of them; d2 p = -(p - p_m), d3 p = -J (p - p_m)), summed
 *   in O(d) by prefix sums of h over the joints in order.
 * d2 g / da db = 2 ((p - p_a) . (p - p_b) - p . (p - p_m)). */
static double hess_bound(const struct dist *s, const double *px, const double *py, const double *grad,
                         const double *h, int sense)
{
	enum { IMAX = 12 };
	int d = s->d, in[FT_MAX_LINKS], ni = 0;
	double x = px[s->to], y = py[s->to], Q[FT_MAX_LINKS * FT_MAX_LINKS], one[FT_MAX_LINKS];
	double L = s->R[s->from], total = 0;

	for (int u = 0; u < d; u++)
		for (int v = u; v < d; v++) {
			int a = s->var[u], b = s->var[v];      /* a <= b: the later is b */
			double q = 2 * ((x - px[a]) * (x - px[b]) + (y - py[a]) * (y - py[b]) - x * (x - px[b]) -
			                y * (y - py[b]));
			Q[u * d + v] = Q[v * d + u] = sense * q;
		}
	/* each joint's own maximum, and which are inside */
	for (int v = 0; v < d; v++) {
		double G = sense * grad[v], q = Q[v * d + v];
		if (q < 0 && fabs(G) < -q * h[v]) {
			one[v] = G * G / (-2 * q);
			in[ni++] = v;
		} else {
			one[v] = fabs(G) * h[v] + 0.5 * q * h[v] * h[v];
		}
	}
	/* the inner ones together, where -Q_II is positive definite
	 * (Cholesky, with a margin on its pivots) */
	bool joint_in = false;
	if (ni >= 2 && ni <= IMAX) {
		double A[IMAX * IMAX], z[IMAX], big = 0;
		for (int i = 0; i < ni; i++) {
			for (int k = 0; k < ni; k++)
				A[i * ni + k] = -Q[in[i] * d + in[k]];
			big = fmax(big, A[i * ni + i]);
		}
		joint_in = true;
		for (int k = 0; k < ni && joint_in; k++) {
			for (int j = 0; j < k; j++)
				A[k * ni + k] -= A[k * ni + j] * A[k * ni + j];
			if (!(A[k * ni + k] > 1e-6 * big)) {
				joint_in = false;
				break;
			}
			A[k * ni + k] = sqrt(A[k * ni + k]);
			for (int i = k + 1; i < ni; i++) {
				for (int j = 0; j < k; j++)
					A[i * ni + k] -= A[i * ni + j] * A[k * ni + j];
				A[i * ni + k] /= A[k * ni + k];
			}
		}
		if (joint_in) {
			/* G^T A^-1 G = |L^-1 G|^2 */
			double qq = 0, sep = 0;
			for (int i = 0; i < ni; i++) {
				double t = sense * grad[in[i]];
				for (int j = 0; j < i; j++)
					t -= A[i * ni + j] * z[j];
				z[i] = t / A[i * ni + i];
				qq += z[i] * z[i];
			}
			/* kept only where it beats the separable bound */
			for (int i = 0; i < ni; i++) {
				sep += one[in[i]];
				for (int k = 0; k < ni; k++)
					if (k != i)
						sep += 0.5 * fabs(Q[in[i] * d + in[k]]) * h[in[i]] * h[in[k]];
			}
			qq = 0.5 * qq * (1 + 1e-6);
			joint_in = qq < sep;
			if (joint_in)
				total += qq;
		}
	}
	bool inner[FT_MAX_LINKS] = {false};
	if (joint_in)
		for (int i = 0; i < ni; i++)
			inner[in[i]] = true;
	for (int v = 0; v < d; v++) {
		if (!inner[v])
			total += one[v];
		for (int w = 0; w < d; w++)
			if (w != v && !(inner[v] && inner[w]))
				total += 0.5 * fabs(Q[v * d + w]) * h[v] * h[w];
	}
	/* the third order */
	double S = 0, q2 = 0, q3 = 0, rh = 0;
	for (int v = 0; v < d; v++) {
		double R = s->R[s->var[v]], S1 = S + h[v];
		q2 += R * (S1 * S1 - S * S);
		q3 += R * (S1 * S1 * S1 - S * S * S);
		rh += R * h[v];
		S = S1;
	}
	return total + (3 * q2 * rh + L * q3) / 3;
}

#define MAX_BOXES (1L << 16)
#define MAX_STEPS 400000L

/* max of sense * g over the box (sense +1: greatest, -1: least), as a
 * bracket [best found, least upper bound]; the bracket in distance is
 * narrowed to tol. */
static ft_status dist_bb(const struct dist *s, const ft_ranges *box, int sense, double tol, long max_steps, double *lo_f,
                         double *hi_f, double *argmin)
{
	int d = s->d;
	long cap = 256;         /* boxes allocated, doubled as needed up to MAX_BOXES */
	double *pool = malloc(sizeof(double) * 2 * (size_t)d * (size_t)cap + 1);
	ft_bb_node *heap = malloc(sizeof *heap * (size_t)cap);
	int *free_slot = malloc(sizeof(int) * (size_t)cap);
	long nh = 0, nfree = 0, used = 0, steps = 0;
	double th[FT_MAX_LINKS] = {0}, g[FT_MAX_LINKS], best = -INFINITY, floor_ub = -INFINITY;
	double best_rho = INFINITY;     /* least: the least |p_to| found, measured as such */
	ft_status st = FT_OK;

	if (!pool || !heap || !free_slot) {
		free(pool);
		free(heap);
		free(free_slot);
		return FT_ENOMEM;
	}
	for (int a = s->from + 1; a < s->to; a++)
		th[a] = box->lo[a];
	/* the root box */
	{
		double *c = pool, *h = pool + d;
		for (int v = 0; v < d; v++) {
			int a = s->var[v];
			double w = fmin(box->hi[a] - box->lo[a], TWO_PI);
			c[v] = box->lo[a] + w / 2;
			h[v] = w / 2;
		}
		used = 1;
		ft_bb_push(heap, &nh, (ft_bb_node){INFINITY, 0});
	}
	while (nh > 0) {
		ft_bb_node nd = ft_bb_pop(heap, &nh);
		double *c = pool + (size_t)nd.slot * 2 * (size_t)d, *h = c + d;
		/* stop when the bracket in distance is narrow enough */
		double ub = fmax(nd.ub, floor_ub);
		if (best > -INFINITY) {
			double a = sense > 0 ? sqrt(fmax(best, 0)) : sqrt(fmax(-ub, 0));
			double b = sense > 0 ? sqrt(fmax(ub, 0)) : best_rho;
			if (b - a <= tol || (sense < 0 && b <= tol)) {
				ft_bb_push(heap, &nh, nd);
				break;
			}
		}
		if (nd.ub <= best) {
			free_slot[nfree++] = nd.slot;
			continue;
		}
		if (++steps > max_steps) {
			ft_bb_push(heap, &nh, nd);
			st = FT_ELIMIT;
			break;
		}
		/* evaluate at the centre and at the corner the gradient points to;
		 * part[v] = sum_w hb[v][w] h[w], the second-order term's row, serves
		 * the bound and the choice of side to split */
		double px[FT_MAX_LINKS + 1], py[FT_MAX_LINKS + 1], part[FT_MAX_LINKS];
		for (int v = 0; v < d; v++)
			th[s->var[v]] = c[v];
		dist_positions(s, th, px, py);
		double f = sense * dist_grad(s, px, py, g), delta = s->margin;
		for (int v = 0; v < d; v++) {
			part[v] = 0;
			for (int w = 0; w < d; w++)
				part[v] += s->hb[v * d + w] * h[w];
			delta += h[v] * (fabs(g[v]) + 0.5 * part[v]);
		}
		if (f > best && sense < 0) {
			double r = dist_zero(s, box, th, px, py);
			if (argmin && r < best_rho)
				memcpy(argmin, th, sizeof th);
			best_rho = fmin(best_rho, r);
			best = fmax(best, -r * r);
		}
		best = fmax(best, f);
		for (int v = 0; v < d; v++)
			th[s->var[v]] = c[v] + (sense * g[v] >= 0 ? h[v] : -h[v]);
		best = fmax(best, sense * dist_eval(s, th, NULL));
		if (sense < 0)
			best_rho = fmin(best_rho, sqrt(fmax(-best, 0)));
		double bound = f + delta;
		if (d >= 3)     /* (in one or two dimensions it pruned no more than it cost) */
			bound = fmin(bound, f + s->margin + hess_bound(s, px, py, g, h, sense));
		if (sense < 0) {
			/* second order in the vector: p = p(c) + J s + r with
			 * |r| <= 1/2 sum h_a h_b R_max(a, b), so |p| >= dist(0,
			 * p(c) + J box) - |r| */
			double gx[FT_MAX_LINKS], gy[FT_MAX_LINKS], rr = 0, x = px[s->to], y = py[s->to];
			for (int v = 0; v < d; v++) {
				int a = s->var[v];
				gx[v] = -(y - py[a]) * h[v];
				gy[v] = (x - px[a]) * h[v];
				for (int w = 0; w < d; w++)
					rr += 0.5 * s->hp[v * d + w] * h[v] * h[w];
			}
			double z = ft_ws_zonotope_extreme(x, y, gx, gy, d, sense) - rr - s->pmargin;
			if (z > 0)
				bound = fmin(bound, -z * z);
			bound = fmin(bound, 0);         /* g >= 0 */
		}
		if (bound <= best) {
			free_slot[nfree++] = nd.slot;
			continue;
		}
		/* split the side that contributes most to the bound */
		int cut = -1;
		double most = -1;
		for (int v = 0; v < d; v++) {
			double share = h[v] * (fabs(g[v]) + part[v]);
			if (share > most && h[v] > 1e-15) {
				most = share;
				cut = v;
			}
		}
		if (cut < 0) {
			floor_ub = fmax(floor_ub, bound);   /* no narrower box to try */
			free_slot[nfree++] = nd.slot;
			continue;
		}
		int slot2;
		if (nfree == 0 && used == cap && cap < MAX_BOXES) {
			double *p2 = realloc(pool, sizeof(double) * 2 * (size_t)d * (size_t)cap * 2 + 1);
			if (p2)
				pool = p2;
			ft_bb_node *h2 = p2 ? realloc(heap, sizeof *heap * (size_t)cap * 2) : NULL;
			if (h2)
				heap = h2;
			int *f2 = h2 ? realloc(free_slot, sizeof(int) * (size_t)cap * 2) : NULL;
			if (f2)
				free_slot = f2;
			if (!f2) {
				st = FT_ENOMEM;
				break;
			}
			cap *= 2;
			c = pool + (size_t)nd.slot * 2 * (size_t)d;
			h = c + d;
		}
		if (nfree > 0)
			slot2 = free_slot[--nfree];
		else if (used < cap)
			slot2 = (int)used++;
		else {
			ft_bb_push(heap, &nh, (ft_bb_node){bound, nd.slot});
			st = FT_ELIMIT;
			break;
		}
		ft_bb_split(pool, d, nd.slot, slot2, cut);
		ft_bb_push(heap, &nh, (ft_bb_node){bound, nd.slot});
		ft_bb_push(heap, &nh, (ft_bb_node){bound, slot2});
	}
	double ub = floor_ub;
	for (long i = 0; i < nh; i++)
		ub = fmax(ub, heap[i].ub);
	if (sense < 0)
		ub = fmin(ub, 0);
	*lo_f = best;
	*hi_f = fmax(ub, best);
	if (sense < 0 && best_rho < INFINITY)
		*lo_f = -best_rho * best_rho;
	free(pool);
	free(heap);
	free(free_slot);
	return st;
}

/* The least and greatest distance from joint `from` to `to` over the box,
 * as brackets; either may be NULL, not wanted.  argmin (may be NULL):
 * where the search for the least distance found it, dmin->hi there to
 * round-off; untouched where a closed form gave it. */
/* The chain from..to without its folded segments (length 0 to round-off
 * between two moving joints: see dist_aligned): the joints on either side
 * of one become a joint whose range is the sum of theirs and of the bend
 * between (a folded first or last segment takes its joint with it: the
 * distance does not depend on it).  The two joints turn the rest as one,
 * so the branch and bound has no direction it cannot narrow.  Returns
 * false where nothing is folded; else the reduced chain's links in
 * c2->length[0 .. c2->n - 1], its box (joints 1 ..) and *zero, the folded
 * lengths, which the distances may differ by. */
static bool unfold(const double *l, int from, int to, const ft_ranges *box, const struct seg *sg, int ns, ft_chain *c2,
                   ft_ranges *b2, double *zero)
{
	int m = 0;
	double L = 0, t_lo = 0, t_w = 0;
	bool any = false, first = true;

	for (int i = from; i < to; i++)
		L += l[i];
	*zero = 0;
	for (int k = 0; k < ns; k++) {
		int a = sg[k].start;
		if (k > 0 && !first) {          /* the joint before the segment */
			t_lo += box->lo[a];
			t_w += fmin(box->hi[a] - box->lo[a], TWO_PI);
		}
		double len = hypot(sg[k].x, sg[k].y);
		if (len <= 1e-12 * L) {
			any = true;
			*zero += len;
			if (!first)
				t_lo += sg[k].psi;
			else
				t_lo = t_w = 0; /* a folded first segment: its joint does not count */
			continue;
		}
		if (!first) {
			/* the joint before it: the sum of the ranges crossed */
			b2->lo[m] = t_lo;
			b2->hi[m] = t_w >= TWO_PI ? t_lo + TWO_PI : t_lo + t_w;
		}
		for (int i = a; i < sg[k].end; i++) {
			if (i > a)
				b2->lo[m] = b2->hi[m] = box->lo[i];
			c2->length[m++] = l[i];
		}
		first = false;
		t_lo = t_w = 0;
	}
	c2->n = m;
	return any;
}

static ft_status distance_tol(const ft_chain *c, int from, int to, const ft_ranges *box, double tol, ft_span *dmin,
                              ft_span *dmax, bool *exact, double *argmin)
{
	double a, b, L = 0;

	for (int i = from; i < to; i++)
		L += c->length[i];
	/* the segments, once for the closed forms, unfold and the bounds */
	struct seg sg[FT_MAX_LINKS];
	int ns = segments(c->length, from, to, box, sg);
	ft_chain c2;
	ft_ranges b2;
	double zero;
	if (unfold(c->length, from, to, box, sg, ns, &c2, &b2, &zero)) {
		ft_status st = FT_OK;
		ft_span mn = {0, 0}, mx = {0, 0};
		if (c2.n > 0)
			st = distance_tol(&c2, 0, c2.n, &b2, tol * L / ft_chain_reach(&c2), &mn, &mx, exact, NULL);
		if (st == FT_ENOMEM)
			return st;
		*exact = *exact && zero == 0;
		if (dmin) {
			dmin->lo = fmax(mn.lo - zero, 0);
			dmin->hi = mn.hi + zero;
		}
		if (dmax) {
			dmax->lo = fmax(mx.lo - zero, 0);
			dmax->hi = mx.hi + zero;
		}
		return st;
	}
	if (dist_closed(from, to, box, sg, ns, &a, &b)) {
		/* exact to round-off: a degenerate bracket */
		if (dmin)
			dmin->lo = dmin->hi = a;
		if (dmax)
			dmax->lo = dmax->hi = b;
		*exact = true;
		return FT_OK;
	}
	struct dist s;
	double lo, hi;
	dist_setup(&s, c->length, from, to, box);
	*exact = false;
	/* the optimizer's coarse tolerance comes with a smaller budget: its
	 * trial limits need the area roughly, the result is evaluated again */
	long steps = tol > 1e-9 ? MAX_STEPS / 200 : MAX_STEPS;
	ft_status st1 = FT_OK, st2 = FT_OK;
	if (dmax && !dist_aligned(box, sg, ns, dmax)) {
		st1 = dist_bb(&s, box, 1, tol * L, steps, &lo, &hi, NULL);
		if (st1 == FT_ENOMEM)
			return st1;
		dmax->lo = sqrt(fmax(lo, 0));
		dmax->hi = sqrt(fmax(hi, 0));
	}
	if (dmin) {
		st2 = dist_bb(&s, box, -1, tol * L, steps, &lo, &hi, argmin);
		if (st2 == FT_ENOMEM)
			return st2;
		dmin->lo = sqrt(fmax(-hi, 0));
		dmin->hi = sqrt(fmax(-lo, 0));
	}
	/* a search stopped at its budget may bound less well than the free
	 * segments do (on 8 links it gave a greatest distance above the
	 * reach) */
	dist_free(sg, ns, &a, &b);
	a *= 1 - 8 * (to - from + 2) * DBL_EPSILON;     /* (their round-off) */
	b *= 1 + 8 * (to - from + 2) * DBL_EPSILON;
	if (dmax && b < dmax->hi)
		dmax->hi = fmax(b, dmax->lo);
	if (dmin && a > dmin->lo)
		dmin->lo = fmin(a, dmin->hi);
	return st1 ? st1 : st2;
}

#define TOL 1e-10

ft_status ft_ws_distance(const ft_chain *c, int from, int to, const ft_ranges *box, ft_span *dmin, ft_span *dmax,
                         bool *exact)
{
	if (from < 0 || to > c->n || from >= to)
		return FT_EINVAL;
	return distance_tol(c, from, to, box, TOL, dmin, dmax, exact, NULL);
}

/* ---- the extremes over lock angles ---- */

/* Over the chain from..to with the joints in mask locked anywhere in art
 * and the others in phys: the greatest least distance and the least
 * greatest one, max_alpha dmin(alpha) and min_alpha dmax(alpha). */
struct ext {
	const ft_chain *c;
	int from, to;
	unsigned mask;
	const ft_ranges *art, *phys;
	double tol;
	struct memo **memo;     /* the failure set's, in ft_ws_cache; may be NULL */
};

/* Interval arithmetic for max(0, 2 max m - sum m) over segments with
 * lengths m[s] in [lo, hi]. */
static void least_of_segments(int ns, const ft_span *m, ft_span *out)
{
	out->lo = 0;
	out->hi = 0;
	for (int s = 0; s < ns; s++) {
		double lo = m[s].lo, hi = m[s].hi;
		for (int t = 0; t < ns; t++)
			if (t != s) {
				lo -= m[t].hi;
				hi -= m[t].lo;
			}
		out->lo = fmax(out->lo, lo);
		out->hi = fmax(out->hi, hi);
	}
}

/* Every joint not locked is free: the segments between free joints are
 * independent, sum m is least at each segment's least length, and
 * max(0, 2 max m - sum m) is convex in m, so greatest at a corner of the
 * box of segment lengths. */
static ft_status ext_segments(const struct ext *x, ft_span *maxmin, ft_span *minmax, bool *exact)
{
	int start[FT_MAX_LINKS + 1], ns = 0;
	ft_span len[FT_MAX_LINKS][2];     /* least and greatest length of each segment */
	ft_ranges box = *x->phys;
	ft_status st = FT_OK;

	*exact = true;
	for (int j = 0; j < x->c->n; j++)
		if (x->mask >> j & 1) {
			box.lo[j] = x->art->lo[j];
			box.hi[j] = x->art->hi[j];
		}
	start[ns++] = x->from;
	for (int a = x->from + 1; a < x->to; a++)
		if (!(x->mask >> a & 1))
			start[ns++] = a;
	start[ns] = x->to;
	for (int s = 0; s < ns; s++) {
		bool ex;
		ft_status t = distance_tol(x->c, start[s], start[s + 1], &box, x->tol, &len[s][0], &len[s][1], &ex, NULL);
		if (t == FT_ENOMEM)
			return t;
		if (t)
			st = t;
		*exact = *exact && ex;
	}
	minmax->lo = minmax->hi = 0;
	for (int s = 0; s < ns; s++) {
		minmax->lo += len[s][0].lo;
		minmax->hi += len[s][0].hi;
	}
	maxmin->lo = maxmin->hi = 0;
	if (ns > 20)
		return FT_ELIMIT;
	for (long corner = 0; corner < 1L << ns; corner++) {
		ft_span m[FT_MAX_LINKS], v;
		for (int s = 0; s < ns; s++)
			m[s] = len[s][corner >> s & 1];
		least_of_segments(ns, m, &v);
		maxmin->lo = fmax(maxmin->lo, v.lo);
		maxmin->hi = fmax(maxmin->hi, v.hi);
	}
	return st;
}

/* Whether the chain from..to comes back to joint `from` (distance 0) at
 * every lock angle of a box: joints var[0..d-1] locked within h[v] of
 * box->lo (where box locks them), the other joints in the box.  th: a
 * configuration of the box (the lock joints at its centre) with the end
 * near joint `from`.  A proof by Banach's fixed point theorem: with J0 the
 * 2 x m Jacobian of p_to in the m moving joints at th, of full rank, and
 * at each lock angle alpha, G(w) = w - p(alpha, th + J0^+ w) contracts the
 * disc |w| <= r into itself, so p = 0 at its fixed point, inside the
 * joints' ranges.  The bounds: |d2 p / du dv| <= R_max(u, v) (the links
 * beyond the later joint), so |dp/d alpha_v| <= R_v and |G(0)| <= e =
 * |p(th)| + sum R_v h_v; |DG| = |(J0 - J) J0^+| <= |J - J0|_F / sigma_min
 * = q, the columns' change from the angles' change (|dtheta_u| <= n_u r,
 * n_u the norm of J0^+'s row u).  With r = 2 e, q <= 1/2 suffices. */
bool ft_ws_zero_everywhere(const double *l, int from, int to, const ft_ranges *box, const int *var, int d,
                           const double *h, const double *th)
{
	double px[FT_MAX_LINKS + 1], py[FT_MAX_LINKS + 1], R[FT_MAX_LINKS + 1] = {0}, phi = 0;
	double jx[FT_MAX_LINKS], jy[FT_MAX_LINKS], nu[FT_MAX_LINKS];
	int mv[FT_MAX_LINKS], m = 0;

	for (int i = to - 1; i >= from; i--)
		R[i] = R[i + 1] + l[i];
	px[from] = py[from] = 0;
	for (int i = from; i < to; i++) {
		if (i > from)
			phi += th[i];
		px[i + 1] = px[i] + l[i] * cos(phi);
		py[i + 1] = py[i] + l[i] * sin(phi);
	}
	double x = px[to], y = py[to], L = R[from], a = 0, b = 0, c = 0;
	for (int u = from + 1; u < to; u++)
		if (!is_locked(box, u)) {
			jx[m] = -(y - py[u]);
			jy[m] = x - px[u];
			a += jx[m] * jx[m];
			b += jx[m] * jy[m];
			c += jy[m] * jy[m];
			mv[m++] = u;
		}
	/* A = J0 J0^T: its least eigenvalue, sigma_min^2 */
	double det = a * c - b * b, lmax = 0.5 * (a + c + hypot(a - c, 2 * b));
	if (m < 2 || !(det > 1e-12 * L * L * L * L))
		return false;
	double lmin = det / lmax, beta = (1 + 1e-9) / sqrt(lmin);
	/* the rows of J0^+ = J0^T A^-1 */
	for (int k = 0; k < m; k++)
		nu[k] = hypot(c * jx[k] - b * jy[k], a * jy[k] - b * jx[k]) / det * (1 + 1e-9);
	double round = 8 * (to - from + 2) * DBL_EPSILON * L, e = hypot(x, y) + round;
	for (int v = 0; v < d; v++)
		e += R[var[v]] * h[v];
	double r = 2 * e, sq = 0;
	for (int k = 0; k < m; k++) {
		int u = mv[k];
		double cu = 0;
		for (int k2 = 0; k2 < m; k2++)
			cu += R[u > mv[k2] ? u : mv[k2]] * nu[k2] * r;
		for (int v = 0; v < d; v++)
			cu += R[u > var[v] ? u : var[v]] * h[v];
		sq += cu * cu;
	}
	double q = beta * (sqrt(sq) + round * m);
	if (!(q <= 0.5))
		return false;
	for (int k = 0; k < m; k++) {
		int u = mv[k];
		if (!is_free(box, u) && !(th[u] - nu[k] * r >= box->lo[u] && th[u] + nu[k] * r <= box->hi[u]))
			return false;
	}
	return true;
}

/* The distances at lock angles already met, for ext_nested: its search
 * runs on the same tree of lock-angle boxes whatever the artificial range
 * (the tree of the physical one), so the optimizer's trials, which move
 * the range a little, meet the same box centres again.  One per failure
 * set and thread (in ft_ws_cache); an open-addressing hash table keyed by
 * the centre's bits, cleared when full or when the tolerance changes.
 * Written here: neither GSL nor libc has a hash table of doubles. */
struct memo {
	double tol;
	int d, nth;             /* key length; the chain's angles kept */
	long cap, count;
	unsigned char *flag;    /* per slot: MEMO_* bits */
	double *data;           /* per slot: key[d], dmin lo hi, dmax lo hi, th[nth] */
};

/* (MEMO_ZERO*: ft_ws_zero_everywhere on the tree's box about the centre,
 * tried and held; a centre belongs to one box of the tree) */
enum {
	MEMO_USED = 1, MEMO_MIN = 2, MEMO_MAX = 4, MEMO_ARG = 8, MEMO_MIN_LIMIT = 16, MEMO_MAX_LIMIT = 32,
	MEMO_ZERO_TRIED = 64, MEMO_ZERO = 128
};
#define MEMO_MAX_CAP (1L << 15)

static void memo_free(struct memo *m)
{
	if (m) {
		free(m->flag);
		free(m->data);
		free(m);
	}
}

static int memo_stride(const struct memo *m) { return m->d + 4 + m->nth; }

static unsigned long memo_hash(const double *key, int d)
{
	unsigned long h = 0x9e3779b97f4a7c15ul;

	for (int v = 0; v < d; v++) {
		unsigned long b;
		memcpy(&b, &key[v], sizeof b);
		h ^= b + 0x9e3779b97f4a7c15ul + (h << 6) + (h >> 2);
		h *= 0xbf58476d1ce4e5b9ul;
		h ^= h >> 31;
	}
	return h;
}

/* The slot of key: where it is, or the empty one where it goes; -1 if the
 * table has no room (then nothing is kept). */
static long memo_slot(struct memo *m, const double *key)
{
	if (m->count * 10 >= m->cap * 7) {
		long cap = m->cap < MEMO_MAX_CAP ? m->cap * 2 : m->cap;
		unsigned char *f = calloc((size_t)cap, 1);
		double *dt = malloc(sizeof(double) * (size_t)cap * (size_t)memo_stride(m));
		if (!f || !dt) {
			free(f);
			free(dt);
			return -1;
		}
		long count = 0;
		int st = memo_stride(m);
		if (cap > m->cap)       /* grown: the entries move; at the cap: cleared */
			for (long i = 0; i < m->cap; i++) {
				if (!(m->flag[i] & MEMO_USED))
					continue;
				long k = (long)(memo_hash(m->data + i * st, m->d) & (unsigned long)(cap - 1));
				while (f[k])
					k = (k + 1) & (cap - 1);
				f[k] = m->flag[i];
				memcpy(dt + k * st, m->data + i * st, sizeof(double) * (size_t)st);
				count++;
			}
		free(m->flag);
		free(m->data);
		m->flag = f;
		m->data = dt;
		m->cap = cap;
		m->count = count;
	}
	long k = (long)(memo_hash(key, m->d) & (unsigned long)(m->cap - 1));
	while (m->flag[k] & MEMO_USED) {
		if (!memcmp(m->data + k * memo_stride(m), key, sizeof(double) * (size_t)m->d))
			return k;
		k = (k + 1) & (m->cap - 1);
	}
	return k;
}

/* A memo for ext_nested on x (d lock angles), made or reset as needed; NULL
 * without one (out of memory: the search runs without). */
static struct memo *memo_for(struct memo **mp, int d, int nth, double tol)
{
	struct memo *m = *mp;

	if (m && (m->d != d || m->nth != nth || m->tol != tol)) {
		memo_free(m);
		m = *mp = NULL;
	}
	if (!m) {
		m = calloc(1, sizeof *m);
		if (!m)
			return NULL;
		m->d = d;
		m->nth = nth;
		m->tol = tol;
		m->cap = 256;
		m->flag = calloc((size_t)m->cap, 1);
		m->data = malloc(sizeof(double) * (size_t)m->cap * (size_t)memo_stride(m));
		if (!m->flag || !m->data) {
			memo_free(m);
			return NULL;
		}
		*mp = m;
	}
	return m;
}

/* The least (want_min) or greatest distance of x's chain with its lock
 * joints var[0..d-1] at alpha, through the memo (may be NULL); th: the
 * least one's argmin, th[x->from] NaN where there is none; *where: the
 * memo's slot, -1 for none. */
static ft_status nested_at(const struct ext *x, struct memo *m, ft_ranges *box, const int *var, int d,
                           const double *alpha, bool want_min, ft_span *val, double *th, long *where)
{
	int from = x->from, nth = x->to - from - 1;
	long k = -1;
	double *slot = NULL;

	th[from] = NAN;
	*where = -1;
	if (m && (k = memo_slot(m, alpha)) >= 0) {
		*where = k;
		slot = m->data + k * memo_stride(m);
		unsigned char f = m->flag[k];
		if (f & (want_min ? MEMO_MIN : MEMO_MAX)) {
			val->lo = slot[m->d + (want_min ? 0 : 2)];
			val->hi = slot[m->d + (want_min ? 1 : 3)];
			if (want_min && (f & MEMO_ARG)) {
				memcpy(th + from + 1, slot + m->d + 4, sizeof(double) * (size_t)nth);
				th[from] = 0;
			}
			return f & (want_min ? MEMO_MIN_LIMIT : MEMO_MAX_LIMIT) ? FT_ELIMIT : FT_OK;
		}
	}
	bool ex;
	for (int v = 0; v < d; v++)
		box->lo[var[v]] = box->hi[var[v]] = alpha[v];
	ft_status st = distance_tol(x->c, from, x->to, box, x->tol, want_min ? val : NULL, want_min ? NULL : val, &ex,
	                            want_min ? th : NULL);
	if (st == FT_ENOMEM || !slot)
		return st;
	if (!(m->flag[k] & MEMO_USED)) {
		m->count++;
		memcpy(slot, alpha, sizeof(double) * (size_t)d);
	}
	m->flag[k] |= MEMO_USED | (want_min ? MEMO_MIN : MEMO_MAX);
	if (st)
		m->flag[k] |= want_min ? MEMO_MIN_LIMIT : MEMO_MAX_LIMIT;
	slot[m->d + (want_min ? 0 : 2)] = val->lo;
	slot[m->d + (want_min ? 1 : 3)] = val->hi;
	if (want_min && !isnan(th[from])) {
		memcpy(slot + m->d + 4, th + from + 1, sizeof(double) * (size_t)nth);
		m->flag[k] |= MEMO_ARG;
	}
	return st;
}

/* Some joint not locked has a physical limit: a Lipschitz branch and bound
 * over the lock angles, each distance moving at most R_a |d alpha_a| (R_a
 * the links beyond joint a), the inner extremes from the distance searches.
 * Its boxes are those of the lock joints' physical ranges halved again and
 * again (the same tree for every artificial range: see struct memo); a box
 * counts while it meets the artificial ranges, and its centre's value
 * counts toward the best only inside them (the ranges' corners too). */
static bool query_meets(int d, const double *cc, const double *h, const double *ql, const double *qw,
                        const double *per)
{
	for (int v = 0; v < d; v++) {
		double t = cc[v] - ql[v], t2 = t + per[v];
		if (!(t + h[v] >= 0 && t - h[v] <= qw[v]) && !(per[v] > 0 && t2 + h[v] >= 0 && t2 - h[v] <= qw[v]))
			return false;
	}
	return true;
}

static ft_status ext_nested(const struct ext *x, ft_span *maxmin, ft_span *minmax)
{
	enum { CAP = 4096 };
	int var[FT_MAX_LINKS], d = 0;
	double R[FT_MAX_LINKS + 1] = {0}, ql[FT_MAX_LINKS], qw[FT_MAX_LINKS], per[FT_MAX_LINKS];
	const ft_chain *c = x->c;
	ft_ranges box = *x->phys;
	ft_status st = FT_OK;

	for (int i = x->to - 1; i >= x->from; i--)
		R[i] = R[i + 1] + c->length[i];
	for (int j = x->from + 1; j < x->to; j++)
		if (x->mask >> j & 1) {
			if (is_locked(x->art, j))
				box.lo[j] = box.hi[j] = x->art->lo[j];
			else
				var[d++] = j;
		}
	if (d == 0) {
		bool ex;
		return distance_tol(c, x->from, x->to, &box, x->tol, maxmin, minmax, &ex, NULL);
	}
	/* the query, each lock joint's artificial range [ql, ql + qw], moved
	 * by whole turns to start in the tree's root, the physical range
	 * [lo, lo + min(width, 2 pi)]; per: 2 pi where the joint turns freely
	 * (the query may then run past the root's end and on from its start),
	 * else 0 */
	for (int v = 0; v < d; v++) {
		int a = var[v];
		double plo = x->phys->lo[a];
		qw[v] = fmin(x->art->hi[a] - x->art->lo[a], TWO_PI);
		per[v] = is_free(x->phys, a) ? TWO_PI : 0;
		ql[v] = x->art->lo[a];
		if (per[v] > 0)
			ql[v] = plo + (ql[v] - plo - TWO_PI * floor((ql[v] - plo) / TWO_PI));
		else if (ql[v] < plo - 1e-9 || ql[v] > plo + TWO_PI - 1e-9)
			/* inside the physical range up to whole turns (ft_ranges_inside) */
			ql[v] -= TWO_PI * floor((ql[v] - plo + 1e-9) / TWO_PI);
	}
	struct memo *m = x->memo ? memo_for(x->memo, d, x->to - x->from - 1, x->tol) : NULL;
	/* two searches: sense 0 for max dmin, 1 for min dmax (as max of -dmax) */
	double *pool = malloc(sizeof(double) * 2 * (size_t)d * CAP);
	ft_bb_node *heap = malloc(sizeof *heap * CAP);
	if (!pool || !heap)
		st = FT_ENOMEM;
	for (int sense = 0; sense < 2 && st != FT_ENOMEM; sense++) {
		long nh = 0, used = 1, steps = 0;
		double best = -INFINITY, th[FT_MAX_LINKS];
		ft_span val;
		/* the best to start: the query's corners (up to 8), or its centre */
		int nc = d <= 3 ? 1 << d : 1;
		for (int k = 0; k < nc; k++) {
			double al[FT_MAX_LINKS];
			for (int v = 0; v < d; v++)
				al[v] = ql[v] + (d <= 3 ? (k >> v & 1) * qw[v] : qw[v] / 2);
			long where;
			ft_status t = nested_at(x, NULL, &box, var, d, al, !sense, &val, th, &where);
			if (t)
				st = t;
			if (t == FT_ENOMEM)
				break;
			best = fmax(best, sense ? -val.hi : val.lo);
		}
		for (int v = 0; v < d; v++) {
			int a = var[v];
			double w = fmin(x->phys->hi[a] - x->phys->lo[a], TWO_PI);
			pool[v] = x->phys->lo[a] + w / 2;
			pool[d + v] = w / 2;
		}
		ft_bb_push(heap, &nh, (ft_bb_node){INFINITY, 0});
		while (nh > 0 && st != FT_ENOMEM) {
			ft_bb_node nd = ft_bb_pop(heap, &nh);
			double *cc = pool + (size_t)nd.slot * 2 * (size_t)d, *h = cc + d;
			if (nd.ub - best <= 10 * x->tol * R[x->from]) {
				ft_bb_push(heap, &nh, nd);
				break;
			}
			/* the centre counts toward the best only inside the query */
			bool inside = true;
			for (int v = 0; v < d; v++) {
				double t = cc[v] - ql[v], t2 = t + per[v];
				inside = inside && ((t >= 0 && t <= qw[v]) || (per[v] > 0 && t2 >= 0 && t2 <= qw[v]));
			}
			if (++steps > CAP / 2 || used >= CAP) {
				ft_bb_push(heap, &nh, nd);
				st = FT_ELIMIT;
				break;
			}
			long where;
			ft_status t = nested_at(x, m, &box, var, d, cc, !sense, &val, th, &where);
			if (t)
				st = t;
			if (t == FT_ENOMEM)
				break;
			double val_lo = sense ? -val.hi : val.lo, val_hi = sense ? -val.lo : val.hi;
			double lip = 0;
			int cut = -1;
			for (int v = 0; v < d; v++) {
				lip += R[var[v]] * h[v];
				if (cut < 0 || R[var[v]] * h[v] > R[var[cut]] * h[cut])
					cut = v;
			}
			if (inside)
				best = fmax(best, val_lo);
			double bound = val_hi + lip;
			/* the least distance 0 all over the box: max dmin there is 0 */
			if (!sense && val.lo == 0 && !isnan(th[x->from])) {
				unsigned char *f = where >= 0 ? &m->flag[where] : NULL;
				if (!f || !(*f & MEMO_ZERO_TRIED)) {
					for (int v = 0; v < d; v++)
						box.lo[var[v]] = box.hi[var[v]] = cc[v];
					bool z = ft_ws_zero_everywhere(c->length, x->from, x->to, &box, var, d, h, th);
					if (f)
						*f |= MEMO_ZERO_TRIED | (z ? MEMO_ZERO : 0);
					if (z)
						bound = 0;
				} else if (*f & MEMO_ZERO) {
					bound = 0;
				}
			}
			if (bound <= best)
				continue;
			/* the halves that meet the query */
			int s2 = (int)used++;
			ft_bb_split(pool, d, nd.slot, s2, cut);
			for (int k = 0; k < 2; k++) {
				int sl = k ? s2 : nd.slot;
				double *c2 = pool + (size_t)sl * 2 * (size_t)d;
				if (query_meets(d, c2, c2 + d, ql, qw, per))
					ft_bb_push(heap, &nh, (ft_bb_node){bound, sl});
			}
		}
		double ub = best;
		for (long i = 0; i < nh; i++)
			ub = fmax(ub, heap[i].ub);
		if (sense == 0) {
			maxmin->lo = fmax(best, 0);
			maxmin->hi = fmax(ub, 0);
		} else {
			minmax->lo = -ub;
			minmax->hi = -best;
		}
	}
	free(pool);
	free(heap);
	return st;
}

static ft_status extremes(const struct ext *x, ft_span *maxmin, ft_span *minmax, bool *exact)
{
	for (int a = x->from + 1; a < x->to; a++)
		if (!(x->mask >> a & 1) && !is_free(x->phys, a)) {
			*exact = false;
			return ext_nested(x, maxmin, minmax);
		}
	return ext_segments(x, maxmin, minmax, exact);
}

/* ---- sets of radii: a lower set (inside the true one) and an upper set ---- */

struct rset {
	int n;
	double lo[FT_WS_MAX_ANNULI], hi[FT_WS_MAX_ANNULI];
	double env_lo, env_hi;  /* the greatest lower and least upper bound applied, holes aside */
};

#define RSET_ALL {1, {0}, {INFINITY}, 0, INFINITY}

static void rset_clip(struct rset *s, double a, double b)
{
	int k = 0;

	s->env_lo = fmax(s->env_lo, a);
	s->env_hi = fmin(s->env_hi, b);
	for (int i = 0; i < s->n; i++) {
		double lo = fmax(s->lo[i], a), hi = fmin(s->hi[i], b);
		if (lo <= hi) {
			s->lo[k] = lo;
			s->hi[k++] = hi;
		}
	}
	s->n = k;
}

/* remove the open interval (a, b) */
static void rset_cut(struct rset *s, double a, double b)
{
	struct rset t = {0, {0}, {0}, s->env_lo, s->env_hi};
	if (!(a < b))
		return;
	for (int i = 0; i < s->n; i++) {
		if (s->hi[i] <= a || s->lo[i] >= b) {
			t.lo[t.n] = s->lo[i];
			t.hi[t.n++] = s->hi[i];
			continue;
		}
		if (s->lo[i] <= a && t.n < FT_WS_MAX_ANNULI) {
			t.lo[t.n] = s->lo[i];
			t.hi[t.n++] = a;
		}
		if (s->hi[i] >= b && t.n < FT_WS_MAX_ANNULI) {
			t.lo[t.n] = b;
			t.hi[t.n++] = s->hi[i];
		}
	}
	*s = t;
}

/* s = s and t */
static void rset_and(struct rset *s, const struct rset *t)
{
	struct rset u = {0, {0}, {0}, fmax(s->env_lo, t->env_lo), fmin(s->env_hi, t->env_hi)};
	for (int i = 0; i < s->n; i++)
		for (int k = 0; k < t->n; k++) {
			double lo = fmax(s->lo[i], t->lo[k]), hi = fmin(s->hi[i], t->hi[k]);
			if (lo <= hi && u.n < FT_WS_MAX_ANNULI) {
				u.lo[u.n] = lo;
				u.hi[u.n++] = hi;
			}
		}
	*s = u;
}

static double rset_area(const struct rset *s)
{
	double a = 0;
	for (int i = 0; i < s->n; i++)
		a += (s->hi[i] - s->lo[i]) * (s->hi[i] + s->lo[i]);
	return FT_PI * a;
}

/* the set with r in [a, b], both brackets */
static void both_clip(struct rset *in, struct rset *out, ft_span a, ft_span b)
{
	rset_clip(in, a.hi, b.lo);
	rset_clip(out, a.lo, b.hi);
}

static void to_set(const struct rset *in, const struct rset *out, double cx, double cy, bool exact, ft_ws_set *o)
{
	memset(o, 0, sizeof *o);
	o->count = out->n;
	o->exact = exact;
	o->paired = in->n == out->n;
	for (int i = 0; i < out->n; i++) {
		o->a[i].cx = cx;
		o->a[i].cy = cy;
		o->a[i].rin.lo = out->lo[i];
		o->a[i].rout.hi = out->hi[i];
		o->a[i].rin.hi = o->paired ? in->lo[i] : out->lo[i];
		o->a[i].rout.lo = o->paired ? in->hi[i] : out->hi[i];
	}
	o->area.lo = rset_area(in);
	o->area.hi = fmax(rset_area(out), o->area.lo);
	o->slack = FT_PI * (in->env_hi - in->env_lo) * (fabs(in->env_hi) + fabs(in->env_lo));
}

static ft_status base_free(const ft_chain *c, const ft_ranges *art, ft_ws_why *why, int *joint)
{
	if (c->limited[0] || (art && !is_free(art, 0))) {
		*why = FT_WS_BASE_LIMITED;
		*joint = 0;
		return FT_EINVAL;
	}
	return FT_OK;
}

ft_status ft_ws_reachable(const ft_chain *c, const ft_ranges *r, ft_ws_set *out, ft_ws_why *why, int *joint)
{
	ft_span dmin, dmax;
	bool exact;
	ft_status st;
	ft_ranges phys;

	*why = FT_WS_OK;
	if ((st = base_free(c, r, why, joint)))
		return st;
	ft_ranges_physical(c, &phys);
	if (!ft_ranges_inside(r, &phys, c->n, joint))
		return *why = FT_WS_OUTSIDE, FT_EINVAL;
	st = ft_ws_distance(c, 0, c->n, r, &dmin, &dmax, &exact);
	if (st == FT_ENOMEM)
		return st;
	struct rset in = RSET_ALL, o = in;
	both_clip(&in, &o, dmin, dmax);
	to_set(&in, &o, 0, 0, exact, out);
	return st;
}

static int first_free_after(unsigned mask, int n)
{
	for (int j = 0; j < n; j++)
		if (!(mask >> j & 1))
			return j;
	return n;
}

ft_status ft_ws_lock_box(const ft_chain *c, int k, const int *lock, const double *angles, ft_ranges *box,
                         unsigned *mask, ft_ws_why *why, int *joint)
{
	ft_ranges_physical(c, box);
	*mask = 0;
	for (int i = 0; i < k; i++) {
		if (lock[i] < 0 || lock[i] >= c->n || (*mask >> lock[i] & 1))
			return FT_EINVAL;
		*mask |= 1u << lock[i];
		box->lo[lock[i]] = box->hi[lock[i]] = angles[i];
		if (!ft_chain_joint_within(c, lock[i], angles[i]))
			return *why = FT_WS_OUTSIDE, *joint = lock[i], FT_EINVAL;
	}
	if (k < 1 || k > c->n - 2)
		return *why = FT_WS_K_RANGE, FT_EINVAL;
	return FT_OK;
}

ft_status ft_ws_locked(const ft_chain *c, int k, const int *lock, const double *angles, ft_ws_set *out,
                       ft_ws_why *why, int *joint)
{
	ft_ranges box;
	unsigned mask = 0;
	ft_status st;

	*why = FT_WS_OK;
	if ((st = ft_ws_lock_box(c, k, lock, angles, &box, &mask, why, joint)))
		return st;
	int from = 0;
	double cx = 0, cy = 0;
	if (mask & 1) {
		from = first_free_after(mask, c->n);
		if (c->limited[from])
			return *why = FT_WS_LOCKED_BASE, *joint = from, FT_EINVAL;
		double phi = 0;
		for (int i = 0; i < from; i++) {
			phi += box.lo[i];
			cx += c->length[i] * cos(phi);
			cy += c->length[i] * sin(phi);
		}
	} else if (c->limited[0]) {
		return base_free(c, NULL, why, joint);
	}
	ft_span dmin, dmax;
	bool exact;
	st = ft_ws_distance(c, from, c->n, &box, &dmin, &dmax, &exact);
	if (st == FT_ENOMEM)
		return st;
	struct rset in = RSET_ALL, o = in;
	both_clip(&in, &o, dmin, dmax);
	to_set(&in, &o, cx, cy, exact, out);
	return st;
}

/* The values a failure set's constraint rests on: over the lock angles,
 * the greatest least distance and the least greatest one of the arm past
 * the base (joint 0 free) or past its first free joint j (joint 0 locked),
 * and then the distance from the base to joint j.  They depend on the
 * artificial ranges of the joints in the set only. */
struct cvals {
	ft_status st;
	ft_span maxmin, minmax, dmin, dmax;
	bool exact;
};

static ft_status constrain_values(const ft_chain *c, const ft_ranges *art, const ft_ranges *phys, unsigned mask,
                                  double tol, struct memo **memo, struct cvals *v, ft_ws_why *why, int *joint)
{
	struct ext x = {c, 0, c->n, mask, art, phys, tol, memo};
	bool ex;

	v->st = FT_OK;
	v->exact = true;
	if (!(mask & 1)) {
		v->st = extremes(&x, &v->maxmin, &v->minmax, &v->exact);
		return v->st;
	}
	int j = first_free_after(mask, c->n);
	if (c->limited[j])
		return *why = FT_WS_LOCKED_BASE, *joint = j, FT_EINVAL;
	ft_ranges box = *phys;
	for (int a = 0; a < j; a++) {
		box.lo[a] = art->lo[a];
		box.hi[a] = art->hi[a];
	}
	ft_status st = distance_tol(c, 0, j, &box, tol, &v->dmin, &v->dmax, &ex, NULL);
	if (st == FT_ENOMEM)
		return st;
	v->exact = ex;
	x.from = j;
	ft_status st2 = extremes(&x, &v->maxmin, &v->minmax, &ex);
	if (st2 == FT_ENOMEM)
		return st2;
	v->exact = v->exact && ex;
	v->st = st ? st : st2;
	return v->st;
}

/* The constraint of failure set mask on the radii, applied to (in, out). */
static void constrain_apply(const struct cvals *v, unsigned mask, struct rset *in, struct rset *out, bool *exact)
{
	*exact = *exact && v->exact;
	if (!(mask & 1)) {
		both_clip(in, out, v->maxmin, v->minmax);
		return;
	}
	/* joint 0 locks anywhere: the locked arm's base, joint j, lies on a
	 * circle of radius d about the base, and it reaches an annulus
	 * [S, U] about it; the circle of radius r lies in that annulus for
	 * every position of j when r + d <= U and |r - d| >= S */
	rset_clip(in, 0, v->minmax.lo - v->dmax.hi);
	rset_clip(out, 0, v->minmax.hi - v->dmax.lo);
	/* the hole is the union over d in [dmin, dmax] of (d - S, d + S):
	 * (dmin - S, dmax + S) when S > 0, nothing when S = 0 */
	if (v->maxmin.hi > 0)
		rset_cut(in, v->dmin.lo - v->maxmin.hi, v->dmax.hi + v->maxmin.hi);
	if (v->maxmin.lo > 0)
		rset_cut(out, v->dmin.hi - v->maxmin.lo, v->dmax.lo + v->maxmin.lo);
}

/* A failure set's values, remembered with the artificial ranges of its
 * joints and the tolerance they were computed for. */
struct cache_entry {
	bool valid;
	double tol;
	double lo[FT_MAX_LINKS], hi[FT_MAX_LINKS];
	struct cvals v;
	struct memo *memo;      /* the set's lock-angle distances, whatever its ranges */
};

struct ft_ws_cache {
	long hits, misses;
	struct cache_entry e[FT_WS_CACHE_SETS];
};

ft_ws_cache *ft_ws_cache_new(void) { return calloc(1, sizeof(ft_ws_cache)); }

void ft_ws_cache_free(ft_ws_cache *k)
{
	if (k)
		for (int i = 0; i < FT_WS_CACHE_SETS; i++)
			memo_free(k->e[i].memo);
	free(k);
}

void ft_ws_cache_stats(const ft_ws_cache *k, long *hits, long *misses)
{
	*hits = k->hits;
	*misses = k->misses;
}

static bool cache_match(const struct cache_entry *e, const ft_ranges *art, unsigned mask, double tol, int n)
{
	if (!e->valid || e->tol != tol)
		return false;
	for (int j = 0; j < n; j++)
		if ((mask >> j & 1) && (e->lo[j] != art->lo[j] || e->hi[j] != art->hi[j]))
			return false;
	return true;
}

ft_status ft_ws_tolerant_at(const ft_chain *c, const ft_ranges *art, int K, double tol, ft_ws_cache *cache,
                            ft_ws_set *out, unsigned *worst, ft_ws_why *why, int *joint)
{
	ft_ranges phys;
	ft_span dmin, dmax;
	bool exact;
	ft_status st, any = FT_OK;
	int n = c->n;

	*why = FT_WS_OK;
	if ((st = base_free(c, art, why, joint)))
		return st;
	if (K < 1 || K > n - 2)
		return *why = FT_WS_K_RANGE, FT_EINVAL;
	if (ft_measure_subset_count(n, K) < 0)
		return *why = FT_WS_SUBSETS, FT_ELIMIT;
	ft_ranges_physical(c, &phys);
	if (!ft_ranges_inside(art, &phys, n, joint))
		return *why = FT_WS_OUTSIDE, FT_EINVAL;
	st = distance_tol(c, 0, n, art, tol, &dmin, &dmax, &exact, NULL);
	if (st == FT_ENOMEM)
		return st;
	any = st;
	struct rset in = RSET_ALL, o = in;
	both_clip(&in, &o, dmin, dmax);
	struct rset pin = in, pout = o;
	double least = INFINITY;
	if (worst)
		*worst = 0;
	/* every K-subset of the joints, in lexicographic order */
	int idx[FT_MAX_LINKS];
	long set = 0;
	for (int i = 0; i < K; i++)
		idx[i] = i;
	for (;; set++) {
		unsigned mask = 0;
		for (int i = 0; i < K; i++)
			mask |= 1u << idx[i];
		struct cvals v;
		struct cache_entry *e = cache && set < FT_WS_CACHE_SETS ? &cache->e[set] : NULL;
		if (e && cache_match(e, art, mask, tol, n)) {
			v = e->v;
			cache->hits++;
		} else {
			st = constrain_values(c, art, &phys, mask, tol, e ? &e->memo : NULL, &v, why, joint);
			if (st == FT_ENOMEM || *why)
				return st ? st : FT_EINVAL;
			if (e) {
				e->valid = true;
				e->tol = tol;
				memcpy(e->lo, art->lo, sizeof e->lo);
				memcpy(e->hi, art->hi, sizeof e->hi);
				e->v = v;
				cache->misses++;
			}
		}
		if (v.st)
			any = v.st;
		/* the set is the intersection over failure sets: apply this one's
		 * constraint to the running sets; the pre-failure set alone tells
		 * which is most restrictive */
		struct rset a = pin, b = pout;
		constrain_apply(&v, mask, &a, &b, &exact);
		if (worst && rset_area(&b) < least) {
			least = rset_area(&b);
			*worst = mask;
		}
		rset_and(&in, &a);
		rset_and(&o, &b);
		if (!ft_measure_next_subset(idx, K, n))
			break;
	}
	to_set(&in, &o, 0, 0, exact, out);
	return any;
}

ft_status ft_ws_tolerant(const ft_chain *c, const ft_ranges *art, int K, ft_ws_set *out, unsigned *worst,
                         ft_ws_why *why, int *joint)
{
	return ft_ws_tolerant_at(c, art, K, TOL, NULL, out, worst, why, joint);
}
