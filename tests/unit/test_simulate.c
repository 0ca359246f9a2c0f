/* The pseudoinverse rates and paths: J+ w solves J theta-dot = w with the
 * least norm (orthogonal to the null space, derived independently from the
 * 2 x 2 minors of J), and path knots and velocities from their definition. */
#define _POSIX_C_SOURCE 200809L
#include <stdbool.h>
#include <stdio.h>
#include <string.h>
#include "testutil.h"
#include "ftanalyze/gradient.h"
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
	ft_sim_opts o = {.gain = 0, .dt = 0.1, .tol = 1e-11, .max_steps = FT_SIM_MAX_STEPS, .progress = NULL};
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
	ft_sim_opts o = {.gain = 0, .dt = 0.1, .tol = 1e-10, .max_steps = 2, .progress = NULL};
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
	ft_sim_opts o = {.gain = 1e9, .dt = 0.1, .tol = 1e-10, .max_steps = FT_SIM_MAX_STEPS, .progress = NULL};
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
	ft_sim_opts o = {.gain = 1e4, .dt = 1, .tol = 1e-10, .max_steps = 100000, .progress = count_progress};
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

/* J_free+ w in closed form, for J_free of full row rank (m >= 2 columns
 * keep[0 .. m-1] of J): J_f^T (J_f J_f^T)^-1 w, the 2 x 2 inverse by its
 * adjugate.  The determinant, for the caller to judge the conditioning. */
static double pinv_closed(const double *J, const int *keep, int m, const double w[2], double *q)
{
	double a = 0, b = 0, d = 0;

	for (int i = 0; i < m; i++) {
		const double *col = J + 2 * keep[i];
		a += col[0] * col[0];
		b += col[0] * col[1];
		d += col[1] * col[1];
	}
	double det = a * d - b * b, y0 = (d * w[0] - b * w[1]) / det, y1 = (a * w[1] - b * w[0]) / det;
	for (int i = 0; i < m; i++)
		q[i] = J[2 * keep[i]] * y0 + J[2 * keep[i] + 1] * y1;
	return det;
}

/* The rates with locked joints: exactly 0 for those; for two or more free
 * joints the closed-form J_f+ w; for one the least-squares rate, its
 * residual orthogonal to the column; for none all 0; and a chain of one
 * link, which dgels alone could not take (its ldb would be 1). */
static void test_free_rates(void **state)
{
	gsl_rng *g = test_rng(61);
	(void)state;
	for (int t = 0; t < 20000; t++) {
		int n = 2 + t % 7, keep[FT_MAX_LINKS], m = 0;
		ft_chain c = random_chain(g, n, 1);
		double th[FT_MAX_LINKS], w[2] = {uniform(g, -1, 1), uniform(g, -1, 1)}, q[FT_MAX_LINKS], J[2 * FT_MAX_LINKS];
		unsigned long locked = gsl_rng_uniform_int(g, 1UL << n);
		for (int i = 0; i < n; i++)
			th[i] = uniform(g, -PI, PI);
		for (int j = 0; j < n; j++)
			if (!(locked >> j & 1))
				keep[m++] = j;
		ft_jacobian(&c, th, J);
		ft_status st = ft_simulate_free_rates(&c, th, locked, w, q);
		if (m >= 2 && st == FT_ESINGULAR)
			continue;       /* exactly rank deficient, as random angles are not */
		assert_int_equal(st, FT_OK);
		for (int j = 0; j < n; j++)
			if (locked >> j & 1)
				assert_true(q[j] == 0);
		if (m >= 2) {
			double want[FT_MAX_LINKS], norm = 0, scale = 0;
			double det = pinv_closed(J, keep, m, w, want);
			for (int i = 0; i < m; i++)
				norm = fmax(norm, fabs(want[i]));
			for (int i = 0; i < 2 * n; i++)
				scale = fmax(scale, fabs(J[i]));
			if (det < 1e-6 * pow(scale, 4))
				continue;       /* too near a singularity for a clean comparison */
			for (int i = 0; i < m; i++)
				assert_close(q[keep[i]], want[i], 1e-9 * (1 + norm));
		} else if (m == 1) {
			const double *f = J + 2 * keep[0];
			double r0 = f[0] * q[keep[0]] - w[0], r1 = f[1] * q[keep[0]] - w[1];
			assert_close(r0 * f[0] + r1 * f[1], 0, 1e-12 * (1 + fabs(q[keep[0]])) * (f[0] * f[0] + f[1] * f[1] + 1));
		}
	}
	ft_chain one = {.n = 1, .length = {2}, .mass = {1}};
	double th1 = 0.3, w[2] = {1, 2}, q1;
	ft_chain_default_rods(&one);
	assert_int_equal(ft_simulate_pinv_rates(&one, &th1, w, &q1), FT_OK);
	/* d x / d theta = 2 (-sin, cos): the rate is its dot with w over 4 */
	assert_close(q1, (-2 * sin(0.3) * 1 + 2 * cos(0.3) * 2) / 4, 1e-15);
	gsl_rng_free(g);
}

