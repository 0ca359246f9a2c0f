/* survival: which failures a task survives (issue 14).
 *
 * A method (the pseudoinverse, an inverse function, ...) follows a path
 * once, without failures; its configurations at the event times are the
 * input.  A failure event is a time t of the event grid and a set of joints
 * locked there at the method's configuration; from t on the locked arm's
 * pseudoinverse (open loop, ft_failure_track) follows the rest of the path.
 * The event survives when it completes the path (FT_TRACK_COMPLETES); else
 * the locked arm lost the path at some time, for a reason (ft_track_end).
 *
 * The event grid: p->t[0] + i every, i = 1, 2, .., strictly before the path's
 * end by more than 1e-9 every (the start and the end are not events), a time
 * within 1e-9 every of an inner corner being that corner.  These are exactly
 * the grid rows of a simulation of p with dt = every (ft_simulate_schedule),
 * so one run of the method with dt = every, recorded by ft_survival_record,
 * gives the configurations at the event times without interpolation. */
#ifndef FTANALYZE_SURVIVAL_H
#define FTANALYZE_SURVIVAL_H

#include "ftanalyze/chain.h"
#include "ftanalyze/failure.h"
#include "ftanalyze/path.h"
#include "ftanalyze/simulate.h"
#include "ftanalyze/status.h"
#include "ftanalyze/swing.h"

#define FT_SURVIVAL_MAX_THREADS 256

/* The event times of p for a spacing every > 0 (s): with times not NULL
 * the first max of them in times (increasing), and their number; with times
 * NULL their number counted without making them (up to rounding at a grid
 * time 1e-9 every from the end), a double, as it may be astronomical. */
double ft_survival_times(const ft_path *p, double every, double *times, long max);

/* A row recorder for the method's run (an ft_sim_out): the configuration of
 * the first row at each of the count times times[] (increasing), in
 * theta[i * n .. i * n + n - 1] (radians, count x n, the caller's); next is
 * the number recorded so far (all of them when next == count after a
 * complete run).  Returns 0: the run goes on. */
typedef struct {
	int n;
	long count, next;
	const double *times;
	double *theta;
} ft_survival_recorder;

int ft_survival_record(void *ctx, const ft_sim_row *row);

/* The same with the joint rates (for free-swinging failures): rec's
 * configurations, and in thetadot (count x n, the caller's) the rates of
 * the last row at each time: at a corner the outgoing segment's, as the
 * path's velocity there. */
typedef struct {
	ft_survival_recorder rec;
	double *thetadot;
} ft_survival_rate_recorder;

int ft_survival_record_rates(void *ctx, const ft_sim_row *row);

/* The locked arm's tracking (ft_failure_track) and the threads. */
typedef struct {
	double dt;              /* rows every dt s, each checked */
	double tol;             /* odeiv2's tolerance */
	int threads;            /* events on this many threads (< 2: the caller's alone) */
} ft_survival_opts;

/* One event: the failure at times[time] of the set of joints sets[set]. */
typedef struct {
	long time, set;         /* indices into the times and the sets */
	double t;               /* the failure time, s */
	ft_track_end end;       /* FT_TRACK_COMPLETES: survived */
	double lost_at;         /* s: when the locked arm lost the path; the path's end if it survived */
	double lost;            /* s: the path's end - lost_at, 0 if it survived */
	double remaining;       /* (end - t) / (end - start): the part of the path, by time, left at the failure */
	double err;             /* m: the largest end-effector error over the rows checked */
} ft_survival_event;

/* The events of ntimes failure times times[] (strictly inside p's, any
 * order) with the method's configurations theta (ntimes x c->n, radians)
 * and nsets sets of k joints (sets[q * k .. q * k + k - 1], 0-based, each
 * set distinct joints, 1 <= k < c->n): ev[i * nsets + q] is the failure at
 * times[i] of set q.  Each event is computed alone, so the results are the
 * same for every thread count.  FT_OK; FT_EINVAL for arguments not so
 * (nothing computed); FT_ENOMEM; else the first failing event's status (in
 * event order) from ft_failure_track. */
ft_status ft_survival_run(const ft_chain *c, const ft_path *p, const double *times, const double *theta, long ntimes,
                          const int *sets, int k, long nsets, const ft_survival_opts *o, ft_survival_event *ev);

/* The same with free-swinging failures (swing.h): at each event the set's
 * joints swing free from the method's configuration and rates there
 * (thetadot, laid out as theta), the healthy ones following the rest of
 * the path (ft_swing_track with swing's gains, max_error and max_steps, o's
 * dt and tol); the statuses of ft_swing_track (FT_EINERTIA: a set whose
 * M_ff is singular). */
ft_status ft_survival_run_free(const ft_chain *c, const ft_path *p, const double *times, const double *theta,
                               const double *thetadot, long ntimes, const int *sets, int k, long nsets,
                               const ft_survival_opts *o, const ft_swing_opts *swing, ft_survival_event *ev);

/* A summary of some events. */
typedef struct {
	long events, survived;
	double fraction;        /* survived / events (0 for no events) */
	long worst;             /* the event that lost the most time (ties: the first in event order,
	                         * the earliest time, then the first set); -1 if every one survived */
} ft_survival_tally;

/* The longest stretch of consecutive event times at which every set
 * survives: times[first] to times[last], length times[last] -
 * times[first] (0 for one time); the earliest of equal length; first = last
 * = -1 and length 0 if there is none. */
typedef struct {
	long first, last;
	double length;
} ft_survival_stretch;

/* Summarize the ntimes x nsets events ev (as ft_survival_run lays them
 * out): *all over every event, per_set[q] (nsets, or NULL) over set q's,
 * and *stretch (or NULL). */
void ft_survival_summarize(const ft_survival_event *ev, long ntimes, long nsets, ft_survival_tally *all,
                           ft_survival_tally *per_set, ft_survival_stretch *stretch);

#endif
