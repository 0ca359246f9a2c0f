/* path: knot times from lengths and speed (hand-computed), time-stamped
 * samples, the segment of a time, positions and velocities on segments and
 * at corners, sub-paths against the path itself, and refused files. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <string.h>
#include "testutil.h"
#include "ftanalyze/path.h"

static ft_path *read_text(const char *text)
{
	FILE *f = fmemopen((void *)text, strlen(text), "r");
	ft_path *p = ft_path_read(f, "test");

	fclose(f);
	return p;
}

/* A 3-4-5 path: (0, 0) to (3, 0) to (3, 4) at 2 m/s from t = 10: the
 * knots at 10, 11.5, 13.5; commas and comments as the format allows. */
static void test_waypoints(void **state)
{
	ft_path *p = read_text("# a 3-4-5 path\nspeed 2\nstart 10\n\npoint 0,0\npoint 3 0  # corner\npoint 3, 4\n");
	double x[2], v[2];

	(void)state;
	assert_non_null(p);
	assert_int_equal(p->n, 3);
	assert_true(p->speed == 2);
	assert_true(p->t[0] == 10 && p->t[1] == 11.5 && p->t[2] == 13.5);
	assert_int_equal(ft_path_segment(p, 9), 0);             /* clamped below */
	assert_int_equal(ft_path_segment(p, 11.4999), 0);
	assert_int_equal(ft_path_segment(p, 11.5), 1);          /* a corner: the segment after it */
	assert_int_equal(ft_path_segment(p, 99), 1);            /* clamped above */
	ft_path_on(p, 0, 11, x, v);
	assert_close(x[0], 2, 1e-15);
	assert_close(x[1], 0, 1e-15);
	assert_close(v[0], 2, 1e-15);
	assert_close(v[1], 0, 1e-15);
	ft_path_on(p, 1, 12.5, x, v);
	assert_close(x[0], 3, 1e-15);
	assert_close(x[1], 2, 1e-15);
	assert_close(v[0], 0, 1e-15);
	assert_close(v[1], 2, 1e-15);
	ft_path_on(p, ft_path_segment(p, 11.5), 11.5, x, v);    /* the corner: the outgoing velocity */
	assert_close(x[0], 3, 1e-15);
	assert_close(v[1], 2, 1e-15);
	ft_path_free(p);
}

/* Samples: the times as given, the velocity each segment's own. */
static void test_samples(void **state)
{
	ft_path *p = read_text("sample 0 1 0\nsample 2 1 1\nsample 3 0 1\n");
	double x[2], v[2];

	(void)state;
	assert_non_null(p);
	assert_int_equal(p->n, 3);
	assert_true(p->speed == 0);
	assert_true(p->t[0] == 0 && p->t[1] == 2 && p->t[2] == 3);
	ft_path_on(p, 0, 1, x, v);
	assert_close(x[1], 0.5, 1e-15);
	assert_close(v[1], 0.5, 1e-15);
	ft_path_on(p, 1, 2.5, x, v);
	assert_close(x[0], 0.5, 1e-15);
	assert_close(v[0], -1, 1e-15);
	ft_path_free(p);
	/* a dwell: two samples at one point, velocity exactly 0 between */
	p = read_text("sample 0 0 1\nsample 5 0 1\n");
	assert_non_null(p);
	ft_path_on(p, 0, 2.5, x, v);
	assert_true(x[0] == 0 && x[1] == 1 && v[0] == 0 && v[1] == 0);
	ft_path_free(p);
}

/* A sub-path shifted by (cx, cy): at every time, the path's point less the
 * shift, with the knots strictly inside kept. */
static void test_sub(void **state)
{
	ft_path *p = read_text("speed 1\npoint 0 0\npoint 1 0\npoint 1 1\npoint 0 1\n"), *q;
	double x[2], v[2], y[2], w[2];

	(void)state;
	assert_non_null(p);
	assert_int_equal(ft_path_sub(p, 0.5, 2.5, 0.25, -1, &q), FT_OK);
	assert_int_equal(q->n, 4);
	assert_true(q->t[0] == 0.5 && q->t[1] == 1 && q->t[2] == 2 && q->t[3] == 2.5);
	for (double t = 0.5; t <= 2.5; t += 0.125) {
		ft_path_on(p, ft_path_segment(p, t), t, x, v);
		ft_path_on(q, ft_path_segment(q, t), t, y, w);
		assert_close(y[0], x[0] - 0.25, 1e-15);
		assert_close(y[1], x[1] + 1, 1e-15);
		assert_close(w[0], v[0], 1e-15);
		assert_close(w[1], v[1], 1e-15);
	}
	ft_path_free(q);
	assert_int_equal(ft_path_sub(p, 2, 2, 0, 0, &q), FT_EINVAL);
	assert_null(q);
	assert_int_equal(ft_path_sub(p, -1, 2, 0, 0, &q), FT_EINVAL);
	assert_int_equal(ft_path_sub(p, 1, 4, 0, 0, &q), FT_EINVAL);
	ft_path_free(p);
}

/* Every refusal of the format (each with its message on stderr). */
static void test_refused(void **state)
{
	static const char *bad[] = {
		"point 0 0\npoint 1 0\n",                       /* waypoints without a speed */
		"speed 1\npoint 0 0\n",                         /* one point */
		"speed 1\nspeed 2\npoint 0 0\npoint 1 0\n",     /* speed twice */
		"speed 0\npoint 0 0\npoint 1 0\n",              /* speed not positive */
		"speed 1\npoint 0 0\npoint 0 0\n",              /* a segment of length 0 */
		"speed 1\npoint 0 0\nsample 1 1 0\n",           /* points and samples mixed */
		"sample 0 0 0\nsample 0 1 0\n",                 /* time not increasing */
		"sample 0 0 0\nsample 1 1 0\nspeed 1\n",        /* speed with samples */
		"speed 1\npont 0 0\npoint 1 0\n",               /* unknown key */
		"speed 1\npoint 0\npoint 1 0\n",                /* too few values */
		"speed 1\npoint 0 nan\npoint 1 0\n",            /* not finite */
		"speed 1\npoint 0,,0\npoint 1 0\n",             /* empty value */
		"speed 1e-300\npoint 0 0\npoint 1 0\n",         /* beyond the time limit */
		"sample 0 0 0\nsample 1e300 1 0\n",             /* likewise */
		"speed 1\npoint 0 0\npoint 1 0 2 3 4 5 6\n",    /* too many values */
		"",                                             /* empty */
	};

	(void)state;
	for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
		ft_path *p = read_text(bad[i]);
		if (p)
			print_error("accepted: %s\n", bad[i]);
		assert_null(p);
	}
	/* a NUL byte in a line */
	FILE *f = fmemopen((void *)"speed 1\npoint 0\0 0\npoint 1 0\n", 27, "r");
	assert_null(ft_path_read(f, "nul"));
	fclose(f);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_waypoints),
		cmocka_unit_test(test_samples),
		cmocka_unit_test(test_sub),
		cmocka_unit_test(test_refused),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
