/* ftanalyze: the command table and the global options. */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_version.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"
#include "ftanalyze/diag.h"
#include "ftanalyze/linalg.h"

static const struct command {
	const char *name;
	int (*run)(int argc, char **argv, cli_robot *robot);
	void (*usage)(FILE *f);
	const char *summary;
} commands[] = {
	{"measure", cmd_measure, cmd_measure_usage, "dexterity and fault-tolerance measures at given configurations"},
	{"sweep", cmd_sweep, cmd_sweep_usage, "a measure over a grid of two joints (Figs. 1-3)"},
	{"optimum", cmd_optimum, cmd_optimum_usage, "optimal configurations: global and local maxima (Fig. 4)"},
	{"regions", cmd_regions, cmd_regions_usage, "the singularity-bounded regions of kfm and dfm"},
	{"selfmotion", cmd_selfmotion, cmd_selfmotion_usage, "self-motion curves of a given end-effector radius (Fig. 5)"},
	{"inverse", cmd_inverse, cmd_inverse_usage, "optimal fault-tolerant inverse functions r -> (theta2, theta3) (Figs. 6-7)"},
	{"simulate", cmd_simulate, cmd_simulate_usage, "track a path: pseudoinverse, null-space gradient or inverse function (Figs. 8-9)"},
	{"failure", cmd_failure, cmd_failure_usage, "lock each joint at a time T: reachable and guaranteed workspace (Fig. 10)"},
	{"survival", cmd_survival, cmd_survival_usage, "which (time, joint) failures a path survives, for a method"},
	{"workspace", cmd_workspace, cmd_workspace_usage, "reachable, post-failure and failure-tolerant workspaces; optimal artificial limits"},
	{"design", cmd_design, cmd_design_usage, "a figure of merit over the link lengths, in shards that merge"},
	{"plot", cmd_plot, cmd_plot_usage, "any output of the commands above as PNG, PDF or SVG through gnuplot"},
	{"robot", cmd_robot, cmd_robot_usage, "print the robot in effect, or list the presets"},
};
#define NCOMMANDS (int)(sizeof commands / sizeof commands[0])

static void usage(FILE *f)
{
	fputs("usage: ftanalyze [--robot FILE | --preset NAME] [--lengths L,..] [--masses M,..]\n"
	      "                 [--limits LO:HI,..] [--failure-probability P,..]\n"
	      "                 COMMAND [OPTIONS] [ARGS]\n"
	      "       ftanalyze help [COMMAND] | --help | --version\n\n"
	      "Fault tolerance of redundant planar arms (Lewis & Maciejewski, 1994).\n\n"
	      "Commands:\n", f);
	for (int i = 0; i < NCOMMANDS; i++)
		fprintf(f, "  %-10s  %s\n", commands[i].name, commands[i].summary);
	fputs("\nRobot options (before or after the command):\n"
	      "  --robot FILE      read the robot from FILE (ftanalyze-robot(5)); - is stdin\n"
	      "  --preset NAME     a shipped robot: paper (default) or paper-heavy\n"
	      "  --lengths L,..    replace the link lengths (m)\n"
	      "  --masses M,..     replace the link masses (kg)\n"
	      "  --limits L,..     replace the joint limits: LO:HI in degrees, or - for none,\n"
	      "                    one per joint\n"
	      "  --failure-probability P,..\n"
	      "                    each joint's probability of failing during the task, in\n"
	      "                    [0, 1]: the weights of the expected measures (ekfm, ..)\n"
	      "  --progress        show progress on stderr even when it is not a terminal\n"
	      "  --quiet           never show progress (default: when stderr is a terminal)\n\n"
	      "Exit status: 0 success, 1 data, numeric or I/O failure, 2 usage error.\n"
	      "See ftanalyze(1).\n", f);
}

static const struct command *find(const char *name)
{
	for (int i = 0; i < NCOMMANDS; i++)
		if (strcmp(commands[i].name, name) == 0)
			return &commands[i];
	return NULL;
}

static int help(int argc, char **argv)
{
	const struct command *c;

	if (argc < 2) {
		usage(stdout);
		return cli_finish_stdout();
	}
	if (!(c = find(argv[1]))) {
		ft_error("help: unknown command '%s'", argv[1]);
		return EXIT_USAGE;
	}
	c->usage(stdout);
	return cli_finish_stdout();
}

static int version(void)
{
	int major, minor, patch;

	if (ft_linalg_lapack_version(&major, &minor, &patch))
		printf("ftanalyze %s (LAPACK %d.%d.%d, GSL %s)\n", FTANALYZE_VERSION, major, minor,
		       patch, gsl_version);
	else
		printf("ftanalyze %s (LAPACK not found, GSL %s)\n", FTANALYZE_VERSION, gsl_version);
	return cli_finish_stdout();
}

int main(int argc, char **argv)
{
	static const struct option lo[] = {
		CLI_ROBOT_OPTIONS,
		{"help", no_argument, NULL, 'h'},
		{"version", no_argument, NULL, 'V'},
		{NULL, 0, NULL, 0},
	};
	cli_robot robot = {.progress = -1};
	const struct command *c;
	int opt;

	gsl_set_error_handler_off();
	cli_output_init();
	opterr = 0;
	while ((opt = getopt_long(argc, argv, "+:hV", lo, NULL)) != -1) {
		if (cli_robot_option(&robot, opt, optarg))
			continue;
		switch (opt) {
		case 'h':
			usage(stdout);
			return cli_finish_stdout();
		case 'V':
			return version();
		default:
			return cli_bad_option(NULL, opt, argv);
		}
	}
	if (optind >= argc) {
		usage(stderr);
		return EXIT_USAGE;
	}
	if (strcmp(argv[optind], "help") == 0)
		return help(argc - optind, argv + optind);
	if (!(c = find(argv[optind]))) {
		ft_error("unknown command '%s' (ftanalyze --help lists them)", argv[optind]);
		return EXIT_USAGE;
	}
	int at = optind;
	optind = 0;     /* GNU getopt: reinitialise for the command's own options */
	/* every output of the run appears together, or none does */
	return cli_out_commit(c->run(argc - at, argv + at, &robot));
}
