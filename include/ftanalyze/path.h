/* path: end-effector paths, piecewise straight, as knots (t_i, x_i, y_i)
 * with the end effector moving at constant velocity between knots.  A path
 * file (ftanalyze-path(5)) gives either waypoints and a constant
 * speed, the knot times following from the lengths, or time-stamped
 * samples.  Corners are discontinuities of the velocity: at a knot the
 * velocity is that of the segment that starts there (of the last segment
 * at the end). */
#ifndef FTANALYZE_PATH_H
#define FTANALYZE_PATH_H

#include <stdio.h>
#include "ftanalyze/status.h"

/* Every time of a path (its start, its samples, the ends of its segments)
 * lies within +-FT_PATH_MAX_TIME s, some 32 years: a path of 1 m at speed
 * 1e-300 is refused, not followed for 1e300 s. */
#define FT_PATH_MAX_TIME 1e9

typedef struct {
	int n;                  /* knots, at least 2 */
	double *t, *x, *y;
	double speed;           /* the constant speed given, or 0 for samples */
} ft_path;

/* Read a path file (named name in messages).  NULL after a message. */
ft_path *ft_path_read(FILE *f, const char *name);
void ft_path_free(ft_path *p);

/* The segment holding time t (clamped to the path): knots i and i + 1. */
int ft_path_segment(const ft_path *p, double t);

/* Position and velocity at time t on segment s (t may lie outside it: the
 * segment's line extended). */
void ft_path_on(const ft_path *p, int s, double t, double x[2], double v[2]);

/* The part of p from time a to time b, p->t[0] <= a < b <= p's end, shifted
 * by -(cx, cy) m (into the frame of a base at (cx, cy)): knots at a, at each
 * knot of p strictly between, and at b, so that at every time in [a, b] it is
 * p's point less (cx, cy), on the same segments' lines; the speed is p's.
 * FT_OK with *out, which the caller frees with ft_path_free; FT_EINVAL if a
 * and b are not so; FT_ENOMEM (*out NULL either way). */
ft_status ft_path_sub(const ft_path *p, double a, double b, double cx, double cy, ft_path **out);

#endif
