/* wsgrid: the reachable, post-failure and failure-tolerant workspaces of a
 * planar chain with any joint ranges (joint 0 limited too), as certified
 * cells of a quadtree, and the point primitive they rest on.
 *
 * The plane is cut into squares from a box holding the reach; a cell is IN
 * (every point of it reachable), OUT (none) or UNKNOWN, and UNKNOWN cells
 * are split down to a depth.  The area is bracketed by [area(IN),
 * area(IN) + area(UNKNOWN)].
 *
 * OUT: a branch and bound over boxes of joint angles inside the ranges; the
 * tips over a box with centre c and half-widths w lie in the zonotope
 * p(c) + J(c) diag(w) [-1, 1]^d widened by the second-order remainder
 * 1/2 sum_ab R_max(a,b) w_a w_b (and in the disc of radius sum_j R_j w_j
 * about p(c)), R_j the sum of the link lengths from joint j on, which
 * bounds |p - p_j| and so |dp/dtheta_j| and |d2p/dtheta_a dtheta_b|.  A
 * box whose bound misses the cell is cleared; the boxes a cell leaves are
 * where its children start.
 *
 * IN: a configuration theta* inside the ranges whose tip is the cell's
 * centre up to a residual e (damped least squares from the last solution,
 * the ranges' middle and quasi-random starts, and for a redundant arm a
 * move in the null space of J toward the middle of the ranges), then Graves'
 * quantitative inverse function theorem: with s = sigma_min(J(theta*)) and
 * ||J(theta) - J(theta*)|| <= L |theta - theta*| (Euclidean norms, over the
 * joints that move), the tips of the ball of radius rho about theta* hold
 * the disc of radius (s - L rho) rho about p(theta*).  For the planar chain,
 * column j of J is sum_{i >= j} l_i perp(u_i), u_i the direction of link i
 * at absolute angle phi_i, and |d phi_i| <= sum_{k <= i} |d theta_k| <=
 * sqrt(m_i) |d theta| (m_i the moving joints up to i), so
 * L = sqrt(sum_j (sum_{i >= j} l_i sqrt(m_i))^2), the Frobenius norm of the
 * bound; per column the lesser of that and |p - p_j| sqrt(m_j) +
 * sum_{i > j} l_i sqrt(m_i - m_j) (p - p_j turned as a whole, then changed
 * in shape), much less for a folded arm.  The variables are scaled by each
 * joint's distance to its nearer limit (J diag(m), m_i then sums of m_k^2),
 * the best of a few caps on the scale taken, so that one narrow range does
 * not shrink the ball in every direction.  The cell is IN when the ball
 * stays inside the ranges and the disc holds the cell: (s - L rho) rho >=
 * half-diagonal + e.  Near a fold of the workspace (arm stretched or
 * folded) s falls to 0 and the disc to O(s^2): cells there stay UNKNOWN to
 * the finest depth, which bounds the brackets' width.
 *
 * Failure-tolerant: a cell is IN when it is IN before the failure and, for
 * each failure set F and each box of lock angles in a cover of F's
 * artificial box, IN for the locked arm (the other joints in their physical
 * ranges) at every lock angle of the box: the lock angles join the Graves
 * bound as variables that J depends on (L over the free and locked joints)
 * and that move the tip by at most sum_k beta_k (|p - p_k| + sum_{k' > k}
 * R_k' beta_k'), beta the box's half-widths.  Lock-angle boxes are halved
 * until they certify.  A cell is OUT when it is OUT before the failure or
 * OUT for the arm locked at one lock angle (where the centre was not found
 * reachable: in the lock-angle search, or at the corners and middle of a
 * failure set's lock-angle box). */
#ifndef FTANALYZE_WSGRID_H
#define FTANALYZE_WSGRID_H

#include <stdbool.h>
#include "ftanalyze/workspace.h"

typedef enum {
	FT_WSG_UNKNOWN = 0,     /* neither certificate within the budget */
	FT_WSG_REACHABLE,       /* certified reachable, with a witness */
	FT_WSG_UNREACHABLE,     /* certified: no configuration inside the ranges reaches it */
} ft_wsg_verdict;

/* A point's verdict.  REACHABLE: theta (every joint, locked ones at their
 * angle) lies inside the ranges, its tip is within residual of the point,
 * and every point within radius (>= residual) of the point is the tip of
 * a configuration inside the ranges within rho of theta (Euclidean, over
 * the joints not locked). */
