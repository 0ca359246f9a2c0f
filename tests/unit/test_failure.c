/* Locking a joint: the reduced chain reproduces the configuration, and the
 * annulus against the closed forms of the 3-link arm; the sub-path against
 * the path, the part of a path outside an annulus against chord lengths,
 * the guaranteed area against exact areas of intersections, the
 * pseudoinverse's configuration against the 2-link arm's closed form, and
 * the verdicts of tracking with a locked arm. */
#include <stdlib.h>
#include "testutil.h"
#include "ftanalyze/failure.h"

static void test_reduced_chain(void **state)
{
	gsl_rng *g = test_rng(70);
	(void)state;
	for (int t = 0; t < 3000; t++) {
		int n = 3 + t % 6;
		ft_chain c = random_chain(g, n, 1);
		double th[FT_MAX_LINKS], x[2], y[2];
		for (int i = 0; i < n; i++)
			th[i] = uniform(g, -PI, PI);
		ft_chain_end(&c, th, x);
		for (int j = 0; j < n; j++) {
			ft_locked k;
			ft_failure_lock(&c, th, j, &k);
			assert_int_equal(k.reduced.n, n - 1);
			ft_chain_end(&k.reduced, k.theta, y);
			/* the same end effector, from the reduced chain's base */
			assert_close(y[0] + k.cx, x[0], 1e-12 * n);
			assert_close(y[1] + k.cy, x[1], 1e-12 * n);
			assert_true(ft_failure_reaches(&k, x[0], x[1]));
		}
	}
	gsl_rng_free(g);
}

/* The unit arm at theta = (t1, 60, 120): joint 1 locked leaves the circle of
 * radius 2 about the end of link 1; joint 2, links 1-2 merged into
 * |p2| = sqrt(3): [sqrt(3) - 1, sqrt(3) + 1]; joint 3, links 2-3 merged into
 * |u2 + u3| = 1: [0, 2]. */
static void test_unit_arm_annuli(void **state)
{
	ft_chain c = paper_arm(1.0 / 3);
	double th[3] = {30 * DEG, 60 * DEG, 120 * DEG};
	ft_locked k;
	(void)state;
	ft_failure_lock(&c, th, 0, &k);
	assert_close(k.cx, cos(30 * DEG), 1e-15);
	assert_close(k.cy, sin(30 * DEG), 1e-15);
	assert_close(k.rmin, 0, 1e-15);
	assert_close(k.rmax, 2, 1e-15);
	ft_failure_lock(&c, th, 1, &k);
	assert_true(k.cx == 0 && k.cy == 0);
	assert_close(k.rmin, sqrt(3) - 1, 1e-15);
	assert_close(k.rmax, sqrt(3) + 1, 1e-15);
	ft_failure_lock(&c, th, 2, &k);
	assert_close(k.rmin, 0, 1e-15);
	assert_close(k.rmax, 2, 1e-15);
	/* folded: theta3 = 180 leaves only the circle r = 1 */
	double fold[3] = {0, 40 * DEG, PI};
	ft_failure_lock(&c, fold, 2, &k);
	assert_close(k.rmin, 1, 1e-15);
	assert_close(k.rmax, 1, 1e-15);
}

/* The annulus against brute force: random configurations of the reduced
 * chain stay within [rmin, rmax] and come close to both ends. */
