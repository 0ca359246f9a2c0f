#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "ftanalyze/measure.h"
#include "ftanalyze/wsgrid.h"
#include "workspace_impl.h"

#define TWO_PI (2 * FT_PI)
#define MAXN FT_MAX_LINKS
#define SQRT2 1.41421356237309504880

static bool is_free(const ft_ranges *r, int j) { return r->hi[j] - r->lo[j] >= TWO_PI * (1 - 1e-15); }

/* ---- one set of joint ranges: the joints not locked are the variables ---- */

struct cond {
	const ft_chain *c;
	ft_ranges r;
	int n, d, var[MAXN];
	double R[MAXN + 1];     /* R[j]: the links' lengths from j on, >= |p - p_j| */
	double warm[MAXN];      /* the last solution, a start for the next cell */
	double slack;           /* round-off allowed in tip positions */
};

static void cond_init(struct cond *k, const ft_chain *c, const ft_ranges *r)
{
	k->c = c;
	k->r = *r;
	k->n = c->n;
	k->d = 0;
	k->R[c->n] = 0;
	for (int i = c->n - 1; i >= 0; i--)
		k->R[i] = k->R[i + 1] + c->length[i];
	for (int j = 0; j < c->n; j++) {
		if (r->hi[j] != r->lo[j])
			k->var[k->d++] = j;
		k->warm[j] = is_free(r, j) ? r->lo[j] + FT_PI : (r->lo[j] + r->hi[j]) / 2;
	}
	k->slack = 64 * (c->n + 2) * DBL_EPSILON * k->R[0];
}

/* Joint positions px, py[0..n] at th. */
static void fk(const struct cond *k, const double *th, double *px, double *py)
{
	double phi = 0;

	px[0] = py[0] = 0;
	for (int i = 0; i < k->n; i++) {
		phi += th[i];
		px[i + 1] = px[i] + k->c->length[i] * cos(phi);
		py[i + 1] = py[i] + k->c->length[i] * sin(phi);
	}
}

static void clamp(const struct cond *k, double *th)
{
	for (int v = 0; v < k->d; v++) {
		int j = k->var[v];
		if (!is_free(&k->r, j))
			th[j] = fmin(fmax(th[j], k->r.lo[j]), k->r.hi[j]);
	}
}

/* J J^T = [a b; b c] from the columns perp(p - p_j) over the variables. */
static void jjt(const struct cond *k, const double *px, const double *py, double *a, double *b, double *c)
{
	double x = px[k->n], y = py[k->n];

	*a = *b = *c = 0;
	for (int v = 0; v < k->d; v++) {
		int j = k->var[v];
		double u0 = -(y - py[j]), u1 = x - px[j];
		*a += u0 * u0;
		*b += u0 * u1;
		*c += u1 * u1;
	}
}

/* Damped least squares for p(th) = q, th kept inside the ranges (locked
 * joints at their angle); a joint at a limit that the step pushes out is
 * held there and the step taken again without it (a narrow range would
 * otherwise stall the others).  Returns the residual |p(th) - q|. */
static double solve(const struct cond *k, double qx, double qy, double *th)
{
	double px[MAXN + 1], py[MAXN + 1], res = INFINITY, best = INFINITY;
	int n = k->n, stall = 0;

	for (int j = 0; j < n; j++)
		if (k->r.lo[j] == k->r.hi[j])
			th[j] = k->r.lo[j];
	clamp(k, th);
	for (int it = 0;; it++) {
		fk(k, th, px, py);
		double ex = qx - px[n], ey = qy - py[n];
		res = hypot(ex, ey);
		stall = res < 0.9 * best ? 0 : stall + 1;
		best = fmin(best, res);
		if (res <= 1e-13 * k->R[0] || it == 40 || stall > 6)
			break;
		bool held[MAXN] = {false};
		double dth[MAXN], big = 0;
		for (int pass = 0; pass < 3; pass++) {
			double a = 0, b = 0, c = 0;
			for (int v = 0; v < k->d; v++) {
				int j = k->var[v];
				if (held[v])
					continue;
				double u0 = -(py[n] - py[j]), u1 = px[n] - px[j];
				a += u0 * u0;
				b += u0 * u1;
				c += u1 * u1;
			}
			double lam = 1e-10 * (a + c) + (stall ? 1e-3 * (a + c) : 0), det = (a + lam) * (c + lam) - b * b;
			if (!(det > 0))
				return res;
			double w0 = ((c + lam) * ex - b * ey) / det, w1 = ((a + lam) * ey - b * ex) / det;
			bool again = false;
			big = 0;
			for (int v = 0; v < k->d; v++) {
				int j = k->var[v];
				dth[v] = held[v] ? 0 : -(py[n] - py[j]) * w0 + (px[n] - px[j]) * w1;
				if (!held[v] && !is_free(&k->r, j) &&
				    ((th[j] <= k->r.lo[j] && dth[v] < 0) || (th[j] >= k->r.hi[j] && dth[v] > 0))) {
					held[v] = again = true;
					dth[v] = 0;
				}
				big = fmax(big, fabs(dth[v]));
			}
			if (!again)
				break;
		}
		/* at most half a radian a joint: the chain is far from linear beyond */
		double sc = big > 0.5 ? 0.5 / big : 1;
		for (int v = 0; v < k->d; v++)
			th[k->var[v]] += sc * dth[v];
		clamp(k, th);
	}
	return res;
}

/* Move th in the null space of J toward the middle of the limited joints'
 * ranges (a redundant arm: d > 2), correcting back onto q. */
