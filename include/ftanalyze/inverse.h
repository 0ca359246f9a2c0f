/* inverse: inverse-function tables r -> (theta2, theta3) of a 3-link arm, as
 * 'ftanalyze inverse' writes them (ftanalyze(1), INVERSE TABLES), read back
 * and interpolated with GSL's Steffen interpolation (monotone between the
 * rows, so no overshoot), the angles unwrapped to be continuous in r. */
#ifndef FTANALYZE_INVERSE_H
#define FTANALYZE_INVERSE_H

#include <stdio.h>
#include "ftanalyze/chain.h"

typedef struct ft_inverse ft_inverse;

/* Read a table from f (named name in messages: "FILE:LINE: what").  At least
 * two rows, r strictly increasing.  Returns NULL after a message. */
ft_inverse *ft_inverse_read(FILE *f, const char *name);
void ft_inverse_free(ft_inverse *inv);

/* theta2, theta3 (radians, in (-pi, pi]) at radius r; -1 if r is outside
 * the table's range. */
int ft_inverse_eval(const ft_inverse *inv, double r, double *t2, double *t3);
void ft_inverse_range(const ft_inverse *inv, double *rmin, double *rmax);

/* The whole configuration (radians) of 3-link chain c for the end effector
 * at x: theta2, theta3 interpolated at r = |x|, put back onto the
 * self-motion curve of r (interpolation between rows does not keep the
 * radius) at its point nearest the interpolated one in the theta2-theta3
 * plane: Newton's method on |x| = r, then steps along the curve; where that
 * does not converge (full reach, the inner radius), the nearest point of
 * the psi parametrization (selfmotion.h).  theta1 by eq. (17).  The end
 * effector is at x to round-off.  -1 if r is outside the table or has no
 * self-motion curve. */
int ft_inverse_config(const ft_inverse *inv, const ft_chain *c, const double x[2], double *theta);

#endif
