/* angle: pi, and angles as the core takes them (radians) from the user's
 * degrees or radians of any size, and wrapped onto the circle. */
#ifndef FTANALYZE_ANGLE_H
#define FTANALYZE_ANGLE_H

#include <stdbool.h>

#define FT_PI 3.14159265358979323846    /* the double nearest pi */

/* t wrapped into [-pi, pi) (t - 2 pi k for the integer k that puts it
 * there, computed with fmod: exact for |t| < 2^52 pi). */
double ft_angle_wrap(double t);

/* A user's joint angle in radians, reduced so that huge angles keep their
 * precision (the sum of the angles along the chain would lose it).
 * ft_angle_from_deg: deg * (pi / 180), pi the double nearest, for |deg| <= 360;
 * beyond, deg is first reduced to [-180, 180] by remainder(deg, 360), which
 * is exact.  ft_angle_reduce: rad for |rad| <= 2 pi, beyond it the angle in
 * [-pi, pi] with the same sine and cosine, from the C library's sin and cos
 * (which reduce by the true pi): within about 1e-16 of rad mod 2 pi for any
 * rad.  ft_angle_to_rad: either, by the unit. */
double ft_angle_from_deg(double deg);
double ft_angle_reduce(double rad);
double ft_angle_to_rad(double x, bool radians);

/* Are a and b (d angles each, every a[i] - b[i] in (-2 pi, 2 pi), as for
 * two points of one box of width at most 2 pi) nearer than r on the torus,
 * Euclidean?  Each difference t counts as |t| or 2 pi - |t|, the same
 * number as remainder(t, 2 pi)'s magnitude (exact by Sterbenz's lemma),
 * without the division; the sum stops once clearly past r^2.  (The
 * multistarts' clustering compares every pair of thousands of starts.) */
bool ft_torus_near(int d, const double *a, const double *b, double r);

#endif
