/* wsgrid: the certified cells against the annular method's closed forms,
 * against the reachable set of an arm with joint 1 limited in closed form
 * (polar coordinates) and against sampled configurations, locked and
 * failure-tolerant cells against the test's own brute-force inverse
 * kinematics, and mirror symmetry.  FT_TEST_SCALE (default 1) scales the
 * sample counts and, below 0.5, takes the quadtrees one level coarser. */
#include <string.h>
#include "testutil.h"
#include "ftanalyze/workspace.h"
#include "ftanalyze/wsgrid.h"

static int depth(int d) { return test_scale() < 0.5 ? d - 1 : d; }

/* a bracket's allowed relative width at depth(8), doubled a level coarser */
static double wide(double w) { return test_scale() < 0.5 ? 2 * w : w; }

static void tip(const ft_chain *c, const double *th, double *x, double *y)
{
	double phi = 0;
	*x = *y = 0;
	for (int i = 0; i < c->n; i++) {
		phi += th[i];
		*x += c->length[i] * cos(phi);
		*y += c->length[i] * sin(phi);
	}
}

static ft_chain arm(int n, const double *l)
{
	ft_chain c = {.n = n};
	for (int i = 0; i < n; i++) {
		c.length[i] = l[i];
		c.mass[i] = 1;
	}
	ft_chain_default_rods(&c);
	return c;
}

/* Joint j of c limited to [lo, hi] degrees. */
static void limit(ft_chain *c, int j, double lo, double hi)
{
	c->limited[j] = true;
	c->lo[j] = lo * DEG;
	c->hi[j] = hi * DEG;
}

/* Is (x, y) in a leaf that is not OUT?  A bitmap of the finest cells. */
struct map {
	int side;
	double half;
	unsigned char *bit;     /* 1 unknown, 2 in */
};

static struct map map_of(const ft_wsg_set *s)
{
	struct map m = {1 << s->depth, s->half, NULL};
	m.bit = calloc((size_t)m.side * (size_t)m.side, 1);
	assert_non_null(m.bit);
	double w = 2 * s->half / m.side;
	for (long i = 0; i < s->ncells; i++) {
		const ft_wsg_cell *c = &s->cells[i];
		int x0 = (int)lround((c->x - c->h + s->half) / w), x1 = (int)lround((c->x + c->h + s->half) / w);
		int y0 = (int)lround((c->y - c->h + s->half) / w), y1 = (int)lround((c->y + c->h + s->half) / w);
		for (int a = x0; a < x1; a++)
			for (int b = y0; b < y1; b++)
				m.bit[(size_t)b * (size_t)m.side + (size_t)a] = c->in ? 2 : 1;
	}
	return m;
}

/* the state of the finest cell at (x, y), the most of the cells within
 * 1e-9 of it (a point on a side belongs to both) */
static int map_at(const struct map *m, double x, double y)
{
	double w = 2 * m->half / m->side;
	int best = 0;
	for (int dx = -1; dx <= 1; dx++)
		for (int dy = -1; dy <= 1; dy++) {
			int a = (int)floor((x + dx * 1e-9 + m->half) / w), b = (int)floor((y + dy * 1e-9 + m->half) / w);
			if (a >= 0 && b >= 0 && a < m->side && b < m->side && m->bit[(size_t)b * (size_t)m->side + (size_t)a] > best)
				best = m->bit[(size_t)b * (size_t)m->side + (size_t)a];
		}
	return best;
}

/* Arcs: the measure of the union of [a0, a1] and [b0, b1] on the circle,
 * each of length below 2 pi (else the whole circle). */
static double arcs_measure(double a0, double a1, double b0, double b1)
{
	double lo[4], hi[4];
	int k = 0;
	if (a1 - a0 >= 2 * PI || b1 - b0 >= 2 * PI)
		return 2 * PI;
	double e[2][2] = {{a0, a1}, {b0, b1}};
	for (int i = 0; i < 2; i++) {
		if (e[i][1] < e[i][0])
			continue;
		double s = fmod(fmod(e[i][0], 2 * PI) + 2 * PI, 2 * PI), t = s + (e[i][1] - e[i][0]);
		if (t <= 2 * PI) {
			lo[k] = s, hi[k++] = t;
		} else {
			lo[k] = s, hi[k++] = 2 * PI;
			lo[k] = 0, hi[k++] = t - 2 * PI;
		}
	}
	/* sort and merge */
	for (int i = 1; i < k; i++)
		for (int j = i; j > 0 && lo[j] < lo[j - 1]; j--) {
			double t = lo[j]; lo[j] = lo[j - 1]; lo[j - 1] = t;
			t = hi[j]; hi[j] = hi[j - 1]; hi[j - 1] = t;
		}
	double m = 0, cl = -1, ch = -1;
	for (int i = 0; i < k; i++) {
		if (lo[i] > ch) {
			m += ch - cl;
			cl = lo[i];
			ch = hi[i];
		} else {
			ch = fmax(ch, hi[i]);
		}
	}
	return m + ch - cl;
}

