/* The pseudoinverse rates and paths: J+ w solves J theta-dot = w with the
 * least norm (orthogonal to the null space, derived independently from the
 * 2 x 2 minors of J), and path knots and velocities from their definition. */
#define _POSIX_C_SOURCE 200809L
#include <stdbool.h>
#include <stdio.h>
#include <string.h>
#include "testutil.h"
#include "ftanalyze/inverse.h"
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
		assert_int_equal(ft_simulate_pinv_rates(&c, th, w, q), 0);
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
	ft_sim_opts o = {0, 0.1, 1e-11, FT_SIM_MAX_STEPS, NULL};
	ft_sim_fail fail;
	(void)when;
	assert_int_equal(ft_simulate_pinv(&c, p, th0, &o, track, &k, &fail), FT_OK);
	assert_true(k.worst < 1e-9);
	assert_true(k.rate < 1e-12);
	ft_path_free(p);
}

static ft_path *path_of(const char *text)
{
	FILE *f = fmemopen((void *)text, strlen(text), "r");
	ft_path *p = ft_path_read(f, "test");

	fclose(f);
	return p;
}

/* A path's times are bounded (FT_PATH_MAX_TIME, 1e9 s): a speed of 1e-300
 * over 1 m would end at t = 1e300, a sample may not lie there; a path
 * ending at 999999999 s is inside. */
static void test_path_time_limit(void **state)
{
	ft_path *p;
	(void)state;
	assert_null(path_of("speed 1e-300\npoint 1 0\npoint 1 1\n"));
	assert_null(path_of("speed 1e-9\npoint 1 0\npoint 1 1.5\n"));     /* 1.5e9 s */
	assert_null(path_of("sample 0 1 0\nsample 1e300 1 1\n"));
	assert_null(path_of("sample -1e10 1 0\nsample 0 1 1\n"));
	assert_null(path_of("start 2e9\nspeed 1\npoint 1 0\npoint 1 1\n"));
	assert_non_null(p = path_of("start 999999998\nspeed 1\npoint 1 0\npoint 1 1\n"));
	assert_true(p->t[1] == 999999999);
	ft_path_free(p);
}

static int count_row(void *ctx, double t, int seg)
{
	(void)t;
	(void)seg;
	++*(long *)ctx;
	return 0;
}

/* The rows of the square path (knots at t = 2, 4, 6), by hand: at dt 0.5
 * the times 2, 2.5, ..., 6 (9) with the corner 4 twice, 10; at dt 0.3 the
 * start, 2.3 ... 5.9 (13 grid times, none on the corner), the corner twice
 * and the end, 17.  ft_simulate_rows counts them without making them, and gives
 * the astronomical counts as well. */
static void test_sim_rows(void **state)
{
	ft_path *p = path_of("speed 0.5\nstart 2\npoint 1 0\npoint 1 1\npoint 0 1\n");
	const double dt[2] = {0.5, 0.3};
	const long want[2] = {10, 17};
	(void)state;
	assert_non_null(p);
	for (int i = 0; i < 2; i++) {
		long n = 0;
		assert_int_equal(ft_simulate_schedule(p, dt[i], count_row, &n), 0);
		assert_int_equal(n, want[i]);
		assert_true(ft_simulate_rows(p, dt[i]) == (double)want[i]);
	}
	/* 4 s in steps of 2^-40: 4 2^40 + 1 times, the corner (on the grid) twice */
	assert_true(ft_simulate_rows(p, ldexp(1, -40)) == ldexp(4, 40) + 2);
	ft_path_free(p);
}

struct steps {
	long calls, rows;
	double last;
	bool monotone;
};

static int count_out(void *ctx, const ft_sim_row *row)
{
	(void)row;
	((struct steps *)ctx)->rows++;
	return 0;
}

static void count_progress(void *ctx, double t)
{
	struct steps *s = ctx;

	s->monotone = s->monotone && t > s->last;
	s->last = t;
	s->calls++;
}

/* The integrator's steps between two rows are bounded: the first step is
 * dt / 10 and GSL's standard control grows a step at most 5 times, so after
 * 2 steps at most 0.6 dt of the first interval is done and a limit of 2
 * stops it between the first two rows; 3 suffice on a smooth path. */
