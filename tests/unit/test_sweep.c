/* sweep: axes by step and by points, the ordered row engine (every thread
 * count gives the same bytes, stops where asked, survives a worker that
 * cannot start), and a grid row against point-by-point evaluation. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "testutil.h"
#include "ftanalyze/io.h"
#include "ftanalyze/sweep.h"

static void test_axis_by_step(void **state)
{
	ft_axis a;

	(void)state;
	assert_int_equal(ft_axis_by_step(&a, -180, 180, 1), FT_AXIS_OK);
	assert_int_equal(a.count, 361);
	assert_true(ft_axis_value(&a, 0) == -180 && ft_axis_value(&a, 360) == 180);
	/* 0.1 does not divide exactly in binary: the end is still hi itself */
	assert_int_equal(ft_axis_by_step(&a, 0, 1, 0.1), FT_AXIS_OK);
	assert_int_equal(a.count, 11);
	assert_true(ft_axis_value(&a, 10) == 1);
	assert_true(ft_axis_value(&a, 3) == 0 + 3 * 0.1);     /* lo + i step, not a running sum */
	/* a step that does not divide: the last point does not pass hi */
	assert_int_equal(ft_axis_by_step(&a, 0, 1, 0.3), FT_AXIS_OK);
	assert_int_equal(a.count, 4);
	assert_true(ft_axis_value(&a, 3) <= 1);
	assert_int_equal(ft_axis_by_step(&a, 1, 1, 0.1), FT_AXIS_EMPTY);
	assert_int_equal(ft_axis_by_step(&a, 0, 1, 0), FT_AXIS_BAD_STEP);
	assert_int_equal(ft_axis_by_step(&a, 0, 1, NAN), FT_AXIS_BAD_STEP);
	assert_int_equal(ft_axis_by_step(&a, 0, 1, 1e-300), FT_AXIS_TOO_MANY);
}

static void test_axis_by_points(void **state)
{
	ft_axis a;

	(void)state;
	assert_int_equal(ft_axis_by_points(&a, -1, 2, 4), FT_AXIS_OK);
	for (long i = 0; i < 4; i++)
		assert_true(ft_axis_value(&a, i) == -1 + (double)i);
	assert_int_equal(ft_axis_by_points(&a, 0, 1, 1), FT_AXIS_BAD_POINTS);
	assert_int_equal(ft_axis_by_points(&a, 0, 1, FT_AXIS_MAX_POINTS + 1), FT_AXIS_TOO_MANY);
}

/* Rows of the engine's tests: row i is "i:" then a pseudo-random count of
 * bytes derived from i, after a pseudo-random pause that scrambles the
 * order in which rows complete. */
struct sink {
	char *text;
	size_t len, cap;
	long rows, stop_fill_at, stop_emit_at;
	int fail_start;         /* the number of workers that may start; -1 all */
	int started;
	long last_row;
	bool in_order;
};

static void *start(void *arg)
{
	struct sink *k = arg;
	int n = __atomic_add_fetch(&k->started, 1, __ATOMIC_SEQ_CST);

	if (k->fail_start >= 0 && n > k->fail_start)
		return NULL;
	return arg;
}

static void stop(void *state) { (void)state; }

static int fill(void *state, long i, char *buf, size_t *len)
{
	struct sink *k = state;
	unsigned h = (unsigned)i * 2654435761u;
	struct timespec pause = {0, (long)(h % 200) * 1000};

	nanosleep(&pause, NULL);
	*len = (size_t)sprintf(buf, "%ld:", i);
	for (unsigned q = 0; q < h % 37; q++)
		buf[(*len)++] = (char)('a' + (i + q) % 26);
	return i == k->stop_fill_at ? 7 : 0;
}

static int emit(void *arg, long i, const char *buf, size_t len, int code)
{
	struct sink *k = arg;

	(void)code;
	if (i != k->last_row + 1)
		k->in_order = false;
	k->last_row = i;
	k->rows++;
	assert_true(k->len + len <= k->cap);
	memcpy(k->text + k->len, buf, len);
	k->len += len;
	return i == k->stop_emit_at ? 9 : 0;
}

static int run(struct sink *k, int threads, long first, long last)
{
	ft_rows r = {first, last, threads, 64, start, stop, fill, emit, k};

	k->len = 0;
	k->rows = 0;
	k->started = 0;
	k->last_row = first - 1;
	k->in_order = true;
	return ft_rows_run(&r);
}