/* Joint 1 in [a, b], the free links 2..n an annulus [rmin, rmax] about the
 * tip of link 1 (length l1): at radius r the directions psi of that
 * annulus about (l1, 0) are |psi| in [psi1, psi2] by the law of cosines,
 * and the reachable directions [a, b] (+) that set. */
static void polar_arcs(double l1, double rmin, double rmax, double a, double b, double r, double *arc)
{
	double chi = (r * r + l1 * l1 - rmin * rmin) / (2 * r * l1), clo = (r * r + l1 * l1 - rmax * rmax) / (2 * r * l1);
	if (clo > 1 || chi < -1) {
		arc[0] = 0, arc[1] = -1, arc[2] = 0, arc[3] = -1;
		return;
	}
	double p1 = acos(fmin(chi, 1)), p2 = acos(fmax(clo, -1));
	arc[0] = a + p1, arc[1] = b + p2, arc[2] = a - p2, arc[3] = b - p1;
}

static double polar_area(double l1, double rmin, double rmax, double a, double b)
{
	int steps = 20000;
	double lo = fmax(0, l1 - rmax), hi = l1 + rmax, h = (hi - lo) / steps, area = 0, arc[4];
	for (int i = 0; i < steps; i++) {
		double r = lo + (i + 0.5) * h;
		polar_arcs(l1, rmin, rmax, a, b, r, arc);
		area += r * arcs_measure(arc[0], arc[1], arc[2], arc[3]) * h;
	}
	return area;
}

static bool polar_in(double l1, double rmin, double rmax, double a, double b, double x, double y)
{
	double r = hypot(x, y), psi = atan2(y, x), arc[4];
	polar_arcs(l1, rmin, rmax, a, b, r, arc);
	for (int i = 0; i < 4; i += 2)
		for (int t = -2; t <= 2; t++) {
			double p = psi + 2 * PI * t;
			if (arc[i] <= arc[i + 1] && p >= arc[i] && p <= arc[i + 1])
				return true;
		}
	return false;
}

static double brute(const ft_chain *c, const double *lo, const double *hi, double qx, double qy);

/* brute's joint ranges: r's, with joint f (-1: none) at angle a. */
static void ranges_at(const ft_ranges *r, int n, int f, double a, double *lo, double *hi)
{
	for (int j = 0; j < n; j++)
		lo[j] = r->lo[j], hi[j] = fmin(r->hi[j], r->lo[j] + 2 * PI);
	if (f >= 0)
		lo[f] = hi[f] = a;
}

/* Points of IN cells (a random one in each of up to `want` cells) are
 * reached by brute force: inside ranges r (f < 0), or for each joint f
 * locked at `locks` angles across art's range of it, the others in r. */
static long check_in_cells(const ft_chain *c, const ft_wsg_set *g, const ft_ranges *r, const ft_ranges *art, int locks,
                           long want, gsl_rng *rng, const char *what)
{
	long checked = 0, stride = g->n_in / want + 1, seen = 0;
	for (long i = 0; i < g->ncells; i++) {
		const ft_wsg_cell *e = &g->cells[i];
		if (!e->in || seen++ % stride)
			continue;
		double qx = e->x + uniform(rng, -1, 1) * e->h, qy = e->y + uniform(rng, -1, 1) * e->h, lo[FT_MAX_LINKS],
		       hi[FT_MAX_LINKS];
		for (int f = art ? 0 : -1; f < (art ? c->n : 0); f++)
			for (int t = 0; t < (art ? locks : 1); t++) {
				double a = art ? uniform(rng, art->lo[f], art->hi[f]) : 0, m;
				ranges_at(r, c->n, f, a, lo, hi);
				if (!((m = brute(c, lo, hi, qx, qy)) < 1e-9))
					fail_msg("%s: (%.17g, %.17g) of IN cell (%.17g, %.17g, half-side %g) missed by %g (joint %d "
					         "locked at %.17g)", what, qx, qy, e->x, e->y, e->h, m, f + 1, a);
			}
		checked++;
	}
	return checked;
}

/* The closed-form certificate (two moving joints, lock angles as
 * intervals) on random arms with random limits on every joint, some
 * across +-180 degrees: points of IN cells reached by brute force, for the
 * locked arm, the reachable set (two joints moving at a time) and the
 * failure-tolerant set at random lock angles; and it is sharp: the paper
 * arm's optimal tolerant set 2 pi (sqrt 2 - 1) has a lower bound within
 * 10 % at depth 8 (Graves' bound alone certified no cell there), and a
 * 4-link arm's within 20 % at depth 7. */
