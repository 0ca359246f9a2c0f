/* jacobian: the 2 x n position Jacobian of the end effector, eq. (1). */
#ifndef FTANALYZE_JACOBIAN_H
#define FTANALYZE_JACOBIAN_H

#include "ftanalyze/chain.h"

/* J (column-major, leading dimension 2) receives dx/dtheta:
 * column j is the perpendicular of (end effector - joint j). */
void ft_jacobian(const ft_chain *c, const double *theta, double *J);

/* The same from the joint positions of ft_chain_positions. */
void ft_jacobian_from(const ft_chain *c, const double *pos, double *J);

#endif
