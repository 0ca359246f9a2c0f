/* gradient: the analytic gradients of km, dm, kfm, dfm, rfm, sfm, sdfm and
 * the expected measures ekfm, edfm, erfm, esfm, esdfm over the joint
 * angles, and the null-space ascent direction of the gradient method
 * (simulate and survival --method gradient).
 *
 * Each measure is a minimum of pieces: km and dm one, sigma_2 of X = J or
 * J M^-1; kfm, dfm, sfm and sdfm one per locked set F, sigma_2 of X_F =
 * FJ, FJ FM^-1, SJ_F or (J M^-1)_a; rfm one per set, rho_F (measure.h).
 * An expected measure is one piece, sum_F w_F of its base's per-set
 * values, its gradient sum_F w_F of theirs (sets of weight 0 left out):
 * smooth where every weighted set's is; at a set's isotropy the sum holds
 * one element of its generalized gradient (any u below).  With A = X X^T (2 x 2), sigma_2^2 is A's least
 * eigenvalue and, where it is simple, d sigma_2 / d theta_i =
 * u^T (dA / d theta_i) u / (2 sigma_2), u its unit eigenvector (the same
 * as u^T (dX / d theta_i) v, v = X^T u / sigma_2).  The derivatives are in
 * closed form for planar chains: a point q fixed on link l moves with
 * joint i <= l as dq / d theta_i = perp(q - p_i) (p_i joint i's position),
 * so column j of J (perp(p_e - p_j)) has derivative -(p_e - p_max(i, j)),
 * column j <= l of the Jacobian of link l's centre of mass q_l has
 * -(q_l - p_max(i, j)) (for i <= l, else 0), whence dM / d theta_i; and
 * for the dynamic measures d(X^T) = FM^-1 (dFJ^T - dFM X^T), the
 * derivative of FM^-1 being -FM^-1 dFM FM^-1 (a Cholesky solve, never an
 * inverse).  For sfm, SJ_F^T = J_a^T - M_af Z, Z = M_ff^-1 J_f^T, so
 * dSJ_F^T = dJ_a^T - dM_af Z - M_af dZ with dZ = M_ff^-1 (dJ_f^T -
 * dM_ff Z) (one factor of M_ff per set); for sdfm X_F^T is the rows a of
 * M^-1 J^T, derivative M^-1 (dJ^T - dM M^-1 J^T) (one factor of M for
 * every set).  rfm's rho_F, smooth wherever J has full rank: rho_F^2 =
 * det A_F / det A (A_F = FJ FJ^T, A = J J^T), d rho_F = rho_F / 2
 * (tr(A_F^-1 dA_F) - tr(A^-1 dA)), det A the sum of the squared minors
 * (Cauchy-Binet, as the evaluator's) and det A_F = rho_F^2 det A.  No
 * finite differences anywhere.  Checked against central differences of
 * ft_measure_eval_run in tests/unit/test_gradient.c (n = 2 .. 8, K = 1 ..
 * 3, random failure probabilities).
 *
 * The direction.  Where several pieces tie at the minimum (at the paper's
 * optimum all three failures do) or a piece is isotropic (sigma_1 =
 * sigma_2, the km optimum), the gradient of the least piece jumps and a
 * controller following it chatters.  ft_grad_direction returns instead
 *
 *     d = argmax_p  min_i ( m (f_i - f) + P_i . p ) - |p|^2 / 2,
 *
 * f = min f_i the measure, P_i the gradients of the pieces projected on
 * the null space of the constraints (an orthonormal basis of their row
 * space is given), the offsets f_i - f weighted by f itself (per radian
 * squared: the weights of the log of the measure, scaled back, so that the
 * direction does not depend on the units of length and mass).  Its dual is
 * the least point of |sum w_i P_i|^2 / 2 + f sum w_i (f_i - f) over the
 * convex hull (ft_ascent_hull, Wolfe's algorithm), d = sum w_i P_i: with one
 * piece active, d is its projected gradient, the plain gradient method;
 * where pieces tie, the least-norm element of the hull of their projected
 * gradients, the steepest ascent direction of the minimum on the null
 * space; in between, pieces not quite tied pull only as much as their
 * offsets allow, so that d is a continuous function of theta (the argmax
 * of a strongly concave function continuous in theta) and an adaptive
 * integrator meets no jump.  Every piece whose constraint can be active
 * takes part (offset below 2 R^2 / f, R the largest projected gradient;
 * of the pieces the lowest FT_GRAD_HULL_MAX); a sigma_2 piece (not rfm's,
 * smooth, nor an expected measure's one) also brings members |X^T u| at
 * fixed u (gradient.c), which sample sigma_2's generalized gradient at
 * isotropy; the hull problem is
 * solved over every candidate by column generation.  Along d every
 * piece in the hull's support rises at least |d|^2 to first order, so
 * theta-dot = K d raises the measure monotonically, and d = 0 exactly
 * where the measure is first-order stationary on the null space. */