static void test_annulus_brute_force(void **state)
{
	gsl_rng *g = test_rng(71);
	(void)state;
	for (int t = 0; t < 200; t++) {
		int n = 3 + t % 4;
		ft_chain c = random_chain(g, n, 1);
		double th[FT_MAX_LINKS];
		for (int i = 0; i < n; i++)
			th[i] = uniform(g, -PI, PI);
		for (int j = 0; j < n; j++) {
			ft_locked k;
			double lo = INFINITY, hi = 0, q[FT_MAX_LINKS], x[2];
			ft_failure_lock(&c, th, j, &k);
			for (int s = 0; s < 20000; s++) {
				for (int i = 0; i < k.reduced.n; i++)
					q[i] = uniform(g, -PI, PI);
				/* and the extremes: straight, and folded back at the longest */
				if (s == 0)
					for (int i = 0; i < k.reduced.n; i++)
						q[i] = 0;
				ft_chain_end(&k.reduced, q, x);
				double r = hypot(x[0], x[1]);
				lo = fmin(lo, r);
				hi = fmax(hi, r);
			}
			assert_true(lo >= k.rmin - 1e-12 && hi <= k.rmax + 1e-12);
			assert_close(hi, k.rmax, 1e-12 * k.rmax);
			assert_close(lo, k.rmin, 0.05 * k.rmax);
		}
	}
	gsl_rng_free(g);
}

/* A path of n waypoints at constant speed, times from t0 (as ft_path_read
 * makes them), for the tests. */
static ft_path *waypoints(int n, const double *xy, double speed, double t0)
{
	ft_path *p = calloc(1, sizeof *p);
	assert_non_null(p);
	p->t = malloc(sizeof(double) * (size_t)n);
	p->x = malloc(sizeof(double) * (size_t)n);
	p->y = malloc(sizeof(double) * (size_t)n);
	assert_true(p->t && p->x && p->y);
	p->n = n;
	p->speed = speed;
	for (int i = 0; i < n; i++) {
		p->x[i] = xy[2 * i];
		p->y[i] = xy[2 * i + 1];
		p->t[i] = i ? p->t[i - 1] + hypot(p->x[i] - p->x[i - 1], p->y[i] - p->y[i - 1]) / speed : t0;
	}
	return p;
}

/* The sub-path against the path itself: at every time of [a, b] the same
 * point less (cx, cy), knots strictly increasing from a to b, and p's knots
 * inside (a, b) kept; a and b on knots, and refusals. */
static void test_path_sub(void **state)
{
	gsl_rng *g = test_rng(72);
	(void)state;
	for (int trial = 0; trial < 500; trial++) {
		int n = 2 + trial % 9;
		double xy[2 * 12];
		for (int i = 0; i < 2 * n; i++)
			xy[i] = uniform(g, -3, 3);
		ft_path *p = waypoints(n, xy, uniform(g, 0.05, 2), uniform(g, -50, 50)), *q;
		double t0 = p->t[0], t1 = p->t[n - 1], a = uniform(g, t0, t1), b = uniform(g, t0, t1);
		double cx = uniform(g, -2, 2), cy = uniform(g, -2, 2);
		if (trial % 5 == 0)
			a = p->t[trial % (n - 1)];      /* on a knot */
		if (trial % 7 == 0)
			b = t1;
		if (a > b) {
			double s = a;
			a = b;
			b = s;
		}
		if (!(a < b))
			continue;
		assert_int_equal(ft_path_sub(p, a, b, cx, cy, &q), FT_OK);
		assert_true(q->t[0] == a && q->t[q->n - 1] == b);
		int inner = 0;
		for (int i = 0; i < n; i++)
			inner += p->t[i] > a && p->t[i] < b;
		assert_int_equal(q->n, inner + 2);
		for (int i = 1; i < q->n; i++)
			assert_true(q->t[i] > q->t[i - 1]);
		assert_true(q->speed == p->speed);
		for (int s = 0; s <= 200; s++) {
			double t = a + (b - a) * s / 200, x[2], y[2], v[2], w[2];
			ft_path_on(p, ft_path_segment(p, t), t, x, v);
			ft_path_on(q, ft_path_segment(q, t), t, y, w);
			assert_close(y[0] + cx, x[0], 1e-12);
			assert_close(y[1] + cy, x[1], 1e-12);
			if (s == 200)
				continue;       /* at b, a corner of p: p's outgoing velocity, q's incoming one */
			assert_close(w[0], v[0], 1e-9 * fmax(1, fabs(v[0])));
			assert_close(w[1], v[1], 1e-9 * fmax(1, fabs(v[1])));
		}
		ft_path_free(q);
		q = (ft_path *)1;
		assert_int_equal(ft_path_sub(p, b, a, 0, 0, &q), FT_EINVAL);
		assert_null(q);
		assert_int_equal(ft_path_sub(p, a, a, 0, 0, &q), FT_EINVAL);
		assert_int_equal(ft_path_sub(p, t0 - 1, b, 0, 0, &q), FT_EINVAL);
		assert_int_equal(ft_path_sub(p, a, t1 + 1, 0, 0, &q), FT_EINVAL);
		ft_path_free(p);
	}
	gsl_rng_free(g);
}