/* What the rows of a run with locks are checked against. */
struct lock_check {
	const ft_chain *c;
	const ft_sim_lock *locks;
	int nlocks;
	long rows, at[2];               /* rows, and those at each lock's time */
	double last_t, frozen[FT_MAX_LINKS];
	unsigned long seen;             /* the locks met */
	double resid, minnorm, off;     /* the largest |J q - v_d|, |q - J_f+ v_d|, |x - x_d| */
};

static int lock_row_check(void *ctx, const ft_sim_row *row)
{
	struct lock_check *k = ctx;
	const ft_chain *c = k->c;
	double J[2 * FT_MAX_LINKS], x[2], want[FT_MAX_LINKS];
	int keep[FT_MAX_LINKS], m = 0;

	assert_true(row->t >= k->last_t);
	k->last_t = row->t;
	/* the joints locked: those of the locks before t, and of one at t once
	 * its second row comes */
	unsigned long expect = 0;
	for (int i = 0; i < k->nlocks; i++) {
		if (row->t == k->locks[i].t)
			k->at[i]++;
		if (row->t > k->locks[i].t || (row->t == k->locks[i].t && row->locked & k->locks[i].joints))
			expect |= k->locks[i].joints;
	}
	assert_true(row->locked == expect);
	for (int j = 0; j < c->n; j++) {
		if (!(row->locked >> j & 1)) {
			keep[m++] = j;
			continue;
		}
		if (!(k->seen >> j & 1))
			k->frozen[j] = row->theta[j];
		k->seen |= 1UL << j;
		assert_true(row->theta[j] == k->frozen[j]);        /* exactly */
		assert_true(row->thetadot[j] == 0);
	}
	ft_jacobian(c, row->theta, J);
	for (int i = 0; i < 2; i++) {
		double s = 0;
		for (int j = 0; j < c->n; j++)
			s += J[2 * j + i] * row->thetadot[j];
		k->resid = fmax(k->resid, fabs(s - row->vd[i]));
	}
	pinv_closed(J, keep, m, row->vd, want);
	for (int i = 0; i < m; i++)
		k->minnorm = fmax(k->minnorm, fabs(row->thetadot[keep[i]] - want[i]));
	ft_chain_end(c, row->theta, x);
	k->off = fmax(k->off, hypot(x[0] - row->xd[0], x[1] - row->xd[1]));
	k->rows++;
	return 0;
}

/* A path of waypoints xy[0 .. 2n-1] at speed v from t = 0. */
static ft_path *path_points(const double *xy, int n, double v)
{
	char text[1024];
	int w = snprintf(text, sizeof text, "speed %.17g\n", v);
	for (int i = 0; i < n; i++)
		w += snprintf(text + w, sizeof text - (size_t)w, "point %.17g %.17g\n", xy[2 * i], xy[2 * i + 1]);
	return path_of(text);
}

/* Locks along a pseudoinverse run, n = 3 .. 7, on a path of two segments
 * of 1 s: one joint at a grid time (t = 0.5 with dt 1/8: the grid row, then
 * the lock's) or at the corner (t = 1: the corner's two rows, then the
 * lock's), then for n >= 4 another 0.3 s later, off the grid (its two
 * rows), never more than n - 2 in all.
 * Every row: the locked joints' angles exactly those at the lock and their
 * rates exactly 0, J theta-dot = v_d, the free rates J_f+ v_d in closed form,
 * the end effector on the path; the rows those of ft_simulate_rows plus the
 * locks'. */