static double centre(const struct cond *k, double qx, double qy, double *th)
{
	double px[MAXN + 1], py[MAXN + 1], res = INFINITY;
	int n = k->n;

	for (int round = 0; round < 4; round++) {
		double g[MAXN], a, b, c, jg0 = 0, jg1 = 0;
		fk(k, th, px, py);
		jjt(k, px, py, &a, &b, &c);
		double det = a * c - b * b;
		if (!(det > 1e-12 * (a + c) * (a + c)))
			break;
		for (int v = 0; v < k->d; v++) {
			int j = k->var[v];
			g[v] = is_free(&k->r, j) ? 0 : (k->r.lo[j] + k->r.hi[j]) / 2 - th[j];
			jg0 += -(py[n] - py[j]) * g[v];
			jg1 += (px[n] - px[j]) * g[v];
		}
		double w0 = (c * jg0 - b * jg1) / det, w1 = (a * jg1 - b * jg0) / det;
		for (int v = 0; v < k->d; v++) {
			int j = k->var[v];
			th[j] += 0.7 * (g[v] - (-(py[n] - py[j]) * w0 + (px[n] - px[j]) * w1));
		}
		res = solve(k, qx, qy, th);
	}
	return res;
}

/* Graves' bound at th (module comment), in scaled variables theta_j =
 * th_j + m_j u_j, m_j the joint's distance to its nearer limit (at most 1;
 * 1 for a free joint), so that a narrow range does not shrink the ball in
 * every direction: the ball |u| <= rho lies inside the ranges for rho <=
 * min margin_j / m_j, J becomes J diag(m), and |d phi_i| <= sqrt(M_i) |du|
 * with M_i = sum_{k <= i} m_k^2 over the moving joints (lock angles with
 * m = 1); L is a bound on ||J(theta) - J(th)|| / |u| over the ball, which
 * is what the theorem needs (the mean value along a segment of the ball).  Returns the radius, less the lock angles' move E and round-off,
 * of the disc about p(th) that the tips of the ball cover for lock angles
 * anywhere within beta[j] (0: not varied) of th[j] for the locked joints;
 * -1 when th is outside the ranges.  *rho: the ball's radius (in u; at
 * most rho cap in theta, cap the largest scale). */
static double graves_scaled(const struct cond *k, const double *th, const double *px, const double *py,
                            const double *beta, double cap, double *rho)
{
	double m[MAXN], rmax = INFINITY, a = 0, b = 0, c = 0;
	bool var[MAXN] = {false};
	int n = k->n;

	for (int v = 0; v < k->d; v++) {
		int j = k->var[v];
		var[j] = true;
		m[j] = cap;
		if (!is_free(&k->r, j)) {
			double g = fmin(th[j] - k->r.lo[j], k->r.hi[j] - th[j]);
			if (!(g > 0))
				return -1;
			m[j] = fmin(g, cap);
			rmax = fmin(rmax, g / m[j]);
		}
	}
	for (int v = 0; v < k->d; v++) {
		int j = k->var[v];
		double u0 = -(py[n] - py[j]) * m[j], u1 = (px[n] - px[j]) * m[j];
		a += u0 * u0;
		b += u0 * u1;
		c += u1 * u1;
	}
	/* the least eigenvalue of J J^T as det / greatest: no cancellation */
	double big = (a + c) / 2 + hypot((a - c) / 2, b), lmin = big > 0 ? (a * c - b * b) / big : 0;
	lmin -= 8 * DBL_EPSILON * (a + c);
	if (!(lmin > 0))
		return -1;
	double s = sqrt(lmin) * (1 - 1e-9);
	/* L from S_i = sum_{i' >= i} l_i' sqrt(M_i'); E the tip's move */
	double M = 0, S[MAXN + 1], B2 = 0, E = 0, after = 0, L2 = 0;
	for (int i = 0; i < n; i++) {
		if (var[i])
			M += m[i] * m[i];
		else if (beta && beta[i] > 0)
			M += 1;
		S[i] = k->c->length[i] * sqrt(M);
	}
	S[n] = 0;
	for (int i = n - 1; i >= 0; i--)
		S[i] += S[i + 1];
	/* or, per column, with p - p_j turned by dphi_j as a whole and changed
	 * in shape by the joints after j: |d(p - p_j)| <= |p - p_j| |dphi_j|
	 * + sum_{i > j} l_i |dphi_i - dphi_j| (much less for a folded arm) */
	double Mc[MAXN];
	for (int i = 0; i < n; i++) {
		Mc[i] = (i ? Mc[i - 1] : 0) + (var[i] ? m[i] * m[i] : !var[i] && beta && beta[i] > 0 ? 1 : 0);
	}
	for (int v = 0; v < k->d; v++) {
		int j = k->var[v];
		double T = hypot(px[n] - px[j], py[n] - py[j]) * sqrt(Mc[j]);
		for (int i = j + 1; i < n; i++)
			T += k->c->length[i] * sqrt(fmax(Mc[i] - Mc[j], 0));
		double col = fmin(S[j], T);
		L2 += m[j] * m[j] * col * col;
	}
	for (int i = n - 1; beta && i >= 0; i--)
		if (!var[i] && beta[i] > 0) {
			B2 += beta[i] * beta[i];
			E += beta[i] * (hypot(px[n] - px[i], py[n] - py[i]) + after);
			after += k->R[i] * beta[i];
		}
	double L = sqrt(L2) * (1 + 1e-12), best = -INFINITY, r0 = fmin(rmax, s / (2 * L));
	*rho = 0;
	for (int t = 0; t < 6; t++) {
		double r = r0 * (1 - 0.15 * t), cover = (s - L * sqrt(r * r + B2)) * r;
		if (cover > best) {
			best = cover;
			*rho = r;
		}
	}
	return best - E - k->slack;
}

/* The best of a few scales: m_j = min(margin_j, cap) for cap from 1 down
 * (a free joint's lever inflates L when the others' ranges are narrow). */
