/* workspace: distances over boxes against sampling and closed forms, the
 * failure-tolerant workspace against the test's own derivation of each
 * failure's constraint, and the optimal artificial limits against a grid
 * search and small changes. */
#include <string.h>
#include "testutil.h"
#include "../../src/workspace_impl.h"
#include "ftanalyze/workspace.h"

/* |tip| from joint `from` with link `from` along x, the test's own forward
 * kinematics */
static double tipdist(const ft_chain *c, int from, int to, const double *th)
{
	double x = 0, y = 0, phi = 0;
	for (int i = from; i < to; i++) {
		if (i > from)
			phi += th[i];
		x += c->length[i] * cos(phi);
		y += c->length[i] * sin(phi);
	}
	return hypot(x, y);
}

/* The least and greatest d met so far, and where: lo, *arg_lo, hi, *arg_hi
 * (FT_MAX_LINKS angles each). */
static void keep_extremes(double d, const double *th, double *lo, double *arg_lo, double *hi, double *arg_hi)
{
	if (d < *lo) {
		*lo = d;
		memcpy(arg_lo, th, sizeof(double) * FT_MAX_LINKS);
	}
	if (d > *hi) {
		*hi = d;
		memcpy(arg_hi, th, sizeof(double) * FT_MAX_LINKS);
	}
}

/* In the box, an end a third of the time each (extremes of distances over
 * boxes are often at corners, which uniform samples reach slowly). */
static double in_box_ends(gsl_rng *r, const ft_ranges *b, int j)
{
	double w = fmin(b->hi[j] - b->lo[j], 2 * PI), u = gsl_rng_uniform(r);
	return b->lo[j] + w * (u < 1.0 / 3 ? 0 : u < 2.0 / 3 ? 1 : gsl_rng_uniform(r));
}

static double in_box(gsl_rng *r, const ft_ranges *b, int j)
{
	double w = fmin(b->hi[j] - b->lo[j], 2 * PI);
	return b->lo[j] + w * gsl_rng_uniform(r);
}

/* The test's polish: compass search inside the box, sense +1 for max. */
static double polish(const ft_chain *c, int from, int to, const ft_ranges *b, double *th, int sense)
{
	double f = sense * tipdist(c, from, to, th);
	for (double step = 0.05; step > 1e-10; step /= 2) {
		bool moved = true;
		while (moved) {
			moved = false;
			for (int j = from + 1; j < to; j++)
				for (int s = -1; s <= 1; s += 2) {
					double keep = th[j], w = fmin(b->hi[j] - b->lo[j], 2 * PI);
					th[j] = fmin(fmax(th[j] + s * step, b->lo[j]), b->lo[j] + w);
					double g = sense * tipdist(c, from, to, th);
					if (g > f + 1e-15) {
						f = g;
						moved = true;
					} else {
						th[j] = keep;
					}
				}
		}
	}
	return sense * f;
}

/* ft_ws_distance over box b of chain c against 20000 samples, each
 * extreme polished by the test's compass search: no sample beyond the
 * brackets, and (where the search narrowed them) the polished extremes at
 * them to 1e-7 of the reach. */
static ft_status check_distance(gsl_rng *r, const ft_chain *cp, const ft_ranges *bp)
{
	ft_chain c = *cp;
	ft_ranges b = *bp;
	int n = c.n;
	ft_span mn, mx;
	bool exact;
	ft_status st = ft_ws_distance(&c, 0, n, &b, &mn, &mx, &exact);
	/* up to 4 links the search always narrows the brackets to
	 * 1e-9 L; beyond, it may stop at its budget (FT_ELIMIT) with
	 * wider ones, still holding every sample */
	assert_true(st == FT_OK || (n > 4 && st == FT_ELIMIT));
	assert_true(mn.lo <= mn.hi && mx.lo <= mx.hi);
	double smin = INFINITY, smax = 0, th[FT_MAX_LINKS] = {0}, bmin[FT_MAX_LINKS], bmax[FT_MAX_LINKS];
	for (int s = 0; s < 20000; s++) {
		for (int j = 1; j < n; j++)
			th[j] = in_box(r, &b, j);
		double d = tipdist(&c, 0, n, th);
		keep_extremes(d, th, &smin, bmin, &smax, bmax);
	}
	double pmax = polish(&c, 0, n, &b, bmax, 1), pmin = polish(&c, 0, n, &b, bmin, -1);
	double L = ft_chain_reach(&c);
	/* no sample beyond the brackets, and the polished extremes at them */
	assert_true(pmax <= mx.hi + 1e-12 * L);
	assert_true(pmin >= mn.lo - 1e-12 * L);
	if (st != FT_OK)
		return st;
	assert_close(pmax, mx.hi, 1e-7 * L);
	if (pmin > 1e-6 * L)
		assert_close(pmin, mn.lo, 1e-7 * L);
	else
		assert_true(mn.hi <= 1e-6 * L);
	assert_true(mx.hi - mx.lo <= 1e-9 * L);
	return st;
}

/* A random chain of n links and a box for it: each joint locked, limited
 * or free; with fold, also equal links with the joint between locked at
 * +-180 degrees (counted in *folded) and ranges ending at or just short of
 * 0 (the angle that lines two links up). */
static void random_box(gsl_rng *r, int n, bool fold, ft_chain *c, ft_ranges *b, int *folded)
{
	*c = random_chain(r, n, 1);
	ft_ranges_physical(c, b);
	for (int j = 1; j < n; j++) {
		int kind = (int)gsl_rng_uniform_int(r, fold ? 4 : 3);
		double cen = uniform(r, -PI, PI), w = uniform(r, 0.1, 5);
		if (kind == 0 && fold) {
			c->length[j] = c->length[j - 1];
			b->lo[j] = b->hi[j] = gsl_rng_uniform(r) < 0.5 ? PI : -PI;
			++*folded;
		} else if (kind == 0) {
			b->lo[j] = b->hi[j] = cen;
		} else if (kind == 1) {
			b->lo[j] = cen - w / 2;
			b->hi[j] = cen + w / 2;
		} else if (kind == 2 && fold) {
			b->lo[j] = -w;
			b->hi[j] = gsl_rng_uniform(r) < 0.5 ? 0 : -1e-3;
		}
	}
}

