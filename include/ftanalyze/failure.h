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

typedef struct {
	double cx, cy;                  /* centre: the reduced chain's base */
	double rmin, rmax;
	ft_chain reduced;               /* its links (masses kept; a merged link's are summed) */
	double theta[FT_MAX_LINKS];     /* its angles, reproducing the locked configuration */
} ft_locked;

/* Lock joint j (0-based) of chain c at configuration theta (radians). */
void ft_lock_joint(const ft_chain *c, const double *theta, int j, ft_locked *out);

/* Is (x, y) in the annulus (to 1e-12 m)? */
int ft_locked_reaches(const ft_locked *l, double x, double y);

#endif