static double graves(const struct cond *k, const double *th, const double *beta, double *rho)
{
	double best = -1, px[MAXN + 1], py[MAXN + 1];

	fk(k, th, px, py);
	for (double cap = 1; cap > 0.05; cap /= 2) {
		double r = 0, g = graves_scaled(k, th, px, py, beta, cap, &r);
		if (g > best) {
			best = g;
			*rho = r * cap;
		}
	}
	return best;
}

/* Starts for the search: the last solution, the ranges' middle, then
 * Kronecker points (fractional parts of multiples of irrationals). */
static void start_point(const struct cond *k, int s, double *th)
{
	static const double irr[] = {0.6180339887, 0.4142135624, 0.7320508076, 0.2360679775, 0.6457513111,
	                             0.1622776602, 0.3166247904, 0.8284271247};
	if (s == 0) {
		memcpy(th, k->warm, sizeof(double) * (size_t)k->n);
		return;
	}
	for (int j = 0; j < k->n; j++) {
		double lo = k->r.lo[j], w = fmin(k->r.hi[j] - k->r.lo[j], TWO_PI);
		double u = s == 1 ? 0.5 : fmod((s - 1) * irr[j % 8] + 0.37 * (j / 8), 1.0);
		th[j] = lo + w * (0.05 + 0.9 * u);
	}
}

#define STARTS 6
#define REACHED(k) (1e-10 * (k)->R[0])

/* Search a configuration reaching q and try Graves' bound for a disc of
 * radius need about q.  Returns true when certified; th receives the
 * witness and *cover the disc's radius about q (on failure those of the
 * best start that reached q, *cover -INFINITY if none did); *reached: some
 * start reached q.  With lock angles varied (beta) the first start that
 * reaches q is the one: the caller narrows the lock angles instead. */
static bool certify(struct cond *k, double qx, double qy, double need, const double *beta, double *th,
                    double *cover, double *rho, bool *reached)
{
	double t[MAXN];

	int tries = 0;

	*reached = false;
	*cover = -INFINITY;
	for (int s = 0; s < STARTS; s++) {
		start_point(k, s, t);
		double res = solve(k, qx, qy, t);
		if (!(res <= REACHED(k)))
			continue;
		*reached = true;
		/* a cell whose centre three starts reach without the bound is near a
		 * fold or a limit: more starts rarely help it */
		if (need > 0 && ++tries > 3)
			break;
		for (int pass = 0; pass < (k->d > 2 ? 2 : 1); pass++) {
			if (pass)
				res = centre(k, qx, qy, t);
			if (!(res <= REACHED(k)))
				break;
			double r, cv = graves(k, t, beta, &r) - res;
			if (cv > *cover) {
				*cover = cv;
				*rho = r;
				memcpy(th, t, sizeof(double) * (size_t)k->n);
			}
			if (cv >= need) {
				memcpy(k->warm, t, sizeof(double) * (size_t)k->n);
				return true;
			}
		}
		if (beta)
			break;
	}
	return false;
}

/* ---- IN for two moving joints: the closed form with error bounds ---- */

/* Is the angle interval [lo, hi] inside joint j's range of k, to 1e-12? */
static bool angles_inside(const struct cond *k, int j, double lo, double hi)
{
	if (is_free(&k->r, j))
		return true;
	double w = k->r.hi[j] - k->r.lo[j] - 1e-12, a = fmod(lo - k->r.lo[j] - 1e-12, TWO_PI);
	if (a < 0)
		a += TWO_PI;
	return hi - lo <= w && a + (hi - lo) <= w;
}

/* [lo, hi] of the quotient of [nlo, nhi] by [dlo, dhi], 0 < dlo <= dhi. */
static void quot(double nlo, double nhi, double dlo, double dhi, double *lo, double *hi)
{
	*lo = fmin(nlo / dlo, nlo / dhi);
	*hi = fmax(nhi / dlo, nhi / dhi);
}

/* Every point of the square cell (q, half-side h) reached by the arm of k
 * with two moving joints u < v, the other joints at k->r.lo (their lock
 * angles) give or take beta[j] (NULL: exactly)?  The law of cosines decides
 * each point: with P the pivot of u, A the links from u to v and B those
 * from v to the tip (both in their own link's frame), the tip is P +
 * e^(i phi_u) (A + e^(i psi) B), psi the angle from link u to link v; the
 * point p is reached iff r = |p - P| lies in [|a - b|, a + b] (a = |A|,
 * b = |B|) and, for one elbow sign s, the joint angles
 *   theta_v = arg A - arg B + s acos((r^2 - a^2 - b^2) / 2ab) - (locked between)
 *   theta_u = arg (p - P) - arg A - s acos((a^2 + r^2 - b^2) / 2ar) - (locked before)
 * lie in their ranges.  Over the cell and the lock angles' box, P moves by
 * at most sum_{j<u} beta_j (R_j - R_u) (|dP/dtheta_j| = |P - p_j|), A by
 * sum beta_j (R_j - R_v), B by sum beta_j R_j, p by h sqrt 2; the arguments
 * by the arcsine of move over length; a, b, r then lie in intervals, and
 * each formula, monotone in each of them, in the interval their ends give.
 * The certificate's margin falls linearly toward a fold (a + b - r, the
 * angles' distance to their limits), where Graves' disc falls with
 * sigma_min^2 / L: so this certifies the cells along the folds that bound a
 * failure-tolerant set, which Graves' bound leaves UNKNOWN. */
