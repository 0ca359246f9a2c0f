/* The command layer: what the subcommands share, one header per job
 * (robot options, arguments, option values, input files, outputs and
 * signals, progress), and the commands themselves.  Exit codes: 0 success,
 * 1 data, numeric or I/O failure, 2 usage. */
#ifndef FTANALYZE_CLI_H
#define FTANALYZE_CLI_H

#include <getopt.h>
#include <stdbool.h>
#include <stdio.h>
#include "ftanalyze/chain.h"
#include "args.h"
#include "inputs.h"
#include "output.h"
#include "parse.h"
#include "progress.h"
#include "robot.h"

struct cli_cols;         /* columns.h */

#define EXIT_DATA 1
#define EXIT_USAGE 2

/* The options of the measure columns, shared by measure and sweep:
 * -m -k -p -e -r -P, --no-header, --lapack. */
struct cli_cols;
#define CLI_MEASURE_SHORT "m:k:perP:"
enum { OPT_NO_HEADER = OPT_FIRST_FREE, OPT_LAPACK, OPT_PROVENANCE, OPT_CMD_FIRST };
#define CLI_MEASURE_OPTIONS \
	{"measures", required_argument, NULL, 'm'}, \
	{"failures", required_argument, NULL, 'k'}, \
	{"per-failure", no_argument, NULL, 'p'}, \
	{"end-effector", no_argument, NULL, 'e'}, \
	CLI_OPT_RADIANS, CLI_OPT_PRECISION, CLI_OPT_NO_HEADER, CLI_OPT_LAPACK

/* The options most commands share, one entry each, and the end of a table
 * (--help and the terminator). */
#define CLI_OPT_RADIANS {"radians", no_argument, NULL, 'r'}
#define CLI_OPT_PRECISION {"precision", required_argument, NULL, 'P'}
#define CLI_OPT_NO_HEADER {"no-header", no_argument, NULL, OPT_NO_HEADER}
#define CLI_OPT_LAPACK {"lapack", no_argument, NULL, OPT_LAPACK}
#define CLI_OPT_FORMAT {"format", required_argument, NULL, 'f'}
#define CLI_OPT_OUTPUT {"output", required_argument, NULL, 'o'}
#define CLI_OPT_PROVENANCE {"provenance", required_argument, NULL, OPT_PROVENANCE}
#define CLI_OPT_END {"help", no_argument, NULL, 'h'}, {NULL, 0, NULL, 0}

/* Take one of those; returns 0, EXIT_USAGE after a message, or -1 if opt is
 * not one of them. */
int cli_measure_option(struct cli_cols *c, int opt, const char *arg);
void cli_measure_options_usage(FILE *f);

/* The commands. */
int cmd_measure(int argc, char **argv, cli_robot *robot);
int cmd_robot(int argc, char **argv, cli_robot *robot);
int cmd_sweep(int argc, char **argv, cli_robot *robot);
int cmd_optimum(int argc, char **argv, cli_robot *robot);
void cmd_optimum_usage(FILE *f);
int cmd_regions(int argc, char **argv, cli_robot *robot);
int cmd_selfmotion(int argc, char **argv, cli_robot *robot);
void cmd_selfmotion_usage(FILE *f);
int cmd_inverse(int argc, char **argv, cli_robot *robot);
int cmd_simulate(int argc, char **argv, cli_robot *robot);
int cmd_failure(int argc, char **argv, cli_robot *robot);
void cmd_failure_usage(FILE *f);
int cmd_survival(int argc, char **argv, cli_robot *robot);
void cmd_survival_usage(FILE *f);
int cmd_workspace(int argc, char **argv, cli_robot *robot);
void cmd_workspace_usage(FILE *f);
int cmd_design(int argc, char **argv, cli_robot *robot);
void cmd_design_usage(FILE *f);
int cmd_plot(int argc, char **argv, cli_robot *robot);
void cmd_plot_usage(FILE *f);
void cmd_simulate_usage(FILE *f);
void cmd_inverse_usage(FILE *f);
void cmd_regions_usage(FILE *f);
void cmd_sweep_usage(FILE *f);
void cmd_measure_usage(FILE *f);
void cmd_robot_usage(FILE *f);

#endif
