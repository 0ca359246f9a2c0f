/* failure: locking a joint of a planar chain at a configuration.
 *
 * Locking joint j (1-based) freezes the angle between links j-1 and j.  If
 * j = 1 the first link is fixed and the rest, links 2..n, is a chain whose
 * base is joint 2 at p1 (its first angle free); if j > 1 links j-1 and j
 * merge into one rigid link from joint j-1 to joint j+1, of length
 * |p_j - p_(j-2)|.  Either way the reachable set of the end effector is an
 * annulus about the reduced chain's base: a planar chain of links L_i
 * reaches every distance from sum L - 2 (sum L - max L) clamped at 0, up to
 * sum L. */
#ifndef FTANALYZE_FAILURE_H
#define FTANALYZE_FAILURE_H

#include "ftanalyze/chain.h"
#include "ftanalyze/path.h"
#include "ftanalyze/status.h"

typedef struct {
	double cx, cy;                  /* centre: the reduced chain's base */
	double rmin, rmax;
	ft_chain reduced;               /* its links (masses kept; a merged link's are summed) */
	double theta[FT_MAX_LINKS];     /* its angles, reproducing the locked configuration */
} ft_locked;

/* Lock joint j (0-based) of chain c at configuration theta (radians). */
void ft_failure_lock(const ft_chain *c, const double *theta, int j, ft_locked *out);

/* Is (x, y) in the annulus (to 1e-12 m)? */
int ft_failure_reaches(const ft_locked *l, double x, double y);

/* The guaranteed workspace of section VI: is (x, y) in every one of the n
 * annuli lk[0..n-1] (one per locked joint), to 1e-12 m?  1 or 0. */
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

/* The rest of path p after time at against the annulus of k: p sampled at
 * at + (end - at) s / steps, s = 0..steps, the length of each chord between
 * samples counted outside if its far end is outside the annulus. */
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
 * configuration at time at on p. */
#define FT_TRACK_MAX_ERROR 1e-6         /* m: an end effector farther from the path has lost it */

typedef enum {
	FT_TRACK_COMPLETES,     /* the whole rest of the path, within FT_TRACK_MAX_ERROR */
	FT_TRACK_UNREACHABLE,   /* a row's desired point is out of the annulus (by 1e-12 m) */
	FT_TRACK_OFF_PATH,      /* a row's end effector is farther than FT_TRACK_MAX_ERROR from it */
	FT_TRACK_SINGULAR,      /* the integration stopped (a singular configuration, or too many steps) */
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
