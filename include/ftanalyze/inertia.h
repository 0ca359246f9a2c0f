/* inertia: the n x n joint-space inertia matrix M(theta) of eq. (4). */
#ifndef FTANALYZE_INERTIA_H
#define FTANALYZE_INERTIA_H

#include "ftanalyze/chain.h"

/* M (column-major, n x n, both triangles filled) receives
 *   M = sum_i  m_i Jc_i^T Jc_i + I_i w_i^T w_i
 * where Jc_i is the Jacobian of link i's centre of mass and w_i = [1..1 0..0]
 * (i+1 ones) maps joint rates to link i's angular velocity. */
void ft_inertia(const ft_chain *c, const double *theta, double *M);

/* The same from the joint positions and link directions of ft_chain_positions. */
void ft_inertia_from(const ft_chain *c, const double *pos, const double *dir, double *M);

#endif
