/* swing: following the rest of a path after a free-swinging failure
 * (English and Maciejewski, IEEE T-RA 14(4), 1998; dynamics.h).
 *
 * From the failure at time T the failed joints have no torque and move with
 * the full dynamics, Coriolis and centrifugal terms included; the healthy
 * ones are commanded at the acceleration level (resolved acceleration
 * control with PD feedback on the end effector, the minimum-norm solution):
 *   theta''_a = SJ_F+ (x''_d + Kd (x'_d - x') + Kp (x_d - x) - bias),
 *   bias = J' theta' - J_f M_ff^-1 h_f,  x' = J theta',
 * and theta''_f = -M_ff^-1 (M_fa theta''_a + h_f).  x''_d = 0: paths are
 * straight segments at constant velocity, whose jumps at corners the
 * feedback takes up.  The state (theta, theta') starts from the method's
 * configuration and rates at T (the failed joints keep the rates they had)
 * and is integrated by GSL's odeiv2 (Runge-Kutta-Prince-Dormand 8(9),
 * absolute and relative tolerance tol on angles and rates), segment by
 * segment so that no step straddles a corner.
 *
 * The verdicts are failure.h's: completes (every row's end effector within
 * max_error of x_d to the path's end), off-path (a row beyond it),
 * singular (sigma_min(SJ_F) below FT_SWING_MIN_SIGMA times the arm's reach
 * at a row or an integrator step, which with a single healthy joint it
 * always is; or a step the integrator could not take), limit (a joint left
 * its limits at an integrator step).  The healthy joints' torques are not
 * bounded. */
#ifndef FTANALYZE_SWING_H
#define FTANALYZE_SWING_H

#include "ftanalyze/chain.h"
#include "ftanalyze/failure.h"
#include "ftanalyze/path.h"
#include "ftanalyze/status.h"

#define FT_SWING_KP 100.0       /* 1/s^2, the default position gain */
#define FT_SWING_KD 20.0        /* 1/s, the default velocity gain: critically damped, 10 rad/s */
#define FT_SWING_MAX_ERROR 0.01 /* m, the default tolerance on the end effector's error */
#define FT_SWING_MIN_SIGMA 1e-4 /* sigma_min(SJ_F) below this times the reach: singular */

typedef struct {
	double kp, kd;          /* the gains, >= 0 */
	double max_error;       /* m, > 0 */
	double dt;              /* rows every dt s from T, each checked */
	double tol;             /* odeiv2's tolerance */
	long max_steps;         /* integrator steps allowed between two rows */
} ft_swing_opts;

/* A row of the run: the state and what the dynamics make of it. */
typedef struct {
	double t;
	int segment;                    /* of the rest of the path, from 0 */
	double xd[2], vd[2];            /* desired position and velocity */
	double x[2];                    /* the end effector */
	double theta[FT_MAX_LINKS], thetadot[FT_MAX_LINKS];
	double thetaddot[FT_MAX_LINKS]; /* the commanded healthy ones' and the failed ones' */
	double tau[FT_MAX_LINKS];       /* N m, by Newton-Euler from the above: the failed joints' 0 to rounding */
	double err;                     /* |x - x_d|, m */
	double sigma;                   /* sigma_min(SJ_F), m */
	double energy;                  /* the kinetic energy, J */
} ft_swing_row;

/* Called for each row (the failing one too); non-zero stops the run with
 * FT_ESTOPPED. */
typedef int (*ft_swing_out)(void *ctx, const ft_swing_row *row);

/* Follow path p from time at (p->t[0] <= at < its end) from the state
 * (theta, thetadot) with the joints of the bit mask failed (bit j: joint
 * j, 0-based; at least one, not all) swinging free, rows every o->dt
 * (ft_simulate_schedule's of the rest of the path: at, every dt, each
 * corner twice), each passed to out (or NULL) and checked.  FT_OK with
 * *res (res->t the time of the row or step that lost the path; at if it
 * completes; res->err the largest row error); FT_EINVAL for arguments not
 * as above; FT_EINERTIA where M_ff is singular; FT_ELAPACK without LAPACK
 * (the pseudoinverse is dgels's); FT_ESTOPPED; FT_ENOMEM. */
ft_status ft_swing_track(const ft_chain *c, const ft_path *p, double at, const double *theta,
                         const double *thetadot, unsigned long failed, const ft_swing_opts *o, ft_swing_out out,
                         void *ctx, ft_track *res);

#endif
