/* Outputs that never harm what they replace, and signals that leave nothing
 * half-written.
 *
 * A regular file (or a new path) is written to a temporary file in the
 * directory of the real target (symbolic links followed) and renamed onto it
 * when the whole run has succeeded, keeping an existing file's mode and, where
 * the process may set it, its owner.  Every output of a run appears together
 * or none does: cli_out_close only finishes a file, and cli_out_commit, called
 * once by main after the command, renames them all (status 0) or removes them
 * all.  Devices, FIFOs and sockets are written through directly, never
 * replaced.  Every write error is kept with its errno and reported as
 * "ftanalyze: FILE: write error: REASON" (standard output is "<stdout>").
 *
 * The module's only mutable file-scope state is the table of outputs of the
 * run and their temporary names, which the signal handler must reach. */
#ifndef FTANALYZE_CLI_OUTPUT_H
#define FTANALYZE_CLI_OUTPUT_H

#include <stdbool.h>
#include <stdio.h>

typedef struct cli_out {
	FILE *f;
	int slot;       /* index into the run's table; -1 for standard output */
	struct cli_csv *csv;    /* cli_out_open_csv's filter, or NULL */
} cli_out;

/* Install the signal handlers (keeping any signal the process inherited as
 * ignored), and route stdout through a stream that keeps the errno of a
 * failed write.  Called once, first thing in main. */
void cli_output_init(void);

/* Open PATH for writing (NULL or "-": standard output).  Returns the stream,
 * or NULL after a message ("FILE: cannot create: REASON", "FILE: is a
 * directory"). */
FILE *cli_out_open(cli_out *o, const char *path);

/* The same for csv that other programs read as they are (a header row, then
 * rows): f is a filter in front of PATH that passes every line through but
 * those starting with '#', which go to the file PROVENANCE (opened as PATH
 * is, with cli_out_open; NULL: dropped), and blank lines, which are dropped.
 * A command writes its csv as it writes text, comment lines included; where
 * its blank or comment lines carry structure, the csv has a column for it.
 * The filter is unbuffered (the file behind it is not), so a command that
 * returns without closing loses nothing.  NULL after a message. */
FILE *cli_out_open_csv(cli_out *o, const char *path, const char *provenance);

/* Finish writing: flush and close, report a write error.  With rc != 0 the
 * output is dropped.  Returns rc, or EXIT_DATA after a write error. */
int cli_out_close(cli_out *o, int rc);

/* After the command: with rc == 0 publish every finished output (rename the
 * temporaries into place), otherwise remove them.  Returns rc, or EXIT_DATA
 * when a rename failed. */
int cli_out_commit(int rc);

/* Do the output paths a and b (NULL or "-": standard output) name one
 * file: the same name, or the same existing file (device and inode)?  Two
 * outputs of one command into one file would leave only the last. */
bool cli_same_output(const char *a, const char *b);

/* Flush stdout and report a write failure.  Returns 0 or EXIT_DATA. */
int cli_finish_stdout(void);

#endif
