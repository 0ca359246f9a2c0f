/* design: arm design over link lengths with a fixed total reach.
 *
 * The candidates are the link lengths reach * p_i / N for the compositions
 * p_1 + .. + p_n = N of N into n positive parts, in lexicographic order of
 * (p_1, .., p_n): C(N - 1, n - 1) of them, each independent of the others,
 * so that any contiguous range of candidates (a shard) can be evaluated on
 * its own. */
#ifndef FTANALYZE_DESIGN_H
#define FTANALYZE_DESIGN_H

#include "ftanalyze/chain.h"
#include "ftanalyze/workspace.h"

typedef enum {
	FT_DESIGN_AREA,         /* the failure-tolerant area with optimal artificial limits */
	FT_DESIGN_KFM,          /* the global optimum of kfm */
	FT_DESIGN_DFM,          /* the global optimum of dfm */
	FT_DESIGN_MEAN_KFM,     /* the mean kfm over the joint angles (uniform, theta1 aside) */
	FT_DESIGN_NFIGURES
} ft_design_figure;

const char *ft_design_figure_name(ft_design_figure f);

/* The number of candidates, or -1 beyond LONG_MAX or for n < 1, N < n. */
long ft_design_count(int n, int N);

/* Candidate i's parts p[0..n-1]. */
void ft_design_candidate(int n, int N, long i, int *p);

/* The figure of candidate chain c (its lengths set, masses as the caller
 * wants them) for K failures: the area search with `starts` starting
 * points (limits, may be NULL, receives the optimal ones).  Where the
 * annuli do not apply (ft_design_area_cells) the area is the certified
 * lower bound area(IN) of the failure-tolerant cells at depth `depth` (1
 * .. FT_WSG_DEPTH_MAX) for limits of every joint optimized on the cells
 * (ft_wsg_optimize, searching at depths depth - 2 and depth - 1, one
 * thread); depth is not used elsewhere. */
ft_status ft_design_eval(const ft_chain *c, ft_design_figure f, int K, int starts, int depth, double *value,
                         ft_ranges *limits);

/* Does the area of chain c for K failures come from the cells: joint 1
 * physically limited, or one of joints 2 .. K + 1 (the first free joint
 * after a locked joint 1)? */
bool ft_design_area_cells(const ft_chain *c, int K);

#endif
