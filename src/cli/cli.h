/* The command layer: option parsing, robot selection and output helpers
 * shared by the subcommands.  Exit codes: 0 success, 1 data, numeric or I/O
 * failure, 2 usage. */
#ifndef FTANALYZE_CLI_H
#define FTANALYZE_CLI_H

#include <getopt.h>
#include <stdbool.h>
#include <stdio.h>
#include "ftanalyze/chain.h"
#include "output.h"
#include "progress.h"

struct cli_cols;         /* columns.h */

#define EXIT_DATA 1
#define EXIT_USAGE 2

#define FT_PI 3.14159265358979323846

/* The robot options, accepted before the command and by every command. */
typedef struct {
	const char *robot;      /* --robot FILE */
	const char *preset;     /* --preset NAME */
	const char *lengths;    /* --lengths L,.. */
	const char *masses;     /* --masses M,.. */
} cli_robot;

enum { OPT_ROBOT = 0x100, OPT_PRESET, OPT_LENGTHS, OPT_MASSES, OPT_QUIET, OPT_PROGRESS, OPT_FIRST_FREE };

/* The robot options, and --quiet and --progress: accepted everywhere. */
#define CLI_ROBOT_OPTIONS \
	{"robot", required_argument, NULL, OPT_ROBOT}, \
	{"preset", required_argument, NULL, OPT_PRESET}, \
	{"lengths", required_argument, NULL, OPT_LENGTHS}, \
	{"masses", required_argument, NULL, OPT_MASSES}, \
	{"quiet", no_argument, NULL, OPT_QUIET}, \
	{"progress", no_argument, NULL, OPT_PROGRESS}

/* Take a robot option returned by getopt_long; false if opt is not one. */
bool cli_robot_option(cli_robot *r, int opt, const char *arg);

/* Resolve the options into a checked chain.  Returns 0, or the exit code
 * after printing why. */
int cli_load_robot(const cli_robot *r, ft_chain *c);

/* One line describing the chain for '#' headers, every number exact. */
void cli_print_robot_header(FILE *f, const ft_chain *c);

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

/* A list of radii: "a,b,c" or "LO:HI:STEP".  *out is allocated.  Returns
 * 0, or -1 after a message. */
int cli_parse_radii(const char *opt, const char *s, double **out, int *n);

/* --axes I,J (1-based, distinct; range checked against the robot later)
 * and --at J=V,.. (given[] marks the joints).  Return 0 or -1 after a
 * message. */
int cli_parse_axes(const char *s, int axis[2]);
int cli_parse_at(const char *s, double *at, bool *given);

/* --measure M: exactly one measure.  Returns 0 or -1 after a message. */
int cli_one_measure(struct cli_cols *c, const char *arg);

/* Open and read an inverse table (a message on failure). */
struct ft_inverse;
struct ft_inverse *cli_read_inverse(const char *path);

/* The options of the measure columns, shared by measure and sweep:
 * -m -k -p -e -r -P, --no-header, --lapack. */
struct cli_cols;
#define CLI_MEASURE_SHORT "m:k:perP:"
enum { OPT_NO_HEADER = OPT_FIRST_FREE, OPT_LAPACK, OPT_CMD_FIRST };
#define CLI_MEASURE_OPTIONS \
	{"measures", required_argument, NULL, 'm'}, \
	{"failures", required_argument, NULL, 'k'}, \
	{"per-failure", no_argument, NULL, 'p'}, \
	{"end-effector", no_argument, NULL, 'e'}, \
	{"radians", no_argument, NULL, 'r'}, \
	{"precision", required_argument, NULL, 'P'}, \
	{"no-header", no_argument, NULL, OPT_NO_HEADER}, \
	{"lapack", no_argument, NULL, OPT_LAPACK}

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
void cmd_simulate_usage(FILE *f);
void cmd_inverse_usage(FILE *f);
void cmd_regions_usage(FILE *f);
void cmd_sweep_usage(FILE *f);
void cmd_measure_usage(FILE *f);
void cmd_robot_usage(FILE *f);

#endif