static void test_locks_track(void **state)
{
	gsl_rng *g = test_rng(62);
	(void)state;
	for (int t = 0; t < 40; t++) {
		int n = 3 + t % 5, keep[FT_MAX_LINKS], m = 0;
		ft_chain c = random_chain(g, n, 1);
		double th0[FT_MAX_LINKS], J[2 * FT_MAX_LINKS], x[2], reach = ft_chain_reach(&c), w[2] = {1, 0};
		double q[FT_MAX_LINKS];
		ft_sim_lock locks[2];
		int nlocks = n >= 4 ? 2 : 1;
		unsigned long all;
		/* a configuration well away from the singularities of every
		 * locked arm the run goes through */
		for (;;) {
			for (int i = 0; i < n; i++)
				th0[i] = uniform(g, -PI, PI);
			int a = (int)gsl_rng_uniform_int(g, (unsigned long)n), b;
			do
				b = (int)gsl_rng_uniform_int(g, (unsigned long)n);
			while (b == a);
			locks[0] = (ft_sim_lock){t % 2 ? 1 : 0.5, 1UL << a};
			locks[1] = (ft_sim_lock){t % 2 ? 1.3 : 0.8, 1UL << b};
			all = locks[0].joints | (nlocks == 2 ? locks[1].joints : 0);
			m = 0;
			for (int j = 0; j < n; j++)
				if (!(all >> j & 1))
					keep[m++] = j;
			/* sigma1^2 sigma2^2 / (sigma1^2 + sigma2^2)^2 of J_f: 1/4 at best */
			double tr = 0;
			ft_jacobian(&c, th0, J);
			for (int i = 0; i < m; i++)
				tr += J[2 * keep[i]] * J[2 * keep[i]] + J[2 * keep[i] + 1] * J[2 * keep[i] + 1];
			if (pinv_closed(J, keep, m, w, q) > 0.03 * tr * tr)
				break;
		}
		ft_chain_end(&c, th0, x);
		double d = 0.03 * reach, a0 = uniform(g, -PI, PI), a1 = uniform(g, -PI, PI);
		double xy[6] = {x[0], x[1], x[0] + d * cos(a0), x[1] + d * sin(a0), 0, 0};
		xy[4] = xy[2] + d * cos(a1);
		xy[5] = xy[3] + d * sin(a1);
		ft_path *p = path_points(xy, 3, d);    /* 1 s a segment */
		assert_non_null(p);
		if (t % 2) {            /* at the corner exactly (1 s to round-off) */
			locks[0].t = p->t[1];
			locks[1].t = p->t[1] + 0.3;
		}
		struct lock_check k = {&c, locks, nlocks, 0, {0, 0}, -INFINITY, {0}, 0, 0, 0, 0};
		ft_sim_opts o = {.gain = 0, .dt = 0.125, .tol = 1e-11, .max_steps = FT_SIM_MAX_STEPS, .progress = NULL};
		ft_sim_fail fail;
		assert_int_equal(ft_simulate_locks(&c, false, NULL, NULL, p, th0, &o, locks, nlocks, lock_row_check, &k,
		                                   &fail), FT_OK);
		assert_true(k.rows == (long)ft_simulate_rows(p, 0.125) + 1 + (nlocks == 2 ? 2 : 0));
		assert_true(k.at[0] == (t % 2 ? 3 : 2) && (nlocks == 1 || k.at[1] == 2));
		assert_true(k.seen == all);
		assert_true(k.resid <= 1e-10);
		assert_true(k.minnorm <= 1e-8);
		assert_true(k.off <= 1e-9);
		ft_path_free(p);
	}
	gsl_rng_free(g);
}

struct keep_rows {
	ft_sim_row row[64];
	int n;
};

static int keep_row(void *ctx, const ft_sim_row *row)
{
	struct keep_rows *k = ctx;

	if (k->n < 64)
		k->row[k->n++] = *row;
	return 0;
}

/* The inverse function before a lock: the rows up to the lock are
 * ft_simulate_inverse's bit for bit, the lock's first row included; from
 * there joint 3 keeps the kfm inverse's angle at the lock (ft_inverse_at
 * there), its rate 0, and the other two follow the path by the
 * pseudoinverse. */