static void test_pinv_step_limit(void **state)
{
	ft_chain c = paper_arm(1.0 / 3);
	ft_path *p = path_of("speed 1\npoint 1 0\npoint 1 1\n");
	double th0[3];
	ft_sim_fail fail;
	ft_sim_opts o = {0, 0.1, 1e-10, 2, NULL};
	struct steps s = {0, 0, 0, true};
	(void)state;
	assert_non_null(p);
	/* (1, 0) with the elbow bent: theta = (-90, 90, 90) ends at (1, 0) */
	th0[0] = -90 * DEG;
	th0[1] = 90 * DEG;
	th0[2] = 90 * DEG;
	assert_int_equal(ft_simulate_pinv(&c, p, th0, &o, count_out, &s, &fail), FT_EMAXITER);
	assert_true(fail.from == 0 && fail.to == 0.1);
	assert_int_equal(s.rows, 1);
	o.max_steps = 3;
	s.rows = 0;
	assert_int_equal(ft_simulate_pinv(&c, p, th0, &o, count_out, &s, &fail), 0);
	assert_int_equal(s.rows, 11);
	ft_path_free(p);
}

/* A stiff gain ends (the default step limit) instead of running for hours. */
static void test_pinv_stiff_ends(void **state)
{
	ft_chain c = paper_arm(1.0 / 3);
	ft_path *p = path_of("speed 1\npoint 1 0\npoint 1 1\n");
	double th0[3] = {-90 * DEG, 90 * DEG, 90 * DEG}, when = -1;
	struct steps s = {0, 0, 0, true};
	(void)state;
	assert_non_null(p);
	ft_sim_opts o = {1e9, 0.1, 1e-10, FT_SIM_MAX_STEPS, NULL};
	ft_sim_fail fail;
	ft_status st = ft_simulate_pinv(&c, p, th0, &o, count_out, &s, &fail);
	(void)when;
	assert_true(st == FT_EMAXITER || st == FT_ESINGULAR);
	assert_true(fail.t >= 0 && fail.t < 0.1);
	ft_path_free(p);
}

/* Progress is reported at every step, not only at rows: with K = 1e4 over
 * one interval of 1 s, rk8pd (explicit, stable for steps up to about 5 / K)
 * needs some 2000 steps; the times reported increase to the end. */
static void test_pinv_progress(void **state)
{
	ft_chain c = paper_arm(1.0 / 3);
	ft_path *p = path_of("speed 1\npoint 1 0\npoint 1 1\n");
	double th0[3] = {-90 * DEG, 90 * DEG, 90 * DEG};
	ft_sim_fail fail;
	ft_sim_opts o = {1e4, 1, 1e-10, 100000, count_progress};
	struct steps s = {0, 0, 0, true};
	(void)state;
	assert_non_null(p);
	assert_int_equal(ft_simulate_pinv(&c, p, th0, &o, count_out, &s, &fail), 0);
	assert_int_equal(s.rows, 2);
	assert_true(s.calls >= 1000 && s.calls < 10000);
	assert_true(s.monotone && s.last == 1);
	ft_path_free(p);
}

struct inv_track {
	const ft_chain *c;
	long rows, stop_at;
	double reach, rate, last_t;
};

/* Each row of the inverse: at x_d (forward kinematics), and J theta-dot =
 * v_d (the Jacobian's product computed here); rows in time order. */
static int inv_check(void *u, const ft_sim_row *row)
{
	struct inv_track *k = u;
	double x[2], J[2 * FT_MAX_LINKS];

	ft_chain_end(k->c, row->theta, x);
	k->reach = fmax(k->reach, hypot(x[0] - row->xd[0], x[1] - row->xd[1]));
	ft_jacobian(k->c, row->theta, J);
	for (int i = 0; i < 2; i++) {
		double s = 0;
		for (int j = 0; j < 3; j++)
			s += J[2 * j + i] * row->thetadot[j];
		k->rate = fmax(k->rate, fabs(s - row->vd[i]));
	}
	assert_true(row->t >= k->last_t);
	k->last_t = row->t;
	return ++k->rows == k->stop_at ? 7 : 0;
}