static void test_closed_cells(void **state)
{
	(void)state;
	gsl_rng *rng = test_rng(23);
	ft_ws_why why;
	int joint;
	ft_wsg_set g;
	ft_wsg_opts o = {depth(6), true}, o7 = {7, true};   /* 7 always: the tolerant sets are thin */
	int arms = test_scale() < 0.5 ? 2 : 5;
	long tolerant = 0;

	for (int t = 0; t < arms; t++) {
		double l[3] = {uniform(rng, 0.5, 1.5), uniform(rng, 0.3, 1.2), uniform(rng, 0.2, 1)};
		ft_chain c = arm(3, l);
		for (int j = 0; j < 3; j++) {
			double w = uniform(rng, 100, 320) * DEG, cen = uniform(rng, -PI, PI);
			c.limited[j] = true;
			c.lo[j] = cen - w / 2, c.hi[j] = cen + w / 2;
		}
		ft_ranges phys, art;
		ft_ranges_physical(&c, &phys);
		int lock = t % 3;
		double angle = uniform(rng, c.lo[lock], c.hi[lock]);
		assert_int_equal(ft_wsg_locked(&c, 1, &lock, &angle, &o, &g, &why, &joint), FT_OK);
		ft_ranges lk = phys;
		lk.lo[lock] = lk.hi[lock] = angle;
		check_in_cells(&c, &g, &lk, NULL, 0, 60, rng, "locked");
		ft_wsg_set_free(&g);
		assert_int_equal(ft_wsg_reachable(&c, &phys, &o, &g, &why, &joint), FT_OK);
		assert_true(g.n_in > 0);
		check_in_cells(&c, &g, &phys, NULL, 0, 25, rng, "reachable");
		ft_wsg_set_free(&g);
		/* a tolerant set that is not empty: near-equal links, wide
		 * physical limits, artificial ones near the paper's optimum */
		for (int j = 0; j < 3; j++) {
			c.length[j] = uniform(rng, 0.9, 1.1);
			c.lo[j] = uniform(rng, -175, -150) * DEG, c.hi[j] = uniform(rng, 150, 175) * DEG;
		}
		ft_chain_default_rods(&c);
		ft_ranges_physical(&c, &phys);
		art = phys;
		double a1 = uniform(rng, -20, 20), a2 = uniform(rng, -100, -85), a3 = uniform(rng, -140, -90);
		art.lo[0] = (a1 - 140) * DEG, art.hi[0] = (a1 + 140) * DEG;
		art.lo[1] = a2 * DEG, art.hi[1] = (a2 + uniform(rng, 1, 6)) * DEG;
		art.lo[2] = a3 * DEG, art.hi[2] = (a3 + uniform(rng, 5, 40)) * DEG;
		assert_int_equal(ft_wsg_tolerant(&c, &art, 1, &o7, &g, &why, &joint), FT_OK);
		tolerant += check_in_cells(&c, &g, &phys, &art, 3, 15, rng, "tolerant");
		ft_wsg_set_free(&g);
	}
	assert_true(tolerant >= 10 * arms / 2);

	double l1[3] = {1, 1, 1};
	ft_chain c = arm(3, l1);
	ft_ranges r, art;
	ft_ranges_physical(&c, &r);
	art = r;
	art.lo[1] = -92.8 * DEG, art.hi[1] = -90 * DEG;
	art.lo[2] = -134.8 * DEG, art.hi[2] = -90 * DEG;
	ft_wsg_opts o8 = {depth(8), true};
	double exact = 2 * PI * (sqrt(2) - 1);
	assert_int_equal(ft_wsg_tolerant(&c, &art, 1, &o8, &g, &why, &joint), FT_OK);
	assert_true(g.area.lo <= exact && exact <= g.area.hi);
	if (!(g.area.lo > (test_scale() < 0.5 ? 0.8 : 0.9) * exact))
		fail_msg("tolerant lower bound %.6g of %.6g", g.area.lo, exact);
	check_in_cells(&c, &g, &r, &art, 2, 12, rng, "paper arm, tolerant");
	ft_wsg_set_free(&g);

	/* 4 links, locked arms of three free joints (two at a time about a
	 * solved configuration): the annular method's exact area inside the
	 * bracket, a lower bound within 20 % (0 without), IN points reached */
	double l4[4] = {1, 1, 1, 1};
	c = arm(4, l4);
	ft_ranges_physical(&c, &r);
	art = r;
	art.lo[1] = -60 * DEG, art.hi[1] = -30 * DEG;
	art.lo[2] = art.lo[3] = -100 * DEG, art.hi[2] = art.hi[3] = -60 * DEG;
	ft_ws_set ann;
	assert_int_equal(ft_ws_tolerant(&c, &art, 1, &ann, NULL, &why, &joint), FT_OK);
	assert_true(ann.area.hi - ann.area.lo < 1e-6 && ann.area.lo > 10);
	ft_wsg_opts o4 = {depth(7), true};
	assert_int_equal(ft_wsg_tolerant(&c, &art, 1, &o4, &g, &why, &joint), FT_OK);
	assert_true(g.area.lo <= ann.area.lo && ann.area.hi <= g.area.hi);
	if (!(g.area.lo > (test_scale() < 0.5 ? 0.6 : 0.8) * ann.area.lo))
		fail_msg("4 links: tolerant lower bound %.6g of %.6g", g.area.lo, ann.area.lo);
	check_in_cells(&c, &g, &r, &art, 2, 6, rng, "4 links, tolerant");
	ft_wsg_set_free(&g);
	gsl_rng_free(rng);
}

