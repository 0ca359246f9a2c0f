/* Locking a joint: the reduced chain reproduces the configuration, and the
 * annulus against the closed forms of the 3-link arm; the sub-path against
 * the path, the part of a path outside an annulus against chord lengths,
 * the guaranteed area against exact areas of intersections, the
 * pseudoinverse's configuration against the 2-link arm's closed form, the
 * verdicts of tracking with a locked arm, and the reach of a locked arm
 * whose base joint has a limit against brute force. */
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>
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
 * chain stay within [rmin, rmax] and come close to both ends (80 random
 * arms of 3 to 6 links, each joint locked in turn). */
static void test_annulus_brute_force(void **state)
{
	gsl_rng *g = test_rng(71);
	(void)state;
	for (int t = 0; t < 80; t++) {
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

/* A random set of k of the n joints (0-based, ascending) into set[], and
 * its flags into locked[]. */
static void random_set(gsl_rng *g, int n, int k, int *set, bool *locked)
{
	for (int j = 0; j < n; j++)
		locked[j] = false;
	for (int i = 0; i < k; i++) {
		int j;
		do
			j = (int)gsl_rng_uniform_int(g, (unsigned long)n);
		while (locked[j]);
		locked[j] = true;
	}
	for (int j = 0, i = 0; j < n; j++)
		if (locked[j])
			set[i++] = j;
}

/* The end effector's distance from base with the free joints of theta set to
 * q[0 ..] in order (the locked ones kept): the whole chain's forward
 * kinematics, nothing of the reduced chain. */
static double free_distance(const ft_chain *c, const double *theta, const bool *locked, const double *q,
                            const double base[2])
{
	double th[FT_MAX_LINKS], x[2];

	for (int j = 0, i = 0; j < c->n; j++)
		th[j] = locked[j] ? theta[j] : q[i++];
	ft_chain_end(c, th, x);
	return hypot(x[0] - base[0], x[1] - base[1]);
}

/* The least and greatest distance of the end effector from base over the
 * m free joints, by brute force: random configurations, then from the best
 * of each and from 15 random starts a random search that keeps what
 * improves (a (1+1) evolution strategy: the step grows after a success,
 * shrinks after a failure), against local extremes.  Every sampled distance is checked against [rmin,
 * rmax] (1e-12, as ft_failure_reaches). */
static void free_extremes(gsl_rng *g, const ft_chain *c, const double *theta, const bool *locked, int m,
                          const double base[2], double rmin, double rmax, int samples, double *lo, double *hi)
{
	double best[2][FT_MAX_LINKS], q[FT_MAX_LINKS];

	*lo = INFINITY;
	*hi = -INFINITY;
	for (int s = 0; s < samples; s++) {
		for (int i = 0; i < m; i++)
			q[i] = uniform(g, -PI, PI);
		double r = free_distance(c, theta, locked, q, base);
		assert_true(r >= rmin - 1e-12 && r <= rmax + 1e-12);
		if (r < *lo) {
			*lo = r;
			memcpy(best[0], q, sizeof q);
		}
		if (r > *hi) {
			*hi = r;
			memcpy(best[1], q, sizeof q);
		}
	}
	for (int side = 0; side < 2 && m > 0; side++) {
		double *at = side ? hi : lo;
		for (int start = 0; start < 16; start++) {
			double p[FT_MAX_LINKS], v, step = 0.5;
			for (int i = 0; i < m; i++)
				p[i] = start ? uniform(g, -PI, PI) : best[side][i];
			v = free_distance(c, theta, locked, p, base);
			for (int it = 0; it < 3000 && step > 1e-12; it++) {
				for (int i = 0; i < m; i++)
					q[i] = p[i] + step * uniform(g, -1, 1);
				double r = free_distance(c, theta, locked, q, base);
				assert_true(r >= rmin - 1e-12 && r <= rmax + 1e-12);
				if (side ? r > v : r < v) {
					v = r;
					memcpy(p, q, sizeof p);
					step *= 1.5;
				} else {
					step *= 0.9;
				}
			}
			*at = side ? fmax(*at, v) : fmin(*at, v);
		}
	}
}

/* The chord of the rigid body from free joint a to b (b = n: the end
 * effector) and the direction of link a, at the locked configuration. */
static void chord(const ft_chain *c, const double *theta, int a, int b, double *len, double *off)
{
	double pos[2 * FT_MAX_LINKS + 2], dir[2 * FT_MAX_LINKS];

	ft_chain_positions(c, theta, pos, dir);
	double dx = pos[2 * b] - pos[2 * a], dy = pos[2 * b + 1] - pos[2 * a + 1];
	*len = hypot(dx, dy);
	*off = atan2(dy, dx) - atan2(dir[2 * a + 1], dir[2 * a]);      /* fixed while a and b are free */
}

/* Set the free joints so that every rigid body's chord points along phi,
 * except that of body `against` (>= 0) along phi + pi: each free joint's
 * link direction is its chord's direction less the chord's fixed offset
 * from it, the locked joints' relative angles kept. */
static void aim_chords(const ft_chain *c, const double *theta, const bool *locked, double phi, int against,
                       double *out)
{
	int free_[FT_MAX_LINKS], m = 0;
	double abs_[FT_MAX_LINKS];

	for (int j = 0; j < c->n; j++)
		if (!locked[j])
			free_[m++] = j;
	double a = 0;
	for (int j = 0, i = 0; j < c->n; j++) {
		if (locked[j]) {
			a += theta[j];
		} else {
			double len, off;
			chord(c, theta, j, i + 1 < m ? free_[i + 1] : c->n, &len, &off);
			a = phi + (i == against ? PI : 0) - off;
			i++;
		}
		abs_[j] = a;
	}
	for (int j = 0; j < c->n; j++)
		out[j] = locked[j] ? theta[j] : j ? abs_[j] - abs_[j - 1] : abs_[0];
}

/* The annulus of an arm with a set of locked joints against brute force:
 * n = 2 .. 8, random lengths, sets of K = 1 .. n - 1 joints (joint 1 among
 * them or not), random configurations.  The base is the first free joint's
 * position; every distance the free joints reach lies in [r_min, r_max];
 * random configurations and a local search reach r_max to 1e-10 of the
 * reach and r_min to 5e-3 (the least distance is a harder search, with
 * local minima at folded configurations and a cone at r_min = 0).  Then
 * exactly: the rigid bodies' chords L_i (from the whole chain's joint
 * positions) give the annulus by induction, a chain's annulus [a, b] and a
 * link L turning freely at its end reaching [max(0, a - L, L - b), b + L];
 * and in closed form, every chord along one direction reaches sum L =
 * r_max, the longest against the others |2 L_max - sum L|. */
static void test_lock_set_annulus(void **state)
{
	gsl_rng *g = test_rng(73);
	(void)state;
	for (int t = 0; t < 140; t++) {
		int n = 2 + t % 7, k = 1 + (t / 7) % (n - 1), set[FT_MAX_LINKS], m = n - k;
		bool locked[FT_MAX_LINKS];
		ft_chain c = random_chain(g, n, 1);
		double th[FT_MAX_LINKS], pos[2 * FT_MAX_LINKS + 2];
		for (int i = 0; i < n; i++)
			th[i] = uniform(g, -PI, PI);
		random_set(g, n, k, set, locked);
		if (t % 5 == 0 && !locked[0]) {         /* joint 1 with the others, often */
			locked[set[k - 1]] = false;
			locked[0] = true;
			for (int j = 0, i = 0; j < n; j++)
				if (locked[j])
					set[i++] = j;
		}
		ft_locked lk;
		assert_int_equal(ft_failure_lock_set(&c, th, set, k, &lk), FT_OK);
		assert_int_equal(lk.reduced.n, m);
		int f0 = 0;
		while (locked[f0])
			f0++;
		ft_chain_positions(&c, th, pos, NULL);
		double base[2] = {pos[2 * f0], pos[2 * f0 + 1]};
		assert_close(lk.cx, base[0], 1e-14 * ft_chain_reach(&c));
		assert_close(lk.cy, base[1], 1e-14 * ft_chain_reach(&c));
		double lo, hi, reach = ft_chain_reach(&c);
		free_extremes(g, &c, th, locked, m, base, lk.rmin, lk.rmax, 3000, &lo, &hi);
		assert_close(hi, lk.rmax, 1e-10 * reach);
		assert_close(lo, lk.rmin, 5e-3 * reach);
		/* the chords, by induction and in closed form */
		double sum = 0, longest = 0, ia = 0, ib = 0, q[FT_MAX_LINKS], x[2];
		int which = -1;
		for (int j = 0, i = 0; j < n; j++) {
			if (locked[j])
				continue;
			int next = j + 1;
			while (next < n && locked[next])
				next++;
			double len, off;
			chord(&c, th, j, next, &len, &off);
			ia = fmax(0, fmax(ia - len, len - ib));
			ib += len;
			sum += len;
			if (len > longest) {
				longest = len;
				which = i;
			}
			i++;
		}
		assert_close(lk.rmax, ib, 1e-13 * reach);
		assert_close(lk.rmin, ia, 1e-13 * reach);
		double phi = uniform(g, -PI, PI);
		aim_chords(&c, th, locked, phi, -1, q);
		ft_chain_end(&c, q, x);
		assert_close(hypot(x[0] - base[0], x[1] - base[1]), lk.rmax, 1e-12 * reach);
		assert_close(atan2(x[1] - base[1], x[0] - base[0]), phi, 1e-9);
		aim_chords(&c, th, locked, phi, which, q);
		ft_chain_end(&c, q, x);
		assert_close(hypot(x[0] - base[0], x[1] - base[1]), fabs(2 * longest - sum), 1e-12 * reach);
	}
	gsl_rng_free(g);
}

/* The reduced chain against the whole one: the same end effector; its
 * joints are the free joints (joint[]), so that turning its joint i by d
 * moves the end effector as turning the chain's joint joint[i] by d does;
 * its masses are those of the links of each rigid body; one free joint
 * leaves a circle (r_min = r_max exactly), none the end effector itself. */
static void test_lock_set_reduced(void **state)
{
	gsl_rng *g = test_rng(74);
	(void)state;
	for (int t = 0; t < 3000; t++) {
		int n = 2 + t % 9, k = (int)gsl_rng_uniform_int(g, (unsigned long)n + 1), set[FT_MAX_LINKS];
		bool locked[FT_MAX_LINKS];
		ft_chain c = random_chain(g, n, 1);
		double th[FT_MAX_LINKS], x[2], y[2];
		for (int i = 0; i < n; i++)
			th[i] = uniform(g, -PI, PI);
		random_set(g, n, k, set, locked);
		ft_locked lk;
		assert_int_equal(ft_failure_lock_set(&c, th, set, k, &lk), FT_OK);
		assert_int_equal(lk.reduced.n, n - k);
		ft_chain_end(&c, th, x);
		ft_chain_end(&lk.reduced, lk.theta, y);
		assert_close(y[0] + lk.cx, x[0], 1e-12 * n);
		assert_close(y[1] + lk.cy, x[1], 1e-12 * n);
		assert_true(ft_failure_reaches(&lk, x[0], x[1]));
		double mass = 0;
		for (int i = 0; i < lk.reduced.n; i++)
			mass += lk.reduced.mass[i];
		int f0 = 0;
		while (f0 < n && locked[f0])
			f0++;
		double want = 0;
		for (int l = f0; l < n; l++)
			want += c.mass[l];      /* the links before the first free joint are fixed */
		assert_close(mass, want, 1e-12 * want);
		for (int i = 0, j = 0; i < lk.reduced.n; i++, j++) {
			while (locked[j])
				j++;
			assert_int_equal(lk.joint[i], j);
			double d = uniform(g, -1, 1), th2[FT_MAX_LINKS], tr[FT_MAX_LINKS];
			memcpy(th2, th, sizeof th2);
			memcpy(tr, lk.theta, sizeof tr);
			th2[j] += d;
			tr[i] += d;
			ft_chain_end(&c, th2, x);
			ft_chain_end(&lk.reduced, tr, y);
			assert_close(y[0] + lk.cx, x[0], 1e-12 * n);
			assert_close(y[1] + lk.cy, x[1], 1e-12 * n);
		}
		if (k == n - 1)
			assert_true(lk.rmin == lk.rmax && lk.rmax > 0);
		if (k == n) {
			ft_chain_end(&c, th, x);
			assert_true(lk.cx == x[0] && lk.cy == x[1] && lk.rmin == 0 && lk.rmax == 0);
		}
	}
	/* the single-joint form is the set of one, and sets out of range fail */
	ft_chain c = paper_arm(1.0 / 3);
	double th[3] = {0.3, -1.2, 2.0};
	ft_locked a, b;
	int j = 1, bad[2][2] = {{0, 0}, {0, 3}};
	ft_failure_lock(&c, th, j, &a);
	assert_int_equal(ft_failure_lock_set(&c, th, &j, 1, &b), FT_OK);
	assert_memory_equal(&a, &b, sizeof a);
	assert_int_equal(ft_failure_lock_set(&c, th, bad[0], 2, &b), FT_EINVAL);
	assert_int_equal(ft_failure_lock_set(&c, th, bad[1], 2, &b), FT_EINVAL);
	assert_int_equal(ft_failure_lock_set(&c, th, bad[0], 4, &b), FT_EINVAL);
	assert_int_equal(ft_failure_lock_set(&c, th, bad[0], -1, &b), FT_EINVAL);
	gsl_rng_free(g);
}

/* Every 2-subset of the joints of a 4- and a 5-link arm: the guaranteed
 * workspace against a membership test of the test's own, a point being
 * reachable with a set locked when its distance from that set's base (the
 * first free joint) lies within the least and greatest distance the free
 * joints reach, found by brute force (free_extremes).  Random points off
 * those boundaries by more than the search's error agree one by one, and
 * the area agrees with a Monte Carlo estimate of the test's set. */
static void test_guaranteed_k2(void **state)
{
	gsl_rng *g = test_rng(75);
	(void)state;
	for (int n = 4; n <= 5; n++) {
		ft_chain c = random_chain(g, n, 1);
		double th[FT_MAX_LINKS], reach = ft_chain_reach(&c), pos[2 * FT_MAX_LINKS + 2];
		for (int i = 0; i < n; i++)
			th[i] = uniform(g, -PI, PI);
		ft_chain_positions(&c, th, pos, NULL);
		ft_locked lk[10];
		double base[10][2], lo[10], hi[10];
		int q = 0;
		for (int a = 0; a < n; a++)
			for (int b = a + 1; b < n; b++, q++) {
				int set[2] = {a, b}, f0 = a == 0 ? (b == 1 ? 2 : 1) : 0;
				bool locked[FT_MAX_LINKS] = {false};
				locked[a] = locked[b] = true;
				assert_int_equal(ft_failure_lock_set(&c, th, set, 2, &lk[q]), FT_OK);
				base[q][0] = pos[2 * f0];
				base[q][1] = pos[2 * f0 + 1];
				free_extremes(g, &c, th, locked, n - 2, base[q], lk[q].rmin, lk[q].rmax, 3000, &lo[q], &hi[q]);
			}
		long hits = 0, tested = 0, agree = 0;
		const long N = 200000;
		for (long s = 0; s < N; s++) {
			double x = uniform(g, -reach, reach), y = uniform(g, -reach, reach), margin = INFINITY;
			int mine = 1;
			for (int i = 0; i < q; i++) {
				double r = hypot(x - base[i][0], y - base[i][1]);
				mine = mine && r >= lo[i] && r <= hi[i];
				margin = fmin(margin, fmin(fabs(r - lo[i]), fabs(r - hi[i])));
			}
			hits += mine;
			if (margin < 1e-5 * reach)
				continue;       /* within the brute force's error of an edge */
			tested++;
			agree += mine == ft_failure_guaranteed(lk, q, x, y);
		}
		assert_true(tested > N / 2);
		assert_int_equal(agree, tested);
		double area, est = 4 * reach * reach * (double)hits / N, se = 4 * reach * reach * sqrt((double)hits) / N;
		assert_int_equal(ft_failure_guaranteed_area(lk, q, reach, 1201, &area), FT_OK);
		assert_true(hits > 100);
		assert_close(area, est, 4 * se + 0.01 * est);
	}
	gsl_rng_free(g);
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
		ft_path *p = waypoints_path(n, xy, uniform(g, 0.05, 2), uniform(g, -50, 50)), *q;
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
		ft_path *p = waypoints_path(2, xy, 1, 0);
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
	ft_path *p = waypoints_path(3, xy, 2, 10);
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
	ft_path *p = waypoints_path(3, xy, 0.1, 5);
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
	return waypoints_path(3, xy, 0.1, 0);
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

/* Tracking with an arm locked at a set of joints, n = 3 .. 7: a short
 * straight path from the end effector, inside the annulus by a margin,
 * completes on the path to 1e-8 m with two or more joints free; one leaving
 * the annulus radially at a known time fails there (the arm stretched
 * straight, singular, or the path out of reach), not before the last 0.1 s;
 * with one free joint (a circle) or none (a point) the first row after the
 * lock is out of reach. */
static void test_track_sets(void **state)
{
	gsl_rng *g = test_rng(76);
	int inside = 0;
	(void)state;
	for (int t = 0; t < 60; t++) {
		int n = 3 + t % 5, k = t < 50 ? 1 + (int)gsl_rng_uniform_int(g, (unsigned long)n - 2) : n - 1 + t % 2;
		int set[FT_MAX_LINKS];
		bool locked[FT_MAX_LINKS];
		ft_chain c = random_chain(g, n, 1);
		double th[FT_MAX_LINKS], x[2];
		for (int i = 0; i < n; i++)
			th[i] = uniform(g, -PI, PI);
		random_set(g, n, k, set, locked);
		ft_locked lk;
		ft_track v;
		assert_int_equal(ft_failure_lock_set(&c, th, set, k, &lk), FT_OK);
		ft_chain_end(&c, th, x);
		double r = hypot(x[0] - lk.cx, x[1] - lk.cy), margin = fmin(r - lk.rmin, lk.rmax - r);
		double u[2] = {r > 0 ? (x[0] - lk.cx) / r : 1, r > 0 ? (x[1] - lk.cy) / r : 0};
		if (k >= n - 1) {
			double xy[4] = {x[0], x[1], x[0] + 0.1 * u[0], x[1] + 0.1 * u[1]};
			ft_path *p = waypoints_path(2, xy, 0.1, 0);
			assert_int_equal(ft_failure_track(&lk, p, 0, 0.01, 1e-10, &v), FT_OK);
			assert_int_equal(v.end, FT_TRACK_UNREACHABLE);
			assert_close(v.t, 0.01, 1e-12);
			ft_path_free(p);
			continue;
		}
		if (margin < 0.02 * lk.rmax)
			continue;       /* too near an edge for a clean path */
		double a = uniform(g, -PI, PI), len = 0.3 * margin;
		double xy[4] = {x[0], x[1], x[0] + len * cos(a), x[1] + len * sin(a)};
		ft_path *p = waypoints_path(2, xy, 0.1, 0);
		assert_int_equal(ft_failure_track(&lk, p, 0, 0.01, 1e-10, &v), FT_OK);
		assert_int_equal(v.end, FT_TRACK_COMPLETES);
		assert_true(v.err <= 1e-8);
		inside++;
		ft_path_free(p);
		/* out along the radius, past r_max at t = (r_max - r) / 0.1 */
		double out = lk.rmax - r + 0.05 * lk.rmax, cross = (lk.rmax - r) / 0.1;
		double xo[4] = {x[0], x[1], x[0] + out * u[0], x[1] + out * u[1]};
		p = waypoints_path(2, xo, 0.1, 0);
		assert_int_equal(ft_failure_track(&lk, p, 0, 0.01, 1e-10, &v), FT_OK);
		assert_true(v.end != FT_TRACK_COMPLETES);
		assert_true(v.t >= cross - 0.1 && v.t <= cross + 0.01 + 1e-9);
		ft_path_free(p);
	}
	assert_true(inside >= 30);
	gsl_rng_free(g);
}

/* Limits on each joint of c with probability p (ranges of 0.6 to 5 rad
 * about a random middle), and a configuration th inside them. */
static void random_limits(gsl_rng *r, ft_chain *c, double p, double *th)
{
	for (int j = 0; j < c->n; j++) {
		c->limited[j] = gsl_rng_uniform(r) < p;
		double mid = uniform(r, -PI, PI), half = uniform(r, 0.3, 2.5);
		c->lo[j] = mid - half;
		c->hi[j] = mid + half;
		if (!c->limited[j])
			c->lo[j] = c->hi[j] = 0;
		th[j] = c->limited[j] ? uniform(r, c->lo[j], c->hi[j]) : uniform(r, -PI, PI);
	}
}

/* Joint limits carried to the locked arm: a free joint turned by delta is
 * inside its limits in the reduced chain exactly when it is in the chain,
 * and the annulus holds every sampled configuration inside the limits (the
 * test's own forward kinematics of the chain). */
static void test_lock_set_limits(void **state)
{
	gsl_rng *r = test_rng(31);
	(void)state;
	for (int trial = 0; trial < 40; trial++) {
		int n = 3 + trial % 4;
		ft_chain c = random_chain(r, n, 1);
		double th[FT_MAX_LINKS];
		random_limits(r, &c, 0.6, th);
		int lock = (int)gsl_rng_uniform_int(r, (unsigned long)n);
		ft_locked k;
		assert_int_equal(ft_failure_lock_set(&c, th, &lock, 1, &k), FT_OK);
		assert_int_equal(ft_chain_outside(&k.reduced, k.theta), -1);
		double rmin = INFINITY, rmax = 0;
		for (int s = 0; s < 4000; s++) {
			double t[FT_MAX_LINKS], u[FT_MAX_LINKS];
			memcpy(t, th, sizeof t);
			memcpy(u, k.theta, sizeof u);
			for (int i = 0; i < k.reduced.n; i++) {
				double d = uniform(r, -PI, PI);
				t[k.joint[i]] += d;
				u[i] += d;
			}
			bool in_chain = true;
			for (int i = 0; i < k.reduced.n; i++)
				in_chain = in_chain && ft_chain_joint_within(&c, k.joint[i], t[k.joint[i]]);
			assert_int_equal(ft_chain_outside(&k.reduced, u) == -1, in_chain);
			if (!in_chain)
				continue;
			double x = 0, y = 0, phi = 0, bx = 0, by = 0;
			for (int i = 0; i < n; i++) {
				if (i == k.joint[0]) {
					bx = x;
					by = y;
				}
				phi += t[i];
				x += c.length[i] * cos(phi);
				y += c.length[i] * sin(phi);
			}
			double d = hypot(x - bx, y - by);
			rmin = fmin(rmin, d);
			rmax = fmax(rmax, d);
		}
		assert_true(k.rmin <= rmin + 1e-12 && rmax <= k.rmax + 1e-12);
	}
	gsl_rng_free(r);
}

/* A locked arm of two free joints whose base joint has a limit reaches
 * only part of its annulus.  Against the whole chain, independently of
 * the reduced one: every tip of a sampled configuration inside the limits
 * is reached, and random points are certified by brute force over the two
 * free angles, unreachable where a 160 x 160 grid's least distance less
 * its Lipschitz margin (each tip moves at most R_j |d theta_j|, R_j the
 * links from joint j on) exceeds 1e-9 m, reachable where Newton's method
 * from the grid's best point lands on the point inside the limits. */
static void tip_jacobian(const ft_chain *c, const double *t, int a, int b, double *x, double *jac)
{
	double pos[2 * FT_MAX_LINKS + 2];
	int n = c->n;

	ft_chain_positions(c, t, pos, NULL);
	x[0] = pos[2 * n];
	x[1] = pos[2 * n + 1];
	jac[0] = -(x[1] - pos[2 * a + 1]);
	jac[1] = x[0] - pos[2 * a];
	jac[2] = -(x[1] - pos[2 * b + 1]);
	jac[3] = x[0] - pos[2 * b];
}

static void test_reaches_base_limited(void **state)
{
	gsl_rng *r = test_rng(47);
	int decided = 0, points = 0, trials = 0;
	enum { G = 160 };

	(void)state;
	while (trials < 24) {
		int n = 3 + trials % 2, lock[FT_MAX_LINKS], nl = 0;
		ft_chain c = random_chain(r, n, 1);
		double th[FT_MAX_LINKS];
		random_limits(r, &c, 0.7, th);
		/* lock n - 2 joints at random */
		int freej[2];
		int a = (int)gsl_rng_uniform_int(r, (unsigned long)n), b;
		do
			b = (int)gsl_rng_uniform_int(r, (unsigned long)n);
		while (b == a);
		freej[0] = a < b ? a : b;
		freej[1] = a < b ? b : a;
		for (int j = 0; j < n; j++)
			if (j != freej[0] && j != freej[1])
				lock[nl++] = j;
		if (!c.limited[freej[0]])
			continue;       /* the base turns freely: the annulus, tested above */
		trials++;
		ft_locked k;
		assert_int_equal(ft_failure_lock_set(&c, th, lock, nl, &k), FT_OK);
		assert_int_equal(k.reduced.n, 2);
		assert_true(k.reduced.limited[0]);
		double lo[2], hi[2];
		for (int i = 0; i < 2; i++) {
			int j = freej[i];
			lo[i] = c.limited[j] ? c.lo[j] : -PI;
			hi[i] = c.limited[j] ? c.hi[j] : PI;
		}
		/* sampled configurations inside the limits are reached */
		for (int s = 0; s < 500; s++) {
			double t[FT_MAX_LINKS], x[2];
			memcpy(t, th, sizeof t);
			for (int i = 0; i < 2; i++)
				t[freej[i]] = uniform(r, lo[i], hi[i]);
			ft_chain_end(&c, t, x);
			assert_int_equal(ft_failure_reaches(&k, x[0], x[1]), 1);
		}
		/* the brute-force certificates */
		double R[2] = {0, 0};
		for (int i = 0; i < 2; i++)
			for (int l = freej[i]; l < n; l++)
				R[i] += c.length[l];
		double *gx = malloc(sizeof(double) * 2 * G * G), ha = (hi[0] - lo[0]) / (2 * G), hb = (hi[1] - lo[1]) / (2 * G);
		for (int u = 0; u < G; u++)
			for (int v = 0; v < G; v++) {
				double t[FT_MAX_LINKS];
				memcpy(t, th, sizeof t);
				t[freej[0]] = lo[0] + (2 * u + 1) * ha;
				t[freej[1]] = lo[1] + (2 * v + 1) * hb;
				ft_chain_end(&c, t, gx + 2 * (u * G + v));
			}
		for (int s = 0; s < 40; s++) {
			double rr = uniform(r, 0, 1.05 * R[0]), ang = uniform(r, -PI, PI);
			double p[2] = {k.cx + rr * cos(ang), k.cy + rr * sin(ang)}, best = INFINITY;
			int bu = 0, bv = 0;
			for (int u = 0; u < G; u++)
				for (int v = 0; v < G; v++) {
					double d = hypot(gx[2 * (u * G + v)] - p[0], gx[2 * (u * G + v) + 1] - p[1]);
					if (d < best) {
						best = d;
						bu = u;
						bv = v;
					}
				}
			points++;
			if (best - (R[0] * ha + R[1] * hb) > 1e-9) {
				assert_int_equal(ft_failure_reaches(&k, p[0], p[1]), 0);
				decided++;
				continue;
			}
			double t[FT_MAX_LINKS], x[2], jac[4];
			memcpy(t, th, sizeof t);
			t[freej[0]] = lo[0] + (2 * bu + 1) * ha;
			t[freej[1]] = lo[1] + (2 * bv + 1) * hb;
			for (int it = 0; it < 30; it++) {
				tip_jacobian(&c, t, freej[0], freej[1], x, jac);
				double ex = p[0] - x[0], ey = p[1] - x[1], det = jac[0] * jac[3] - jac[2] * jac[1];
				if (fabs(det) < 1e-12)
					break;
				t[freej[0]] += (jac[3] * ex - jac[2] * ey) / det;
				t[freej[1]] += (-jac[1] * ex + jac[0] * ey) / det;
			}
			ft_chain_end(&c, t, x);
			if (hypot(x[0] - p[0], x[1] - p[1]) < 1e-13 && ft_chain_joint_within(&c, freej[0], t[freej[0]]) &&
			    ft_chain_joint_within(&c, freej[1], t[freej[1]])) {
				assert_int_equal(ft_failure_reaches(&k, p[0], p[1]), 1);
				decided++;
			}
		}
		free(gx);
	}
	print_message("# %d of %d points decided\n", decided, points);
	/* near the boundary neither certificate may hold: few such points */
	assert_true(decided >= points * 9 / 10);
	gsl_rng_free(r);
}

/* The same for locked arms of 3, 4 and 5 free joints, against the whole
 * chain with the test's own kinematics: limits on the base and, by
 * pattern, on no other free joint, on the next one, on all, or at random,
 * the base's range crossing +-180 degrees in every other trial.  Every tip
 * of a sampled configuration inside the limits is reached; a random point
 * is unreachable where a branch and bound on the Lipschitz bound alone
 * (the tip moves at most |p - p_j| |d theta_j| for joint j, |p - p_j| at
 * most R_j, the links' lengths from j on, and at most its value at the
 * box's centre plus R_k w_k over the joints k after j, the box's
 * half-widths w: the joints before j turn p - p_j without changing its
 * length) excludes every box of the free
 * joints' ranges by 1e-9 m, reachable where Gauss-Newton from one of the
 * samples nearest to it lands on it (1e-13 m) inside the limits. */
struct free_box {
	const ft_chain *c;
	const double *th;
	int d, fj[FT_MAX_LINKS];
	double lo[FT_MAX_LINKS], hi[FT_MAX_LINKS], R[FT_MAX_LINKS];
};

static void free_tip(const struct free_box *f, const double *t, double *x, double *pos)
{
	double th[FT_MAX_LINKS];

	memcpy(th, f->th, sizeof(double) * (size_t)f->c->n);
	for (int i = 0; i < f->d; i++)
		th[f->fj[i]] = t[i];
	double phi = 0;
	x[0] = x[1] = 0;
	for (int i = 0; i < f->c->n; i++) {
		if (pos) {
			pos[2 * i] = x[0];
			pos[2 * i + 1] = x[1];
		}
		phi += th[i];
		x[0] += f->c->length[i] * cos(phi);
		x[1] += f->c->length[i] * sin(phi);
	}
}

/* Is every box of the free joints' ranges farther than 1e-9 m from p?
 * Depth first, at most 20000 boxes (false if undecided). */
static bool lipschitz_out(const struct free_box *f, const double *p)
{
	enum { MAXD = 400 };
	static double stack[MAXD][2 * FT_MAX_LINKS];
	int top = 0, d = f->d;
	long boxes = 0;

	for (int i = 0; i < d; i++) {
		stack[0][i] = f->lo[i];
		stack[0][d + i] = f->hi[i];
	}
	top = 1;
	while (top > 0) {
		double *b = stack[--top], t[FT_MAX_LINKS], x[2], pos[2 * FT_MAX_LINKS], margin = 0, wide = -1, after = 0;
		int cut = 0;
		if (++boxes > 20000)
			return false;
		for (int i = 0; i < d; i++)
			t[i] = (b[i] + b[d + i]) / 2;
		free_tip(f, t, x, pos);
		/* |p - p_j| over the box: at the centre, plus what the joints
		 * after j can change of it (those before j turn it rigidly) */
		for (int i = d - 1; i >= 0; i--) {
			int j = f->fj[i];
			double w = (b[d + i] - b[i]) / 2;
			double lever = fmin(f->R[i], hypot(x[0] - pos[2 * j], x[1] - pos[2 * j + 1]) + after);
			double share = lever * w;
			margin += share;
			after += f->R[i] * w;
			if (share > wide) {
				wide = share;
				cut = i;
			}
		}
		if (hypot(x[0] - p[0], x[1] - p[1]) - margin > 1e-9)
			continue;
		if (wide < 1e-7 || top + 2 > MAXD)
			return false;
		double *b2 = stack[top + 1], *b1 = stack[top];
		memcpy(b2, b, sizeof(double) * 2 * (size_t)d);
		if (b1 != b)
			memcpy(b1, b, sizeof(double) * 2 * (size_t)d);
		b1[d + cut] = b2[cut] = t[cut];
		top += 2;
	}
	return true;
}

/* Gauss-Newton (the least-norm step) from t towards p: true if it lands
 * within 1e-13 m with every free joint inside its limits. */
static bool newton_in(const struct free_box *f, double *t, const double *p)
{
	double x[2], pos[2 * FT_MAX_LINKS];

	for (int it = 0; it < 40; it++) {
		free_tip(f, t, x, pos);
		double ex = p[0] - x[0], ey = p[1] - x[1], a = 0, b = 0, c = 0, ux[FT_MAX_LINKS], uy[FT_MAX_LINKS];
		if (hypot(ex, ey) < 1e-14)
			break;
		for (int i = 0; i < f->d; i++) {
			int j = f->fj[i];
			ux[i] = -(x[1] - pos[2 * j + 1]);
			uy[i] = x[0] - pos[2 * j];
			a += ux[i] * ux[i];
			b += ux[i] * uy[i];
			c += uy[i] * uy[i];
		}
		double det = a * c - b * b;
		if (!(det > 1e-12))
			return false;
		double w0 = (c * ex - b * ey) / det, w1 = (a * ey - b * ex) / det;
		for (int i = 0; i < f->d; i++)
			t[i] += ux[i] * w0 + uy[i] * w1;
	}
	free_tip(f, t, x, NULL);
	bool in = hypot(x[0] - p[0], x[1] - p[1]) < 1e-13;
	for (int i = 0; i < f->d; i++)
		in = in && ft_chain_joint_within(f->c, f->fj[i], t[i]);
	return in;
}

static void test_reaches_base_limited_many(void **state)
{
	gsl_rng *r = test_rng(48);
	int decided = 0, points = 0, outs = 0, ins = 0, deep = 0;
	enum { S = 600, NEAR = 4 };

	(void)state;
	for (int trial = 0; trial < 24; trial++) {
		int d = 3 + trial % 3, pattern = trial / 3 % 4, nl = 1 + trial % 2, n = d + nl;
		ft_chain c = random_chain(r, n, 1);
		double th[FT_MAX_LINKS];
		random_limits(r, &c, 0.5, th);
		if (pattern == 0)       /* a short first link, a hole about the pivot */
			c.length[0] *= 0.3;
		struct free_box f = {.c = &c, .th = th, .d = d};
		/* the free joints: d of the n at random, in order */
		bool isfree[FT_MAX_LINKS] = {false};
		for (int i = 0; i < d; i++) {
			int j;
			do
				j = (int)gsl_rng_uniform_int(r, (unsigned long)n);
			while (isfree[j]);
			isfree[j] = true;
		}
		int lock[FT_MAX_LINKS], k = 0;
		for (int j = 0, i = 0; j < n; j++)
			if (isfree[j])
				f.fj[i++] = j;
			else
				lock[k++] = j;
		for (int i = 0; i < d; i++) {
			int j = f.fj[i];
			bool lim = i == 0 || (pattern == 1 && i == 1) || pattern == 2 ||
			           (pattern != 2 && i > (pattern == 1) && gsl_rng_uniform(r) < (pattern == 3 ? 0.6 : 0.3));
			if (pattern == 0 && i == 1)
				lim = false;
			double mid = i == 0 && trial % 2 ? PI + uniform(r, -0.4, 0.4) : uniform(r, -PI, PI);
			double half = uniform(r, 0.4, 2.6);
			c.limited[j] = lim;
			c.lo[j] = lim ? mid - half : 0;
			c.hi[j] = lim ? mid + half : 0;
			if (c.lo[j] < -2 * PI) {
				c.lo[j] += 2 * PI;
				c.hi[j] += 2 * PI;
			}
			if (c.hi[j] > 2 * PI) {
				c.lo[j] -= 2 * PI;
				c.hi[j] -= 2 * PI;
			}
			f.lo[i] = lim ? c.lo[j] : -PI;
			f.hi[i] = lim ? c.hi[j] : PI;
			th[j] = uniform(r, f.lo[i], f.hi[i]);
		}
		for (int i = d - 1; i >= 0; i--) {
			f.R[i] = 0;
			for (int l = f.fj[i]; l < n; l++)
				f.R[i] += c.length[l];
		}
		ft_locked lk;
		assert_int_equal(ft_failure_lock_set(&c, th, lock, k, &lk), FT_OK);
		assert_int_equal(lk.reduced.n, d);
		assert_true(lk.reduced.limited[0]);
		/* sampled configurations inside the limits are reached */
		double *tips = malloc(sizeof(double) * 2 * S), *ts = malloc(sizeof(double) * (size_t)(d * S));
		for (int s = 0; s < S; s++) {
			for (int i = 0; i < d; i++)
				ts[s * d + i] = uniform(r, f.lo[i], f.hi[i]);
			free_tip(&f, ts + s * d, tips + 2 * s, NULL);
			assert_int_equal(ft_failure_reaches(&lk, tips[2 * s], tips[2 * s + 1]), 1);
		}
		/* random points about the base (the last ones near it, where the
		 * pivot's farthest point decides), and points near sampled tips */
		for (int q = 0; q < 28; q++) {
			double p[2];
			if (q < 16 || q >= 24) {
				double rr = uniform(r, 0, (q < 16 ? 1.05 : 0.2) * f.R[0]), ang = uniform(r, -PI, PI);
				p[0] = lk.cx + rr * cos(ang);
				p[1] = lk.cy + rr * sin(ang);
			} else {
				int s = (int)gsl_rng_uniform_int(r, S);
				double ang = uniform(r, -PI, PI), e = 0.05 * f.R[0];
				p[0] = tips[2 * s] + e * cos(ang);
				p[1] = tips[2 * s + 1] + e * sin(ang);
			}
			points++;
			if (lipschitz_out(&f, p)) {
				assert_int_equal(ft_failure_reaches(&lk, p[0], p[1]), 0);
				decided++;
				outs++;
				deep += lk.pivot >= 2;
				continue;
			}
			/* Gauss-Newton from the NEAR nearest samples */
			int best[NEAR];
			double bd[NEAR];
			for (int b = 0; b < NEAR; b++) {
				best[b] = -1;
				bd[b] = INFINITY;
			}
			for (int s = 0; s < S; s++) {
				double e = hypot(tips[2 * s] - p[0], tips[2 * s + 1] - p[1]);
				for (int b = 0; b < NEAR; b++)
					if (e < bd[b]) {
						for (int u = NEAR - 1; u > b; u--) {
							bd[u] = bd[u - 1];
							best[u] = best[u - 1];
						}
						bd[b] = e;
						best[b] = s;
						break;
					}
			}
			for (int b = 0; b < NEAR; b++) {
				double t[FT_MAX_LINKS];
				memcpy(t, ts + best[b] * d, sizeof(double) * (size_t)d);
				if (newton_in(&f, t, p)) {
					assert_int_equal(ft_failure_reaches(&lk, p[0], p[1]), 1);
					decided++;
					ins++;
					deep += lk.pivot >= 2;
					break;
				}
			}
		}
		free(tips);
		free(ts);
	}
	print_message("# %d of %d points decided (%d out, %d in; %d with the pivot beyond joint 2)\n", decided, points,
	              outs, ins, deep);
	assert_true(decided >= points * 3 / 4);
	assert_true(outs >= points / 5 && ins >= points / 5 && deep >= points / 4);
	gsl_rng_free(r);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_reduced_chain),
		cmocka_unit_test(test_unit_arm_annuli),
		cmocka_unit_test(test_annulus_brute_force),
		cmocka_unit_test(test_lock_set_annulus),
		cmocka_unit_test(test_lock_set_reduced),
		cmocka_unit_test(test_guaranteed_k2),
		cmocka_unit_test(test_path_sub),
		cmocka_unit_test(test_outside_line),
		cmocka_unit_test(test_outside_corner),
		cmocka_unit_test(test_guaranteed_area),
		cmocka_unit_test(test_pinv_config),
		cmocka_unit_test(test_track),
		cmocka_unit_test(test_track_sets),
		cmocka_unit_test(test_lock_set_limits),
		cmocka_unit_test(test_reaches_base_limited),
		cmocka_unit_test(test_reaches_base_limited_many),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