static bool closed_in(const struct cond *k, double qx, double qy, double h, const double *beta)
{
	if (k->d != 2)
		return false;
	const double *l = k->c->length;
	int n = k->n, u = k->var[0], v = k->var[1];
	double th[MAXN], bt[MAXN], slack = k->slack + 1e-13 * k->R[0];

	for (int j = 0; j < n; j++) {
		th[j] = j == u || j == v ? 0 : k->r.lo[j];
		bt[j] = beta && j != u && j != v ? beta[j] : 0;
	}
	double phi = 0, Px = 0, Py = 0, eP = slack, ePhi = 1e-13;
	for (int i = 0; i < u; i++) {
		phi += th[i];
		Px += l[i] * cos(phi);
		Py += l[i] * sin(phi);
		eP += bt[i] * (k->R[i] - k->R[u]);
		ePhi += bt[i];
	}
	double t = 0, Ax = 0, Ay = 0, eA = slack, mid = 0, eMid = 1e-13;
	for (int i = u; i < v; i++) {
		if (i > u) {
			t += th[i];
			mid += th[i];
			eA += bt[i] * (k->R[i] - k->R[v]);
			eMid += bt[i];
		}
		Ax += l[i] * cos(t);
		Ay += l[i] * sin(t);
	}
	double Bx = 0, By = 0, eB = slack;
	t = 0;
	for (int i = v; i < n; i++) {
		if (i > v) {
			t += th[i];
			eB += bt[i] * k->R[i];
		}
		Bx += l[i] * cos(t);
		By += l[i] * sin(t);
	}
	double wx = qx - Px, wy = qy - Py, r0 = hypot(wx, wy), a0 = hypot(Ax, Ay), b0 = hypot(Bx, By);
	double ew = h * SQRT2 + eP;
	if (!(r0 > ew && a0 > eA && b0 > eB))
		return false;
	double rlo = r0 - ew, rhi = r0 + ew, alo = a0 - eA, ahi = a0 + eA, blo = b0 - eB, bhi = b0 + eB;
	if (!(rlo > fmax(ahi - blo, bhi - alo) && alo + blo > rhi))
		return false;           /* some point, at some lock angle, outside the annulus */
	double clo, chi, glo, ghi;
	quot(rlo * rlo - ahi * ahi - bhi * bhi, rhi * rhi - alo * alo - blo * blo, 2 * alo * blo, 2 * ahi * bhi, &clo,
	     &chi);
	quot(alo * alo + rlo * rlo - bhi * bhi, ahi * ahi + rhi * rhi - blo * blo, 2 * alo * rlo, 2 * ahi * rhi, &glo,
	     &ghi);
	/* the true cosines are inside [-1, 1]; the intervals may reach past */
	double qlo = acos(fmin(chi, 1)), qhi = acos(fmax(clo, -1)), gmin = acos(fmin(ghi, 1)),
	       gmax = acos(fmax(glo, -1));
	double sw = asin(fmin(ew / r0, 1)), sA = asin(fmin(eA / a0, 1)), sB = asin(fmin(eB / b0, 1));
	double cv = atan2(Ay, Ax) - atan2(By, Bx) - mid, ev = sA + sB + eMid + 1e-12;
	double cu = atan2(wy, wx) - atan2(Ay, Ax) - phi, eu = sw + sA + ePhi + 1e-12;
	for (int sg = 1; sg >= -1; sg -= 2) {
		double vlo = cv - ev + (sg > 0 ? qlo : -qhi), vhi = cv + ev + (sg > 0 ? qhi : -qlo);
		double ulo = cu - eu + (sg > 0 ? -gmax : gmin), uhi = cu + eu + (sg > 0 ? -gmin : gmax);
		if (angles_inside(k, v, vlo, vhi) && angles_inside(k, u, ulo, uhi))
			return true;
	}
	return false;
}

/* closed_in with two of k's moving joints moving and the others fixed at
 * th (a configuration inside the ranges, say one reaching the cell's
 * centre): a sufficient condition for a redundant arm, since a tip the
 * smaller arm reaches the whole arm reaches.  Every pair is tried. */
static bool closed_pairs(const struct cond *k, double qx, double qy, double h, const double *th, const double *beta)
{
	struct cond two = *k;

	for (int a = 0; a < k->d; a++)
		for (int b = a + 1; b < k->d; b++) {
			two.r = k->r;
			for (int v = 0; v < k->d; v++)
				if (v != a && v != b)
					two.r.lo[k->var[v]] = two.r.hi[k->var[v]] = th[k->var[v]];
			two.d = 2;
			two.var[0] = k->var[a];
			two.var[1] = k->var[b];
			if (closed_in(&two, qx, qy, h, beta))
				return true;
		}
	return false;
}

/* ---- OUT: branch and bound over boxes of joint angles ---- */

/* Boxes of 2 d doubles: centres then half-widths. */
struct blist {
	double *b;
	long n, cap;
};

#define BLIST_MAX (1L << 18)
#define STACK 512

static bool blist_push(struct blist *l, int d, const double *box)
{
	if (l->n == l->cap) {
		long cap = l->cap ? 2 * l->cap : 1024;
		if (cap > BLIST_MAX)
			return false;
		double *b = realloc(l->b, sizeof(double) * 2 * (size_t)d * (size_t)cap + 1);
		if (!b)
			return false;
		l->b = b;
		l->cap = cap;
	}
	memcpy(l->b + (size_t)l->n++ * 2 * (size_t)d, box, sizeof(double) * 2 * (size_t)d);
	return true;
}

enum { OUT_CLEAR, OUT_HIT, OUT_OPEN, OUT_FULL };

/* A box against the square cell (q, half-side h): 1 cleared (no tip of the
 * box in the cell), 2 a hit (the centre's tip in the cell), 0 neither;
 * *rad the bound on the tips' distance from the centre's. */
