/* One round of GSL's Nelder-Mead, as optimum.c and manifold.c run it.
 * Private to the core. */
#ifndef FTANALYZE_SIMPLEX_IMPL_H
#define FTANALYZE_SIMPLEX_IMPL_H

#include <math.h>
#include <gsl/gsl_multimin.h>

#define FT_SIMPLEX_STALL 500    /* iterations without a new best that end a round */

/* Iterate s (set up by the caller) until the simplex is smaller than size,
 * max_iter iterations have run, or its best value has not improved in
 * FT_SIMPLEX_STALL of them.  (At a kink of a minimum of pieces the values
 * across the simplex fall to round-off and it stops shrinking: on the
 * paper's arm 148 of optimum's 540 rounds ran to their 20000-iteration cap
 * without a new best after the 200th, and 785 of 2362 of the manifold unit
 * test's rounds to theirs; rounds that converge improve at least every 110
 * (optimum) and 176 (manifold) iterations.) */
static inline void ft_simplex_round(gsl_multimin_fminimizer *s, int max_iter, double size)
{
	double best = INFINITY;

	for (int it = 0, last = 0; it < max_iter && it - last < FT_SIMPLEX_STALL; it++) {
		if (gsl_multimin_fminimizer_iterate(s) != GSL_SUCCESS)
			break;
		if (gsl_multimin_test_size(gsl_multimin_fminimizer_size(s), size) == GSL_SUCCESS)
			break;
		if (s->fval < best) {
			best = s->fval;
			last = it;
		}
	}
}

#endif
