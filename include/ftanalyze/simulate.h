/* simulate: tracking an end-effector path.
 *
 * The pseudoinverse: theta-dot = J+ (x-dot_d + K (x_d - x(theta))), J+ the
 * minimum-norm inverse (LAPACK's dgels on the 2 x n system), integrated by
 * GSL's odeiv2 (Runge-Kutta-Prince-Dormand 8(9), absolute and relative
 * tolerance tol on the joint angles) segment by segment, so that no step
 * straddles a corner of the path, where x-dot_d jumps.  K = 0 is the open
 * loop of the paper; K > 0 (1/s) pulls the drift back.  Locked joints
 * (ft_simulate_locks) keep their angles: their rates are 0 and the others'
 * the pseudoinverse of the free columns of J. */
#ifndef FTANALYZE_SIMULATE_H
#define FTANALYZE_SIMULATE_H

#include <stdbool.h>
#include "ftanalyze/chain.h"
#include "ftanalyze/gradient.h"
#include "ftanalyze/inverse.h"
#include "ftanalyze/path.h"

typedef struct {
	double t;
	int segment;                    /* of the path whose velocity applies */
	double xd[2], vd[2];            /* desired position and velocity */
	double theta[FT_MAX_LINKS];     /* radians */
	double thetadot[FT_MAX_LINKS];
	unsigned long locked;           /* the joints locked at this row: bit j for joint j (0-based) */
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
	ft_grad *null;          /* the gradient method (below), or NULL: the plain pseudoinverse */
	double null_gain;       /* its K, 1/s, >= 0 */
	bool inverse_dfm;       /* the inverse function without a table maximizes dfm (its evaluator passed for kfm's) */
} ft_sim_opts;

/* Why a locked arm lost the path (ft_simulate_locks' FT_EDOM). */
typedef enum {
	FT_SIM_FOLLOWS,         /* it did not: the inverse function had no configuration */
	FT_SIM_UNREACHABLE,     /* x_d is outside the locked arm's annulus (by 1e-12 m) */
	FT_SIM_OFF_PATH,        /* the end effector is farther than FT_TRACK_MAX_ERROR (failure.h) from x_d */
	FT_SIM_LIMIT,           /* a joint left its limits (chain.h): fail->joint, at fail->t */
} ft_sim_lost;

/* Where and why a simulation stopped. */
typedef struct {
	double t;               /* where it stopped */
	double from, to;        /* the two rows it was between */
	int code;               /* with FT_ESTOPPED: the callback's non-zero return */
	ft_status why;          /* with FT_EDOM: the inverse function's status at t */
	ft_sim_lost lost;       /* with FT_EDOM after a lock: why the locked arm lost the path */
	double err;             /* and then |x_d - x| at t, m */
	int joint;              /* with FT_SIM_LIMIT: the joint (0-based) */
	double angle;           /* and its angle there, radians */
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
 * FT_OK, or FT_ESINGULAR where J is rank deficient.  A chain of one link
 * gets the least-squares rate (the pseudoinverse of its 2 x 1 J). */
ft_status ft_simulate_pinv_rates(const ft_chain *c, const double *theta, const double w[2], double *rates);

/* The same with the joints of the bit mask locked (bit j: joint j,
 * 0-based): their rates exactly 0, the others J_free+ w, J_free the columns
 * of the free joints (2 x m; one column: the least-squares rate; none: all
 * rates 0).  FT_OK, or FT_ESINGULAR where J_free is rank deficient (for m
 * >= 2) or zero (m = 1). */
ft_status ft_simulate_free_rates(const ft_chain *c, const double *theta, unsigned long locked, const double w[2],
                                 double *rates);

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
 * differences modulo 2 pi), so that a corner's jump is kept.  Any chain
 * the inverse API takes (ft_inverse_at's refusal is its FT_EDOM).  Returns
 * FT_OK; FT_ESTOPPED when the callback returned non-zero (fail->code);
 * FT_EDOM where the inverse has no configuration, with fail->t the row's
 * time and fail->why ft_inverse_at's status (FT_EINVAL: a point outside the
 * table's radii or the workspace; else a failed evaluation's). */
ft_status ft_simulate_inverse(const ft_chain *c, ft_eval *kfm, const ft_inverse *inv, const ft_path *p, double dt,
                              ft_sim_out out, void *ctx, ft_sim_fail *fail);

/* A locked-joint failure during a simulation: from time t on, the joints
 * whose bits are set (bit j: joint j, 0-based) are locked. */
typedef struct {
	double t;               /* s */
	unsigned long joints;
} ft_sim_lock;

/* Joint limits.  With a chain that has them, every method stops where a
 * joint leaves its limits: the pseudoinverse at the first integrator step
 * beyond (fail->t that step's time), the inverse function at the first row
 * beyond; FT_EDOM with fail->lost FT_SIM_LIMIT, fail->joint and
 * fail->angle, the row not passed to out. */

/* Track path p as ft_simulate_pinv (inverse false: from theta0, with o) or
 * ft_simulate_inverse (inverse true: kfm, inv, o->dt; theta0 unused) do, up
 * to the first of the locks locks[0 .. nlocks-1] (nlocks >= 0, times
 * strictly increasing and strictly inside p's, each a non-empty set of
 * joints of c, no joint in two), and from each lock on the pseudoinverse
 * of the joints left (ft_simulate_free_rates, with o's gain, tolerance and
 * steps) from the configuration there, whatever the method before, on the
 * same rows.  At a lock at time T the row of T comes twice: with the joints
 * locked before (not repeated if the last row was at T already, as at a
 * grid time or a corner), then with the new set (row.locked), on the
 * segment holding T; the locked angles stay exactly as they were at T.
 * Each row with joints locked is checked against the locked arm
 * (ft_failure_lock_set at the configuration of the last lock): x_d in its
 * annulus to 1e-12 m, the end effector within FT_TRACK_MAX_ERROR of x_d.
 * The first row that is not stops the run before it is passed to out:
 * FT_EDOM with fail->t its time, fail->lost (FT_SIM_UNREACHABLE or
 * FT_SIM_OFF_PATH) and fail->err.  Otherwise the statuses of
 * ft_simulate_pinv and ft_simulate_inverse (an FT_EDOM of the inverse
 * function with fail->lost FT_SIM_FOLLOWS), and FT_EINVAL for locks not as
 * above. */
ft_status ft_simulate_locks(const ft_chain *c, bool inverse, ft_eval *kfm, const ft_inverse *inv, const ft_path *p,
                            const double *theta0, const ft_sim_opts *o, const ft_sim_lock *locks, int nlocks,
                            ft_sim_out out, void *ctx, ft_sim_fail *fail);

#endif