/* The line y = 1/2 from x = -3 to 3 at 1 m/s (t = x + 3) against the
 * annulus 1 <= r <= 2 about the origin, and then the same shifted by (2, -1)
 * with the annulus about (2, -1).  From t = 1.5 (x = -1.5, r = sqrt(2.5),
 * inside) the path is outside for |x| < sqrt(3)/2 (the hole) and for x >
 * sqrt(15)/2 (beyond r = 2): 4.5 m in all, sqrt(3) + 3 - sqrt(15)/2 of it
 * outside, first left at x = -sqrt(3)/2. */
static void test_outside_line(void **state)
{
	(void)state;
	for (int shift = 0; shift < 2; shift++) {
		double ox = shift ? 2 : 0, oy = shift ? -1 : 0, xy[4] = {-3 + ox, 0.5 + oy, 3 + ox, 0.5 + oy};
		ft_path *p = waypoints(2, xy, 1, 0);
		ft_locked k = {.cx = ox, .cy = oy, .rmin = 1, .rmax = 2};
		ft_outside o;
		const int steps = 100000;
		double h = 4.5 / steps;
		assert_int_equal(ft_failure_outside(&k, p, 1.5, steps, &o), FT_OK);
		assert_true(o.leaves);
		double first = 3 - sqrt(3) / 2, frac = (sqrt(3) + 3 - sqrt(15) / 2) / 4.5;
		/* the first sample past the crossing, and the fraction to within
		 * the three chords that straddle an edge */
		assert_true(o.first >= first && o.first <= first + h * (1 + 1e-9));
		assert_close(o.fraction, frac, 3 * h / 4.5);
		/* from t = 3.2 (x = 0.2, in the hole) the first sample after it is
		 * outside already */
		assert_int_equal(ft_failure_outside(&k, p, 3.2, steps, &o), FT_OK);
		assert_close(o.first, 3.2 + 2.8 / steps, 1e-12);
		assert_close(o.fraction, (sqrt(3) / 2 - 0.2 + 3 - sqrt(15) / 2) / 2.8, 3 * 2.8 / steps / 2.8);
		/* a wider annulus holds it all */
		k.rmin = 0.25;
		k.rmax = 4;
		assert_int_equal(ft_failure_outside(&k, p, 0, 1000, &o), FT_OK);
		assert_true(!o.leaves && o.fraction == 0);
		assert_int_equal(ft_failure_outside(&k, p, 6, 1000, &o), FT_EINVAL);
		assert_int_equal(ft_failure_outside(&k, p, -0.1, 1000, &o), FT_EINVAL);
		assert_int_equal(ft_failure_outside(&k, p, 1, 0, &o), FT_EINVAL);
		ft_path_free(p);
	}
}

/* A corner: (0, -2) to (0, 2) then to (4, 2) at 2 m/s against the disc r <= 1
 * about (0, 1): inside for y in [0, 2] on the first leg (2 of its 4 m), then
 * outside along the whole second leg (x > 0 at y = 2 is r > 1), so from the
 * start 4 - 2 + 4 = 6 of 8 m is outside; it first leaves at once. */
