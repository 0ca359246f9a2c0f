/* dynamics: the equations of motion of the planar chain, horizontal (no
 * gravity, as in the paper):
 *   M(theta) theta'' + h(theta, theta') = tau,   h = C(theta, theta') theta'
 * M the inertia matrix of eq. (4) (inertia.h), h the Coriolis and
 * centrifugal torques, tau the joint torques (N m; angles in radians,
 * rates in rad/s).  h and the inverse dynamics come from a recursive
 * Newton-Euler pass over the links (Craig, "Introduction to Robotics",
 * ch. 6; planar: each link's angular velocity is a scalar, the sum of the
 * rates up to it); tests/unit/test_dynamics.c checks it against the
 * Christoffel symbols of finite differences of M, and its M against
 * inertia.c's.
 *
 * The free-swinging failures of English and Maciejewski (IEEE T-RA 14(4),
 * 1998): the joints of a failed set F have no torque, tau_f = 0, and move
 * as the dynamics dictate; the healthy ones, A, are commanded.  The rows f
 * of the equations give the failed joints' accelerations from the healthy
 * ones',
 *   theta''_f = -M_ff^-1 (M_fa theta''_a + h_f),
 * so the end effector's acceleration x'' = J theta'' + J' theta' is
 *   x'' = SJ_F theta''_a + J' theta' - J_f M_ff^-1 h_f,
 *   SJ_F = J_a - J_f M_ff^-1 M_fa,
 * the free-swinging Jacobian (measure.h's sfm is min_F sigma_min(SJ_F)). */
#ifndef FTANALYZE_DYNAMICS_H
#define FTANALYZE_DYNAMICS_H

#include "ftanalyze/chain.h"
#include "ftanalyze/status.h"

/* Inverse dynamics by Newton-Euler: tau = M theta'' + h for the state
 * (theta, thetadot) and the accelerations thetaddot (any of thetadot and
 * thetaddot may be NULL: zero).  Every array n = c->n long. */
void ft_dyn_inverse(const ft_chain *c, const double *theta, const double *thetadot, const double *thetaddot,
                    double *tau);

/* The end effector's acceleration at theta'' = 0, J' theta' (m/s^2). */
void ft_dyn_tip_bias(const ft_chain *c, const double *theta, const double *thetadot, double a[2]);

/* Forward dynamics: theta'' = M^-1 (tau - h) (tau NULL: zero), by
 * Cholesky.  FT_OK, or FT_EINERTIA where M is singular to working
 * precision (linalg.h's pivot rule: a link beyond the last massive one). */
ft_status ft_dyn_forward(const ft_chain *c, const double *theta, const double *thetadot, const double *tau,
                         double *thetaddot);

/* The kinetic energy 1/2 theta'^T M theta' (J). */
double ft_dyn_energy(const ft_chain *c, const double *theta, const double *thetadot);

/* The free-swinging step for the failed joints of the bit mask failed
 * (bit j: joint j, 0-based; at least one, not all), m = n - k healthy
 * joints in increasing order.  SJ (2 x m, column-major; or NULL) receives
 * SJ_F; bias (or NULL) J' theta' - J_f M_ff^-1 h_f, so that x'' = SJ_F
 * theta''_a + bias; with thetadd_a given (m values; else NULL), thetaddot
 * (n) the whole theta'' (the healthy joints' as given, the failed ones'
 * from the rows f above) and tau (n, or NULL) the torques, M theta'' + h:
 * the failed joints' zero, exactly.  FT_OK; FT_EINVAL for a mask not so;
 * FT_EINERTIA where M_ff is singular to working precision. */
ft_status ft_dyn_swing(const ft_chain *c, const double *theta, const double *thetadot, unsigned long failed,
                       double *SJ, double bias[2], const double *thetadd_a, double *thetaddot, double *tau);

#endif