static int box_test(const struct cond *k, const double *box, double qx, double qy, double h, double *rad)
{
	double th[MAXN], px[MAXN + 1], py[MAXN + 1], gx[FT_WS_ZONO_MAX], gy[FT_WS_ZONO_MAX];
	int n = k->n, d = k->d;
	const double *w = box + d;

	memcpy(th, k->r.lo, sizeof(double) * (size_t)n);
	for (int v = 0; v < d; v++)
		th[k->var[v]] = box[v];
	fk(k, th, px, py);
	double ex = px[n] - qx, ey = py[n] - qy;
	if (fabs(ex) <= h && fabs(ey) <= h)
		return 2;
	double dist = hypot(fmax(fabs(ex) - h, 0), fmax(fabs(ey) - h, 0));
	/* first order with R_j; with the actual levers and the second-order
	 * remainder 1/2 sum_ab R_max(a,b) w_a w_b (R falls with the index) */
	double rad1 = 0, rad2 = 0, rr = 0, wsum = 0;
	for (int v = 0; v < d; v++) {
		int j = k->var[v];
		rad1 += k->R[j] * w[v];
		gx[v] = -(py[n] - py[j]) * w[v];
		gy[v] = (px[n] - px[j]) * w[v];
		rad2 += hypot(gx[v], gy[v]);
		rr += k->R[j] * w[v] * (w[v] + 2 * wsum);
		wsum += w[v];
	}
	rr /= 2;
	rad2 += rr;
	*rad = fmin(rad1, rad2);
	if (dist > *rad + k->slack)
		return 1;
	gx[d] = h;
	gy[d] = 0;
	gx[d + 1] = 0;
	gy[d + 1] = h;
	if (ft_ws_zonotope_extreme(ex, ey, gx, gy, d + 2, -1) - rr > k->slack)
		return 1;
	return 0;
}

/* The boxes in[0..nin-1] against the cell: the cleared dropped, the others
 * halved while their bound exceeds max(half the cell's half-diagonal,
 * floor), what is left appended to out.  OUT_CLEAR: all cleared, the cell
 * is OUT; OUT_HIT: a tip in the cell (the boxes not yet seen copied as
 * they are); OUT_OPEN: neither; OUT_FULL: out could not take them all (out
 * is then no certificate of anything).  At most budget boxes are tested. */
static int out_boxes(const struct cond *k, const double *in, long nin, double qx, double qy, double h, double floor,
                     long budget, struct blist *out, double *stack)
{
	int d = k->d, result = OUT_CLEAR;
	size_t sz = 2 * (size_t)d;
	double keep = fmax(h * SQRT2 / 2, floor);

	out->n = 0;
	for (long i = 0; i < nin; i++) {
		int top = 0;
		memcpy(stack, in + (size_t)i * sz, sizeof(double) * sz);
		top = 1;
		while (top > 0) {
			double *box = stack + (size_t)(top - 1) * sz, rad;
			int t = budget-- > 0 ? box_test(k, box, qx, qy, h, &rad) : -1;
			if (t == 1) {
				top--;
				continue;
			}
			if (t == 2 || t == -1) {
				/* a hit, or out of budget: keep everything not yet cleared */
				for (int s = 0; s < top; s++)
					if (!blist_push(out, d, stack + (size_t)s * sz))
						return OUT_FULL;
				for (long r = i + 1; r < nin; r++)
					if (!blist_push(out, d, in + (size_t)r * sz))
						return OUT_FULL;
				return t == 2 ? OUT_HIT : OUT_OPEN;
			}
			if (rad <= keep || top == STACK) {
				if (!blist_push(out, d, box))
					return OUT_FULL;
				result = OUT_OPEN;
				top--;
				continue;
			}
			/* halve the side with the largest reach times half-width */
			int cut = 0;
			for (int v = 1; v < d; v++)
				if (k->R[k->var[v]] * box[d + v] > k->R[k->var[cut]] * box[d + cut])
					cut = v;
			double *two = box + sz;
			memcpy(two, box, sizeof(double) * sz);
			box[d + cut] /= 2;
			two[d + cut] = box[d + cut];
			box[cut] -= box[d + cut];
			two[cut] += box[d + cut];
			top++;
		}
	}
	return result;
}

/* The box of every variable's range. */
static void root_box(const struct cond *k, double *box)
{
	for (int v = 0; v < k->d; v++) {
		int j = k->var[v];
		double w = fmin(k->r.hi[j] - k->r.lo[j], TWO_PI);
		box[v] = k->r.lo[j] + w / 2;
		box[k->d + v] = w / 2;
	}
}

/* ---- the point primitive ---- */

ft_status ft_wsg_point_classify(const ft_chain *c, const ft_ranges *r, double x, double y, const double *theta0,
                                ft_wsg_point *out)
{
	struct cond k;
	double box[2 * MAXN], rho = 0, cover = 0;
	bool reached;

	memset(out, 0, sizeof *out);
	for (int j = 0; j < c->n; j++)
		if (!(r->hi[j] >= r->lo[j]))
			return FT_EINVAL;
	cond_init(&k, c, r);
	if (theta0)
		memcpy(k.warm, theta0, sizeof(double) * (size_t)c->n);
	if (certify(&k, x, y, 0, NULL, out->theta, &cover, &rho, &reached)) {
		double px[MAXN + 1], py[MAXN + 1];
		fk(&k, out->theta, px, py);
		out->verdict = FT_WSG_REACHABLE;
		out->residual = hypot(px[c->n] - x, py[c->n] - y);
		out->radius = cover;
		out->rho = rho;
		return FT_OK;
	}
	if (reached)
		return FT_OK;
	if (hypot(x, y) > k.R[0] * (1 + 1e-12)) {
		out->verdict = FT_WSG_UNREACHABLE;
		return FT_OK;
	}
	struct blist l = {0};
	double *stack = malloc(sizeof(double) * 2 * (size_t)(k.d ? k.d : 1) * (STACK + 1));
	if (!stack)
		return FT_ENOMEM;
	root_box(&k, box);
	int t = out_boxes(&k, box, 1, x, y, 0, 1e-9 * k.R[0], 2000000, &l, stack);
	if (t == OUT_CLEAR)
		out->verdict = FT_WSG_UNREACHABLE;
	free(stack);
	free(l.b);
	return FT_OK;
}