static void test_outside_corner(void **state)
{
	double xy[6] = {0, -2, 0, 2, 4, 2};
	ft_path *p = waypoints(3, xy, 2, 10);
	ft_locked k = {.cx = 0, .cy = 1, .rmin = 0, .rmax = 1};
	ft_outside o;
	(void)state;
	assert_int_equal(ft_failure_outside(&k, p, 10, 80000, &o), FT_OK);
	assert_true(o.leaves);
	assert_close(o.first, 10 + 4.0 / 80000, 1e-12);
	assert_close(o.fraction, 6.0 / 8, 3.0 / 80000);
	/* from t = 11 (the disc's bottom, y = 0) the rest, 6 m, is 4 m outside,
	 * from the first sample past y = 2, t = 12 */
	assert_int_equal(ft_failure_outside(&k, p, 11, 60000, &o), FT_OK);
	assert_true(o.first > 12 && o.first <= 12 + 3.0 / 60000 * (1 + 1e-9));
	assert_close(o.fraction, 4.0 / 6, 3.0 / 60000);
	ft_path_free(p);
}

/* Lattice points y_b = -half + b h, 0 <= b < grid, with |y_b| <= Y. */
static long column(double half, double h, int grid, double Y)
{
	if (!(Y >= 0))
		return 0;
	long lo = (long)ceil((half - Y) / h), hi = (long)floor((half + Y) / h);
	lo = lo < 0 ? 0 : lo;
	hi = hi > grid - 1 ? grid - 1 : hi;
	return hi >= lo ? hi - lo + 1 : 0;
}

/* The lattice count column by column for discs centred on y = 0, |y| <=
 * sqrt(R^2 - (x - c)^2) for each, less the hole's column when there is
 * one: the grid's area without testing a single point. */
static double lattice_area(const ft_locked *k, int n, double half, int grid)
{
	double h = 2 * half / (grid - 1);
	long count = 0;
	for (int a = 0; a < grid; a++) {
		double x = -half + a * h, Y = INFINITY, hole = -1;
		for (int j = 0; j < n; j++) {
			double dx = x - k[j].cx, R = k[j].rmax + 1e-12, r = k[j].rmin - 1e-12;
			Y = fmin(Y, R * R >= dx * dx ? sqrt(R * R - dx * dx) : -1);
			if (r > 0 && r * r > dx * dx)
				hole = fmax(hole, sqrt(r * r - dx * dx));
		}
		count += column(half, h, grid, Y);
		if (hole > 0 && Y > hole)   /* the open hole |y| < hole, on the same lattice */
			count -= column(half, h, grid, hole * (1 - 1e-15));
	}
	return (double)count * h * h;
}

/* The guaranteed area against exact areas: two concentric annuli [1/2, 2]
 * and [1, 3] meet in [1, 2], 3 pi; a disc of radius 1 about (1/2, 0) inside
 * the disc of radius 3 leaves pi; the discs of radius 1 about (0, 0) and
 * (1, 0) meet in a lens of 2 acos(1/2) - sqrt(3)/2 = 2 pi/3 - sqrt(3)/2.
 * A lattice of spacing h counts the area to within the boundary's length
 * times h sqrt(2) (the cells the boundary crosses); it is the lattice's
 * count exactly, which columns of the discs give without a point test. */
