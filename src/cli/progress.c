/* Progress of long runs on stderr. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <time.h>
#include <unistd.h>
#include "progress.h"


static double wall(void)
{
	struct timespec t;

	clock_gettime(CLOCK_MONOTONIC, &t);
	return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

void cli_progress_start(cli_progress *p, int mode, const char *what, const char *unit, long total)
{
	p->unit = unit;
	p->on = mode == 1 || (mode == -1 && isatty(STDERR_FILENO));
	p->what = what;
	p->total = total > 0 ? total : 1;
	p->start = p->last = wall();
	p->shown = false;
}

void cli_progress_step(cli_progress *p, long done)
{
	double now, frac, rate;
	char bar[21];

	if (!p->on || (now = wall()) - p->last < 0.1)
		return;
	p->last = now;
	frac = (double)done / (double)p->total;
	rate = done / fmax(now - p->start, 1e-9);
	for (int i = 0; i < 20; i++)
		bar[i] = i < (int)(20 * frac) ? '#' : '.';
	bar[20] = '\0';
	fprintf(stderr, "\r%s [%s] %3.0f%%  %.3g %s/s  %.0f s left ", p->what, bar, 100 * frac, rate, p->unit,
	        rate > 0 ? (double)(p->total - done) / rate : 0);
	fflush(stderr);
	p->shown = true;
}

void cli_progress_end(cli_progress *p)
{
	if (p->on && p->shown) {
		fprintf(stderr, "\r%*s\r", 72, "");
		fflush(stderr);
	}
}