/* A second algorithm: where joint 1 is free the annular method's areas
 * (closed forms) lie in the cells' brackets, which are reasonably tight. */
static void test_against_annuli(void **state)
{
	(void)state;
	double l[3] = {1, 1, 1};
	ft_chain c = arm(3, l);
	ft_ranges r;
	ft_ws_set ann;
	ft_wsg_set g;
	ft_ws_why why;
	int joint;
	ft_wsg_opts o = {depth(8), false};

	ft_ranges_physical(&c, &r);
	assert_int_equal(ft_wsg_reachable(&c, &r, &o, &g, &why, &joint), FT_OK);
	assert_true(g.area.lo <= 9 * PI && 9 * PI <= g.area.hi);
	assert_true(g.area.hi - g.area.lo < wide(0.25) * 9 * PI);
	assert_true(g.n_in > 0);
	/* an annulus: links 1, 0.4, 0.3 reach [0.3, 1.7] */
	double l2[3] = {1, 0.4, 0.3};
	c = arm(3, l2);
	assert_int_equal(ft_ws_reachable(&c, &r, &ann, &why, &joint), FT_OK);
	assert_close(ann.area.lo, PI * (1.7 * 1.7 - 0.3 * 0.3), 1e-12);
	assert_int_equal(ft_wsg_reachable(&c, &r, &o, &g, &why, &joint), FT_OK);
	assert_true(g.area.lo <= ann.area.lo && ann.area.hi <= g.area.hi);
	assert_true(g.area.hi - g.area.lo < wide(0.3) * ann.area.lo);
	/* the paper's arm with its optimal limits, K = 1: 2 pi (sqrt 2 - 1) */
	c = arm(3, l);
	ft_ranges art = r;
	art.lo[1] = -92.8 * DEG, art.hi[1] = -90 * DEG;
	art.lo[2] = -134.8 * DEG, art.hi[2] = -90 * DEG;
	assert_int_equal(ft_ws_tolerant(&c, &art, 1, &ann, NULL, &why, &joint), FT_OK);
	assert_close(ann.area.lo, 2 * PI * (sqrt(2) - 1), 1e-6);
	ft_wsg_opts o7 = {depth(7), false};
	assert_int_equal(ft_wsg_tolerant(&c, &art, 1, &o7, &g, &why, &joint), FT_OK);
	assert_true(g.area.lo <= ann.area.lo && ann.area.hi <= g.area.hi);
	assert_true(g.area.hi < (1 + wide(0.25)) * ann.area.hi);
}

/* Joint 1 limited, the others free: the area in closed form (polar
 * quadrature here) lies in the bracket; no sampled tip lies in an OUT
 * cell; every sampled point of an IN cell is in the closed-form set. */
static void test_base_limited_polar(void **state)
{
	(void)state;
	double l[3] = {1, 0.8, 0.6};
	ft_chain c = arm(3, l);
	limit(&c, 0, -20, 70);
	ft_ranges r;
	ft_wsg_set g;
	ft_ws_why why;
	int joint;
	ft_wsg_opts o = {depth(8), true};

	ft_ranges_physical(&c, &r);
	assert_int_equal(ft_wsg_reachable(&c, &r, &o, &g, &why, &joint), FT_OK);
	double a = polar_area(1, 0.2, 1.4, c.lo[0], c.hi[0]);
	assert_true(a > 1 && a < PI * 2.4 * 2.4);
	assert_true(g.area.lo <= a && a <= g.area.hi);
	assert_true(g.area.hi - g.area.lo < wide(0.2) * a);
	struct map m = map_of(&g);
	gsl_rng *rng = test_rng(11);
	long ns = (long)(40000 * test_scale());
	for (long i = 0; i < ns; i++) {
		double th[3] = {uniform(rng, c.lo[0], c.hi[0]), uniform(rng, -PI, PI), uniform(rng, -PI, PI)}, x, y;
		tip(&c, th, &x, &y);
		if (map_at(&m, x, y) == 0)
			fail_msg("tip (%.17g, %.17g) of a configuration inside the ranges lies in an OUT cell", x, y);
	}
	long checked = 0;
	for (long i = 0; i < g.ncells && checked < ns; i++) {
		if (!g.cells[i].in)
			continue;
		for (int t = 0; t < 4; t++, checked++) {
			double x = g.cells[i].x + uniform(rng, -1, 1) * g.cells[i].h, y = g.cells[i].y + uniform(rng, -1, 1) * g.cells[i].h;
			if (!polar_in(1, 0.2, 1.4, c.lo[0], c.hi[0], x, y))
				fail_msg("(%.17g, %.17g) of an IN cell is not reachable (closed form)", x, y);
		}
	}
	assert_true(checked > 1000 * test_scale());
	free(m.bit);
	ft_wsg_set_free(&g);
	gsl_rng_free(rng);
}

