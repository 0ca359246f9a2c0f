/* sweep: c-space grids over two joints, evaluated row by row in parallel
 * and delivered in order.
 *
 * The axes.  An axis runs from lo to hi (the
 * user's angle unit) either by a step, stopping at the last point that does
 * not pass hi (hi itself when the step divides the range to 1e-9), or by a
 * number of points that includes both ends.  Values are computed as
 * lo + i * step, never accumulated. */
#ifndef FTANALYZE_SWEEP_H
#define FTANALYZE_SWEEP_H

#include <stdbool.h>
#include <stddef.h>
#include "ftanalyze/measure.h"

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

/* Rows in order.  Rows first .. last - 1 are filled by `threads` worker
 * threads (rows claimed one at a time, as the ring of 2 * threads + 2 row
 * buffers allows) and handed to emit in row order by the calling thread,
 * which sleeps while it waits, as do workers waiting for a free buffer: no
 * barrier, no spinning.  With threads == 1 everything runs in the calling
 * thread.  The bytes emitted are the same for every thread count.
 *
 * start(arg) makes a worker's state (NULL: out of memory), stop frees it;
 * fill(state, i, buf, &len) writes row i into buf (rowcap bytes) and
 * returns 0, or a non-zero code to stop after this row (the row, as far as
 * it got, is still emitted).  emit(arg, i, buf, len, code) gets each row
 * and fill's code, and returns 0 to go on, non-zero to stop.  Returns 0, the
 * first non-zero code of fill or emit (in row order), or FT_SWEEP_ENOMEM. */
#define FT_SWEEP_ENOMEM (-1)
typedef struct {
	long first, last;
	int threads;
	size_t rowcap;
	void *(*start)(void *arg);
	void (*stop)(void *state);
	int (*fill)(void *state, long i, char *buf, size_t *len);
	int (*emit)(void *arg, long i, const char *buf, size_t len, int code);
	void *arg;
} ft_rows;
int ft_rows_run(const ft_rows *r);

/* A grid of two joints of a chain: the outer axis axis[0] (one row per
 * value), the inner axis[1]; the other joints fixed at at[] (radians).
 * Axis values are in degrees unless radians. */
typedef struct {
	const ft_chain *chain;
	int axis[2];                    /* 0-based joints */
	ft_axis ax[2];
	double at[FT_MAX_LINKS];
	bool radians;
} ft_grid;

/* One point of a row: the command turns it into bytes at p (the row
 * buffer's next free byte) and returns how many it wrote.  a, b are the
 * axis values in the grid's unit, x the end effector (when asked for). */
typedef size_t (*ft_grid_point_fn)(void *arg, double a, double b, const double x[2],
                                   const ft_result *r, char *p);

/* Evaluate row i of grid g with evaluator e, point by point, calling point
 * for each.  *len is the bytes written.  Returns FT_OK, or the evaluation's
 * status at the first point that failed: *bad is its inner index, *r its
 * result (for the message); the points before it are in the buffer. */
ft_status ft_grid_row(const ft_grid *g, ft_eval *e, long i, bool end, ft_grid_point_fn point,
                      void *arg, char *buf, size_t *len, long *bad, ft_result *r);

#endif
