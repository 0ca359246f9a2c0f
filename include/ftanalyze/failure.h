/* failure: locking joints of a planar chain at a configuration.
 *
 * A locked joint freezes the angle between the two links it joins, which
 * then move as one rigid link; locking several merges several.  What is
 * left is a chain whose joints are the free ones: its base is the first
 * free joint (the links before it are fixed: locking joint 1 fixes link 1
 * and moves the base to joint 2), and each of its links runs from a free
 * joint to the next free one (or to the end effector), the rigid body of
 * the links between.  The reachable set of the end effector is an annulus
 * about that base: a planar chain of links L_i reaches every distance from
 * max(0, max L - (sum L - max L)) up to sum L; one link leaves a circle
 * (r_min = r_max), none a point (the end effector, r_min = r_max = 0).
 * Joint limits beyond the base narrow the annulus; a limit on the base
 * joint leaves only the part of the annulus that its range sweeps. */
#ifndef FTANALYZE_FAILURE_H
#define FTANALYZE_FAILURE_H

#include "ftanalyze/chain.h"
#include "ftanalyze/path.h"
#include "ftanalyze/status.h"

typedef struct {
	double cx, cy;                  /* centre: the reduced chain's base */
	double rmin, rmax;
	ft_chain reduced;               /* its links (masses kept; a merged link's are summed); n may be 0 */
	double theta[FT_MAX_LINKS];     /* its angles, reproducing the locked configuration */
	int joint[FT_MAX_LINKS];        /* the chain's joint (0-based) that each of its joints is */
	/* for ft_failure_reaches: the pivot, 0 when the reduced chain's
	 * base turns freely, else the first of its joints after the base
	 * without a limit (n if all have one), and the least and greatest
	 * distance from it to the end effector over the joints after it
	 * (within 1e-12 / 16 m of the extremes, outside them) */
	int pivot;
	double dlo, dhi;
} ft_locked;

/* Lock the k joints locked[0 .. k-1] (0-based, distinct, in any order; 0 <=
 * k <= n) of chain c at configuration theta (radians).  FT_OK with *out;
 * FT_EINVAL (out untouched) for a joint out of range or given twice. */
ft_status ft_failure_lock_set(const ft_chain *c, const double *theta, const int *locked, int k, ft_locked *out);

/* Lock joint j (0-based, 0 <= j < n) alone: ft_failure_lock_set of {j}. */
void ft_failure_lock(const ft_chain *c, const double *theta, int j, ft_locked *out);

/* Does the locked arm reach (x, y), to 1e-12 m?  The annulus when its base
 * joint (the first free one) turns freely; with a limit on it, the part of
 * the annulus its limits allow: closed forms for one or two free joints;
 * for more, the joints from the pivot on reach an annulus about it, and a
 * branch and bound over the joints before it (closed form for one) decides
 * whether the pivot's distance from (x, y) meets it.  1 for every point
 * within 1e-12 m of the reach, 0 for every point farther than 2e-12 m (the
 * closed forms: to 1e-12 m, each angle checked to its lever arm); a search
 * that runs out of its budget (20000 boxes) counts the point reached. */
int ft_failure_reaches(const ft_locked *l, double x, double y);

/* The guaranteed workspace of section VI: is (x, y) in every one of the n
 * annuli lk[0..n-1] (one per locked joint, or per subset of joints locked
 * at once), to 1e-12 m?  1 or 0. */
int ft_failure_guaranteed(const ft_locked *lk, int n, double x, double y);

/* The guaranteed workspace's area, m^2: the points of a grid x grid lattice
 * on the square [-half, half]^2 (corners included, spacing h = 2 half /
 * (grid - 1)) that ft_failure_guaranteed, each standing for h^2.  FT_OK with
 * *area; FT_EINVAL unless grid >= 2, n >= 1 and half > 0 (finite). */
ft_status ft_failure_guaranteed_area(const ft_locked *lk, int n, double half, int grid, double *area);

/* The configuration at time at of the pseudoinverse (open loop, gain 0)
 * following path p from theta0 at its start, p->t[0] < at <= p's end: rows
 * every dt s, odeiv2 tolerance tol, FT_SIM_MAX_STEPS (ft_simulate_pinv).  FT_OK
 * with theta[c->n] (radians); FT_ESINGULAR (a step the integrator could not
 * take, near a singular configuration) or FT_EMAXITER (too many steps
 * between two rows) with *when, the time the integration stopped;
 * FT_EINVAL; FT_ENOMEM. */
ft_status ft_failure_pinv_config(const ft_chain *c, const ft_path *p, const double *theta0, double at, double dt,
                                 double tol, double *theta, double *when);

/* The rest of path p after time at against the reach of k: p sampled at
 * at + (end - at) s / steps, s = 0..steps, the length of each chord between
 * samples counted outside if its far end is outside the reach
 * (ft_failure_reaches). */
typedef struct {
	double fraction;        /* the length outside over the whole length, 0 to 1 */
	int leaves;             /* does a sample after at lie outside? */
	double first;           /* if so the first such sample's time, s */
} ft_outside;

/* FT_OK with *out; FT_EINVAL unless p->t[0] <= at < p's end and steps >= 1. */
ft_status ft_failure_outside(const ft_locked *k, const ft_path *p, double at, int steps, ft_outside *out);

/* Tracking the rest of a path with the locked arm (section VI): its
 * pseudoinverse (open loop) along p from time at to the end, in the frame of
 * the reduced chain's base, from k->theta, k being the arm locked at its
 * configuration at time at on p.  With one free joint the pseudoinverse is
 * the least-squares rate, which follows only the path's component along the
 * circle; with none, nothing moves and the rows are only checked. */
#define FT_TRACK_MAX_ERROR 1e-6         /* m: an end effector farther from the path has lost it */

typedef enum {
	FT_TRACK_COMPLETES,     /* the whole rest of the path, within FT_TRACK_MAX_ERROR */
	FT_TRACK_UNREACHABLE,   /* a row's desired point is out of reach (ft_failure_reaches) */
	FT_TRACK_OFF_PATH,      /* a row's end effector is farther than FT_TRACK_MAX_ERROR from it */
	FT_TRACK_SINGULAR,      /* the integration stopped (a singular configuration, or too many steps) */
	FT_TRACK_LIMIT,         /* a joint of the locked arm left its limits */
} ft_track_end;

typedef struct {
	ft_track_end end;
	double t;               /* s: the row that failed, or where the integration stopped; at if it completes */
	double err;             /* m: the largest end-effector error over the rows checked */
} ft_track;

/* Rows every dt s from at, odeiv2 tolerance tol (ft_simulate_pinv), each
 * checked as above, the first failure ending the run.  FT_OK with *out;
 * FT_EINVAL unless p->t[0] <= at < p's end; FT_ENOMEM. */
ft_status ft_failure_track(const ft_locked *k, const ft_path *p, double at, double dt, double tol, ft_track *out);

#endif