static void test_rows_same_bytes(void **state)
{
	struct sink k = {.cap = 1 << 20, .stop_fill_at = -1, .stop_emit_at = -1, .fail_start = -1};
	char *want;
	size_t wlen;

	(void)state;
	k.text = malloc(k.cap);
	want = malloc(k.cap);
	/* the reference, written here without the engine */
	wlen = 0;
	for (long i = 3; i < 1003; i++) {
		size_t len;
		fill(&k, i, want + wlen, &len);
		wlen += len;
	}
	for (int t = 1; t <= 8; t++) {
		assert_int_equal(run(&k, t, 3, 1003), 0);
		assert_true(k.in_order);
		assert_int_equal(k.rows, 1000);
		assert_true(k.len == wlen && memcmp(k.text, want, wlen) == 0);
	}
	/* more threads than rows, and no rows */
	assert_int_equal(run(&k, 8, 5, 7), 0);
	assert_int_equal(k.rows, 2);
	assert_int_equal(run(&k, 4, 5, 5), 0);
	assert_int_equal(k.rows, 0);
	free(k.text);
	free(want);
}

static void test_rows_stop(void **state)
{
	struct sink k = {.cap = 1 << 20, .stop_emit_at = -1, .fail_start = -1};

	(void)state;
	k.text = malloc(k.cap);
	for (int t = 1; t <= 4; t++) {
		k.stop_fill_at = 500;      /* fill's code: this row is emitted, then nothing */
		k.stop_emit_at = -1;
		assert_int_equal(run(&k, t, 0, 1000), 7);
		assert_true(k.in_order && k.last_row == 500 && k.rows == 501);
		k.stop_fill_at = -1;       /* emit's code: the same */
		k.stop_emit_at = 250;
		assert_int_equal(run(&k, t, 0, 1000), 9);
		assert_true(k.in_order && k.last_row == 250 && k.rows == 251);
	}
	free(k.text);
}

static void test_rows_no_memory(void **state)
{
	struct sink k = {.cap = 1 << 20, .stop_fill_at = -1, .stop_emit_at = -1};

	(void)state;
	k.text = malloc(k.cap);
	for (int t = 1; t <= 4; t++) {
		k.fail_start = 0;          /* no worker starts */
		assert_int_equal(run(&k, t, 0, 100), FT_SWEEP_ENOMEM);
		assert_int_equal(k.rows, 0);
		if (t > 1) {
			k.fail_start = 1;  /* one starts, the others do not: still an error, in order */
			assert_int_equal(run(&k, t, 0, 100), FT_SWEEP_ENOMEM);
			assert_true(k.in_order);
		}
	}
	free(k.text);
}

/* A grid row's points, each against its own evaluation at the same angles. */
struct pts {
	double a[400], b[400], v[400];
	int n;
};

static size_t point(void *arg, double a, double b, const double x[2], const ft_result *r, char *p)
{
	struct pts *q = arg;

	(void)x;
	q->a[q->n] = a;
	q->b[q->n] = b;
	q->v[q->n++] = r->value[FT_KFM];
	*p = 'x';
	return 1;
}

static void test_grid_row(void **state)
{
	ft_chain c;
	ft_grid g = {.chain = &c, .axis = {1, 2}};
	ft_eval *e;
	ft_result r;
	struct pts q = {0};
	char buf[400];
	size_t len;
	long bad = -1;

	(void)state;
	assert_int_equal(ft_robot_preset("paper", &c), 0);
	e = ft_eval_alloc(&c, 1, 1u << FT_KFM);
	assert_non_null(e);
	ft_axis_by_step(&g.ax[0], -180, 180, 10);
	ft_axis_by_step(&g.ax[1], -180, 180, 1);
	g.at[0] = 0.25;
	assert_int_equal(ft_grid_row(&g, e, 7, false, point, &q, buf, &len, &bad, &r), FT_OK);
	assert_int_equal(q.n, 361);
	assert_int_equal(len, 361);
	for (int j = 0; j < q.n; j++) {
		double th[3] = {0.25, q.a[j] * DEG, q.b[j] * DEG};
		assert_true(q.a[j] == -180 + 70);
		assert_true(q.b[j] == -180 + j);
		assert_int_equal(ft_eval_run(e, th, &r), FT_OK);
		assert_rel(q.v[j], r.value[FT_KFM], 1e-15, 1e-300);
	}
	ft_eval_free(e);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_axis_by_step),
		cmocka_unit_test(test_axis_by_points),
		cmocka_unit_test(test_rows_same_bytes),
		cmocka_unit_test(test_rows_stop),
		cmocka_unit_test(test_rows_no_memory),
		cmocka_unit_test(test_grid_row),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
