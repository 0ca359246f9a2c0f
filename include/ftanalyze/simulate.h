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
#include "ftanalyze/inverse.h"
#include "ftanalyze/path.h"

typedef struct {
	double t;
	int segment;                    /* of the path whose velocity applies */
	double xd[2], vd[2];            /* desired position and velocity */
	double theta[FT_MAX_LINKS];     /* radians */
	double thetadot[FT_MAX_LINKS];
} ft_sim_row;

/* Called for each row; a positive return stops the simulation (FT_ESTOPPED,
 * the value kept in ft_sim_fail's code). */
typedef int (*ft_sim_out)(void *ctx, const ft_sim_row *row);

#define FT_SIM_MAX_ROWS 10000000L       /* rows of a run, by default */
#define FT_SIM_MAX_STEPS 100000L        /* integrator steps between two rows, by default (about 1 s) */
#define FT_SIM_TOL_MIN 1e-14            /* the least tolerance: some 50 ulps of an angle of 1 rad */
#define FT_SIM_STABLE 5.0               /* rk8pd, explicit, is stable for steps up to about 5 / gain */

typedef struct {
	double gain;            /* K, 1/s, >= 0 */
	double dt;              /* output step, s */
	double tol;             /* odeiv2's absolute and relative tolerance */
	long max_steps;         /* integrator steps allowed between two rows, >= 1 */
	void (*progress)(void *ctx, double t);  /* after every step, with out's ctx; or NULL */
} ft_sim_opts;

/* Where and why a simulation stopped. */
typedef struct {
	double t;               /* where it stopped */
	double from, to;        /* the two rows it was between */
	int code;               /* with FT_ESTOPPED: the callback's non-zero return */
	ft_status why;          /* with FT_EDOM: the inverse function's status at t */
} ft_sim_fail;

/* The times of a simulation's rows: the path's start, every dt from it, and
 * each corner twice (on the incoming segment, then on the outgoing one); a
 * grid time within 1e-9 dt of a corner is that corner.  Calls row(ctx, t,
 * segment) in order; a non-zero return stops it and is returned. */
int ft_simulate_schedule(const ft_path *p, double dt, int (*row)(void *ctx, double t, int segment), void *ctx);

/* The number of rows ft_simulate_schedule makes for p and dt, counted without
 * making them (up to rounding at a grid time 1e-9 dt from a corner); a
 * double, as it may be astronomical. */
double ft_simulate_rows(const ft_path *p, double dt);

/* The minimum-norm joint rates for an end-effector velocity w at theta:
 * FT_OK, or FT_ESINGULAR where J is rank deficient. */
ft_status ft_simulate_pinv_rates(const ft_chain *c, const double *theta, const double w[2], double *rates);

/* Track path p from theta0 (at the path's start) with the pseudoinverse,
 * one row every o->dt from the start, and two at each corner (its incoming
 * segment's velocity, then its outgoing one), calling o->progress (if not
 * NULL) after every step of the integrator.  Returns FT_OK; FT_ESTOPPED
 * when the callback returned non-zero (fail->code); FT_ESINGULAR for a step
 * GSL could not take (near a singular configuration) and FT_EMAXITER for
 * more than o->max_steps steps between two rows, with *fail; FT_ENOMEM. */
ft_status ft_simulate_pinv(const ft_chain *c, const ft_path *p, const double *theta0, const ft_sim_opts *o,
                           ft_sim_out out, void *ctx, ft_sim_fail *fail);

/* Track path p with an inverse function: the table inv, or with inv NULL
 * the kfm optimum of evaluator kfm (of c) on each self-motion curve
 * (ft_inverse_at), on the rows of ft_simulate_schedule(p, dt).  Each row's
 * configuration is the inverse's at x_d, its joint rates central
 * differences of the inverse along the segment's velocity v_d,
 * (theta(x_d + h v_d) - theta(x_d - h v_d)) / 2h with h = 1e-6 s (angle
 * differences modulo 2 pi), so that a corner's jump is kept.  3-link chains.
 * Returns FT_OK; FT_ESTOPPED when the callback returned non-zero
 * (fail->code); FT_EDOM where the inverse has no configuration, with
 * fail->t the row's time and fail->why ft_inverse_at's status (FT_EINVAL: a
 * point outside the table's radii or the workspace; else a failed
 * evaluation's); FT_EINVAL if c is not 3 links. */
ft_status ft_simulate_inverse(const ft_chain *c, ft_eval *kfm, const ft_inverse *inv, const ft_path *p, double dt,
                              ft_sim_out out, void *ctx, ft_sim_fail *fail);

#endif
