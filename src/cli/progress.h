/* Progress of a long run on stderr: shown when stderr is a terminal, or
 * always (mode 1, --progress), or never (mode 0, --quiet).  At most ten
 * updates a second, erased at the end. */
#ifndef FTANALYZE_CLI_PROGRESS_H
#define FTANALYZE_CLI_PROGRESS_H

#include <stdbool.h>

typedef struct {
	bool on, shown;
	const char *what, *unit;
	long total;
	double start, last;
} cli_progress;

void cli_progress_start(cli_progress *p, int mode, const char *what, const char *unit, long total);
void cli_progress_step(cli_progress *p, long done);
void cli_progress_end(cli_progress *p);

#endif