/* Tracking with an inverse function, the kfm optimum of each curve and an
 * inverse table of it (written and read back): every row reaches x_d to
 * 1e-12 m, its rates give the path's velocity to 1e-6 m/s through J, the
 * rows are ft_simulate_schedule's; a callback's value stops it and is returned;
 * a path leaving the table's radii fails there with FT_EINVAL. */
static void test_inverse_tracks(void **state)
{
	ft_chain c = paper_arm(1.0 / 3);
	ft_eval *e = test_eval(&c, 1, 1u << FT_KFM);
	ft_path *p = path_of("speed 0.2\npoint 1.5 0.2\npoint 1.2 1.0\npoint 0.6 1.1\n");
	ft_inverse_row rows[51];
	ft_sim_fail fail;
	(void)state;
	assert_non_null(e);
	assert_non_null(p);
	for (int i = 0; i < 51; i++) {
		ft_curve_max cm;
		int region;
		double r = 0.9 + 0.02 * i;
		assert_int_equal(ft_inverse_best(e, FT_KFM, r, FT_INVERSE_SCAN, NULL, NULL, 0, &cm, &region), FT_OK);
		assert_int_equal(region, 0);
		rows[i] = (ft_inverse_row){r, cm.theta[1], cm.theta[2], cm.value, 0, {0}, 0};
	}
	FILE *f = tmpfile();
	ft_inverse_style st = {.radians = true, .precision = 17, .sep = ' ', .header = true};
	assert_int_equal(ft_inverse_write(f, &st, NULL, "kfm", rows, 51), FT_OK);
	rewind(f);
	ft_inverse *inv = ft_inverse_read(f, "table");
	fclose(f);
	assert_non_null(inv);
	long expect = (long)ft_simulate_rows(p, 0.5);
	for (int t = 0; t < 2; t++) {
		struct inv_track k = {&c, 0, -1, 0, 0, -INFINITY};
		assert_int_equal(ft_simulate_inverse(&c, e, t ? inv : NULL, p, 0.5, inv_check, &k, &fail), FT_OK);
		assert_int_equal(k.rows, expect);
		assert_true(k.rows >= 10);
		assert_close(k.reach, 0, 1e-12);
		assert_close(k.rate, 0, 1e-6);
		k = (struct inv_track){&c, 0, 3, 0, 0, -INFINITY};
		assert_int_equal(ft_simulate_inverse(&c, e, t ? inv : NULL, p, 0.5, inv_check, &k, &fail), FT_ESTOPPED);
		assert_int_equal(fail.code, 7);
		assert_int_equal(k.rows, 3);
	}
	/* from r = 1.51 out to 2.12, beyond the table's 1.9 */
	ft_path *out = path_of("speed 0.2\npoint 1.5 0.2\npoint 2.1 0.3\n");
	struct inv_track k = {&c, 0, -1, 0, 0, -INFINITY};
	assert_int_equal(ft_simulate_inverse(&c, e, inv, out, 0.5, inv_check, &k, &fail), FT_EDOM);
	assert_int_equal(fail.why, FT_EINVAL);
	double x[2], v[2];
	ft_path_on(out, 0, fail.t, x, v);
	assert_true(hypot(x[0] + 1e-6 * v[0], x[1] + 1e-6 * v[1]) > 1.9);
	ft_path_on(out, 0, fail.t - 0.5, x, v);
	assert_true(hypot(x[0], x[1]) < 1.9);
	ft_path_free(out);
	ft_inverse_free(inv);
	ft_path_free(p);
	ft_measure_eval_free(e);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_pinv_min_norm),
		cmocka_unit_test(test_path_knots),
		cmocka_unit_test(test_pinv_tracks),
		cmocka_unit_test(test_path_time_limit),
		cmocka_unit_test(test_sim_rows),
		cmocka_unit_test(test_pinv_step_limit),
		cmocka_unit_test(test_pinv_stiff_ends),
		cmocka_unit_test(test_pinv_progress),
		cmocka_unit_test(test_inverse_tracks),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
