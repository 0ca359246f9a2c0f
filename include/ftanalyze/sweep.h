/* sweep: the axes of c-space grids.  An axis runs from lo to hi (the
 * user's angle unit) either by a step, stopping at the last point that does
 * not pass hi (hi itself when the step divides the range to 1e-9), or by a
 * number of points that includes both ends.  Values are computed as
 * lo + i * step, never accumulated. */
#ifndef FTANALYZE_SWEEP_H
#define FTANALYZE_SWEEP_H

#include <stdbool.h>

#define FT_AXIS_MAX_POINTS 100000000L           /* per axis */
#define FT_GRID_MAX_POINTS 1000000000L          /* per grid: about 3 minutes at 5e6/s */

typedef struct {
	double lo, hi, step;
	long count;
	bool by_points;         /* count given: the last point is hi */
	bool exact_end;         /* the last point is hi */
} ft_axis;

typedef enum {
	FT_AXIS_OK = 0,
	FT_AXIS_EMPTY,          /* hi <= lo */
	FT_AXIS_BAD_STEP,       /* step not finite or <= 0 */
	FT_AXIS_BAD_POINTS,     /* fewer than 2 points */
	FT_AXIS_TOO_MANY,       /* more than FT_AXIS_MAX_POINTS */
} ft_axis_status;

ft_axis_status ft_axis_by_step(ft_axis *a, double lo, double hi, double step);
ft_axis_status ft_axis_by_points(ft_axis *a, double lo, double hi, long points);
double ft_axis_value(const ft_axis *a, long i);

/* The number of steps asked for, before any limit: for messages. */
double ft_axis_requested(double lo, double hi, double step);

#endif