static void test_guaranteed_area(void **state)
{
	ft_locked k[3][2] = {
		{{.rmin = 0.5, .rmax = 2}, {.rmin = 1, .rmax = 3}},
		{{.cx = 0.5, .rmin = 0, .rmax = 1}, {.rmin = 0, .rmax = 3}},
		{{.rmin = 0, .rmax = 1}, {.cx = 1, .rmin = 0, .rmax = 1}},
	};
	double exact[3] = {3 * PI, PI, 2 * PI / 3 - sqrt(3) / 2}, edge[3] = {6 * PI, 2 * PI, 4 * PI / 3};
	(void)state;
	for (int c = 0; c < 3; c++) {
		for (int grid = 301; grid <= 1201; grid += 450) {
			double area, h = 2 * 3.0 / (grid - 1);
			assert_int_equal(ft_failure_guaranteed_area(k[c], 2, 3, grid, &area), FT_OK);
			assert_close(area, exact[c], edge[c] * h * sqrt(2));
			/* and the lattice's own count, to a few points on an edge */
			assert_close(area, lattice_area(k[c], 2, 3, grid), 4 * h * h);
		}
		double one;
		/* one annulus alone: the first */
		assert_int_equal(ft_failure_guaranteed_area(k[c], 1, 3, 601, &one), FT_OK);
		double r0 = k[c][0].rmin, r1 = k[c][0].rmax;
		assert_close(one, PI * (r1 * r1 - r0 * r0), 2 * PI * (r0 + r1) * 0.01 * sqrt(2));
	}
	/* the points themselves */
	assert_true(ft_failure_guaranteed(k[0], 2, 1.5, 0));
	assert_true(!ft_failure_guaranteed(k[0], 2, 0.75, 0));   /* in the first, not the second */
	assert_true(!ft_failure_guaranteed(k[0], 2, 0, 2.5));     /* in the second, not the first */
	assert_true(ft_failure_guaranteed(k[2], 2, 0.5, 0.8));    /* r = 0.943 from both centres */
	assert_true(!ft_failure_guaranteed(k[2], 2, 0.5, 0.9));   /* r = 1.03 */
	double area;
	assert_int_equal(ft_failure_guaranteed_area(k[0], 2, 3, 1, &area), FT_EINVAL);
	assert_int_equal(ft_failure_guaranteed_area(k[0], 0, 3, 11, &area), FT_EINVAL);
	assert_int_equal(ft_failure_guaranteed_area(k[0], 2, 0, 11, &area), FT_EINVAL);
	assert_int_equal(ft_failure_guaranteed_area(k[0], 2, NAN, 11, &area), FT_EINVAL);
}

/* Elbow-up inverse kinematics of the 2-link arm of unit links: theta2 =
 * acos((r^2 - 2) / 2), theta1 = atan2(y, x) - theta2 / 2. */
static void ik2(double x, double y, double th[2])
{
	th[1] = acos((x * x + y * y - 2) / 2);
	th[0] = atan2(y, x) - th[1] / 2;
}

/* A 2-link arm has no redundancy: its pseudoinverse follows the one inverse
 * on its elbow's branch, so the configuration at T is the closed form's. */
static void test_pinv_config(void **state)
{
	ft_chain c = {.n = 2, .length = {1, 1}, .mass = {1, 1}};
	double xy[6] = {1.2, 0.3, 0.4, 1.3, -0.6, 1.1}, th0[2], th[2], want[2], when;
	ft_path *p = waypoints(3, xy, 0.1, 5);
	(void)state;
	ft_chain_default_rods(&c);
	ik2(xy[0], xy[1], th0);
	for (int s = 1; s <= 4; s++) {
		double at = 5 + (p->t[2] - 5) * s / 4, x[2], v[2];
		ft_path_on(p, ft_path_segment(p, at), at, x, v);
		ik2(x[0], x[1], want);
		assert_int_equal(ft_failure_pinv_config(&c, p, th0, at, 0.1, 1e-10, th, &when), FT_OK);
		assert_close(remainder(th[0] - want[0], 2 * PI), 0, 1e-7);
		assert_close(remainder(th[1] - want[1], 2 * PI), 0, 1e-7);
	}
	assert_int_equal(ft_failure_pinv_config(&c, p, th0, 5, 0.1, 1e-10, th, &when), FT_EINVAL);
	assert_int_equal(ft_failure_pinv_config(&c, p, th0, p->t[2] + 1, 0.1, 1e-10, th, &when), FT_EINVAL);
	ft_path_free(p);
}

/* The unit arm at (30, 60, 120) with joint 1 locked: two unit links about
 * p1 = (cos 30, sin 30), the end effector at distance 1 from it in the
 * direction d = (cos 150, sin 150).  A path along d at 0.1 m/s, at distance
 * 1 + 0.1 (t - 2) from p1 for t >= 2, locked at t = 2. */
