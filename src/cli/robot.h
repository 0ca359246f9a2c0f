/* The robot options, accepted before the command and by every command. */
#ifndef FTANALYZE_CLI_ROBOT_H
#define FTANALYZE_CLI_ROBOT_H

#include <getopt.h>
#include <stdbool.h>
#include <stdio.h>
#include "ftanalyze/chain.h"

typedef struct {
	const char *robot;      /* --robot FILE */
	const char *preset;     /* --preset NAME */
	const char *lengths;    /* --lengths L,.. */
	const char *masses;     /* --masses M,.. */
	const char *limits;     /* --limits LO:HI|-,.. */
	const char *pfail;      /* --failure-probability P,.. */
	int progress;           /* -1 on a terminal (the default), 0 never (--quiet), 1 always (--progress) */
} cli_robot;

enum { OPT_ROBOT = 0x100, OPT_PRESET, OPT_LENGTHS, OPT_MASSES, OPT_LIMITS, OPT_PFAIL, OPT_QUIET, OPT_PROGRESS, OPT_FIRST_FREE };

/* The robot options, and --quiet and --progress: accepted everywhere. */
#define CLI_ROBOT_OPTIONS \
	{"robot", required_argument, NULL, OPT_ROBOT}, \
	{"preset", required_argument, NULL, OPT_PRESET}, \
	{"lengths", required_argument, NULL, OPT_LENGTHS}, \
	{"masses", required_argument, NULL, OPT_MASSES}, \
	{"limits", required_argument, NULL, OPT_LIMITS}, \
	{"failure-probability", required_argument, NULL, OPT_PFAIL}, \
	{"quiet", no_argument, NULL, OPT_QUIET}, \
	{"progress", no_argument, NULL, OPT_PROGRESS}

/* Take a robot option returned by getopt_long; false if opt is not one. */
bool cli_robot_option(cli_robot *r, int opt, const char *arg);

/* Resolve the options into a checked chain.  Returns 0, or the exit code
 * after printing why. */
int cli_load_robot(const cli_robot *r, ft_chain *c);

/* One line describing the chain for '#' headers, every number exact. */
void cli_print_robot_header(FILE *f, const ft_chain *c);

#endif