#ifndef FTANALYZE_GRADIENT_H
#define FTANALYZE_GRADIENT_H

#include "ftanalyze/chain.h"
#include "ftanalyze/measure.h"

#define FT_GRAD_HULL_MAX 64     /* pieces in one direction's hull, the lowest kept */

typedef struct ft_grad ft_grad;

/* A gradient evaluator for measure m (FT_KM, FT_DM, FT_KFM, FT_DFM,
 * FT_RFM, FT_SFM, FT_SDFM or an expected measure FT_EKFM .. FT_ESDFM) of
 * chain c (copied, its failure probabilities with it), k locked joints
 * for the fault and expected measures (1 .. n - 2; ignored otherwise).
 * FT_OK; FT_EINVAL for another measure, k out of range or an expected
 * measure no k joints can fail together for (ft_measure_weights);
 * FT_ELIMIT for more than FT_MAX_SUBSETS sets; FT_EINERTIA for a dynamic
 * measure (dm, dfm, sfm, sdfm and theirs) of an arm whose last link is
 * massless; FT_ENOMEM. */
ft_status ft_grad_create(const ft_chain *c, ft_measure_id m, int k, ft_grad **out);
void ft_grad_free(ft_grad *g);

/* The number of pieces: 1 for km, dm and the expected measures, C(n, k)
 * for the fault measures (the subsets in ft_measure_eval's order). */
int ft_grad_npieces(const ft_grad *g);

/* At theta (radians): *f the measure, value[s] each piece's value (its
 * sigma_2, rho_F, or an expected measure's value, bit for bit as
 * ft_measure_eval_run's) and grad[s * n .. s * n + n - 1] its gradient
 * (units of the measure per radian), u the least eigenvector of A (at an
 * isotropic piece any unit u: then an element of the generalized
 * gradient); a piece of value 0 (or an rfm piece where J is singular) has
 * gradient 0.  value and grad may be
 * NULL.  FT_OK; FT_EINERTIA where M is singular; FT_ERANGE if a value
 * does not fit in a double. */
ft_status ft_grad_pieces(ft_grad *g, const double *theta, double *f, double *value, double *grad);

/* The direction above at theta, the constraints' row space spanned by the
 * r orthonormal vectors Q[0 .. r n - 1] (r = 0: no constraint, Q unused):
 * d (n values, in the measure's units per radian) and *f the measure.
 * FT_OK, the statuses of ft_grad_pieces, or FT_ESINGULAR where the measure
 * is 0, or NaN (rfm where J is singular: no piece has a gradient there);
 * d is 0 unless FT_OK. */
ft_status ft_grad_direction(ft_grad *g, const double *theta, const double *Q, int r, double *d, double *f);

/* An orthonormal basis Q (2 rows of n) of the row space of the 2 x n J
 * (column-major, as ft_jacobian), by Gram-Schmidt twice (the larger row
 * first): *r = 2, 1 (J of rank one) or 0 (J = 0). */
void ft_grad_row_basis(int n, const double *J, double *Q, int *r);

/* v less its projection on the row space of Q (r orthonormal rows of n):
 * the null-space component, twice for accuracy. */
void ft_grad_project(int n, const double *Q, int r, double *v);

#endif