/* The point primitive: a witness inside the ranges whose tip is the point,
 * and the unreachable certified. */
static void test_point(void **state)
{
	(void)state;
	double l[3] = {1, 0.8, 0.6};
	ft_chain c = arm(3, l);
	ft_ranges r;
	ft_wsg_point p;

	limit(&c, 0, -20, 70);
	ft_ranges_physical(&c, &r);
	assert_int_equal(ft_wsg_point_classify(&c, &r, 1.2, 0.9, NULL, &p), FT_OK);
	assert_int_equal(p.verdict, FT_WSG_REACHABLE);
	double x, y;
	tip(&c, p.theta, &x, &y);
	assert_true(hypot(x - 1.2, y - 0.9) <= p.residual + 1e-14 && p.residual < 1e-9);
	assert_true(p.theta[0] >= c.lo[0] && p.theta[0] <= c.hi[0] && p.radius >= 0);
	assert_true(polar_in(1, 0.2, 1.4, c.lo[0], c.hi[0], 1.2, 0.9));
	/* behind the base, out of joint 1's sweep; and beyond the reach */
	assert_false(polar_in(1, 0.2, 1.4, c.lo[0], c.hi[0], -1.5, -0.2));
	assert_int_equal(ft_wsg_point_classify(&c, &r, -1.5, -0.2, NULL, &p), FT_OK);
	assert_int_equal(p.verdict, FT_WSG_UNREACHABLE);
	assert_int_equal(ft_wsg_point_classify(&c, &r, 2.5, 0, NULL, &p), FT_OK);
	assert_int_equal(p.verdict, FT_WSG_UNREACHABLE);
	r.lo[1] = 1, r.hi[1] = 0;
	assert_int_equal(ft_wsg_point_classify(&c, &r, 1, 0, NULL, &p), FT_EINVAL);
}

/* The test's own inverse kinematics for a locked arm: a dense grid over the
 * two free joints, then a compass search from each of the best few grid
 * points (one basin may end on a limit); the least |tip - q| found. */
#define SEEDS 6
static double brute(const ft_chain *c, const double *lo, const double *hi, double qx, double qy)
{
	int n = c->n, free_j[FT_MAX_LINKS], nf = 0;
	double th[FT_MAX_LINKS], seed[SEEDS][FT_MAX_LINKS], sd[SEEDS], bd = INFINITY;
	for (int j = 0; j < n; j++)
		if (hi[j] > lo[j])
			free_j[nf++] = j;
	assert_true(nf == 2 || nf == 3);
	int g = nf == 2 ? 64 : 24, cells = nf == 2 ? (g + 1) * (g + 1) : (g + 1) * (g + 1) * (g + 1);
	for (int i = 0; i < SEEDS; i++)
		sd[i] = INFINITY;
	memcpy(th, lo, sizeof(double) * (size_t)n);
	for (int e = 0; e < cells; e++) {
		double x, y;
		for (int v = 0, rest = e; v < nf; v++, rest /= g + 1)
			th[free_j[v]] = lo[free_j[v]] + (hi[free_j[v]] - lo[free_j[v]]) * (rest % (g + 1)) / g;
		tip(c, th, &x, &y);
		double d = hypot(x - qx, y - qy);
		int k = SEEDS;
		while (k > 0 && d < sd[k - 1]) {
			if (k < SEEDS) {
				sd[k] = sd[k - 1];
				memcpy(seed[k], seed[k - 1], sizeof(double) * (size_t)n);
			}
			k--;
		}
		if (k < SEEDS) {
			sd[k] = d;
			memcpy(seed[k], th, sizeof(double) * (size_t)n);
		}
	}
	for (int sdi = 0; sdi < SEEDS; sdi++) {
		double *best = seed[sdi], d = sd[sdi];
		for (double step = 0.05; step > 1e-12; step /= 2) {
			bool moved = true;
			while (moved) {
				moved = false;
				for (int v = 0; v < nf; v++)
					for (int s = -1; s <= 1; s += 2) {
						int j = free_j[v];
						double keep = best[j], x, y;
						best[j] = fmin(fmax(best[j] + s * step, lo[j]), hi[j]);
						tip(c, best, &x, &y);
						if (hypot(x - qx, y - qy) < d - 1e-16) {
							d = hypot(x - qx, y - qy);
							moved = true;
						} else {
							best[j] = keep;
						}
					}
			}
		}
		bd = fmin(bd, d);
	}
	return bd;
}

/* Locked and failure-tolerant with joint 1 limited: points of IN cells are
 * reached by the locked arms at sampled lock angles (brute force); sampled
 * tips of the locked arm are never in an OUT cell. */