typedef struct {
	ft_wsg_verdict verdict;
	double theta[FT_MAX_LINKS];
	double residual, radius, rho;
} ft_wsg_point;

/* Classify the point (x, y) for chain c with joints in ranges r (r->lo ==
 * r->hi locks a joint; hi - lo >= 2 pi turns freely).  theta0 (may be NULL):
 * a start for the search (the last answer for a nearby point is a good
 * one).  FT_EINVAL for a range with hi < lo. */
ft_status ft_wsg_point_classify(const ft_chain *c, const ft_ranges *r, double x, double y, const double *theta0,
                                ft_wsg_point *out);

/* A leaf of the quadtree that is not OUT: centre (x, y), half-side h. */
typedef struct {
	double x, y, h;
	bool in;                /* IN, else UNKNOWN */
} ft_wsg_cell;

#define FT_WSG_DEPTH_MAX 14
#define FT_WSG_DEPTH_DEFAULT 8

typedef struct {
	int depth;              /* 1 .. FT_WSG_DEPTH_MAX: finest cells 2 half / 2^depth */
	bool keep_cells;        /* fill cells[] */
} ft_wsg_opts;

/* A workspace as cells: the root square [-half, half]^2 about the base. */
typedef struct {
	ft_span area;           /* [area(IN), area(IN) + area(UNKNOWN)] */
	double half;
	int depth;
	long classified;        /* cells classified, all depths */
	long n_in, n_unknown;   /* leaves */
	long ncells;            /* cells[] (keep_cells): the IN and UNKNOWN leaves */
	ft_wsg_cell *cells;
} ft_wsg_set;

/* Release s's cells (s itself is the caller's). */
void ft_wsg_set_free(ft_wsg_set *s);

/* As ft_ws_reachable, ft_ws_locked and ft_ws_tolerant (the same why codes,
 * but never FT_WS_BASE_LIMITED or FT_WS_LOCKED_BASE): the workspace with
 * joints in ranges r; after joints lock[0..k-1] lock at angles[] (the
 * others physical); failure-tolerant for artificial ranges art and K
 * failures.  FT_EINVAL for a bad depth; FT_ENOMEM. */
ft_status ft_wsg_reachable(const ft_chain *c, const ft_ranges *r, const ft_wsg_opts *o, ft_wsg_set *out,
                           ft_ws_why *why, int *joint);
ft_status ft_wsg_locked(const ft_chain *c, int k, const int *lock, const double *angles, const ft_wsg_opts *o,
                        ft_wsg_set *out, ft_ws_why *why, int *joint);
ft_status ft_wsg_tolerant(const ft_chain *c, const ft_ranges *art, int K, const ft_wsg_opts *o, ft_wsg_set *out,
                          ft_ws_why *why, int *joint);

/* Optimal artificial ranges on the cells: the ranges of the joints not in
 * s->hold (bit j: joint j, kept at its physical range; joint 0 too)
 * inside the physical ones that maximize area(IN) of the failure-tolerant
 * cells, coarse to fine: o->starts Halton starts climbed by the simplex
 * at depth s->explore, the best polished at depth s->polish (restarted
 * simplices, then for the gradient method a compass search, steps 0.1 and
 * 0.01 rad: the figure is a staircase in the limits, finite differences
 * are 0 or jumps).  Deterministic, the same for any o->threads; o->evals
 * out, o->set_evals 0.  out: the failure-tolerant cells at the best
 * ranges at go's depth.  The optimum is over the figure at s->polish, not
 * certified. */
typedef struct {
	int explore, polish;    /* 1 .. FT_WSG_DEPTH_MAX */
	unsigned hold;
	const ft_ranges *start; /* NULL, or ranges inside the physical ones (held
	                         * joints at theirs) also polished (the compass
	                         * search), and kept where at go's depth their
	                         * area(IN) is larger than the search's */
	int explored;           /* out: the starts' depth, explore or, where no
	                         * start there had an IN cell, finer up to polish */
	bool kept_start;        /* out: the start kept */
} ft_wsg_search;

ft_status ft_wsg_optimize(const ft_chain *c, int K, ft_ws_opt *o, const ft_wsg_opts *go, ft_wsg_search *s,
                          ft_ranges *best, ft_wsg_set *out, ft_ws_why *why, int *joint);

#endif
