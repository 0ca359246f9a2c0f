/* optimum: the maxima of a measure over c-space.  The measures do not
 * depend on theta1, so the search runs over theta2..thetan (d = n - 1
 * angles) on the torus.
 *
 * The search is systematic: a periodic grid of P points per angle is
 * scanned; every grid point at least as high as all its neighbours (all
 * 3^d - 1 of them for d <= 3, the 2 d along the axes beyond) and above
 * 1e-9 of the highest is refined by GSL's Nelder-Mead simplex
 * (nmsimplex2, restarted until it stops improving), which needs no
 * derivatives: kfm and dfm are minima of smooth functions, with creases
 * where two of them cross, and km has a kink where sigma1 = sigma2.
 * A refined point is kept only if no step of 1e-4 or 1e-6 radians along
 * any axis or along eight fixed oblique directions improves it, and, for
 * more than two angles, a fresh simplex 0.02 rad wide does not climb more
 * than 1e-9 from it (else the search goes on from there, six times at
 * most; a simplex can stall on a ridge oblique to every test direction):
 * the false peaks that
 * creases and round-off ties make on a grid climb to a true maximum of the
 * continuous function, and the duplicates merge: within 1e-4 rad, or within
 * 0.05 rad at values equal to 1e-6 (on the flat ridges of longer chains the
 * simplex stops anywhere along the ridge). */
#ifndef FTANALYZE_OPTIMUM_H
#define FTANALYZE_OPTIMUM_H

#include "ftanalyze/measure.h"

typedef struct {
	double theta[FT_MAX_LINKS];     /* radians, theta[0] = 0, the rest in (-pi, pi] */
	double value;
	int ties[FT_MAX_LINKS];         /* the subsets within 1e-7 of the minimum (fault measures) */
	int nties;
	int mirror;                     /* index of (-theta2, ..), itself if symmetric, or -1 */
} ft_peak;

typedef struct {
	ft_peak *peak;                  /* best first: value, then theta2, theta3, .. descending */
	int count;
	long scan;                      /* P */
	int candidates;                 /* grid local maxima refined */
	int dropped;                    /* refinements that did not reach a true maximum */
} ft_peaks;

/* The default P for d = n - 1 angles: 360 for d <= 2 (1 degree), then
 * fewer, so that P^d stays near 2e6. */
long ft_optimum_scan_default(int d);

/* Find the maxima of measure m (k locked joints for fault measures) on
 * chain c with P points per angle (0: the default).  Returns FT_OK,
 * FT_ENOMEM, or FT_EINERTIA (at the configuration in *bad). */
ft_status ft_optimum_find(const ft_chain *c, ft_measure_id m, int k, long P, bool lapack,
                          ft_peaks *out, double *bad);
void ft_optimum_peaks_free(ft_peaks *p);

#endif
