/* The command line: negative numbers as arguments, integer values, option
 * errors. */
#ifndef FTANALYZE_CLI_ARGS_H
#define FTANALYZE_CLI_ARGS_H

#include <getopt.h>
#include <stdbool.h>
#include <stdio.h>
#include "robot.h"


/* getopt_long would take "-60" for options -6 -0: rebuild argv so that
 * arguments that look like negative numbers follow a "--".  Returns the new
 * argc; *out is allocated (free it) and keeps argv's strings. */
int cli_protect_numbers(int argc, char **argv, const struct option *lo,
                        const char *so, char ***out);

/* Parse an integer option value in [lo, hi].  Returns 0 or -1 with a message. */
int cli_parse_int(const char *opt, const char *s, long lo, long hi, long *out);

/* Report the option error getopt_long returned as opt (':' for a missing
 * value, '?' otherwise; optstrings start with ':').  Returns EXIT_USAGE. */
int cli_bad_option(const char *cmd, int opt, char **argv);

/* A command's options: its name (for messages), getopt_long's short
 * (starting with ':') and long options, its usage (for -h, --help), whether
 * it takes operands, and a hint added to the "unexpected argument" message
 * when it does not (or NULL). */
typedef struct {
	const char *name;
	const char *so;
	const struct option *lo;
	void (*usage)(FILE *f);
	bool operands;
	const char *hint;
} cli_command;

/* take(ctx, opt, arg) handles one of the command's own options: it returns
 * 0, an exit status after a message, or CLI_UNKNOWN for an option it does
 * not know (reported as unknown). */
#define CLI_UNKNOWN (-1)
typedef int (*cli_take_fn)(void *ctx, int opt, const char *arg);

/* Parse a command's options with getopt_long: the robot options (and
 * --quiet, --progress) into robot, -h and --help print the usage, every
 * other option to take; then the progress mode into cols (if not NULL).
 * Returns CLI_GO_ON to go on (optind at the first operand), or the exit
 * status to return at once (0 after --help). */
struct cli_cols;
#define CLI_GO_ON (-1)
int cli_options(int argc, char **argv, const cli_command *cmd, cli_robot *robot, cli_take_fn take, void *ctx,
                struct cli_cols *cols);

#endif