static void test_locks_inverse(void **state)
{
	ft_chain c = paper_arm(1.0 / 3);
	ft_eval *e = test_eval(&c, 1, 1u << FT_KFM);
	ft_path *p = path_of("speed 0.2\npoint 1.5 0.2\npoint 1.2 1.0\npoint 0.6 1.1\n");
	ft_sim_lock lock = {2.25, 1UL << 2};
	ft_sim_opts o = {.gain = 0, .dt = 0.5, .tol = 1e-11, .max_steps = FT_SIM_MAX_STEPS, .progress = NULL};
	ft_sim_fail fail;
	struct keep_rows a = {.n = 0}, b = {.n = 0};
	(void)state;
	assert_non_null(p);
	assert_int_equal(ft_simulate_inverse(&c, e, NULL, p, 0.5, keep_row, &a, &fail), FT_OK);
	assert_int_equal(ft_simulate_locks(&c, true, e, NULL, p, NULL, &o, &lock, 1, keep_row, &b, &fail), FT_OK);
	int i = 0;
	for (; a.row[i].t < 2.25; i++)
		assert_memory_equal(&a.row[i], &b.row[i], sizeof a.row[i]);
	double x[2], v[2], th[FT_MAX_LINKS];
	ft_path_on(p, 0, 2.25, x, v);
	assert_int_equal(ft_inverse_at(NULL, &c, e, FT_KFM, x, th), FT_OK);
	assert_true(b.row[i].t == 2.25 && b.row[i].locked == 0 && b.row[i + 1].t == 2.25 && b.row[i + 1].locked == 4);
	for (int j = 0; j < 3; j++)
		assert_true(b.row[i].theta[j] == th[j] && b.row[i + 1].theta[j] == th[j]);
	assert_int_equal(b.n, a.n + 2);
	for (int r = i + 1; r < b.n; r++) {
		double y[2];
		assert_true(b.row[r].theta[2] == th[2] && b.row[r].thetadot[2] == 0 && b.row[r].locked == 4);
		ft_chain_end(&c, b.row[r].theta, y);
		assert_close(hypot(y[0] - b.row[r].xd[0], y[1] - b.row[r].xd[1]), 0, 1e-9);
	}
	ft_path_free(p);
	ft_measure_eval_free(e);
}

/* Losing the path after a lock, and locks refused.  The unit arm at (0, 60,
 * 100) degrees on a path out along the radius: joints 2 and 3 locked at t =
 * 0.05 leave the circle of |x| about the base, which the row of t = 0.1 is
 * 0.01 m beyond, unreachable: the rows of 0 and of 0.05 (twice) are made,
 * no later one.  Starting 1 mm off the path, open loop, the arm stays 1 mm
 * off, and a lock finds it off the path at its own row. */
static void test_locks_lost(void **state)
{
	ft_chain c = paper_arm(1.0 / 3);
	double th0[3] = {0, 60 * DEG, 100 * DEG}, x[2];
	ft_sim_opts o = {.gain = 0, .dt = 0.1, .tol = 1e-11, .max_steps = FT_SIM_MAX_STEPS, .progress = NULL};
	ft_sim_fail fail;
	struct keep_rows k = {.n = 0};
	(void)state;
	ft_chain_end(&c, th0, x);
	double r = hypot(x[0], x[1]), xy[4] = {x[0], x[1], x[0] * (1 + 0.5 / r), x[1] * (1 + 0.5 / r)};
	ft_path *p = path_points(xy, 2, 0.1);
	assert_non_null(p);
	ft_sim_lock two = {0.05, 6};
	assert_int_equal(ft_simulate_locks(&c, false, NULL, NULL, p, th0, &o, &two, 1, keep_row, &k, &fail), FT_EDOM);
	assert_int_equal(fail.lost, FT_SIM_UNREACHABLE);
	assert_true(fail.t == 0.1);
	assert_int_equal(k.n, 3);
	assert_true(k.row[0].t == 0 && k.row[1].t == 0.05 && k.row[2].t == 0.05 && k.row[2].locked == 6);
	/* 1 mm off */
	double off[4] = {xy[0] + 1e-3, xy[1], xy[2] + 1e-3, xy[3]};
	ft_path *q = path_points(off, 2, 0.1);
	ft_sim_lock one = {0.35, 1};
	k.n = 0;
	assert_int_equal(ft_simulate_locks(&c, false, NULL, NULL, q, th0, &o, &one, 1, keep_row, &k, &fail), FT_EDOM);
	assert_int_equal(fail.lost, FT_SIM_OFF_PATH);
	assert_true(fail.t == 0.35 && fail.err > 0.9e-3 && fail.err < 1.1e-3);
	assert_int_equal(k.n, 5);      /* 0, 0.1, 0.2, 0.3 and 0.35 before the lock */
	/* refused: times outside the path or not increasing, no joint, a joint
	 * beyond the chain's, one joint twice */
	ft_sim_lock bad[][2] = {
		{{0, 1}, {1, 2}}, {{5, 1}, {6, 2}}, {{2, 1}, {1, 2}}, {{1, 0}, {2, 2}},
		{{1, 8}, {2, 2}}, {{1, 3}, {2, 2}}, {{1, 1}, {1, 2}},
	};
	for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
		k.n = 0;
		assert_int_equal(ft_simulate_locks(&c, false, NULL, NULL, p, th0, &o, bad[i], 2, keep_row, &k, &fail),
		                 FT_EINVAL);
		assert_int_equal(k.n, 0);
	}
	ft_path_free(p);
	ft_path_free(q);
}