/* ---- the quadtree ---- */

enum { CELL_OUT, CELL_IN, CELL_UNKNOWN };

struct grid {
	const ft_chain *c;
	int depth;
	double reach;
	struct cond pre;                /* the ranges of reachable, locked, or before a failure */
	/* failure-tolerant: one locked arm per failure set */
	int nf, K;
	unsigned *masks;
	struct cond *locked;
	const ft_ranges *art;
	struct blist lists[FT_WSG_DEPTH_MAX + 1], scratch;
	double *stack;
	ft_wsg_set *out;
	ft_status st;
};

#define CELL_BUDGET 200000L
#define LOCK_BUDGET 4000L        /* a locked arm from its root box, for one cell */
#define ALPHA_BOXES 256
#define BETA_MIN 1e-4

/* OUT for cond k from the boxes in (NULL: the root box), the survivors in
 * *res; returns CELL_OUT or CELL_UNKNOWN, *child the children's boxes. */
static int out_cell(struct grid *g, const struct cond *k, double x, double y, double h, const struct blist *in,
                    long budget, struct blist *res, const struct blist **child)
{
	double box[2 * MAXN];
	int t;

	if (in) {
		t = out_boxes(k, in->b, in->n, x, y, h, 0, budget, res, g->stack);
	} else {
		root_box(k, box);
		t = out_boxes(k, box, 1, x, y, h, 0, budget, res, g->stack);
	}
	if (child)
		*child = t == OUT_FULL ? NULL : res;
	return t == OUT_CLEAR ? CELL_OUT : CELL_UNKNOWN;
}

/* A cell for one set of ranges. */
static int classify_one(struct grid *g, int depth, double x, double y, double h, const struct blist *in,
                        const struct blist **child)
{
	double th[MAXN], cover, rho;
	bool reached;

	*child = in;
	if (closed_in(&g->pre, x, y, h, NULL) || certify(&g->pre, x, y, h * SQRT2, NULL, th, &cover, &rho, &reached))
		return CELL_IN;
	if (reached)            /* the centre is reachable: not OUT */
		return g->pre.d > 2 && closed_pairs(&g->pre, x, y, h, th, NULL) ? CELL_IN : CELL_UNKNOWN;
	return out_cell(g, &g->pre, x, y, h, in, CELL_BUDGET, &g->lists[depth], child);
}

#define ASTACK 256
#define PIECES 64

/* A box of lock angles for joints lj[0..K-1]: centres a[0..K-1] and
 * half-widths a[K..2K-1].  lock_root: the artificial ranges' box. */
static void lock_root(const ft_ranges *art, const int *lj, int K, double *a)
{
	for (int i = 0; i < K; i++) {
		a[i] = (art->lo[lj[i]] + art->hi[lj[i]]) / 2;
		a[K + i] = (art->hi[lj[i]] - art->lo[lj[i]]) / 2;
	}
}

/* Lock k's joints at box a's centres, their half-widths into beta; the
 * index of the widest lever (reach times half-width), where to cut. */
static int lock_set(struct cond *k, const int *lj, int K, const double *a, double *beta)
{
	double widest = -1;
	int cut = 0;

	for (int i = 0; i < K; i++) {
		k->r.lo[lj[i]] = k->r.hi[lj[i]] = a[i];
		beta[lj[i]] = a[K + i];
		if (k->R[lj[i]] * a[K + i] > widest) {
			widest = k->R[lj[i]] * a[K + i];
			cut = i;
		}
	}
	return cut;
}

#define CLOSED_BOXES 512

/* closed_pairs about a configuration reaching (x, y) with k's lock angles
 * at their middle, beta their half-widths. */
static bool closed_solved(struct cond *k, double x, double y, double h, const double *beta)
{
	double th[MAXN], cover, rho;
	bool reached;

	certify(k, x, y, INFINITY, NULL, th, &cover, &rho, &reached);
	return reached && closed_pairs(k, x, y, h, th, beta);
}

/* closed_in for every lock angle of the joints lj[0..K-1] in their
 * artificial ranges art, over the cell: the lock box bisected along its
 * widest lever as needed, CLOSED_BOXES boxes at most (a sixteenth of that
 * for more than two free joints, where each box first solves for a
 * configuration reaching the centre at its middle lock angles, then tries
 * closed_pairs about it). */
static bool closed_failure(struct cond *k, const ft_ranges *art, const int *lj, int K, double x, double y, double h)
{
	double stk[ASTACK][2 * MAXN], beta[MAXN] = {0};
	int top = 1, tried = 0, most = k->d == 2 ? CLOSED_BOXES : CLOSED_BOXES / 16;

	lock_root(art, lj, K, stk[0]);
	while (top > 0) {
		double *a = stk[--top];
		int cut = lock_set(k, lj, K, a, beta);
		if (k->d == 2 ? closed_in(k, x, y, h, beta) : closed_solved(k, x, y, h, beta))
			continue;
		if (++tried > most || top + 2 > ASTACK || a[K + cut] < BETA_MIN)
			return false;
		double *b = stk[top + 1];
		memmove(stk[top], a, sizeof(double) * 2 * (size_t)K);   /* a is stk[top] */
		memcpy(b, stk[top], sizeof(double) * 2 * (size_t)K);
		stk[top][K + cut] = b[K + cut] = a[K + cut] / 2;
		stk[top][cut] -= stk[top][K + cut];
		b[cut] += b[K + cut];
		top += 2;
	}
	return true;
}

