#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>
#include "ftanalyze/diag.h"
#include "ftanalyze/io.h"
#include "ftanalyze/path.h"

void ft_path_free(ft_path *p)
{
	if (!p)
		return;
	free(p->t);
	free(p->x);
	free(p->y);
	free(p);
}

static int grow(ft_path *p, int *room)
{
	if (p->n < *room)
		return 0;
	*room = *room ? 2 * *room : 64;
	double *t = realloc(p->t, sizeof *t * (size_t)*room), *x, *y;
	if (t)
		p->t = t;
	x = realloc(p->x, sizeof *x * (size_t)*room);
	if (x)
		p->x = x;
	y = realloc(p->y, sizeof *y * (size_t)*room);
	if (y)
		p->y = y;
	return t && x && y ? 0 : ft_error("out of memory");
}

/* What a path file says, line by line. */
struct reading {
	const char *name;
	ft_path *p;
	int room, points, samples;
	long speed_line, start_line;
	double start;
};

/* 'speed' and 'start' lines. */
static int take_setting(struct reading *r, const char *key, double v, long lineno)
{
	bool speed = !strcmp(key, "speed");
	long *seen = speed ? &r->speed_line : &r->start_line;

	if (*seen)
		return ft_error_at(r->name, lineno, "'%s' given twice (first on line %ld)", key, *seen);
	if (speed && !(v > 0))
		return ft_error_at(r->name, lineno, "speed %g is not positive", v);
	if (!speed && !(fabs(v) <= FT_PATH_MAX_TIME))
		return ft_error_at(r->name, lineno, "start %g is beyond the limit of %g s on a path's times", v,
		                   FT_PATH_MAX_TIME);
	if (speed)
		r->p->speed = v;
	else
		r->start = v;
	*seen = lineno;
	return 0;
}

/* 'point X Y' and 'sample T X Y' lines: a knot. */
static int take_knot(struct reading *r, bool sample, const double *v, long lineno)
{
	ft_path *p = r->p;
	double t = sample ? v[0] : 0, x = sample ? v[1] : v[0], y = sample ? v[2] : v[1];

	if ((!sample && r->samples) || (sample && r->points))
		return ft_error_at(r->name, lineno, "'point' and 'sample' lines do not mix");
	if (grow(p, &r->room))
		return -1;
	/* waypoints at a speed cannot repeat (the segment would take no
	 * time); samples can: the end effector holds still between them */
	if (!sample && p->n && x == p->x[p->n - 1] && y == p->y[p->n - 1])
		return ft_error_at(r->name, lineno, "the same point as the line before: a segment of length 0");
	if (sample && !(fabs(t) <= FT_PATH_MAX_TIME))
		return ft_error_at(r->name, lineno, "time %g is beyond the limit of %g s on a path's times", t,
		                   FT_PATH_MAX_TIME);
	if (sample && p->n && !(t > p->t[p->n - 1]))
		return ft_error_at(r->name, lineno, "time %g does not exceed the previous sample's %g", t,
		                   p->t[p->n - 1]);
	p->t[p->n] = t;
	p->x[p->n] = x;
	p->y[p->n] = y;
	p->n++;
	r->points += !sample;
	r->samples += sample;
	return 0;
}

/* One line: its key and values. */
static int take_line(struct reading *r, char **tok, int nt, long lineno)
{
	double v[3];
	int want = !strcmp(tok[0], "point") ? 2 : !strcmp(tok[0], "sample") ? 3 :
	           !strcmp(tok[0], "speed") || !strcmp(tok[0], "start") ? 1 : -1;

	if (nt == FT_LINES_TOO_MANY)
		return ft_error_at(r->name, lineno, "too many values");
	if (want < 0)
		return ft_error_at(r->name, lineno, "unknown key '%s'", tok[0]);
	if (nt - 1 != want)
		return ft_error_at(r->name, lineno, "'%s' takes %d value%s, found %d", tok[0], want,
		                   want == 1 ? "" : "s", nt - 1);
	for (int i = 0; i < want; i++)
		if (ft_parse_number(tok[i + 1], &v[i]))
			return ft_error_at(r->name, lineno, "'%s' value %d: '%s' %s", tok[0], i + 1, tok[i + 1],
			                   ft_number_problem(tok[i + 1]));
	if (want == 1)
		return take_setting(r, tok[0], v[0], lineno);
	return take_knot(r, want == 3, v, lineno);
}

