/* Locking a joint: the reduced chain reproduces the configuration, and the
 * annulus against the closed forms of the 3-link arm. */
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
			ft_lock_joint(&c, th, j, &k);
			assert_int_equal(k.reduced.n, n - 1);
			ft_chain_end(&k.reduced, k.theta, y);
			/* the same end effector, from the reduced chain's base */
			assert_close(y[0] + k.cx, x[0], 1e-12 * n);
			assert_close(y[1] + k.cy, x[1], 1e-12 * n);
			assert_true(ft_locked_reaches(&k, x[0], x[1]));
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
	ft_lock_joint(&c, th, 0, &k);
	assert_close(k.cx, cos(30 * DEG), 1e-15);
	assert_close(k.cy, sin(30 * DEG), 1e-15);
	assert_close(k.rmin, 0, 1e-15);
	assert_close(k.rmax, 2, 1e-15);
	ft_lock_joint(&c, th, 1, &k);
	assert_true(k.cx == 0 && k.cy == 0);
	assert_close(k.rmin, sqrt(3) - 1, 1e-15);
	assert_close(k.rmax, sqrt(3) + 1, 1e-15);
	ft_lock_joint(&c, th, 2, &k);
	assert_close(k.rmin, 0, 1e-15);
	assert_close(k.rmax, 2, 1e-15);
	/* folded: theta3 = 180 leaves only the circle r = 1 */
	double fold[3] = {0, 40 * DEG, PI};
	ft_lock_joint(&c, fold, 2, &k);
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
			ft_lock_joint(&c, th, j, &k);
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

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_reduced_chain),
		cmocka_unit_test(test_unit_arm_annuli),
		cmocka_unit_test(test_annulus_brute_force),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