/* Every lock angle of failure set f certified for the cell: CELL_IN; a box
 * of lock angles that fails is cut into as many pieces as the bound's
 * fall with the box's width says it needs (at most PIECES).  CELL_OUT when
 * the arm locked at some angle misses the cell; else CELL_UNKNOWN (no
 * witness good enough even for one lock angle, or the budget spent). */
static int classify_failure(struct grid *g, int f, double x, double y, double h)
{
	struct cond *k = &g->locked[f];
	int lj[MAXN], K = 0, top = 1, tested = 0;
	double stk[ASTACK][2 * MAXN], beta[MAXN] = {0}, th[MAXN], cover, rho, need = h * SQRT2;
	bool reached;

	for (int j = 0; j < k->n; j++)
		if (g->masks[f] >> j & 1)
			lj[K++] = j;
	if (closed_failure(k, g->art, lj, K, x, y, h))
		return CELL_IN;
	lock_root(g->art, lj, K, stk[0]);
	while (top > 0) {
		double *a = stk[--top];
		int cut = lock_set(k, lj, K, a, beta);
		if (certify(k, x, y, need, beta, th, &cover, &rho, &reached))
			continue;
		if (!reached) {
			/* the centre not found at these angles: perhaps the cell is OUT there */
			return out_cell(g, k, x, y, h, NULL, LOCK_BUDGET, &g->scratch, NULL);
		}
		/* the bound at the witness without the lock angles' spread, and
		 * the pieces that bring the spread's cost under the margin */
		double g0 = graves(k, th, NULL, &rho);
		if (!(g0 > need) || a[K + cut] < BETA_MIN || ++tested > ALPHA_BOXES)
			return CELL_UNKNOWN;
		double per = (g0 - cover) / a[K + cut];     /* cost per radian of half-width */
		int np = (int)fmin(PIECES, fmax(2, ceil(a[K + cut] * per / (0.7 * (g0 - need)))));
		if (top + np > ASTACK)
			return CELL_UNKNOWN;
		double lo = a[cut] - a[K + cut], w = a[K + cut] / np;
		memcpy(stk[top + np - 1], a, sizeof(double) * 2 * (size_t)K);  /* a is stk[top] */
		for (int p = 0; p < np; p++) {
			double *b = stk[top + p];
			if (p > 0 && p < np - 1)
				memcpy(b, stk[top + np - 1], sizeof(double) * 2 * (size_t)K);
			b[cut] = lo + (2 * p + 1) * w;
			b[K + cut] = w;
		}
		top += np;
	}
	return CELL_IN;
}

/* OUT for failure set f at the lock angles' corners and middle (K <= 3;
 * the middle alone beyond), where the cell's centre is not found. */
static int out_corners(struct grid *g, int f, double x, double y, double h)
{
	struct cond *k = &g->locked[f];
	int lj[MAXN], K = 0;

	for (int j = 0; j < k->n; j++)
		if (g->masks[f] >> j & 1)
			lj[K++] = j;
	int corners = K <= 3 ? 1 << K : 0;
	for (int t = 0; t <= corners; t++) {
		double th[MAXN], cover, rho;
		bool reached;
		for (int i = 0; i < K; i++) {
			int j = lj[i];
			k->r.lo[j] = k->r.hi[j] = t == corners ? (g->art->lo[j] + g->art->hi[j]) / 2 :
			                           t >> i & 1 ? g->art->hi[j] : g->art->lo[j];
		}
		certify(k, x, y, INFINITY, NULL, th, &cover, &rho, &reached);
		if (!reached && out_cell(g, k, x, y, h, NULL, LOCK_BUDGET, &g->scratch, NULL) == CELL_OUT)
			return CELL_OUT;
	}
	return CELL_UNKNOWN;
}

/* *known: what holds for the parent, so for this cell too (bit 63 IN
 * before the failure, bit f < 63 failure set f certified); updated. */
static int classify_tolerant(struct grid *g, int depth, double x, double y, double h, const struct blist *in,
                             const struct blist **child, uint64_t *known)
{
	const uint64_t PRE = (uint64_t)1 << 63;
	int v = CELL_IN;

	*child = in;
	if (!(*known & PRE))
		v = classify_one(g, depth, x, y, h, in, child);
	if (v != CELL_IN)
		return v;
	*known |= PRE;
	for (int f = 0; f < g->nf; f++) {
		if (f < 63 && (*known >> f & 1))
			continue;
		int w = classify_failure(g, f, x, y, h);
		if (w == CELL_IN && f < 63)
			*known |= (uint64_t)1 << f;
		if (w == CELL_UNKNOWN)
			for (int e = 0; e < g->nf && w == CELL_UNKNOWN; e++)
				w = out_corners(g, e, x, y, h);
		if (w != CELL_IN)
			return w;
	}
	return CELL_IN;
}

static void leaf(struct grid *g, double x, double y, double h, bool in)
{
	ft_wsg_set *s = g->out;
	double a = 4 * h * h;

	if (in) {
		s->n_in++;
		s->area.lo += a;
	} else {
		s->n_unknown++;
	}
	s->area.hi += a;
	if (!g->out->cells)
		return;
	if (s->ncells > 0 && (s->ncells & (s->ncells - 1)) == 0 && s->ncells >= 1024) {
		ft_wsg_cell *c2 = realloc(s->cells, sizeof *c2 * (size_t)s->ncells * 2);
		if (!c2) {
			g->st = FT_ENOMEM;
			return;
		}
		s->cells = c2;
	}
	s->cells[s->ncells++] = (ft_wsg_cell){x, y, h, in};
}

