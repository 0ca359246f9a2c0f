#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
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

ft_path *ft_path_read(FILE *f, const char *name)
{
	ft_path *p = calloc(1, sizeof *p);
	char *line = NULL;
	size_t cap = 0;
	ssize_t len;
	long lineno = 0, speed_line = 0, start_line = 0;
	int room = 0, points = 0, samples = 0;
	double start = 0;

	if (!p) {
		ft_error("out of memory");
		return NULL;
	}
	while ((len = getline(&line, &cap, f)) != -1) {
		char *tok[6], *hash;
		int nt;
		double v[3];

		lineno++;
		if (strlen(line) != (size_t)len) {
			ft_error_at(name, lineno, "NUL byte in line: not a path file");
			goto fail;
		}
		if ((hash = strchr(line, '#')))
			*hash = '\0';
		nt = ft_split_fields(line, tok, 6);
		if (nt == 0)
			continue;
		if (nt < 0) {
			ft_error_at(name, lineno, nt == -1 ? "empty value between commas" : "too many values");
			goto fail;
		}
		int want = !strcmp(tok[0], "point") ? 2 : !strcmp(tok[0], "sample") ? 3 :
		           !strcmp(tok[0], "speed") || !strcmp(tok[0], "start") ? 1 : -1;
		if (want < 0) {
			ft_error_at(name, lineno, "unknown key '%s'", tok[0]);
			goto fail;
		}
		if (nt - 1 != want) {
			ft_error_at(name, lineno, "'%s' takes %d value%s, found %d", tok[0], want, want == 1 ? "" : "s", nt - 1);
			goto fail;
		}
		for (int i = 0; i < want; i++) {
			if (ft_parse_number(tok[i + 1], &v[i])) {
				ft_error_at(name, lineno, "'%s' value %d: '%s' is not a finite number", tok[0], i + 1, tok[i + 1]);
				goto fail;
			}
		}
		if (!strcmp(tok[0], "speed")) {
			if (speed_line) {
				ft_error_at(name, lineno, "'speed' given twice (first on line %ld)", speed_line);
				goto fail;
			}
			if (!(v[0] > 0)) {
				ft_error_at(name, lineno, "speed %g is not positive", v[0]);
				goto fail;
			}
			p->speed = v[0];
			speed_line = lineno;
			continue;
		}
		if (!strcmp(tok[0], "start")) {
			if (start_line) {
				ft_error_at(name, lineno, "'start' given twice (first on line %ld)", start_line);
				goto fail;
			}
			if (!(fabs(v[0]) <= FT_PATH_MAX_TIME)) {
				ft_error_at(name, lineno, "start %g is beyond the limit of %g s on a path's times", v[0],
				            FT_PATH_MAX_TIME);
				goto fail;
			}
			start = v[0];
			start_line = lineno;
			continue;
		}
		if ((tok[0][0] == 'p' && samples) || (tok[0][0] == 's' && points)) {
			ft_error_at(name, lineno, "'point' and 'sample' lines do not mix");
			goto fail;
		}
		if (grow(p, &room))
			goto fail;
		double t = tok[0][0] == 's' ? v[0] : 0, x = tok[0][0] == 's' ? v[1] : v[0], y = tok[0][0] == 's' ? v[2] : v[1];
		if (p->n && x == p->x[p->n - 1] && y == p->y[p->n - 1]) {
			ft_error_at(name, lineno, "the same point as the line before: a segment of length 0");
			goto fail;
		}
		if (tok[0][0] == 's' && !(fabs(t) <= FT_PATH_MAX_TIME)) {
			ft_error_at(name, lineno, "time %g is beyond the limit of %g s on a path's times", t, FT_PATH_MAX_TIME);
			goto fail;
		}
		if (tok[0][0] == 's' && p->n && !(t > p->t[p->n - 1])) {
			ft_error_at(name, lineno, "time %g does not exceed the previous sample's %g", t, p->t[p->n - 1]);
			goto fail;
		}
		p->t[p->n] = t;
		p->x[p->n] = x;
		p->y[p->n] = y;
		p->n++;
		points += tok[0][0] == 'p';
		samples += tok[0][0] == 's';
	}
	if (ferror(f)) {
		ft_error_at(name, 0, "read error: %s", strerror(errno));
		goto fail;
	}
	if (p->n < 2) {
		ft_error_at(name, 0, "a path needs at least 2 points, found %d", p->n);
		goto fail;
	}
	if (points) {
		if (!speed_line) {
			ft_error_at(name, 0, "waypoints need a 'speed' line");
			goto fail;
		}
		double end = start;
		for (int i = 1; i < p->n; i++)
			end += hypot(p->x[i] - p->x[i - 1], p->y[i] - p->y[i - 1]) / p->speed;
		if (!(end <= FT_PATH_MAX_TIME)) {
			ft_error_at(name, speed_line, "speed %g is too low: the path would end at t = %g s, beyond the limit "
			            "of %g s on a path's times", p->speed, end, FT_PATH_MAX_TIME);
			goto fail;
		}
		p->t[0] = start;
		for (int i = 1; i < p->n; i++) {
			double len = hypot(p->x[i] - p->x[i - 1], p->y[i] - p->y[i - 1]);
			p->t[i] = p->t[i - 1] + len / p->speed;
			if (!(p->t[i] > p->t[i - 1]) || !isfinite(p->t[i])) {
				/* found by fuzzing (tests/fuzz/regressions/path) */
				ft_error_at(name, 0, "segment %d, %g m long, is too short for its time %.17g to advance "
				            "at speed %g", i, len, p->t[i - 1], p->speed);
				goto fail;
			}
		}
	} else if (speed_line || start_line) {
		ft_error_at(name, speed_line ? speed_line : start_line, "'%s' goes with 'point' lines, not samples",
		            speed_line ? "speed" : "start");
		goto fail;
	}
	free(line);
	return p;
fail:
	free(line);
	ft_path_free(p);
	return NULL;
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
