/* ftanalyze robot: print the robot in effect, exactly, in the robot file
 * format, or list the shipped presets. */
#include <string.h>
#include "cli.h"
#include "ftanalyze/diag.h"
#include "ftanalyze/io.h"

void cmd_robot_usage(FILE *f)
{
	fputs("usage: ftanalyze [ROBOT OPTIONS] robot [--list]\n\n"
	      "Print the robot that the robot options select, every value exact, in the\n"
	      "format of ftanalyze-robot(5): the file can be edited and read back with --robot.\n\n"
	      "  -l, --list    list the presets instead\n"
	      "  -h, --help    this help\n", f);
}

static int take(void *ctx, int opt, const char *arg)
{
	(void)arg;
	if (opt != 'l')
		return CLI_UNKNOWN;
	*(bool *)ctx = true;
	return 0;
}

int cmd_robot(int argc, char **argv, cli_robot *robot)
{
	static const struct option lo[] = {
		CLI_ROBOT_OPTIONS,
		{"list", no_argument, NULL, 'l'},
		CLI_OPT_END,
	};
	static const cli_command cmd = {"robot", ":lh", lo, cmd_robot_usage, false, NULL};
	bool list = false;
	ft_chain c;
	int rc;

	if ((rc = cli_options(argc, argv, &cmd, robot, take, &list, NULL)) != CLI_GO_ON)
		return rc;
	if (list) {
		for (int i = 0; i < ft_npresets; i++) {
			const char *t = ft_presets[i].text, *nl = strchr(t, '\n');
			/* The first comment line of the file is its description. */
			printf("%-12s %.*s\n", ft_presets[i].name,
			       t[0] == '#' && nl ? (int)(nl - t - 2) : 0, t + 2);
		}
		return cli_finish_stdout();
	}
	if ((rc = cli_load_robot(robot, &c)))
		return rc;
	printf("# ftanalyze %s robot\n", FTANALYZE_VERSION);
	ft_robot_write(stdout, &c);
	return cli_finish_stdout();
}
