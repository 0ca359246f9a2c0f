/* simulate: tracking an end-effector path.
 *
 * The pseudoinverse: theta-dot = J+ (x-dot_d + K (x_d - x(theta))), J+ the
 * minimum-norm inverse (LAPACK's dgels on the 2 x n system), integrated by
 * GSL's odeiv2 (Runge-Kutta-Prince-Dormand 8(9), absolute and relative
 * tolerance tol on the joint angles) segment by segment, so that no step
 * straddles a corner of the path, where x-dot_d jumps.  K = 0 is the open
 * loop of the paper; K > 0 (1/s) pulls the drift back. */
#ifndef FTANALYZE_SIMULATE_H
#define FTANALYZE_SIMULATE_H

#include "ftanalyze/chain.h"
#include "ftanalyze/path.h"

typedef struct {
	double t;
	int segment;                    /* of the path whose velocity applies */
	double xd[2], vd[2];            /* desired position and velocity */
	double theta[FT_MAX_LINKS];     /* radians */
	double thetadot[FT_MAX_LINKS];
} ft_sim_row;

/* Called for each row; a non-zero return stops the simulation with it. */
typedef int (*ft_sim_out)(void *ctx, const ft_sim_row *row);

/* The times of a simulation's rows: the path's start, every dt from it, and
 * each corner twice (on the incoming segment, then on the outgoing one); a
 * grid time within 1e-9 dt of a corner is that corner.  Calls row(ctx, t,
 * segment) in order; a non-zero return stops it and is returned. */
int ft_sim_schedule(const ft_path *p, double dt, int (*row)(void *ctx, double t, int segment), void *ctx);

/* The minimum-norm joint rates for an end-effector velocity w at theta. */
int ft_pinv_rates(const ft_chain *c, const double *theta, const double w[2], double *rates);

/* Track path p from theta0 (at the path's start) with the pseudoinverse,
 * one row every dt from the start, and two at each corner (its incoming
 * segment's velocity, then its outgoing one).  Returns 0, the callback's
 * non-zero value, or -1 if the integration failed (its time in *when). */
int ft_simulate_pinv(const ft_chain *c, const ft_path *p, const double *theta0, double gain,
                     double dt, double tol, ft_sim_out out, void *ctx, double *when);

#endif