static ft_path *radial(const ft_locked *k, double to, double *x0)
{
	double d[2] = {cos(150 * DEG), sin(150 * DEG)}, xy[6];
	for (int i = 0; i < 3; i++) {
		double r = i == 0 ? 0.8 : i == 1 ? 1 : to;
		xy[2 * i] = k->cx + r * d[0];
		xy[2 * i + 1] = k->cy + r * d[1];
	}
	x0[0] = xy[2];
	x0[1] = xy[3];
	return waypoints(3, xy, 0.1, 0);
}

static void test_track(void **state)
{
	ft_chain c = paper_arm(1.0 / 3);
	double th[3] = {30 * DEG, 60 * DEG, 120 * DEG}, x[2], x0[2], y[2];
	ft_locked k;
	ft_track v;
	(void)state;
	ft_failure_lock(&c, th, 0, &k);
	ft_chain_end(&c, th, x);
	/* inside all along, r from 1 to 1.5: it completes */
	ft_path *p = radial(&k, 1.5, x0);
	assert_close(hypot(x0[0] - x[0], x0[1] - x[1]), 0, 1e-15);
	assert_int_equal(ft_failure_track(&k, p, 2, 0.01, 1e-10, &v), FT_OK);
	assert_int_equal(v.end, FT_TRACK_COMPLETES);
	assert_true(v.t == 2 && v.err <= 1e-8);
	/* the same with the annulus cut to r <= 1.3049: the path leaves it at
	 * t = 5.049, the row of t = 5.05 is the first out */
	ft_locked cut = k;
	cut.rmax = 1.3049;
	assert_int_equal(ft_failure_track(&cut, p, 2, 0.01, 1e-10, &v), FT_OK);
	assert_int_equal(v.end, FT_TRACK_UNREACHABLE);
	assert_close(v.t, 5.05, 1e-9);
	/* and from a configuration 1e-4 rad off: off the path at once, by
	 * the distance forward kinematics gives */
	ft_locked off = k;
	off.theta[1] += 1e-4;
	ft_chain_end(&off.reduced, off.theta, y);
	assert_int_equal(ft_failure_track(&off, p, 2, 0.01, 1e-10, &v), FT_OK);
	assert_int_equal(v.end, FT_TRACK_OFF_PATH);
	assert_true(v.t == 2);
	assert_close(v.err, hypot(y[0] + k.cx - x[0], y[1] + k.cy - x[1]), 1e-15);
	assert_int_equal(ft_failure_track(&k, p, p->t[2], 0.01, 1e-10, &v), FT_EINVAL);
	assert_int_equal(ft_failure_track(&k, p, -1, 0.01, 1e-10, &v), FT_EINVAL);
	ft_path_free(p);
	/* out to r = 2.2: the arm stretches straight at r = 2, t = 12, and
	 * cannot go on; it fails there, not before the last 1 cm (0.1 s) */
	p = radial(&k, 2.2, x0);
	assert_int_equal(ft_failure_track(&k, p, 2, 0.01, 1e-10, &v), FT_OK);
	assert_true(v.end == FT_TRACK_SINGULAR || v.end == FT_TRACK_UNREACHABLE || v.end == FT_TRACK_OFF_PATH);
	assert_true(v.t >= 12 - 0.1 && v.t <= 12 + 0.01 + 1e-9);
	ft_path_free(p);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_reduced_chain),
		cmocka_unit_test(test_unit_arm_annuli),
		cmocka_unit_test(test_annulus_brute_force),
		cmocka_unit_test(test_path_sub),
		cmocka_unit_test(test_outside_line),
		cmocka_unit_test(test_outside_corner),
		cmocka_unit_test(test_guaranteed_area),
		cmocka_unit_test(test_pinv_config),
		cmocka_unit_test(test_track),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