/* The gradient method's climb in place (x-dot = 0 at (0, 1) on the
 * paper's arm, from (0, 90, 90)): kfm, by an evaluator of its own, never
 * falls from row to row, the end effector stays at (0, 1), and the arm
 * ends at the isotropic configuration (30, 60, 120) of section IV, where
 * kfm = sqrt(1/2) in closed form. */
struct climb {
	const ft_chain *c;
	ft_eval *e;
	double last, worst_fall, worst_err, theta[FT_MAX_LINKS];
	int rows;
};

static int climb_row(void *ctx, const ft_sim_row *row)
{
	struct climb *k = ctx;
	ft_result r;
	double x[2];

	assert_int_equal(ft_measure_eval_run(k->e, row->theta, &r), FT_OK);
	if (k->rows++)
		k->worst_fall = fmax(k->worst_fall, k->last - r.value[FT_KFM]);
	k->last = r.value[FT_KFM];
	ft_chain_end(k->c, row->theta, x);
	k->worst_err = fmax(k->worst_err, hypot(x[0] - row->xd[0], x[1] - row->xd[1]));
	memcpy(k->theta, row->theta, sizeof(double) * (size_t)k->c->n);
	return 0;
}

static void test_gradient_climbs(void **state)
{
	ft_chain c = paper_arm(1);
	ft_path *p = path_of("sample 0 0 1\nsample 60 0 1\n");
	double th0[3] = {0, 90 * DEG, 90 * DEG};
	ft_grad *g;
	ft_sim_fail fail;
	(void)state;
	assert_non_null(p);
	assert_int_equal(ft_grad_create(&c, FT_KFM, 1, &g), FT_OK);
	struct climb k = {.c = &c};
	assert_int_equal(ft_measure_eval_create(&c, 1, 1u << FT_KFM, &k.e), FT_OK);
	ft_sim_opts o = {.dt = 0.5, .tol = 1e-11, .max_steps = FT_SIM_MAX_STEPS, .null = g, .null_gain = 1};
	assert_int_equal(ft_simulate_pinv(&c, p, th0, &o, climb_row, &k, &fail), FT_OK);
	assert_int_equal(k.rows, 121);
	assert_true(k.worst_fall <= 1e-13);
	assert_true(k.worst_err <= 1e-10);
	assert_close(k.last, sqrt(0.5), 1e-12);
	assert_close(remainder(k.theta[0] - 30 * DEG, 2 * PI), 0, 1e-6);
	assert_close(remainder(k.theta[1] - 60 * DEG, 2 * PI), 0, 1e-6);
	assert_close(remainder(k.theta[2] - 120 * DEG, 2 * PI), 0, 1e-6);
	ft_measure_eval_free(k.e);
	ft_grad_free(g);
	ft_path_free(p);
}

/* Along a moving path, any n and k, every measure: J theta-dot = v_d at
 * every row (the null-space term adds nothing to the end effector's
 * motion), the end effector on the path to the tolerance; with gain 0
 * the rows are the pseudoinverse's bit for bit. */