static void test_locked_and_tolerant(void **state)
{
	(void)state;
	double l[3] = {1, 0.8, 0.6};
	ft_chain c = arm(3, l);
	limit(&c, 0, -60, 60);
	limit(&c, 2, -150, 150);
	ft_ranges phys, art;
	ft_wsg_set g;
	ft_ws_why why;
	int joint, lock = 1;
	double angle = 40 * DEG;
	ft_wsg_opts o = {depth(7), true};
	gsl_rng *rng = test_rng(5);

	ft_ranges_physical(&c, &phys);
	assert_int_equal(ft_wsg_locked(&c, 1, &lock, &angle, &o, &g, &why, &joint), FT_OK);
	assert_true(g.n_in > 0);
	struct map m = map_of(&g);
	for (long i = 0; i < (long)(20000 * test_scale()); i++) {
		double th[3] = {uniform(rng, c.lo[0], c.hi[0]), angle, uniform(rng, c.lo[2], c.hi[2])}, x, y;
		tip(&c, th, &x, &y);
		if (map_at(&m, x, y) == 0)
			fail_msg("locked: tip (%.17g, %.17g) in an OUT cell", x, y);
	}
	free(m.bit);
	int done = 0;
	for (long i = 0; i < g.ncells && done < 10; i += 1 + g.ncells / 10) {
		if (!g.cells[i].in)
			continue;
		double lo[3] = {c.lo[0], angle, c.lo[2]}, hi[3] = {c.hi[0], angle, c.hi[2]};
		double qx = g.cells[i].x + 0.9 * g.cells[i].h, qy = g.cells[i].y - 0.9 * g.cells[i].h, e = brute(&c, lo, hi, qx, qy);
		if (!(e < 1e-9))
			fail_msg("locked: (%.17g, %.17g) of IN cell (%.17g, %.17g, %.17g) missed by %g", qx, qy, g.cells[i].x,
			         g.cells[i].y, g.cells[i].h, e);
		done++;
	}
	ft_wsg_set_free(&g);

	art = phys;
	art.lo[0] = -20 * DEG, art.hi[0] = 20 * DEG;
	art.lo[1] = -30 * DEG, art.hi[1] = 30 * DEG;
	art.lo[2] = -90 * DEG, art.hi[2] = 90 * DEG;
	ft_wsg_opts o8 = {8, true};
	assert_int_equal(ft_wsg_tolerant(&c, &art, 1, &o8, &g, &why, &joint), FT_OK);
	assert_true(g.n_in > 0);
	done = 0;
	long nin = g.n_in, seen = 0;
	for (long i = 0; i < g.ncells && done < 6; i++) {
		if (!g.cells[i].in || seen++ % (nin / 6 + 1))
			continue;
		double qx = g.cells[i].x + uniform(rng, -1, 1) * g.cells[i].h, qy = g.cells[i].y + uniform(rng, -1, 1) * g.cells[i].h;
		for (int f = 0; f < 3; f++)
			for (int t = 0; t < 3; t++) {
				double lo[3], hi[3];
				for (int j = 0; j < 3; j++)
					lo[j] = phys.lo[j], hi[j] = fmin(phys.hi[j], phys.lo[j] + 2 * PI);
				lo[f] = hi[f] = art.lo[f] + (art.hi[f] - art.lo[f]) * t / 2;
				if (brute(&c, lo, hi, qx, qy) > 1e-9)
					fail_msg("tolerant: (%.17g, %.17g) of an IN cell missed by joint %d locked at %g degrees", qx,
					         qy, f + 1, lo[f] / DEG);
			}
		done++;
	}
	assert_true(done > 0);
	ft_wsg_set_free(&g);
	gsl_rng_free(rng);
}

/* The optimizer on the cells (ft_wsg_optimize), (a): joint 1 physically in
 * [-179.9, 179.9] degrees and held there, the paper arm (K = 1).  Where joint
 * 1 turns freely the largest failure-tolerant area is 2 pi (sqrt 2 - 1)
 * (closed form: joint 1 locking anywhere leaves |p| <= 1, joint 2 or 3
 * locking at alpha leaves r >= |2 cos(alpha / 2) - 1|, whose least worst
 * case over a range with an annulus left is sqrt 2 - 1); the 0.2 degree gap
 * adds a sliver of O(gap) angle and O(gap^2) radius, below 1e-6.  So no
 * certified lower bound exceeds 2.6026 + 1e-3.  And the search finds limits
 * near the optimum: a lower bound of 2 or more at depth 7 (the optimum's own
 * limits -, 90:105, 90:115 certify 2.24 there: the method's resolution, not
 * the search, bounds what can be asked) and an upper bound of 2.5 or more.
 * (The search is asked to start at depth 4, where no start has an IN cell,
 * so that it screens again at 5.) */