static void visit(struct grid *g, int depth, double x, double y, double h, const struct blist *in, uint64_t known)
{
	const struct blist *child = in;

	if (g->st)
		return;
	g->out->classified++;
	/* no tip is farther than the reach from the base */
	double near = hypot(fmax(fabs(x) - h, 0), fmax(fabs(y) - h, 0));
	if (near > g->reach * (1 + 1e-12))
		return;
	int v = g->nf ? classify_tolerant(g, depth, x, y, h, in, &child, &known) :
	                classify_one(g, depth, x, y, h, in, &child);
	if (v == CELL_OUT)
		return;
	if (v == CELL_IN || depth == g->depth) {
		leaf(g, x, y, h, v == CELL_IN);
		return;
	}
	/* children in U order: the last solution is a neighbour's */
	h /= 2;
	visit(g, depth + 1, x - h, y - h, h, child, known);
	visit(g, depth + 1, x + h, y - h, h, child, known);
	visit(g, depth + 1, x + h, y + h, h, child, known);
	visit(g, depth + 1, x - h, y + h, h, child, known);
}

static ft_status run(struct grid *g, const ft_wsg_opts *o, ft_wsg_set *out)
{
	int d = g->pre.d;

	for (int f = 0; f < g->nf; f++)
		d = g->locked[f].d > d ? g->locked[f].d : d;
	memset(out, 0, sizeof *out);
	g->out = out;
	g->depth = o->depth;
	g->reach = g->pre.R[0];
	g->st = FT_OK;
	out->depth = o->depth;
	/* a little more than the reach, so that the root's sides are off the
	 * outer circle */
	out->half = g->reach * (1 + 1.0 / 64);
	g->stack = malloc(sizeof(double) * 2 * (size_t)(d ? d : 1) * (STACK + 1));
	if (o->keep_cells)
		out->cells = malloc(sizeof *out->cells * 1024);
	if (!g->stack || (o->keep_cells && !out->cells))
		g->st = FT_ENOMEM;
	else
		visit(g, 0, 0, 0, out->half, NULL, 0);
	free(g->stack);
	for (int i = 0; i <= FT_WSG_DEPTH_MAX; i++)
		free(g->lists[i].b);
	free(g->scratch.b);
	if (g->st) {
		ft_wsg_set_free(out);
		return g->st;
	}
	return FT_OK;
}

void ft_wsg_set_free(ft_wsg_set *s)
{
	free(s->cells);
	s->cells = NULL;
	s->ncells = 0;
}

static bool bad_opts(const ft_wsg_opts *o) { return !o || o->depth < 1 || o->depth > FT_WSG_DEPTH_MAX; }

ft_status ft_wsg_reachable(const ft_chain *c, const ft_ranges *r, const ft_wsg_opts *o, ft_wsg_set *out,
                           ft_ws_why *why, int *joint)
{
	ft_ranges phys;
	struct grid g = {.c = c};

	*why = FT_WS_OK;
	memset(out, 0, sizeof *out);
	if (bad_opts(o))
		return FT_EINVAL;
	ft_ranges_physical(c, &phys);
	if (!ft_ranges_inside(r, &phys, c->n, joint))
		return *why = FT_WS_OUTSIDE, FT_EINVAL;
	cond_init(&g.pre, c, r);
	return run(&g, o, out);
}

ft_status ft_wsg_locked(const ft_chain *c, int k, const int *lock, const double *angles, const ft_wsg_opts *o,
                        ft_wsg_set *out, ft_ws_why *why, int *joint)
{
	ft_ranges box;
	unsigned mask = 0;
	struct grid g = {.c = c};

	*why = FT_WS_OK;
	memset(out, 0, sizeof *out);
	if (bad_opts(o))
		return FT_EINVAL;
	ft_status st = ft_ws_lock_box(c, k, lock, angles, &box, &mask, why, joint);
	if (st)
		return st;
	cond_init(&g.pre, c, &box);
	return run(&g, o, out);
}

ft_status ft_wsg_tolerant(const ft_chain *c, const ft_ranges *art, int K, const ft_wsg_opts *o, ft_wsg_set *out,
                          ft_ws_why *why, int *joint)
{
	ft_ranges phys;
	struct grid g = {.c = c, .K = K, .art = art};
	int n = c->n, idx[MAXN];

	*why = FT_WS_OK;
	memset(out, 0, sizeof *out);
	if (bad_opts(o))
		return FT_EINVAL;
	if (K < 1 || K > n - 2)
		return *why = FT_WS_K_RANGE, FT_EINVAL;
	long count = ft_measure_subset_count(n, K);
	if (count < 0)
		return *why = FT_WS_SUBSETS, FT_ELIMIT;
	ft_ranges_physical(c, &phys);
	if (!ft_ranges_inside(art, &phys, n, joint))
		return *why = FT_WS_OUTSIDE, FT_EINVAL;
	g.masks = malloc(sizeof *g.masks * (size_t)count);
	g.locked = malloc(sizeof *g.locked * (size_t)count);
	if (!g.masks || !g.locked) {
		free(g.masks);
		free(g.locked);
		return FT_ENOMEM;
	}
	cond_init(&g.pre, c, art);
	/* every K-subset in lexicographic order; the locked joints' angles are
	 * set per lock-angle box, the others keep their physical ranges */
	for (int i = 0; i < K; i++)
		idx[i] = i;
	for (;;) {
		unsigned mask = 0;
		ft_ranges r = phys;
		for (int i = 0; i < K; i++) {
			mask |= 1u << idx[i];
			r.lo[idx[i]] = r.hi[idx[i]] = (art->lo[idx[i]] + art->hi[idx[i]]) / 2;
		}
		g.masks[g.nf] = mask;
		cond_init(&g.locked[g.nf++], c, &r);
		if (!ft_measure_next_subset(idx, K, n))
			break;
	}
	ft_status st = run(&g, o, out);
	free(g.masks);
	free(g.locked);
	return st;
}