static void test_gradient_tracks(void **state)
{
	gsl_rng *rg = test_rng(64);
	const ft_measure_id ms[] = {FT_KM, FT_DM, FT_KFM, FT_DFM};
	(void)state;
	for (int n = 3; n <= 7; n++) {
		ft_chain c = random_chain(rg, n, n % 2);
		ft_measure_id m = ms[n % 4];
		int k = ft_measure_fault(m) && n >= 5 ? 2 : 1;
		double th0[FT_MAX_LINKS], x[2];
		for (int i = 0; i < n; i++)
			th0[i] = uniform(rg, -2, 2);
		ft_chain_end(&c, th0, x);
		double xy[6] = {x[0], x[1], x[0] + 0.1, x[1] - 0.05, x[0] + 0.05, x[1] + 0.05};
		ft_path *p = path_points(xy, 3, 0.05);
		ft_grad *g;
		ft_sim_fail fail;
		assert_non_null(p);
		assert_int_equal(ft_grad_create(&c, m, k, &g), FT_OK);
		struct track tk = {&c, 0, 0};
		ft_sim_opts o = {.dt = 0.25, .tol = 1e-11, .max_steps = FT_SIM_MAX_STEPS, .null = g, .null_gain = 0.5};
		assert_int_equal(ft_simulate_pinv(&c, p, th0, &o, track, &tk, &fail), FT_OK);
		assert_true(tk.worst <= 1e-8);
		assert_true(tk.rate <= 1e-9);
		struct keep_rows a = {.n = 0}, b = {.n = 0};
		o.null_gain = 0;
		assert_int_equal(ft_simulate_pinv(&c, p, th0, &o, keep_row, &a, &fail), FT_OK);
		o.null = NULL;
		assert_int_equal(ft_simulate_pinv(&c, p, th0, &o, keep_row, &b, &fail), FT_OK);
		assert_int_equal(a.n, b.n);
		assert_memory_equal(a.row, b.row, sizeof(ft_sim_row) * (size_t)a.n);
		ft_grad_free(g);
		ft_path_free(p);
	}
	gsl_rng_free(rg);
}

/* Joint limits: the pseudoinverse stops where a joint leaves them, at the
 * integrator step beyond; the crossing, by linear interpolation of an
 * unlimited run's dense rows, lies inside the reported bracket (to a row),
 * and every row passed on is within the limits. */
struct angle_rows {
	double t[4096], v[4096];
	int n;
};

static int keep_theta3(void *ctx, const ft_sim_row *row)
{
	struct angle_rows *k = ctx;

	if (k->n < 4096) {
		k->t[k->n] = row->t;
		k->v[k->n++] = row->theta[2];
	}
	return 0;
}

static void test_limits_stop(void **state)
{
	ft_chain c = paper_arm(1.0 / 3);
	double th0[3] = {0, 60 * DEG, 100 * DEG}, x[2], lo = 85 * DEG, cross = NAN;
	ft_sim_opts o = {.dt = 0.01, .tol = 1e-11, .max_steps = FT_SIM_MAX_STEPS};
	ft_sim_fail fail;
	static struct angle_rows k;
	(void)state;
	ft_chain_end(&c, th0, x);
	double xy[4] = {x[0], x[1], x[0] * 1.6, x[1] * 1.6};   /* outward: theta3 falls as the arm unfolds */
	ft_path *p = path_points(xy, 2, 0.5);
	assert_non_null(p);
	k.n = 0;
	assert_int_equal(ft_simulate_pinv(&c, p, th0, &o, keep_theta3, &k, &fail), FT_OK);
	for (int i = 1; i < k.n && isnan(cross); i++)
		if (k.v[i] < lo)
			cross = k.t[i - 1] + (k.t[i] - k.t[i - 1]) * (k.v[i - 1] - lo) / (k.v[i - 1] - k.v[i]);
	assert_false(isnan(cross));
	c.limited[2] = true;
	c.lo[2] = lo;
	c.hi[2] = 170 * DEG;
	k.n = 0;
	assert_int_equal(ft_simulate_pinv(&c, p, th0, &o, keep_theta3, &k, &fail), FT_EDOM);
	assert_int_equal(fail.lost, FT_SIM_LIMIT);
	assert_int_equal(fail.joint, 2);
	assert_true(fail.angle < lo && fail.from < fail.to);
	assert_true(cross >= fail.from - 0.01 && cross <= fail.to + 1e-9);
	assert_true(k.n > 0 && k.t[k.n - 1] <= fail.to);
	for (int i = 0; i < k.n; i++)
		assert_true(k.v[i] >= lo);
	ft_path_free(p);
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
		cmocka_unit_test(test_free_rates),
		cmocka_unit_test(test_locks_track),
		cmocka_unit_test(test_locks_inverse),
		cmocka_unit_test(test_locks_lost),
		cmocka_unit_test(test_gradient_climbs),
		cmocka_unit_test(test_gradient_tracks),
		cmocka_unit_test(test_limits_stop),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