static void test_optimize_free_base(void **state)
{
	(void)state;
	ft_chain c = paper_arm(1);
	limit(&c, 0, -179.9, 179.9);
	ft_ws_opt o = {.starts = 1, .method = FT_WS_OPT_GRADIENT, .threads = 2};
	ft_wsg_opts go = {7, false};
	ft_wsg_search plan = {.explore = 4, .polish = 6, .hold = 1};
	ft_ranges best, phys;
	ft_wsg_set g;
	ft_ws_why why;
	int joint;
	double opt = 2 * PI * (sqrt(2) - 1);

	assert_int_equal(ft_wsg_optimize(&c, 1, &o, &go, &plan, &best, &g, &why, &joint), FT_OK);
	ft_ranges_physical(&c, &phys);
	assert_true(best.lo[0] == phys.lo[0] && best.hi[0] == phys.hi[0]);
	if (!(g.area.lo <= opt + 1e-3 && g.area.lo >= 2 && g.area.hi >= 2.5))
		fail_msg("the bracket [%.17g, %.17g] at depth 7: want a lower bound in [2, %.17g], an upper >= 2.5",
		         g.area.lo, g.area.hi, opt + 1e-3);
	/* no start has an IN cell at depth 4: the screening went on at 5 */
	assert_true(o.evals > 0 && plan.explored == 5);
	/* the bracket is the limits' own */
	ft_wsg_set h;
	assert_int_equal(ft_wsg_tolerant(&c, &best, 1, &go, &h, &why, &joint), FT_OK);
	assert_true(h.area.lo == g.area.lo && h.area.hi == g.area.hi);
	/* every joint held: nothing to search */
	plan.hold = 7;
	assert_int_equal(ft_wsg_optimize(&c, 1, &o, &go, &plan, &best, &g, &why, &joint), FT_EINVAL);
}

/* Why the free joint's 2 pi (sqrt 2 - 1) bounds the search above only with
 * joint 1 held: a joint 1 that may lock only in a sector leaves more than
 * |p| <= 1.  Limits from a trial search (joint 1 in [-179.11, -132.83]):
 * the cells certify more than 2.6026 + 0.3 at depth 7, and points of their
 * IN cells are reached by brute force before a failure and after each
 * joint locks at sampled angles. */
static void test_sector_beats_free(void **state)
{
	(void)state;
	ft_chain c = paper_arm(1);
	limit(&c, 0, -179.9, 179.9);
	ft_ranges phys, art;
	ft_wsg_opts o = {7, true};
	ft_wsg_set g;
	ft_ws_why why;
	int joint;
	gsl_rng *rng = test_rng(3);

	ft_ranges_physical(&c, &phys);
	art = phys;
	art.lo[0] = -179.11 * DEG, art.hi[0] = -132.83 * DEG;
	art.lo[1] = -110.64 * DEG, art.hi[1] = 103.11 * DEG;
	art.lo[2] = -112.18 * DEG, art.hi[2] = 112.07 * DEG;
	assert_int_equal(ft_wsg_tolerant(&c, &art, 1, &o, &g, &why, &joint), FT_OK);
	if (!(g.area.lo > 2 * PI * (sqrt(2) - 1) + 0.3))
		fail_msg("the sector's lower bound %.17g", g.area.lo);
	assert_true(check_in_cells(&c, &g, &art, NULL, 0, 12, rng, "sector, before a failure") > 0);
	assert_true(check_in_cells(&c, &g, &phys, &art, 4, 12, rng, "sector, after a failure") > 0);
	ft_wsg_set_free(&g);
	gsl_rng_free(rng);
}

/* (b) Joint 1 limited to [-60, 60], joint 3 to [-150, 150] (the arm of
 * test_locked_and_tolerant): points of the optimum's IN cells are reached
 * by brute force before a failure (every joint in the optimal ranges) and
 * after each joint locks at sampled angles of its optimal range; the
 * optimum's lower bound is no less than at the physical ranges or at the
 * start given, the hand-chosen limits of test_locked_and_tolerant, at the
 * same depth; and
 * (c) the same ranges, bracket and count of evaluations on 1 and 3 threads. */
