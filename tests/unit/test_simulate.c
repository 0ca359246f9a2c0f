/* The pseudoinverse rates and paths: J+ w solves J theta-dot = w with the
 * least norm (orthogonal to the null space, derived independently from the
 * 2 x 2 minors of J), and path knots and velocities from their definition. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <string.h>
#include "testutil.h"
#include "ftanalyze/jacobian.h"
#include "ftanalyze/path.h"
#include "ftanalyze/simulate.h"

static void test_pinv_min_norm(void **state)
{
	gsl_rng *g = test_rng(60);
	(void)state;
	for (int t = 0; t < 20000; t++) {
		ft_chain c = random_chain(g, 3, 1);
		double th[3] = {uniform(g, -PI, PI), uniform(g, -PI, PI), uniform(g, -PI, PI)};
		double w[2] = {uniform(g, -1, 1), uniform(g, -1, 1)}, q[3], J[6];
		assert_int_equal(ft_pinv_rates(&c, th, w, q), 0);
		ft_jacobian(&c, th, J);
		double n[3] = {J[2] * J[5] - J[4] * J[3], -(J[0] * J[5] - J[4] * J[1]), J[0] * J[3] - J[2] * J[1]};
		double nn = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
		if (nn < 1e-3)
			continue;       /* too near a singularity for a clean comparison */
		double jq0 = J[0] * q[0] + J[2] * q[1] + J[4] * q[2], jq1 = J[1] * q[0] + J[3] * q[1] + J[5] * q[2];
		double qn = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
		assert_close(jq0, w[0], 1e-10 * (1 + qn));
		assert_close(jq1, w[1], 1e-10 * (1 + qn));
		/* the null space of J is spanned by n: the least-norm rates are orthogonal to it */
		assert_close((q[0] * n[0] + q[1] * n[1] + q[2] * n[2]) / nn, 0, 1e-10 * (1 + qn));
	}
	gsl_rng_free(g);
}

static void test_path_knots(void **state)
{
	const char *text = "# a square\nspeed 0.5\nstart 2\npoint 1 0\npoint 1 1\npoint 0 1\n";
	FILE *f = fmemopen((void *)text, strlen(text), "r");
	ft_path *p = ft_path_read(f, "square");
	double x[2], v[2];
	(void)state;
	fclose(f);
	assert_non_null(p);
	assert_int_equal(p->n, 3);
	assert_true(p->t[0] == 2 && p->t[1] == 4 && p->t[2] == 6);
	assert_int_equal(ft_path_segment(p, 3.9), 0);
	assert_int_equal(ft_path_segment(p, 4), 1);     /* a corner belongs to the segment after it */
	assert_int_equal(ft_path_segment(p, 7), 1);
	ft_path_on(p, 1, 5, x, v);
	assert_true(x[0] == 0.5 && x[1] == 1 && v[0] == -0.5 && v[1] == 0);
	ft_path_free(p);
}

struct track {
	const ft_chain *c;
	double worst, rate;
};

static int track(void *u, const ft_sim_row *row)
{
	struct track *k = u;
	double x[2], J[2 * FT_MAX_LINKS];

	ft_chain_end(k->c, row->theta, x);
	k->worst = fmax(k->worst, hypot(x[0] - row->xd[0], x[1] - row->xd[1]));
	/* J theta-dot = x-dot_d at every row (open loop) */
	ft_jacobian(k->c, row->theta, J);
	for (int i = 0; i < 2; i++) {
		double s = 0;
		for (int j = 0; j < k->c->n; j++)
			s += J[2 * j + i] * row->thetadot[j];
		k->rate = fmax(k->rate, fabs(s - row->vd[i]));
	}
	return 0;
}

/* Open-loop pseudoinverse tracking of a corner path well inside the
 * workspace stays on it to the integration tolerance. */
static void test_pinv_tracks(void **state)
{
	ft_chain c = paper_arm(1.0 / 3);
	double th0[3] = {0, 60 * DEG, 100 * DEG}, x[2], when;
	char text[256];
	(void)state;
	ft_chain_end(&c, th0, x);
	snprintf(text, sizeof text, "speed 0.2\npoint %.17g %.17g\npoint %.17g %.17g\npoint %.17g %.17g\n",
	         x[0], x[1], x[0] - 0.8, x[1] + 0.3, x[0] - 0.5, x[1] - 0.6);
	FILE *f = fmemopen(text, strlen(text), "r");
	ft_path *p = ft_path_read(f, "corner");
	fclose(f);
	assert_non_null(p);
	struct track k = {&c, 0, 0};
	assert_int_equal(ft_simulate_pinv(&c, p, th0, 0, 0.1, 1e-11, track, &k, &when), 0);
	assert_true(k.worst < 1e-9);
	assert_true(k.rate < 1e-12);
	ft_path_free(p);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_pinv_min_norm),
		cmocka_unit_test(test_path_knots),
		cmocka_unit_test(test_pinv_tracks),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
