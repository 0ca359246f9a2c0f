/* Self-motion curves and their maxima: every configuration at its radius,
 * the branches joining where the paper's geometry says, and golden section
 * against a dense scan of the same curve. */
#include <stdlib.h>
#include "testutil.h"
#include "ftanalyze/selfmotion.h"

static double radius(const ft_chain *c, const double *theta)
{
	double x[2];
	ft_chain_end(c, theta, x);
	return hypot(x[0], x[1]);
}

/* Every configuration of the parametrization is at its radius, with the end
 * effector at (r, 0), on random 3-link arms and radii. */
static void test_on_radius(void **state)
{
	gsl_rng *g = test_rng(50);
	(void)state;
	for (int t = 0; t < 3000; t++) {
		ft_chain c = random_chain(g, 3, 1);
		double reach = c.length[0] + c.length[1] + c.length[2];
		double r = t % 50 == 0 ? 0 : t % 50 == 1 ? reach : uniform(g, 0, reach);
		ft_psi_interval iv[2];
		int ni = ft_selfmotion_intervals(&c, r, iv);
		for (int k = 0; k < ni; k++)
			for (int i = 0; i <= 50; i++)
				for (int s = -1; s <= 1; s += 2) {
					double th[3], x[2];
					double psi = iv[k].lo + (iv[k].hi - iv[k].lo) * i / 50;
					assert_true(ft_selfmotion_config(&c, r, psi, s, th));
					ft_chain_end(&c, th, x);
					assert_close(x[0], r, 1e-12 * reach);
					assert_close(x[1], 0, 1e-12 * reach);
				}
		/* and no radius beyond the reach has a curve */
		assert_int_equal(ft_selfmotion_intervals(&c, reach * (1 + 1e-9), iv), 0);
	}
	gsl_rng_free(g);
}

/* The unit arm: for 1 < r < 3 one interval of psi through 0, its branches
 * joined where theta3 = 0 (D = l2 + l3); for r <= 1 the whole circle, each
 * elbow branch closing alone (D = |(r, 0) - p1| never reaches 2, and
 * |l2 - l3| = 0 only at r = 1, psi = 0).  An arm with l2 != l3 has two
 * intervals for small r, joined where theta3 = pi. */
static void test_unit_arm_topology(void **state)
{
	ft_chain c = paper_arm(1.0 / 3);
	ft_psi_interval iv[2];
	double th[3];
	(void)state;
	assert_int_equal(ft_selfmotion_intervals(&c, 2, iv), 1);
	assert_false(iv[0].whole);
	assert_true(ft_selfmotion_config(&c, 2, iv[0].hi, 1, th));
	assert_close(th[2], 0, 1e-7);
	assert_int_equal(ft_selfmotion_intervals(&c, 0.5, iv), 1);
	assert_true(iv[0].whole);
	ft_chain u = c;
	u.length[2] = 0.5;              /* |l2 - l3| = 0.5: D >= 0.5 cuts psi near 0 */
	assert_int_equal(ft_selfmotion_intervals(&u, 0.9, iv), 2);
	assert_true(ft_selfmotion_config(&u, 0.9, iv[0].lo, 1, th));
	assert_close(fabs(th[2]), PI, 1e-6);
	assert_int_equal(ft_selfmotion_intervals(&c, 1, iv), 1);
	assert_true(iv[0].whole);
	/* r = 0: every psi gives the equilateral triangle theta2 = theta3 = +-120 */
	assert_int_equal(ft_selfmotion_intervals(&c, 0, iv), 1);
	for (double psi = -3; psi <= 3; psi += 0.5) {
		assert_true(ft_selfmotion_config(&c, 0, psi, 1, th));
		assert_close(fabs(remainder(th[1], 2 * PI)), 120 * DEG, 1e-12);
		assert_close(th[2], 120 * DEG, 1e-12);
		assert_close(radius(&c, th), 0, 1e-12);
	}
	/* r = 3: stretched out */
	assert_int_equal(ft_selfmotion_intervals(&c, 3, iv), 1);
	assert_true(ft_selfmotion_config(&c, 3, 0, 1, th));
	assert_close(th[1], 0, 1e-7);
	assert_close(th[2], 0, 1e-7);
}

/* Golden section: the best maximum is at least the best of a dense scan of
 * the same curve (1e5 points a branch) and within the scan's resolution. */
static void test_golden_vs_scan(void **state)
{
	ft_chain c = paper_arm(1.0 / 3);
	(void)state;
	for (int q = 0; q < 2; q++) {
		ft_measure_id m = q ? FT_DFM : FT_KFM;
		ft_eval *e = ft_eval_alloc(&c, 1, 1u << m);
		for (double r = 0.15; r < 3; r += 0.35) {
			ft_curve_max mx[64];
			int n = ft_selfmotion_maxima(e, m, r, 720, mx, 64);
			assert_true(n >= 1);
			ft_psi_interval iv[2];
			int ni = ft_selfmotion_intervals(&c, r, iv);
			double best = -1;
			for (int k = 0; k < ni; k++)
				for (int s = -1; s <= 1; s += 2)
					for (int i = 0; i <= 100000; i++) {
						double th[3];
						ft_result res;
						if (!ft_selfmotion_config(&c, r, iv[k].lo + (iv[k].hi - iv[k].lo) * i / 100000, s, th))
							continue;
						ft_eval_run(e, th, &res);
						best = fmax(best, res.value[m]);
					}
			if (!(mx[0].value >= best - 1e-13 && mx[0].value - best < 1e-4)) {
				print_error("%s at r = %g: golden section %.17g, scan %.17g\n", ft_measure_name(m), r,
				            mx[0].value, best);
				fail();
			}
			assert_close(radius(&c, mx[0].theta), r, 1e-12);
		}
		ft_eval_free(e);
	}
}

/* eq. (17): theta1 turns the end effector to any angle phi. */
static void test_theta1(void **state)
{
	gsl_rng *g = test_rng(51);
	(void)state;
	for (int t = 0; t < 10000; t++) {
		ft_chain c = random_chain(g, 3, 1);
		double th[3] = {0, uniform(g, -PI, PI), uniform(g, -PI, PI)}, x[2], phi = uniform(g, -PI, PI);
		th[0] = ft_theta1(&c, phi, th[1], th[2]);
		ft_chain_end(&c, th, x);
		if (hypot(x[0], x[1]) < 1e-6)
			continue;
		assert_close(remainder(atan2(x[1], x[0]) - phi, 2 * PI), 0, 1e-9);
	}
	gsl_rng_free(g);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_on_radius),
		cmocka_unit_test(test_unit_arm_topology),
		cmocka_unit_test(test_golden_vs_scan),
		cmocka_unit_test(test_theta1),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