static void test_optimize_limited_base(void **state)
{
	(void)state;
	double l[3] = {1, 0.8, 0.6};
	ft_chain c = arm(3, l);
	limit(&c, 0, -60, 60);
	limit(&c, 2, -150, 150);
	ft_ws_opt o = {.starts = 2, .method = FT_WS_OPT_GRADIENT, .threads = 2};
	ft_wsg_opts go = {6, true};
	ft_ranges best, phys, hand;
	ft_wsg_search plan = {.explore = 4, .polish = 5, .start = &hand};
	ft_wsg_set g, h;
	ft_ws_why why;
	int joint;
	gsl_rng *rng = test_rng(11);

	ft_ranges_physical(&c, &phys);
	hand = phys;
	hand.lo[0] = -20 * DEG, hand.hi[0] = 20 * DEG;
	hand.lo[1] = -30 * DEG, hand.hi[1] = 30 * DEG;
	hand.lo[2] = -90 * DEG, hand.hi[2] = 90 * DEG;
	assert_int_equal(ft_wsg_optimize(&c, 1, &o, &go, &plan, &best, &g, &why, &joint), FT_OK);
	assert_true(ft_ranges_inside(&best, &phys, 3, &joint));
	assert_true(g.n_in > 0);
	long pre = check_in_cells(&c, &g, &best, NULL, 0, 8, rng, "optimum, before a failure");
	long post = check_in_cells(&c, &g, &phys, &best, 3, 6, rng, "optimum, after a failure");
	assert_true(pre > 0 && post > 0);
	ft_wsg_opts bare = {6, false};
	for (int k = 0; k < 2; k++) {
		assert_int_equal(ft_wsg_tolerant(&c, k ? &hand : &phys, 1, &bare, &h, &why, &joint), FT_OK);
		if (!(g.area.lo >= h.area.lo))
			fail_msg("the optimum's lower bound %.17g < %.17g at the %s limits", g.area.lo, h.area.lo,
			         k ? "hand-chosen" : "physical");
	}
	/* (c) without the start (the search's own limits) on 1 and 3 threads */
	ft_ranges bt[2];
	ft_wsg_set gt[2];
	long evals[2];
	for (int t = 0; t < 2; t++) {
		ft_ws_opt ot = {.starts = 2, .method = FT_WS_OPT_GRADIENT, .threads = 1 + 2 * t};
		ft_wsg_opts gob = {6, false};
		ft_wsg_search pt = {.explore = 4, .polish = 5};
		assert_int_equal(ft_wsg_optimize(&c, 1, &ot, &gob, &pt, &bt[t], &gt[t], &why, &joint), FT_OK);
		evals[t] = ot.evals;
	}
	assert_memory_equal(&bt[0], &bt[1], sizeof bt[0]);
	assert_true(gt[0].area.lo == gt[1].area.lo && gt[0].area.hi == gt[1].area.hi && evals[0] == evals[1]);
	ft_wsg_set_free(&g);
	gsl_rng_free(rng);
}

/* A symmetric arm with symmetric ranges: the mirror of an IN cell is no OUT
 * cell (it is reachable), and the IN areas above and below the x axis
 * agree to the unknown area. */
static void test_mirror(void **state)
{
	(void)state;
	double l[3] = {1, 0.7, 0.5};
	ft_chain c = arm(3, l);
	limit(&c, 0, -45, 45);
	limit(&c, 2, -100, 100);
	ft_ranges phys;
	ft_wsg_set g;
	ft_ws_why why;
	int joint;
	ft_wsg_opts o = {depth(8), true};

	ft_ranges_physical(&c, &phys);
	assert_int_equal(ft_wsg_reachable(&c, &phys, &o, &g, &why, &joint), FT_OK);
	struct map m = map_of(&g);
	double up = 0, down = 0;
	for (long i = 0; i < g.ncells; i++) {
		const ft_wsg_cell *e = &g.cells[i];
		if (!e->in)
			continue;
		if (map_at(&m, e->x, -e->y) == 0)
			fail_msg("the mirror of IN cell (%g, %g) is OUT", e->x, e->y);
		if (e->y > 0)
			up += 4 * e->h * e->h;
		else
			down += 4 * e->h * e->h;
	}
	assert_true(fabs(up - down) <= g.area.hi - g.area.lo);
	free(m.bit);
	ft_wsg_set_free(&g);
}

static void test_refusals(void **state)
{
	(void)state;
	ft_chain c = paper_arm(1);
	ft_ranges r, art;
	ft_wsg_set g;
	ft_ws_why why;
	int joint = -1, lock = 1;
	double angle = 0;
	ft_wsg_opts bad = {0, false}, o = {3, false};

	ft_ranges_physical(&c, &r);
	assert_int_equal(ft_wsg_reachable(&c, &r, &bad, &g, &why, &joint), FT_EINVAL);
	bad.depth = FT_WSG_DEPTH_MAX + 1;
	assert_int_equal(ft_wsg_reachable(&c, &r, &bad, &g, &why, &joint), FT_EINVAL);
	assert_int_equal(ft_wsg_tolerant(&c, &r, 2, &o, &g, &why, &joint), FT_EINVAL);
	assert_int_equal(why, FT_WS_K_RANGE);
	limit(&c, 2, -30, 30);
	ft_ranges_physical(&c, &r);
	art = r;
	art.lo[2] = 0, art.hi[2] = 40 * DEG;
	assert_int_equal(ft_wsg_tolerant(&c, &art, 1, &o, &g, &why, &joint), FT_EINVAL);
	assert_int_equal(why, FT_WS_OUTSIDE);
	assert_int_equal(joint, 2);
	lock = 2;
	angle = 50 * DEG;
	assert_int_equal(ft_wsg_locked(&c, 1, &lock, &angle, &o, &g, &why, &joint), FT_EINVAL);
	assert_int_equal(why, FT_WS_OUTSIDE);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_against_annuli),
		cmocka_unit_test(test_base_limited_polar),
		cmocka_unit_test(test_point),
		cmocka_unit_test(test_locked_and_tolerant),
		cmocka_unit_test(test_mirror),
		cmocka_unit_test(test_refusals),
		cmocka_unit_test(test_closed_cells),
		cmocka_unit_test(test_sector_beats_free),
		cmocka_unit_test(test_optimize_free_base),
		cmocka_unit_test(test_optimize_limited_base),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
