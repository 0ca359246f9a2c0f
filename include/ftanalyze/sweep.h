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

/* FT_OK; FT_EINVAL for hi <= lo, a step not finite or <= 0, or fewer than
 * 2 points; FT_ELIMIT for more than FT_AXIS_MAX_POINTS. */
ft_status ft_sweep_axis_by_step(ft_axis *a, double lo, double hi, double step);
ft_status ft_sweep_axis_by_points(ft_axis *a, double lo, double hi, long points);
double ft_sweep_axis_value(const ft_axis *a, long i);

/* The number of steps asked for, before any limit: for messages. */
double ft_sweep_axis_requested(double lo, double hi, double step);

/* Rows in order.  Rows first .. last - 1 are filled by `threads` threads,
 * the calling one and threads - 1 workers (rows claimed one at a time, as
 * the ring of row buffers allows: 8 MB of them, at least 2 threads + 2,
 * at most 256), and handed to emit in
 * row order by the calling thread, which fills a row itself whenever the
 * next to emit is not ready and the ring has room; when it has none, or no
 * row is left to claim, it fills the next row to emit too (a spare buffer;
 * the copy done first is emitted, so fill may run twice for a row and
 * must give the same bytes both times), and sleeps only when that row is
 * not claimed yet; workers sleep while they wait for a free buffer: no
 * barrier, no spinning.  With threads == 1 everything runs in the calling
 * thread.  The bytes emitted are the same for every thread count.
 *
 * start(arg) makes a worker's state (NULL: out of memory), stop frees it;
 * fill(state, i, buf, &len) writes row i into buf (rowcap bytes) and
 * returns 0, or a non-zero code to stop after this row (the row, as far as
 * it got, is still emitted).  emit(arg, i, buf, len, code) gets each row
 * and fill's code, and returns 0 to go on, non-zero to stop.  Returns FT_OK;
 * FT_ESTOPPED with *code the first non-zero code of fill or emit (in row
 * order); or FT_ENOMEM. */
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
ft_status ft_sweep_rows_run(const ft_rows *r, int *code);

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

/* A sweep of a grid: rows first .. last - 1 evaluated by `threads`
 * workers, each with its own evaluator for (k, want, lapack), and delivered
 * in row order through write.  The command formats: with its own state per
 * worker (start/stop, may be NULL), row_start(state, i, a, p) opens row i
 * (a the outer value), point(state, j, a, b, x, r, p) writes inner point j
 * (x the end effector when end is set), row_end(state, p) closes a
 * complete row; each returns the bytes it wrote at p, within rowcap per
 * row.  write(arg, i, buf, len) gets each row in order and returns 0 to go
 * on.  A point that fails stops the sweep after the points before it.
 * Unless each is set, a row is evaluated by ft_measure_eval_row and r has
 * only its values (each[] NULL, worst[] -1).  points, if set, takes the
 * place of point where neither end, each nor a joint limit applies:
 * points(state, j0, n, a, b, v, p) writes the n inner points j0 ..
 * j0 + n - 1 at once, b their inner values and v their measures in
 * ft_measure_eval_row's layout, as n calls of point would.
 *
 * Returns FT_OK; a point's status, with *fail saying where; FT_ENOMEM; or
 * FT_ESTOPPED when write asked to stop. */
typedef struct {
	long row, col;          /* the failing point: row, and inner index */
	ft_status st;
	int bad_joint;          /* ft_result's, for FT_EINERTIA */
} ft_grid_failure;

typedef struct {
	const ft_grid *grid;
	int k;
	unsigned want;
	bool lapack, end;
	bool each;              /* r's per-subset values are used: one configuration at a time */
	long first, last;
	int threads;
	size_t rowcap;
	void *(*start)(void *arg);
	void (*stop)(void *state);
	size_t (*row_start)(void *state, long i, double a, char *p);
	size_t (*point)(void *state, long j, double a, double b, const double x[2],
	                const ft_result *r, char *p);
	size_t (*row_end)(void *state, char *p);
	int (*write)(void *arg, long i, const char *buf, size_t len);
	void *arg;
	size_t (*points)(void *state, long j0, long n, double a, const double *b, const double *v, char *p);
} ft_grid_sweep;

ft_status ft_sweep_grid_run(const ft_grid_sweep *s, ft_grid_failure *fail);

/* The processors this process may run on (its affinity mask): the
 * default thread count. */
int ft_sweep_processors(void);

#endif
