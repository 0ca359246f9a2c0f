/* workspace: the reachable, post-failure and failure-tolerant workspaces of
 * a planar chain whose first joint turns freely, and the artificial joint
 * limits that make the failure-tolerant one largest.
 *
 * With joint 0 free, every workspace here is a union of annuli: the
 * distance of the end effector from the base takes every value of an
 * interval (the image of a connected box of joint angles), and turning
 * joint 0 sweeps each distance into a full circle.  The failure-tolerant
 * workspace (Paredis and Khosla 1996; Roberts, Jamisola and Maciejewski
 * 2007; Bader and Maciejewski 2020) holds the points reachable before a
 * failure with every joint inside its artificial range and, for every set F
 * of K joints and every lock angles inside their artificial ranges, after F
 * locks with the other joints inside their physical ranges.  Its radii are
 * extremes of distances over boxes of joint angles: closed forms where every
 * joint involved is locked or free (a free chain reaches
 * [max(0, 2 m_max - sum m), sum m] of its rigid segments m), and otherwise a
 * branch and bound with second-order Taylor bounds that returns each radius
 * as a certified bracket.  Areas are pi sum (b^2 - a^2), bracketed by the
 * radii's brackets. */
#ifndef FTANALYZE_WORKSPACE_H
#define FTANALYZE_WORKSPACE_H

#include <stdbool.h>
#include "ftanalyze/chain.h"

/* A value known to lie in [lo, hi]. */
typedef struct {
	double lo, hi;
} ft_span;

/* A range per joint, radians: lo[j] <= theta[j] <= hi[j]; hi - lo >= 2 pi
 * means the joint turns freely, lo == hi that it is locked at lo. */
typedef struct {
	double lo[FT_MAX_LINKS], hi[FT_MAX_LINKS];
} ft_ranges;

/* The chain's physical ranges: its limits, free where it has none. */
void ft_ranges_physical(const ft_chain *c, ft_ranges *r);

/* Is range a inside range b for every joint (modulo 2 pi)? */
bool ft_ranges_inside(const ft_ranges *a, const ft_ranges *b, int n, int *joint);

/* The distance between joint `from` and joint `to` (to = n: the end
 * effector), over joints from + 1 .. to - 1 in box: its least and greatest
 * values as brackets; *exact when closed forms gave them (every joint in
 * between locked or free).  FT_ELIMIT if the branch and bound ran out of
 * its box budget (the brackets are then still valid, only wider). */
ft_status ft_ws_distance(const ft_chain *c, int from, int to, const ft_ranges *box, ft_span *dmin, ft_span *dmax,
                         bool *exact);

#define FT_WS_MAX_ANNULI 16

/* An annulus with centre (cx, cy): rin <= |x - c| <= rout. */
typedef struct {
	double cx, cy;
	ft_span rin, rout;
} ft_annulus;

/* A workspace: disjoint concentric annuli, and its area as a bracket. */
typedef struct {
	int count;
	ft_annulus a[FT_WS_MAX_ANNULI];
	ft_span area;
	double slack;           /* pi (b - a)(|a| + |b|) for the greatest lower bound a
	                         * and least upper bound b on the radii, holes aside:
	                         * negative when they leave nothing */
	bool exact;             /* closed forms only: exact to round-off */
	bool paired;            /* the brackets' lower and upper sets have the
	                         * same annuli (else a[] is the upper set's) */
} ft_ws_set;

typedef enum {
	FT_WS_OK = 0,
	FT_WS_BASE_LIMITED,     /* joint 0 has a physical or artificial limit */
	FT_WS_OUTSIDE,          /* an artificial range not inside the physical one (joint in *joint) */
	FT_WS_K_RANGE,          /* K outside 1 .. n - 2 */
	FT_WS_LOCKED_BASE,      /* joint 0 locks and the first free joint after it (*joint) has a physical limit */
	FT_WS_SUBSETS,          /* more than FT_MAX_SUBSETS failure sets */
} ft_ws_why;

/* The workspace reachable with every joint in ranges r (the physical
 * ranges: the reachable workspace; artificial ones: before a failure). */
ft_status ft_ws_reachable(const ft_chain *c, const ft_ranges *r, ft_ws_set *out, ft_ws_why *why, int *joint);

/* The workspace after joints lock[0..k-1] (distinct, any order) lock at
 * angles[] (radians), the other joints in their physical ranges: an
 * annulus about the base, or, when joint 0 locks, about the first free
 * joint. */
ft_status ft_ws_locked(const ft_chain *c, int k, const int *lock, const double *angles, ft_ws_set *out,
                       ft_ws_why *why, int *joint);

/* The failure-tolerant workspace for artificial ranges art and K
 * simultaneous failures.  worst (may be NULL) receives the first failure set
 * whose constraint is binding (as a bit mask of joints), or 0. */
ft_status ft_ws_tolerant(const ft_chain *c, const ft_ranges *art, int K, ft_ws_set *out, unsigned *worst,
                         ft_ws_why *why, int *joint);

/* Optimal artificial ranges: the ranges of joints 1 .. n-1 (joint 0 free)
 * inside the physical ones that maximize the failure-tolerant area, from
 * `starts` Halton points (deterministic).  Both methods explore with a
 * Nelder-Mead multistart (GSL nmsimplex2) on sin^2 maps of the ranges and
 * polish the best with restarted simplices; the gradient method (the
 * default; Bader and Maciejewski 2020) then climbs from there on the
 * limits themselves, projected onto the physical ranges and lo <= hi:
 * central differences of the area and an Armijo line search along the
 * projected path; where the one-sided differences disagree (a kink) or
 * that gives no rise, a gradient-sampling step
 * (Burke, Lewis and Overton 2005: the least-norm point of the hull of the
 * gradients sampled about the point, by Wolfe's algorithm, ascent_impl.h)
 * with a radius that shrinks to 1e-6 rad; last a compass search over
 * single limits (steps 1e-2 .. 1e-5 rad), at the full tolerance where no
 * joint 2..n is limited; with fine (and no joint 2..n limited) on to
 * steps of 1e-9 rad, and where no single limit rises, pairs of them on
 * arms of up to 5 links (a kink where two radii tie rises only along a
 * diagonal: the paper arm's optimum is one), for some 8 times its
 * evaluations.  Its point replaces the simplex's if its area is
 * larger.  Trial areas have a tolerance of 1e-7 of the reach (the
 * gradient method's starts 1e-5 where a joint 2..n is limited: each trial
 * area there is a branch and bound over lock angles around one over the
 * joints).
 * ft_ws_optimize: one thread. */
typedef enum {
	FT_WS_OPT_GRADIENT = 0,
	FT_WS_OPT_SIMPLEX,
} ft_ws_opt_method;

typedef struct {
	int starts;             /* 1 .. */
	ft_ws_opt_method method;
	int threads;            /* the starts on this many threads (< 1: one); the
	                         * result is the same for any number */
	long evals;             /* out: trial areas evaluated */
	long set_evals;         /* out: failure sets' radii computed (the others came
	                         * from a cache keyed by their joints' ranges, one per
	                         * thread: this count depends on threads) */
	bool fine;              /* the last compass search finer (see above) */
} ft_ws_opt;

ft_status ft_ws_optimize_with(const ft_chain *c, int K, ft_ws_opt *o, ft_ranges *best, ft_ws_set *out,
                              ft_ws_why *why, int *joint);

/* ft_ws_optimize_with by the gradient method, on one thread. */
ft_status ft_ws_optimize(const ft_chain *c, int K, int starts, ft_ranges *best, ft_ws_set *out, ft_ws_why *why,
                         int *joint);

#endif
