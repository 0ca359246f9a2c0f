#include <math.h>
#include "ftanalyze/sweep.h"

double ft_axis_requested(double lo, double hi, double step)
{
	return floor((hi - lo) / step * (1 + 1e-12)) + 1;
}

ft_axis_status ft_axis_by_step(ft_axis *a, double lo, double hi, double step)
{
	double q, k;

	if (!(hi > lo))
		return FT_AXIS_EMPTY;
	if (!isfinite(step) || step <= 0)
		return FT_AXIS_BAD_STEP;
	q = (hi - lo) / step;
	if (!(q < FT_AXIS_MAX_POINTS))
		return FT_AXIS_TOO_MANY;
	k = nearbyint(q);
	a->lo = lo;
	a->hi = hi;
	a->step = step;
	a->by_points = false;
	a->exact_end = fabs(q - k) <= 1e-9 * fmax(1, k);
	a->count = (long)(a->exact_end ? k : floor(q)) + 1;
	return FT_AXIS_OK;
}

ft_axis_status ft_axis_by_points(ft_axis *a, double lo, double hi, long points)
{
	if (!(hi > lo))
		return FT_AXIS_EMPTY;
	if (points < 2)
		return FT_AXIS_BAD_POINTS;
	if (points > FT_AXIS_MAX_POINTS)
		return FT_AXIS_TOO_MANY;
	a->lo = lo;
	a->hi = hi;
	a->count = points;
	a->step = (hi - lo) / (points - 1);
	a->by_points = a->exact_end = true;
	return FT_AXIS_OK;
}

double ft_axis_value(const ft_axis *a, long i)
{
	if (i == a->count - 1 && a->exact_end)
		return a->hi;
	if (a->by_points)
		return a->lo + (double)i * (a->hi - a->lo) / (double)(a->count - 1);
	return a->lo + (double)i * a->step;
}