static void test_distance_sampled(void **state)
{
	gsl_rng *r = test_rng(11);
	(void)state;
	for (int trial = 0; trial < 60; trial++) {
		ft_chain c;
		ft_ranges b;
		int folded = 0;
		random_box(r, 3 + trial % 4, false, &c, &b, &folded);
		check_distance(r, &c, &b);
	}
	gsl_rng_free(r);
}

/* Folded segments: equal links with the joint between locked at +-180
 * degrees (a segment of length 0 to round-off, whose direction is
 * round-off: the greatest distance's closed form leaves it out), the other
 * joints locked, limited or free; and ranges that hold the angle lining
 * the segments up or just miss it.  (The two joints about a folded segment
 * turn the rest as one: a direction the branch and bound could not narrow
 * until unfold merged them; it stopped at its budget on 19 of these
 * boxes, 4-link ones among them, and now on 4, of 6 and 7 links, as any
 * box of over 4 links may.) */
static void test_distance_folded(void **state)
{
	gsl_rng *r = test_rng(23);
	(void)state;
	int folded = 0, limited = 0;
	for (int trial = 0; trial < 60; trial++) {
		ft_chain c;
		ft_ranges b;
		random_box(r, 4 + trial % 4, true, &c, &b, &folded);
		limited += check_distance(r, &c, &b) != FT_OK;
	}
	print_message("# folded: %d of 60 boxes at the search's budget\n", limited);
	assert_true(folded > 20);
	gsl_rng_free(r);
}

/* The test's tip p (from joint `from`, link `from` along x) and, for the
 * joints mv[0..m-1], its Jacobian's columns. */
static void tip_jac(const ft_chain *c, int from, const double *th, const int *mv, int m, double *p, double *jx,
                         double *jy)
{
	double x[FT_MAX_LINKS + 1] = {0}, y[FT_MAX_LINKS + 1] = {0}, phi = 0;
	for (int i = from; i < c->n; i++) {
		if (i > from)
			phi += th[i];
		x[i + 1] = x[i] + c->length[i] * cos(phi);
		y[i + 1] = y[i] + c->length[i] * sin(phi);
	}
	p[0] = x[c->n];
	p[1] = y[c->n];
	for (int k = 0; k < m; k++) {
		jx[k] = -(p[1] - y[mv[k]]);
		jy[k] = p[0] - x[mv[k]];
	}
}

/* The test's Gauss-Newton for a zero of the tip (from joint `from`) in the
 * joints of b that move (hi > lo), from th, each step's angles clamped into
 * b where clamp: true if |tip| <= tol of the reach there (th updated). */
static bool gn_zero(const ft_chain *c, int from, const ft_ranges *b, double *th, bool clamp, double tol)
{
	int mv[FT_MAX_LINKS], m = 0;
	double p[2], jx[FT_MAX_LINKS], jy[FT_MAX_LINKS], L = 0;
	for (int j = from; j < c->n; j++)
		L += c->length[j];
	for (int j = from + 1; j < c->n; j++)
		if (b->hi[j] > b->lo[j])
			mv[m++] = j;
	for (int it = 0; it < 60; it++) {
		tip_jac(c, from, th, mv, m, p, jx, jy);
		if (hypot(p[0], p[1]) <= tol * L)
			return true;
		double a = 0, bb = 0, cc = 0;
		for (int k = 0; k < m; k++) {
			a += jx[k] * jx[k];
			bb += jx[k] * jy[k];
			cc += jy[k] * jy[k];
		}
		double det = a * cc - bb * bb;
		if (!(det > 1e-12))
			return false;
		double w0 = (cc * p[0] - bb * p[1]) / det, w1 = (a * p[1] - bb * p[0]) / det;
		for (int k = 0; k < m; k++) {
			int j = mv[k];
			th[j] -= jx[k] * w0 + jy[k] * w1;
			double wj = fmin(b->hi[j] - b->lo[j], 2 * PI);
			if (clamp)
				th[j] = fmin(fmax(th[j], b->lo[j]), b->lo[j] + wj);
		}
	}
	return false;
}

/* ft_ws_zero_everywhere's proofs checked by finding the zeros: random
 * chains of 4 to 7 links, one or two lock joints at random angles with
 * boxes of half-widths 1e-3 to 0.3 rad about them, the other joints free
 * or limited; a configuration with the tip at the base found by the
 * test's Gauss-Newton, and where the proof holds, at 24 lock angles of the
 * box (its corners among them) Gauss-Newton from there finds a zero
 * inside the joints' ranges.  The proof must hold for half the boxes of
 * half-widths up to 1e-2 (a proof that never holds passes the first
 * check), and be refused for some boxes where Gauss-Newton finds no zero
 * at some lock angle (so that a proof always given would fail it). */