/* After the last line: enough knots, and the times of waypoints. */
static int finish(struct reading *r)
{
	ft_path *p = r->p;

	if (p->n < 2)
		return ft_error_at(r->name, 0, "a path needs at least 2 points, found %d", p->n);
	if (!r->points) {
		if (r->speed_line || r->start_line)
			return ft_error_at(r->name, r->speed_line ? r->speed_line : r->start_line,
			                   "'%s' goes with 'point' lines, not samples", r->speed_line ? "speed" : "start");
		return 0;
	}
	if (!r->speed_line)
		return ft_error_at(r->name, 0, "waypoints need a 'speed' line");
	double end = r->start;
	for (int i = 1; i < p->n; i++)
		end += hypot(p->x[i] - p->x[i - 1], p->y[i] - p->y[i - 1]) / p->speed;
	if (!(end <= FT_PATH_MAX_TIME))
		return ft_error_at(r->name, r->speed_line, "speed %g is too low: the path would end at t = %g s, "
		                   "beyond the limit of %g s on a path's times", p->speed, end, FT_PATH_MAX_TIME);
	p->t[0] = r->start;
	for (int i = 1; i < p->n; i++) {
		double len = hypot(p->x[i] - p->x[i - 1], p->y[i] - p->y[i - 1]);
		p->t[i] = p->t[i - 1] + len / p->speed;
		if (!(p->t[i] > p->t[i - 1]) || !isfinite(p->t[i]))
			/* found by fuzzing (tests/fuzz/regressions/path) */
			return ft_error_at(r->name, 0, "segment %d, %g m long, is too short for its time %.17g to "
			                   "advance at speed %g", i, len, p->t[i - 1], p->speed);
	}
	return 0;
}

ft_path *ft_path_read(FILE *f, const char *name)
{
	struct reading r = {.name = name, .p = calloc(1, sizeof(ft_path))};
	ft_lines in;
	char *tok[6];
	int nt;

	if (!r.p) {
		ft_error("out of memory");
		return NULL;
	}
	ft_lines_init(&in, f, name, "a path file");
	while ((nt = ft_lines_next(&in, tok, 6)) != 0)
		if (nt == FT_LINES_ERROR || take_line(&r, tok, nt, in.lineno))
			break;
	ft_lines_free(&in);
	if (nt != 0 || finish(&r)) {
		ft_path_free(r.p);
		return NULL;
	}
	return r.p;
}

int ft_path_segment(const ft_path *p, double t)
{
	int lo = 0, hi = p->n - 2;

	while (lo < hi) {       /* the last segment whose start is at or before t */
		int mid = (lo + hi + 1) / 2;
		if (p->t[mid] <= t)
			lo = mid;
		else
			hi = mid - 1;
	}
	return lo;
}

void ft_path_on(const ft_path *p, int s, double t, double x[2], double v[2])
{
	double dt = p->t[s + 1] - p->t[s];

	v[0] = (p->x[s + 1] - p->x[s]) / dt;
	v[1] = (p->y[s + 1] - p->y[s]) / dt;
	x[0] = p->x[s] + v[0] * (t - p->t[s]);
	x[1] = p->y[s] + v[1] * (t - p->t[s]);
}

/* A knot of the sub-path: p's point at time t (on segment s) less (cx, cy). */
static void sub_knot(ft_path *q, const ft_path *p, int s, double t, double cx, double cy)
{
	double x[2], v[2];

	ft_path_on(p, s, t, x, v);
	q->t[q->n] = t;
	q->x[q->n] = x[0] - cx;
	q->y[q->n] = x[1] - cy;
	q->n++;
}

ft_status ft_path_sub(const ft_path *p, double a, double b, double cx, double cy, ft_path **out)
{
	*out = NULL;
	if (!(a >= p->t[0] && a < b && b <= p->t[p->n - 1]))
		return FT_EINVAL;
	int sa = ft_path_segment(p, a), sb = ft_path_segment(p, b), n = sb - sa + 2;
	ft_path *q = calloc(1, sizeof *q);

	if (!q || !(q->t = malloc(sizeof(double) * (size_t)n)) || !(q->x = malloc(sizeof(double) * (size_t)n)) ||
	    !(q->y = malloc(sizeof(double) * (size_t)n))) {
		ft_path_free(q);
		return FT_ENOMEM;
	}
	sub_knot(q, p, sa, a, cx, cy);
	for (int k = sa + 1; k <= sb; k++) {
		if (p->t[k] <= a || p->t[k] >= b)
			continue;
		q->t[q->n] = p->t[k];
		q->x[q->n] = p->x[k] - cx;
		q->y[q->n] = p->y[k] - cy;
		q->n++;
	}
	sub_knot(q, p, sb, b, cx, cy);
	q->speed = p->speed;
	*out = q;
	return FT_OK;
}
