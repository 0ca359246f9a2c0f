/* The command line: arguments that look like negative numbers, integer
 * option values, and option errors. */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"
#include "columns.h"
#include "ftanalyze/diag.h"

static bool looks_negative_number(const char *a)
{
	return a[0] == '-' && (isdigit((unsigned char)a[1]) || (a[1] == '.' && isdigit((unsigned char)a[2])));
}

static int takes_argument(const struct option *lo, const char *so, const char *a)
{
	if (a[1] == '-') {
		size_t len = strcspn(a + 2, "=");
		if (a[2 + len] == '=')
			return 0;
		for (; lo->name; lo++)
			if (strlen(lo->name) >= len && strncmp(lo->name, a + 2, len) == 0)
				return lo->has_arg == required_argument;
		return 0;
	}
	for (const char *p = a + 1; *p; p++) {
		const char *s = strchr(so, *p);
		if (s && s[1] == ':')
			return p[1] == '\0';    /* the value is the next argument */
	}
	return 0;
}

int cli_protect_numbers(int argc, char **argv, const struct option *lo,
                        const char *so, char ***out)
{
	char **v = malloc(sizeof(char *) * (argc + 2));
	char **ops = malloc(sizeof(char *) * (argc + 1));
	int n = 0, nops = 0, i;

	if (!v || !ops) {
		free(v);
		free(ops);
		*out = NULL;
		return -1;
	}
	v[n++] = argv[0];
	for (i = 1; i < argc; i++) {
		char *a = argv[i];
		if (strcmp(a, "--") == 0) {
			i++;
			break;
		}
		if (a[0] != '-' || a[1] == '\0' || looks_negative_number(a)) {
			ops[nops++] = a;
			continue;
		}
		v[n++] = a;
		if (takes_argument(lo, so, a)) {
			if (i + 1 == argc) {    /* no value: let getopt say so */
				memcpy(v, argv, sizeof(char *) * argc);
				v[argc] = NULL;
				free(ops);
				*out = v;
				return argc;
			}
			v[n++] = argv[++i];
		}
	}
	for (; i < argc; i++)
		ops[nops++] = argv[i];
	v[n++] = "--";
	for (int j = 0; j < nops; j++)
		v[n++] = ops[j];
	v[n] = NULL;
	free(ops);
	*out = v;
	return n;
}

int cli_parse_int(const char *opt, const char *s, long lo, long hi, long *out)
{
	char *end;

	errno = 0;
	*out = strtol(s, &end, 10);
	if (end == s || *end || errno || isspace((unsigned char)*s))
		return ft_error("%s: '%s' is not an integer", opt, s);
	if (*out < lo || *out > hi)
		return ft_error("%s: %ld is out of range [%ld, %ld]", opt, *out, lo, hi);
	return 0;
}

int cli_bad_option(const char *cmd, int opt, char **argv)
{
	const char *arg = argv[optind - 1];

	if (opt == ':')
		ft_error("%s%soption '%s' needs a value", cmd ? cmd : "", cmd ? ": " : "", arg);
	else
		ft_error("%s%sunknown option '%s' (ftanalyze help%s%s)", cmd ? cmd : "", cmd ? ": " : "",
		         arg, cmd ? " " : "", cmd ? cmd : "");
	return EXIT_USAGE;
}


int cli_options(int argc, char **argv, const cli_command *cmd, cli_robot *robot, cli_take_fn take, void *ctx,
                struct cli_cols *cols)
{
	int opt, rc;

	while ((opt = getopt_long(argc, argv, cmd->so, cmd->lo, NULL)) != -1) {
		if (cli_robot_option(robot, opt, optarg))
			continue;
		if (opt == 'h') {
			cmd->usage(stdout);
			return cli_finish_stdout();
		}
		rc = opt == '?' || opt == ':' ? CLI_UNKNOWN : take(ctx, opt, optarg);
		if (rc == CLI_UNKNOWN)
			return cli_bad_option(cmd->name, opt, argv);
		if (rc)
			return rc;
	}
	if (!cmd->operands && optind < argc) {
		ft_error("%s: unexpected argument '%s'%s", cmd->name, argv[optind], cmd->hint ? cmd->hint : "");
		return EXIT_USAGE;
	}
	if (cols)
		cols->progress = robot->progress;
	if (cols && (rc = cli_cols_check_provenance(cols)))
		return rc;
	return CLI_GO_ON;
}