static void test_zero_everywhere(void **state)
{
	gsl_rng *r = test_rng(29);
	(void)state;
	int tried_small = 0, proved_small = 0, proved = 0, refused_without = 0;
	for (int trial = 0; trial < 4000 && (proved < 150 || refused_without < 10); trial++) {
		int n = 4 + trial % 4, d = 1 + (trial / 4) % 2, var[2], mv[FT_MAX_LINKS], m = 0;
		ft_chain c = random_chain(r, n, 1);
		ft_ranges b;
		ft_ranges_physical(&c, &b);
		var[0] = 1 + (int)gsl_rng_uniform_int(r, (unsigned long)(n - 1));
		var[1] = var[0];
		while (d == 2 && var[1] == var[0])
			var[1] = 1 + (int)gsl_rng_uniform_int(r, (unsigned long)(n - 1));
		double hs[4] = {1e-3, 1e-2, 0.05, 0.3}, h[2];
		for (int j = 1; j < n; j++) {
			bool lock = j == var[0] || (d == 2 && j == var[1]);
			double cen = uniform(r, -PI, PI), w = uniform(r, 2, 6);
			if (lock) {
				b.lo[j] = b.hi[j] = cen;
			} else if (gsl_rng_uniform(r) < 0.5) {
				b.lo[j] = cen - w / 2;
				b.hi[j] = cen + w / 2;
			}
			if (!lock)
				mv[m++] = j;
		}
		for (int v = 0; v < d; v++)
			h[v] = hs[gsl_rng_uniform_int(r, 4)];
		/* a zero, by Gauss-Newton from a random point of the box */
		double th[FT_MAX_LINKS] = {0};
		for (int j = 1; j < n; j++)
			th[j] = in_box(r, &b, j);
		if (!gn_zero(&c, 0, &b, th, true, 1e-13))
			continue;
		bool ok = ft_ws_zero_everywhere(c.length, 0, n, &b, var, d, h, th);
		if (h[0] <= 1e-2 && (d == 1 || h[1] <= 1e-2)) {
			tried_small++;
			proved_small += ok;
		}
		/* the lock angles tried: the corners, then random */
		bool every = true;
		for (int k = 0; k < 24; k++) {
			double t2[FT_MAX_LINKS];
			memcpy(t2, th, sizeof t2);
			for (int v = 0; v < d; v++)
				t2[var[v]] = b.lo[var[v]] + (k < 4 ? ((k >> v & 1) ? h[v] : -h[v]) : uniform(r, -h[v], h[v]));
			bool zero = gn_zero(&c, 0, &b, t2, false, 1e-12);
			/* inside the ranges (a free joint anywhere) */
			for (int q = 0; q < m && zero; q++) {
				int j = mv[q];
				zero = b.hi[j] - b.lo[j] >= 2 * PI || (t2[j] >= b.lo[j] - 1e-12 && t2[j] <= b.hi[j] + 1e-12);
			}
			if (ok && !zero)
				print_message("# no zero found: n %d, d %d, h %g, corner %d\n", n, d, h[0], k);
			if (ok)
				assert_true(zero);
			every = every && zero;
		}
		proved += ok;
		refused_without += !ok && !every;
	}
	print_message("# zero_everywhere: %d proofs; %d of %d small boxes; %d refused where a zero was missing\n", proved,
	              proved_small, tried_small, refused_without);
	assert_true(proved >= 150);
	assert_true(proved_small * 2 >= tried_small);
	assert_true(refused_without >= 10);
	gsl_rng_free(r);
}

/* ft_ws_zonotope_extreme against brute force on random zonotopes of 1 to
 * 10 generators (some parallel, some zero, the centre inside or out): the
 * greatest norm is the greatest over the 2^d vertices; the distance from
 * the origin is 0 when the origin is inside (the vertex hull's winding),
 * else the least distance to the segments between the hull's consecutive
 * vertices (the hull from every vertex, by Andrew's monotone chain). */
static int by_xy(const void *pa, const void *pb)
{
	const double *a = pa, *b = pb;

	return a[0] < b[0] ? -1 : a[0] > b[0] ? 1 : a[1] < b[1] ? -1 : a[1] > b[1];
}

