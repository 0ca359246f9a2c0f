/* The pieces of workspace.c that wsgrid.c uses too.  Private to the core. */
#ifndef FTANALYZE_WORKSPACE_IMPL_H
#define FTANALYZE_WORKSPACE_IMPL_H

#include <string.h>
#include "ftanalyze/chain.h"
#include "ftanalyze/workspace.h"

/* The most generators ft_ws_zonotope_extreme takes: a joint each and two
 * more (wsgrid.c adds a square cell's sides). */
#define FT_WS_ZONO_MAX (FT_MAX_LINKS + 2)

/* For the zonotope c + sum_a s_a g_a (|s_a| <= 1, d <= FT_WS_ZONO_MAX
 * generators): sense -1, its distance from the origin; sense +1, its
 * greatest norm. */
double ft_ws_zonotope_extreme(double cx, double cy, const double *gx, const double *gy, int d, int sense);

/* Whether the chain of links l[from .. to-1] brings its end back to joint
 * `from` at every angle of joints var[0..d-1] within h[v] of box->lo[var]
 * (box locks them there), the other joints anywhere in the box: a proof
 * from th, a configuration of the box (the var joints at box->lo) with
 * the end near joint `from` (workspace.c).  False: no proof, not a
 * disproof. */
bool ft_ws_zero_everywhere(const double *l, int from, int to, const ft_ranges *box, const int *var, int d,
                           const double *h, const double *th);

/* The box of ft_ws_locked and ft_wsg_locked: the physical ranges, joints
 * lock[0..k-1] locked at angles[] (*mask their bits).  FT_OK; FT_EINVAL
 * for a joint out of range or given twice, or with *why FT_WS_OUTSIDE
 * (*joint the lock outside its limits) or FT_WS_K_RANGE (k outside
 * 1 .. n - 2). */
ft_status ft_ws_lock_box(const ft_chain *c, int k, const int *lock, const double *angles, ft_ranges *box,
                         unsigned *mask, ft_ws_why *why, int *joint);

/* The failure-tolerant workspace as ft_ws_tolerant, at relative tolerance
 * tol on the radii (ft_ws_tolerant: 1e-10; the optimizer's trials: 1e-7,
 * whose distance searches also get a smaller budget).  cache (may be NULL,
 * from ft_ws_cache_new, one per thread) remembers each of the first
 * FT_WS_CACHE_SETS failure sets' values with the artificial ranges of its
 * joints, which alone they depend on: a call that changes one joint's
 * range recomputes only the sets that hold it (and the pre-failure
 * radii); and, for the sets whose lock-angle search runs (a joint they
 * leave free is physically limited), the distances at the centres of the
 * search's boxes, which do not depend on the ranges.  The results are the
 * same with or without it. */
#define FT_WS_CACHE_SETS 256
typedef struct ft_ws_cache ft_ws_cache;
ft_ws_cache *ft_ws_cache_new(void);
void ft_ws_cache_free(ft_ws_cache *k);
void ft_ws_cache_stats(const ft_ws_cache *k, long *hits, long *misses);
ft_status ft_ws_tolerant_at(const ft_chain *c, const ft_ranges *art, int K, double tol, ft_ws_cache *cache,
                            ft_ws_set *out, unsigned *worst, ft_ws_why *why, int *joint);

/* A max-heap of branch-and-bound boxes by their upper bound ub (slot: the
 * box's place in the caller's pool), for the searches of workspace.c and
 * failure.c.  Written here, not taken from a library: neither GSL nor libc
 * has a priority queue. */
typedef struct {
	double ub;
	int slot;
} ft_bb_node;

static inline void ft_bb_push(ft_bb_node *h, long *n, ft_bb_node x)
{
	long i = (*n)++;

	while (i > 0 && h[(i - 1) / 2].ub < x.ub) {
		h[i] = h[(i - 1) / 2];
		i = (i - 1) / 2;
	}
	h[i] = x;
}

static inline ft_bb_node ft_bb_pop(ft_bb_node *h, long *n)
{
	ft_bb_node top = h[0], x = h[--*n];
	long i = 0;

	for (;;) {
		long c = 2 * i + 1;
		if (c >= *n)
			break;
		if (c + 1 < *n && h[c + 1].ub > h[c].ub)
			c++;
		if (h[c].ub <= x.ub)
			break;
		h[i] = h[c];
		i = c;
	}
	if (*n > 0)
		h[i] = x;
	return top;
}

/* Halve box `from` of pool (boxes of d centres then d half-widths) along
 * side cut, into itself and slot to. */
static inline void ft_bb_split(double *pool, int d, int from, int to, int cut)
{
	double *c = pool + (size_t)from * 2 * (size_t)d, *h = c + d;
	double *c2 = pool + (size_t)to * 2 * (size_t)d, *h2 = c2 + d;

	memcpy(c2, c, sizeof(double) * 2 * (size_t)d);
	h[cut] /= 2;
	h2[cut] = h[cut];
	c[cut] -= h[cut];
	c2[cut] += h[cut];
}

#endif