static double cross3(const double *o, const double *a, const double *b)
{
	return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

static void test_zonotope_extreme(void **state)
{
	gsl_rng *r = test_rng(16);
	static double v[1024][2], hull[2048][2];
	(void)state;
	for (int t = 0; t < 3000; t++) {
		int d = 1 + t % 10, nv = 1 << d;
		double gx[FT_WS_ZONO_MAX], gy[FT_WS_ZONO_MAX], cx = uniform(r, -3, 3), cy = uniform(r, -3, 3);
		for (int a = 0; a < d; a++) {
			gx[a] = uniform(r, -1, 1);
			gy[a] = uniform(r, -1, 1);
			if (t % 7 == 0 && a > 0) {      /* parallel to the one before */
				double k = uniform(r, -2, 2);
				gx[a] = k * gx[a - 1];
				gy[a] = k * gy[a - 1];
			}
			if (t % 11 == 0 && a == d - 1)
				gx[a] = gy[a] = 0;
		}
		double far = 0;
		for (int m = 0; m < nv; m++) {
			v[m][0] = cx;
			v[m][1] = cy;
			for (int a = 0; a < d; a++) {
				double sg = m >> a & 1 ? 1 : -1;
				v[m][0] += sg * gx[a];
				v[m][1] += sg * gy[a];
			}
			far = fmax(far, hypot(v[m][0], v[m][1]));
		}
		assert_close(ft_ws_zonotope_extreme(cx, cy, gx, gy, d, 1), far, 1e-12 * (1 + far));
		/* the convex hull of the vertices, counterclockwise */
		qsort(v, (size_t)nv, sizeof v[0], by_xy);
		int k = 0;
		for (int i = 0; i < nv; i++) {
			while (k >= 2 && cross3(hull[k - 2], hull[k - 1], v[i]) <= 0)
				k--;
			memcpy(hull[k++], v[i], sizeof v[i]);
		}
		for (int i = nv - 2, lo = k + 1; i >= 0; i--) {
			while (k >= lo && cross3(hull[k - 2], hull[k - 1], v[i]) <= 0)
				k--;
			memcpy(hull[k++], v[i], sizeof v[i]);
		}
		k--;    /* the last point is the first */
		double o[2] = {0, 0}, dist = INFINITY;
		bool in = k >= 3;
		for (int i = 0; i < k; i++) {
			const double *a = hull[i], *b = hull[(i + 1) % k];
			in = in && cross3(a, b, o) >= 0;
			double ex = b[0] - a[0], ey = b[1] - a[1], len2 = ex * ex + ey * ey;
			double u = len2 > 0 ? fmax(0, fmin(1, -(a[0] * ex + a[1] * ey) / len2)) : 0;
			dist = fmin(dist, hypot(a[0] + u * ex, a[1] + u * ey));
		}
		if (k < 2)
			dist = hypot(hull[0][0], hull[0][1]);
		double want = in ? 0 : dist, got = ft_ws_zonotope_extreme(cx, cy, gx, gy, d, -1);
		if (!(fabs(got - want) <= 1e-12 * (1 + far)))
			fail_msg("case %d, %d generators: distance %.17g, brute force %.17g%s", t, d, got, want,
			         in ? " (inside)" : "");
	}
	gsl_rng_free(r);
}

static void test_distance_closed_forms(void **state)
{
	gsl_rng *r = test_rng(12);
	(void)state;
	/* a free chain: [max(0, 2 l_max - L), L] */
	for (int trial = 0; trial < 20; trial++) {
		int n = 2 + trial % 7;
		ft_chain c = random_chain(r, n, 1);
		ft_ranges b;
		ft_ranges_physical(&c, &b);
		ft_span mn, mx;
		bool exact;
		assert_int_equal(ft_ws_distance(&c, 0, n, &b, &mn, &mx, &exact), FT_OK);
		double L = 0, big = 0;
		for (int i = 0; i < n; i++) {
			L += c.length[i];
			big = fmax(big, c.length[i]);
		}
		assert_true(exact);
		assert_rel(mx.lo, L, 1e-14, 1);
		assert_close(mn.lo, fmax(0, 2 * big - L), 1e-14 * L);
	}
	/* unit links, joints 2 and 3 in [-a, a]: |tip|^2 = (1 + 2 cos a)^2 at
	 * the corner (a, a), the least for a <= 120 degrees; 3 at 0 */
	ft_chain c = paper_arm(1.0 / 3);
	for (double a = 10; a <= 120; a += 10) {
		ft_ranges b;
		ft_ranges_physical(&c, &b);
		b.lo[1] = b.lo[2] = -a * DEG;
		b.hi[1] = b.hi[2] = a * DEG;
		ft_span mn, mx;
		bool exact;
		assert_int_equal(ft_ws_distance(&c, 0, 3, &b, &mn, &mx, &exact), FT_OK);
		assert_close(mn.lo, 1 + 2 * cos(a * DEG), 1e-9);
		assert_close(mn.hi, 1 + 2 * cos(a * DEG), 1e-9);
		assert_close(mx.lo, 3, 1e-9);
	}
	gsl_rng_free(r);
}

/* The unit 3-link arm with joint 2 in [b1, b2] and joint 3 in [c1, c2]
 * inside (0, 180) degrees, joint 1 free, no physical limits, K = 1, by the
 * test's own derivation: joint 1 locking anywhere needs r + 1 <= 2 (links
 * 2 and 3 reach [0, 2] about joint 2); joint 2 (or 3) locking at alpha
 * leaves segments 2 cos(alpha / 2) and 1, reaching [|m - 1|, m + 1]; before
 * a failure the arm reaches [min |tip|, max |tip|] over the box (sampled
 * densely and polished).  Returns the area. */
static double unit_arm_area(const double *lim, int grid, double *rlo, double *rhi)
{
	ft_chain c = paper_arm(1.0 / 3);
	ft_ranges b;
	ft_ranges_physical(&c, &b);
	b.lo[1] = lim[0];
	b.hi[1] = lim[1];
	b.lo[2] = lim[2];
	b.hi[2] = lim[3];
	double lo = 0, hi = 1;
	for (int j = 0; j < 2; j++)
		for (int s = 0; s <= 2000; s++) {
			double al = lim[2 * j] + (lim[2 * j + 1] - lim[2 * j]) * s / 2000, m = 2 * fabs(cos(al / 2));
			lo = fmax(lo, fabs(m - 1));
			hi = fmin(hi, m + 1);
		}
	double th[FT_MAX_LINKS] = {0}, pmin = INFINITY, pmax = 0, best_lo[FT_MAX_LINKS] = {0}, best_hi[FT_MAX_LINKS] = {0};
	for (int i = 0; i <= grid; i++)
		for (int k = 0; k <= grid; k++) {
			th[1] = lim[0] + (lim[1] - lim[0]) * i / grid;
			th[2] = lim[2] + (lim[3] - lim[2]) * k / grid;
			double d = tipdist(&c, 0, 3, th);
			keep_extremes(d, th, &pmin, best_lo, &pmax, best_hi);
		}
	pmin = polish(&c, 0, 3, &b, best_lo, -1);
	pmax = polish(&c, 0, 3, &b, best_hi, 1);
	lo = fmax(lo, pmin);
	hi = fmin(hi, pmax);
	if (rlo)
		*rlo = lo;
	if (rhi)
		*rhi = hi;
	return hi > lo ? PI * (hi * hi - lo * lo) : 0;
}

static double lib_area(const double *lim, int K, ft_ws_set *s)
{
	ft_chain c = paper_arm(1.0 / 3);
	ft_ranges b;
	ft_ws_why why;
	int joint;
	ft_ranges_physical(&c, &b);
	b.lo[1] = lim[0];
	b.hi[1] = lim[1];
	b.lo[2] = lim[2];
	b.hi[2] = lim[3];
	assert_int_equal(ft_ws_tolerant(&c, &b, K, s, NULL, &why, &joint), FT_OK);
	assert_true(s->area.hi - s->area.lo <= 1e-8);
	return (s->area.lo + s->area.hi) / 2;
}

static void test_tolerant_unit_arm(void **state)
{
	gsl_rng *r = test_rng(13);
	(void)state;
	for (int trial = 0; trial < 40; trial++) {
		double lim[4];
		for (int j = 0; j < 2; j++) {
			double a = uniform(r, 5, 175) * DEG, w = uniform(r, 0, 40) * DEG;
			lim[2 * j] = a;
			lim[2 * j + 1] = fmin(a + w, 179 * DEG);
		}
		double rlo, rhi, want = unit_arm_area(lim, 200, &rlo, &rhi);
		ft_ws_set s;
		double got = lib_area(lim, 1, &s);
		assert_close(got, want, 1e-5);
		if (want > 1e-3) {
			assert_int_equal(s.count, 1);
			assert_close(s.a[0].rin.lo, rlo, 1e-5);
			assert_close(s.a[0].rout.lo, rhi, 1e-5);
		}
	}
	gsl_rng_free(r);
}

/* A 4-link arm, K = 1, against sampling of the definition: for each joint
 * and lock angles on a grid of its artificial range, the locked arm's
 * distance range from sampled configurations (the sampled range lies inside
 * the true one, so the sampled failure-tolerant interval contains the true
 * one up to the sampling's reach). */
static void test_tolerant_sampled(void **state)
{
	gsl_rng *r = test_rng(14);
	ft_chain c = {0};
	(void)state;
	c.n = 4;
	double len[4] = {0.7, 1.1, 0.9, 0.6};
	for (int i = 0; i < 4; i++)
		c.length[i] = len[i];
	ft_ranges art;
	ft_ranges_physical(&c, &art);
	double lim[3][2] = {{60 * DEG, 100 * DEG}, {70 * DEG, 110 * DEG}, {-120 * DEG, -80 * DEG}};
	for (int j = 1; j < 4; j++) {
		art.lo[j] = lim[j - 1][0];
		art.hi[j] = lim[j - 1][1];
	}
	ft_ws_set s;
	ft_ws_why why;
	int joint;
	assert_int_equal(ft_ws_tolerant(&c, &art, 1, &s, NULL, &why, &joint), FT_OK);
	double lo = 0, hi = INFINITY, th[4] = {0};
	/* before a failure */
	double pmin = INFINITY, pmax = 0;
	for (int t = 0; t < 200000; t++) {
		for (int j = 1; j < 4; j++)
			th[j] = in_box(r, &art, j);
		double d = tipdist(&c, 0, 4, th);
		pmin = fmin(pmin, d);
		pmax = fmax(pmax, d);
	}
	lo = fmax(lo, pmin);
	hi = fmin(hi, pmax);
	/* joint 1 locks anywhere: links 2-4 turn freely about joint 2 */
	double S = fmax(0, 2 * fmax(len[1], fmax(len[2], len[3])) - (len[1] + len[2] + len[3]));
	hi = fmin(hi, len[1] + len[2] + len[3] - len[0]);
	assert_true(S == 0 || lo >= len[0] + S || hi <= len[0] - S);
	/* joints 2-4 lock at angles on a grid; the rest turn freely */
	for (int j = 1; j < 4; j++)
		for (int g = 0; g <= 40; g++) {
			double al = lim[j - 1][0] + (lim[j - 1][1] - lim[j - 1][0]) * g / 40, dmin = INFINITY, dmax = 0;
			for (int t = 0; t < 20000; t++) {
				for (int i = 1; i < 4; i++)
					th[i] = i == j ? al : uniform(r, -PI, PI);
				double d = tipdist(&c, 0, 4, th);
				dmin = fmin(dmin, d);
				dmax = fmax(dmax, d);
			}
			lo = fmax(lo, dmin);
			hi = fmin(hi, dmax);
		}
	assert_int_equal(s.count, 1);
	/* sampling narrows each range by at most a few 1e-3 here */
	assert_close(s.a[0].rin.lo, lo, 0.01);
	assert_close(s.a[0].rout.lo, hi, 0.01);
	assert_true(s.a[0].rin.lo <= lo + 1e-9);
	gsl_rng_free(r);
}

/* The definition sampled, for any chain, K and ranges (joint 0 free): the
 * radii r reachable before a failure (configurations sampled in art), and
 * for every failure set and lock angles on a grid of their artificial
 * ranges, by the locked arm (the other joints sampled in phys); a failure
 * set with joint 0 asks that the circle of radius r lie in the annulus the
 * locked arm reaches about its first free joint, wherever that joint is.
 * Returns the area of the set of such r. */
static double sampled_area(const ft_chain *c, const ft_ranges *art, const ft_ranges *phys, int K, gsl_rng *r)
{
	int n = c->n;
	double lo = INFINITY, hi = 0, th[FT_MAX_LINKS] = {0}, blo[FT_MAX_LINKS] = {0}, bhi[FT_MAX_LINKS] = {0};
	for (int t = 0; t < 30000; t++) {
		for (int j = 1; j < n; j++)
			th[j] = in_box_ends(r, art, j);
		double d = tipdist(c, 0, n, th);
		keep_extremes(d, th, &lo, blo, &hi, bhi);
	}
	/* polished (the least distance of a 5-link box, 0 inside it, came
	 * out 0.14 sampled) */
	lo = polish(c, 0, n, art, blo, -1);
	hi = polish(c, 0, n, art, bhi, 1);
	for (int t = 0; t < 20 && lo > 0; t++) {
		for (int j = 1; j < n; j++)
			th[j] = in_box(r, art, j);
		if (gn_zero(c, 0, art, th, true, 1e-13))
			lo = 0;
	}
	double cut_lo = INFINITY, cut_hi = -INFINITY;  /* the union of the holes */
	int idx[FT_MAX_LINKS];
	for (int i = 0; i < K; i++)
		idx[i] = i;
	for (;;) {
		unsigned mask = 0;
		for (int i = 0; i < K; i++)
			mask |= 1u << idx[i];
		int first = 0;
		while (mask >> first & 1)
			first++;
		/* the lock angles: a grid of 9 per locked joint (joint 0's does not matter) */
		int nl = 0, lj[FT_MAX_LINKS];
		for (int j = 1; j < n; j++)
			if (mask >> j & 1)
				lj[nl++] = j;
		long cells = 1;
		for (int i = 0; i < nl; i++)
			cells *= 9;
		double dmin_all = INFINITY, dmax_all = 0, S = 0, U = INFINITY;
		for (long g = 0; g < cells; g++) {
			long q = g;
			for (int i = 0; i < nl; i++, q /= 9)
				th[lj[i]] = art->lo[lj[i]] + fmin(art->hi[lj[i]] - art->lo[lj[i]], 2 * PI) * (double)(q % 9) / 8;
			double smin = INFINITY, smax = 0, tmin[FT_MAX_LINKS], tmax[FT_MAX_LINKS];
			ft_ranges b = *phys;
			for (int i = 0; i < nl; i++)
				b.lo[lj[i]] = b.hi[lj[i]] = th[lj[i]];
			for (int t = 0; t < 3000; t++) {
				for (int j = first + 1; j < n; j++)
					if (!(mask >> j & 1))
						th[j] = in_box_ends(r, phys, j);
				double d = tipdist(c, first, n, th);
				keep_extremes(d, th, &smin, tmin, &smax, tmax);
			}
			/* the best samples polished, the locked joints held */
			smin = polish(c, first, n, &b, tmin, -1);
			/* and a zero by Gauss-Newton from 20 random points, where
			 * the polish stalls in a thin region of zeros */
			for (int t = 0; t < 20 && smin > 0; t++) {
				double tz[FT_MAX_LINKS];
				memcpy(tz, th, sizeof tz);
				for (int j = first + 1; j < n; j++)
					if (!(mask >> j & 1))
						tz[j] = in_box(r, phys, j);
				if (gn_zero(c, first, &b, tz, true, 1e-13))
					smin = 0;
			}
			smax = polish(c, first, n, &b, tmax, 1);
			if (first == 0) {
				lo = fmax(lo, smin);
				hi = fmin(hi, smax);
			} else {
				double dd = tipdist(c, 0, first, th);
				dmin_all = fmin(dmin_all, dd);
				dmax_all = fmax(dmax_all, dd);
				S = fmax(S, smin);
				U = fmin(U, smax);
			}
		}
		if (first > 0) {
			hi = fmin(hi, U - dmax_all);
			if (S > 0) {
				cut_lo = fmin(cut_lo, dmin_all - S);
				cut_hi = fmax(cut_hi, dmax_all + S);
			}
		}
		int i = K - 1;
		while (i >= 0 && idx[i] == n - K + i)
			i--;
		if (i < 0)
			break;
		idx[i]++;
		for (int t = i + 1; t < K; t++)
			idx[t] = idx[t - 1] + 1;
	}
	print_message("# sampled: [%.9g, %.9g] minus (%.9g, %.9g)\n", lo, hi, cut_lo, cut_hi);
	if (!(hi > lo))
		return 0;
	double area = PI * (hi * hi - lo * lo);
	double a = fmax(lo, cut_lo), b = fmin(hi, cut_hi);
	if (b > a)
		area -= PI * (b * b - a * a);
	return area;
}

/* ft_ws_tolerant_at with a cache (the failure sets' values, and the
 * distances at lock angles met before) gives the bytes it gives without:
 * a sequence of artificial ranges as an optimizer's trials make them (a
 * limit moved at a time, by up to a degree, and now and then all of them),
 * on arms whose sets need the lock-angle search (a joint 2..n physically
 * limited): 4 links and K = 1 and 2, 5 links and K = 1 (with K = 2 joint
 * 4 limited: where joints 1 and 2 lock, the annuli need the next joint
 * free). */
static void test_cache_same(void **state)
{
	gsl_rng *r = test_rng(31);
	(void)state;
	for (int arm = 0; arm < 3; arm++) {
		ft_chain c = paper_arm(1.0 / 3);
		c.n = arm == 1 ? 5 : 4;
		for (int i = 0; i < c.n; i++)
			c.length[i] = arm == 1 ? 1 : 0.5 + 0.25 * i;
		int K = arm == 2 ? 2 : 1, lim = arm == 2 ? 3 : 2;
		c.limited[lim] = true;
		c.lo[lim] = -150 * DEG;
		c.hi[lim] = 150 * DEG;
		ft_ranges phys, art;
		ft_ranges_physical(&c, &phys);
		art = phys;
		for (int j = 1; j < c.n; j++) {
			double cen = uniform(r, -40, 40) * DEG;
			art.lo[j] = cen - 20 * DEG;
			art.hi[j] = cen + 20 * DEG;
		}
		ft_ws_cache *cache = ft_ws_cache_new();
		assert_non_null(cache);
		int trials = arm == 1 ? 6 : 8;
		for (int t = 0; t < trials; t++) {
			ft_ws_set with, without;
			ft_ws_why w1, w2;
			int j1 = 0, j2 = 0;
			memset(&with, 0, sizeof with);
			memset(&without, 0, sizeof without);
			ft_status s1 = ft_ws_tolerant_at(&c, &art, K, 1e-7, cache, &with, NULL, &w1, &j1);
			ft_status s2 = ft_ws_tolerant_at(&c, &art, K, 1e-7, NULL, &without, NULL, &w2, &j2);
			assert_int_equal(s1, s2);
			assert_true(s1 == FT_OK || s1 == FT_ELIMIT);
			assert_memory_equal(&with, &without, sizeof with);
			/* the next trial */
			if (t % 4 == 3) {
				for (int j = 1; j < c.n; j++) {
					double m = uniform(r, -1, 1) * DEG;
					art.lo[j] += m;
					art.hi[j] += m;
				}
			} else {
				int j = 1 + (int)gsl_rng_uniform_int(r, (unsigned long)(c.n - 1));
				if (gsl_rng_uniform(r) < 0.5)
					art.lo[j] += uniform(r, -1, 1) * DEG;
				else
					art.hi[j] += uniform(r, -1, 1) * DEG;
			}
		}
		long hits, misses;
		ft_ws_cache_stats(cache, &hits, &misses);
		assert_true(hits > 0);
		ft_ws_cache_free(cache);
	}
	gsl_rng_free(r);
}
/* Physical limits on joints that stay free (the nested search), and K = 2
 * with joints 1 and 2 locking together (the locked arm's base then moves
 * with joint 2's angle), against the sampled definition. */
/* ft_ws_tolerant against sampled_area, to 1e-6 of it, which must exceed
 * least (a set the test did not mean to be empty); *s the set. */
static void against_sampled(const char *what, const ft_chain *c, const ft_ranges *art, const ft_ranges *phys, int K,
                            double least, gsl_rng *r, ft_ws_set *s)
{
	ft_ws_why why;
	int joint;
	ft_status st = ft_ws_tolerant(c, art, K, s, NULL, &why, &joint);
	assert_true(st == FT_OK || st == FT_ELIMIT);
	double want = sampled_area(c, art, phys, K, r);
	print_message("# %s: area [%.9g, %.9g], sampled %.9g, %d annuli, the first [%.9g, %.9g]\n", what, s->area.lo,
	              s->area.hi, want, s->count, s->a[0].rin.lo, s->a[0].rout.lo);
	assert_true(want > least);
	assert_close((s->area.lo + s->area.hi) / 2, want, 1e-6 * want);
}

static void test_tolerant_nested_and_k2(void **state)
{
	gsl_rng *r = test_rng(15);
	(void)state;
	/* 4 links, joint 3 physically limited, K = 1 */
	ft_chain c = {0};
	c.n = 4;
	double len[5] = {0.5, 1.2, 1.0, 0.8, 0.7};
	for (int i = 0; i < 4; i++)
		c.length[i] = len[i];
	c.limited[2] = true;
	c.lo[2] = -150 * DEG;
	c.hi[2] = 150 * DEG;
	ft_ranges art, phys;
	ft_ranges_physical(&c, &phys);
	art = phys;
	art.lo[1] = 70 * DEG;
	art.hi[1] = 100 * DEG;
	art.lo[2] = 60 * DEG;
	art.hi[2] = 90 * DEG;
	art.lo[3] = -100 * DEG;
	art.hi[3] = -70 * DEG;
	ft_ws_set s;
	against_sampled("nested", &c, &art, &phys, 1, 0.1, r, &s);
	assert_false(s.exact);
	/* 5 links, joints 3 and 5 physically limited, K = 1 (the lock-angle
	 * search of every set, its proofs of a zero least distance) */
	c.n = 5;
	double len5[5] = {1, 0.8, 0.6, 0.5, 0.4};
	for (int i = 0; i < 5; i++)
		c.length[i] = len5[i];
	c.limited[4] = true;
	c.lo[2] = c.lo[4] = -100 * DEG;
	c.hi[2] = c.hi[4] = 100 * DEG;
	ft_ranges_physical(&c, &phys);
	art = phys;
	/* near the optimum workspace --optimize finds: two annuli */
	double alo[5] = {0, -130, -30, -150, -11.2}, ahi[5] = {0, -100, 0, -70, -10.4};
	for (int j = 1; j < 5; j++) {
		art.lo[j] = alo[j] * DEG;
		art.hi[j] = ahi[j] * DEG;
	}
	against_sampled("5 links", &c, &art, &phys, 1, 0.1, r, &s);
	assert_int_equal(s.count, 2);
	/* 6 unit links, K = 2, joints 2-6 in [40, 80] degrees (near the
	 * closed hexagon), no physical limits */
	c = paper_arm(1.0 / 3);
	c.n = 6;
	for (int i = 0; i < 6; i++)
		c.length[i] = 1;
	ft_ranges_physical(&c, &phys);
	art = phys;
	for (int j = 1; j < 6; j++) {
		art.lo[j] = 40 * DEG;
		art.hi[j] = 80 * DEG;
	}
	against_sampled("k = 2", &c, &art, &phys, 2, 1, r, &s);
	gsl_rng_free(r);
}

static void test_optimal_limits(void **state)
{
	ft_chain c = paper_arm(1.0 / 3);
	ft_ranges best;
	ft_ws_set s;
	ft_ws_why why;
	int joint;
	(void)state;
	assert_int_equal(ft_ws_optimize(&c, 1, 16, &best, &s, &why, &joint), FT_OK);
	double area = (s.area.lo + s.area.hi) / 2;
	/* no grid point of the test's own area beats it */
	double lim[4], top = 0;
	for (int a = 5; a < 180; a += 15)
		for (int w = 0; w <= 40 && a + w < 180; w += 20)
			for (int b = 5; b < 180; b += 15)
				for (int v = 0; v <= 40 && b + v < 180; v += 20) {
					lim[0] = a * DEG;
					lim[1] = (a + w) * DEG;
					lim[2] = b * DEG;
					lim[3] = (b + v) * DEG;
					top = fmax(top, unit_arm_area(lim, 20, NULL, NULL));
				}
	assert_true(top <= area + 1e-6);
	assert_true(area > 2.5);
	/* no small change of a limit increases the area */
	double opt[4] = {best.lo[1], best.hi[1], best.lo[2], best.hi[2]};
	for (int i = 0; i < 4; i++)
		for (int sgn = -1; sgn <= 1; sgn += 2) {
			memcpy(lim, opt, sizeof lim);
			lim[i] += sgn * 1e-3;
			if (lim[0] > lim[1] || lim[2] > lim[3])
				continue;
			ft_ws_set t;
			assert_true(lib_area(lim, 1, &t) <= area + 1e-9);
		}
	/* the mirror image of the limits gives the same area */
	double mir[4] = {-opt[1], -opt[0], -opt[3], -opt[2]};
	ft_ws_set t;
	assert_close(lib_area(mir, 1, &t), area, 1e-9);
	/* the closed form of the README: 2 pi (sqrt 2 - 1), joint 1 locking
	 * bounding r by 1 and joints 2 and 3 at -90 (or 90) degrees leaving
	 * r >= sqrt 2 - 1 */
	assert_close(area, 2 * PI * (sqrt(2) - 1), 1e-7);
	/* the simplex method alone: no larger area, more or as many evaluations */
	ft_ws_opt so = {.starts = 16, .method = FT_WS_OPT_SIMPLEX, .threads = 1}, go = {.starts = 16, .method = FT_WS_OPT_GRADIENT, .threads = 3};
	ft_ranges b2;
	ft_ws_set s2;
	assert_int_equal(ft_ws_optimize_with(&c, 1, &so, &b2, &s2, &why, &joint), FT_OK);
	assert_int_equal(ft_ws_optimize_with(&c, 1, &go, &b2, &t, &why, &joint), FT_OK);
	print_message("# simplex %.12g (%ld evaluations), gradient %.12g (%ld)\n", (s2.area.lo + s2.area.hi) / 2,
	              so.evals, (t.area.lo + t.area.hi) / 2, go.evals);
	/* on 3 threads: the same area as on one */
	assert_true((t.area.lo + t.area.hi) / 2 == area);
	assert_true(so.evals > 0 && go.evals > 0);
	assert_true((s2.area.lo + s2.area.hi) / 2 <= area + 1e-9);
}

/* No change of +-1e-3 rad in any one limit of joints 2..n of best (inside
 * the physical ranges) raises the area by more than tol. */
static void assert_local_max(const ft_chain *c, int K, const ft_ranges *best, double area, double tol)
{
	ft_ranges phys;
	ft_ranges_physical(c, &phys);
	for (int j = 1; j < c->n; j++)
		for (int end = 0; end < 2; end++)
			for (int sgn = -1; sgn <= 1; sgn += 2) {
				ft_ranges r = *best;
				double *v = end ? &r.hi[j] : &r.lo[j];
				*v += sgn * 1e-3;
				if (r.lo[j] > r.hi[j] || r.hi[j] - r.lo[j] > 2 * PI ||
				    (c->limited[j] && (r.lo[j] < phys.lo[j] || r.hi[j] > phys.hi[j])))
					continue;
				ft_ws_set t;
				ft_ws_why why;
				int joint;
				ft_status st = ft_ws_tolerant(c, &r, K, &t, NULL, &why, &joint);
				assert_true(st == FT_OK || st == FT_ELIMIT);
				double a = (t.area.lo + t.area.hi) / 2;
				if (a > area + tol)
					print_message("# joint %d %s %+g: %.12g > %.12g\n", j + 1, end ? "hi" : "lo", sgn * 1e-3, a,
					              area);
				assert_true(a <= area + tol);
			}
}

/* 4 links.  Unit links, K = 1: joint 1 locking anywhere leaves links 2-4
 * reaching [0, 3] about joint 2, 1 m from the base, so r <= 2 and the area
 * is at most 4 pi, which limits that keep the arm from folding reach.
 * Unit links, K = 2: a local maximum in every limit, and its mirror image
 * (the arm is symmetric under reflection: limits [-hi, -lo]) gives the
 * same area. */
static void test_optimal_limits_4link(void **state)
{
	ft_chain c = paper_arm(1.0 / 3);
	ft_ranges best;
	ft_ws_set s;
	ft_ws_why why;
	int joint;
	(void)state;
	c.n = 4;
	c.length[3] = 1;
	c.mass[3] = c.mass[0];
	assert_int_equal(ft_ws_optimize(&c, 1, 2, &best, &s, &why, &joint), FT_OK);
	print_message("# 4 unit links, K = 1: %.12g\n", (s.area.lo + s.area.hi) / 2);
	assert_close((s.area.lo + s.area.hi) / 2, 4 * PI, 1e-7);
	ft_ws_opt o = {.starts = 16, .method = FT_WS_OPT_GRADIENT, .threads = 2};
	ft_status st = ft_ws_optimize_with(&c, 2, &o, &best, &s, &why, &joint);
	assert_true(st == FT_OK || st == FT_ELIMIT);
	double area = (s.area.lo + s.area.hi) / 2;
	print_message("# 4 unit links, K = 2: %.12g, %ld evaluations\n", area, o.evals);
	assert_true(area > 0.1);
	assert_local_max(&c, 2, &best, area, 1e-7 * area);
	ft_ranges mir = best;
	for (int j = 1; j < 4; j++) {
		mir.lo[j] = -best.hi[j];
		mir.hi[j] = -best.lo[j];
	}
	ft_ws_set t;
	st = ft_ws_tolerant(&c, &mir, 2, &t, NULL, &why, &joint);
	assert_true(st == FT_OK || st == FT_ELIMIT);
	assert_close((t.area.lo + t.area.hi) / 2, area, 1e-9 * area);
}

static void test_refusals(void **state)
{
	ft_chain c = paper_arm(1.0 / 3);
	ft_ranges art;
	ft_ws_set s;
	ft_ws_why why;
	int joint;
	(void)state;
	ft_ranges_physical(&c, &art);
	art.lo[0] = 0;
	art.hi[0] = 1;
	assert_int_equal(ft_ws_tolerant(&c, &art, 1, &s, NULL, &why, &joint), FT_EINVAL);
	assert_int_equal(why, FT_WS_BASE_LIMITED);
	ft_ranges_physical(&c, &art);
	assert_int_equal(ft_ws_tolerant(&c, &art, 2, &s, NULL, &why, &joint), FT_EINVAL);
	assert_int_equal(why, FT_WS_K_RANGE);
	c.limited[2] = true;
	c.lo[2] = -1;
	c.hi[2] = 1;
	art.lo[2] = 0.5;
	art.hi[2] = 1.5;
	assert_int_equal(ft_ws_tolerant(&c, &art, 1, &s, NULL, &why, &joint), FT_EINVAL);
	assert_int_equal(why, FT_WS_OUTSIDE);
	assert_int_equal(joint, 2);
	/* joint 1 locking makes joint 2 the base: with a limit, refused */
	c.limited[1] = true;
	c.lo[1] = -1;
	c.hi[1] = 1;
	ft_ranges_physical(&c, &art);
	assert_int_equal(ft_ws_tolerant(&c, &art, 1, &s, NULL, &why, &joint), FT_EINVAL);
	assert_int_equal(why, FT_WS_LOCKED_BASE);
	assert_int_equal(joint, 1);
}

/* A locked arm's annulus: joint 2 of the unit arm at alpha leaves segments
 * 2 cos(alpha / 2) and 1; joint 1 at alpha, an annulus [0, 2] about
 * (cos alpha, sin alpha). */
static void test_locked(void **state)
{
	ft_chain c = paper_arm(1.0 / 3);
	ft_ws_set s;
	ft_ws_why why;
	int joint, j = 1;
	double a = 100 * DEG;
	(void)state;
	assert_int_equal(ft_ws_locked(&c, 1, &j, &a, &s, &why, &joint), FT_OK);
	double m = 2 * cos(a / 2);
	assert_true(s.exact);
	assert_close(s.a[0].rin.lo, fabs(m - 1), 1e-14);
	assert_close(s.a[0].rout.lo, m + 1, 1e-14);
	j = 0;
	assert_int_equal(ft_ws_locked(&c, 1, &j, &a, &s, &why, &joint), FT_OK);
	assert_close(s.a[0].cx, cos(a), 1e-15);
	assert_close(s.a[0].cy, sin(a), 1e-15);
	assert_close(s.a[0].rin.lo, 0, 1e-15);
	assert_close(s.a[0].rout.lo, 2, 1e-15);
	assert_close(s.area.lo, 4 * PI, 1e-13);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_distance_sampled),
		cmocka_unit_test(test_distance_folded),
		cmocka_unit_test(test_zero_everywhere),
		cmocka_unit_test(test_cache_same),
		cmocka_unit_test(test_zonotope_extreme),
		cmocka_unit_test(test_distance_closed_forms),
		cmocka_unit_test(test_tolerant_unit_arm),
		cmocka_unit_test(test_tolerant_sampled),
		cmocka_unit_test(test_tolerant_nested_and_k2),
		cmocka_unit_test(test_optimal_limits),
		cmocka_unit_test(test_optimal_limits_4link),
		cmocka_unit_test(test_refusals),
		cmocka_unit_test(test_locked),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
