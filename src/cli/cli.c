#define _DEFAULT_SOURCE
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <math.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"
#include "columns.h"
#include "ftanalyze/diag.h"
#include "ftanalyze/io.h"
#include "ftanalyze/inverse.h"

#define CLI_MAX_RADII 1000000   /* in a list LO:HI:STEP */

bool cli_robot_option(cli_robot *r, int opt, const char *arg)
{
	switch (opt) {
	case OPT_ROBOT: r->robot = arg; return true;
	case OPT_PRESET: r->preset = arg; return true;
	case OPT_LENGTHS: r->lengths = arg; return true;
	case OPT_MASSES: r->masses = arg; return true;
	case OPT_QUIET: cli_progress_mode(0); return true;
	case OPT_PROGRESS: cli_progress_mode(1); return true;
	}
	return false;
}

/* Replace lengths or masses from a command-line list; offsets and inertias
 * the robot file left to the thin-rod default follow the new values. */
static int override(const char *opt, const char *list, ft_chain *c, double *dest, bool lengths)
{
	double v[FT_MAX_LINKS + 1];
	int n = ft_parse_list(list, v, FT_MAX_LINKS + 1, opt);

	if (n < 0)
		return EXIT_USAGE;
	if (n > FT_MAX_LINKS || n < FT_MIN_LINKS) {
		ft_error("%s: %d link%s: a chain needs %d to %d", opt, n, n == 1 ? "" : "s",
		         FT_MIN_LINKS, FT_MAX_LINKS);
		return EXIT_USAGE;
	}
	if (n != c->n && !lengths) {
		ft_error("%s: %d values but the robot has %d links", opt, n, c->n);
		return EXIT_USAGE;
	}
	for (int i = 0; i < n; i++) {
		if (lengths && v[i] <= 0) {
			ft_error("%s: link %d: length %g is not positive", opt, i + 1, v[i]);
			return EXIT_USAGE;
		}
		if (!lengths && v[i] < 0) {
			ft_error("%s: link %d: mass %g is negative", opt, i + 1, v[i]);
			return EXIT_USAGE;
		}
		dest[i] = v[i];
	}
	c->n = n;
	return 0;
}

int cli_load_robot(const cli_robot *r, ft_chain *c)
{
	int n0, rc;

	if (r->robot && r->preset) {
		ft_error("--robot and --preset exclude each other");
		return EXIT_USAGE;
	}
	if (r->robot) {
		bool is_stdin = strcmp(r->robot, "-") == 0;
		FILE *f = is_stdin ? stdin : fopen(r->robot, "r");
		if (!f) {
			ft_error_at(r->robot, 0, "cannot open robot file: %s", strerror(errno));
			return EXIT_DATA;
		}
		rc = ft_robot_read(f, is_stdin ? "<stdin>" : r->robot, c);
		if (!is_stdin)
			fclose(f);
		if (rc)
			return EXIT_DATA;
	} else if (ft_robot_preset(r->preset ? r->preset : "paper", c)) {
		return r->preset ? EXIT_USAGE : EXIT_DATA;
	}
	n0 = c->n;
	if (r->lengths && (rc = override("--lengths", r->lengths, c, c->length, true)))
		return rc;
	if (r->masses && (rc = override("--masses", r->masses, c, c->mass, false)))
		return rc;
	if (c->n != n0 && !r->masses) {
		ft_error("--lengths: %d links but the robot has %d masses: give --masses too", c->n, n0);
		return EXIT_USAGE;
	}
	if (c->n != n0)
		c->com_given = c->inertia_given = false;
	if (r->lengths || r->masses) {
		char base[FT_NAME_MAX];
		snprintf(base, sizeof base, "%s", c->name);
		snprintf(c->name, sizeof c->name, "%.40s%s%s", base, r->lengths ? "+lengths" : "",
		         r->masses ? "+masses" : "");
	}
	ft_chain_default_rods(c);
	if (ft_robot_check(c, r->lengths || r->masses ? "--lengths/--masses" : c->name))
		return r->lengths || r->masses ? EXIT_USAGE : EXIT_DATA;
	return 0;
}

static void print_row(FILE *f, const char *key, const double *v, int n)
{
	fprintf(f, "; %s", key);
	for (int i = 0; i < n; i++)
		fprintf(f, " %.17g", v[i]);
}

void cli_print_robot_header(FILE *f, const ft_chain *c)
{
	fprintf(f, "# robot %s: %d links", c->name, c->n);
	print_row(f, "length", c->length, c->n);
	print_row(f, "mass", c->mass, c->n);
	print_row(f, "com", c->com, c->n);
	print_row(f, "inertia", c->inertia, c->n);
	fputc('\n', f);
}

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

int cli_parse_radii(const char *opt, const char *s, double **out, int *n)
{
	double v[3];
	char *colon = strchr(s, ':');

	*out = NULL;
	*n = 0;
	if (strlen(s) > FT_LIST_MAX)
		return ft_error("%s: longer than %d characters", opt, FT_LIST_MAX);
	if (colon) {            /* LO:HI:STEP */
		char buf[FT_LIST_MAX + 1], *f[3];
		int k = 0;
		strcpy(buf, s);
		for (char *p = strtok(buf, ":"); p && k < 3; p = strtok(NULL, ":"))
			f[k++] = p;
		if (k != 3 || strchr(strchr(colon + 1, ':') ? strchr(colon + 1, ':') + 1 : "", ':'))
			return ft_error("%s: '%s' is not LO:HI:STEP", opt, s);
		for (int i = 0; i < 3; i++) {
			int rc = ft_parse_number(f[i], &v[i]);
			if (rc == FT_NUMBER_TINY || rc == FT_NUMBER_LONG)
				return ft_error("%s: '%s' %s", opt, f[i], ft_number_problem(f[i]));
			if (rc)
				return ft_error("%s: '%s' is not LO:HI:STEP", opt, s);
		}
		if (!(v[2] > 0) || v[1] < v[0])
			return ft_error("%s: '%s' needs LO <= HI and a positive STEP", opt, s);
		double want = floor((v[1] - v[0]) / v[2] * (1 + 1e-12)) + 1;
		if (!(want <= CLI_MAX_RADII))
			return ft_error("%s: '%s' asks for %s radii; the limit is %d", opt, s, cli_count(want),
			                CLI_MAX_RADII);
		long cnt = (long)want;
		if (!(*out = malloc(sizeof(double) * (size_t)cnt)))
			return ft_error("out of memory");
		for (long i = 0; i < cnt; i++)
			(*out)[i] = fmin(v[0] + (double)i * v[2], v[1]);
		*n = (int)cnt;
		return 0;
	}
	int cap = 1;
	for (const char *p = s; *p; p++)
		cap += *p == ',';
	if (!(*out = malloc(sizeof(double) * (size_t)cap)))
		return ft_error("out of memory");
	char *buf = strdup(s), *tok;
	if (!buf)
		return ft_error("out of memory");
	char *rest = buf;
	while ((tok = strsep(&rest, ","))) {
		if (ft_parse_number(tok, &(*out)[*n])) {
			ft_error("%s: '%s' %s", opt, tok, ft_number_problem(tok));
			free(buf);
			free(*out);
			*out = NULL;
			*n = 0;
			return -1;
		}
		(*n)++;
	}
	free(buf);
	return 0;
}

int cli_parse_axes(const char *s, int axis[2])
{
	const char *comma = strchr(s, ',');
	char a[64], b[64];
	long j[2];

	if (!comma || strchr(comma + 1, ',') || (size_t)(comma - s) >= sizeof a || strlen(comma + 1) >= sizeof b)
		return ft_error("--axes: '%s' is not two joints I,J", s);
	memcpy(a, s, (size_t)(comma - s));
	a[comma - s] = '\0';
	strcpy(b, comma + 1);
	if (cli_parse_int("--axes", a, 1, FT_MAX_LINKS, &j[0]) || cli_parse_int("--axes", b, 1, FT_MAX_LINKS, &j[1]))
		return -1;
	if (j[0] == j[1])
		return ft_error("--axes: the two axes are the same joint %ld", j[0]);
	axis[0] = (int)j[0] - 1;
	axis[1] = (int)j[1] - 1;
	return 0;
}

int cli_parse_at(const char *s, double *at, bool *given)
{
	char buf[FT_LIST_MAX + 1], *tok[FT_MAX_LINKS + 1];
	bool here[FT_MAX_LINKS] = {false};
	int n;

	if (strlen(s) >= sizeof buf)
		return ft_error("--at: longer than %d characters", FT_LIST_MAX);
	strcpy(buf, s);
	n = ft_split_fields(buf, tok, FT_MAX_LINKS + 1);
	if (n == -2)
		return ft_error("--at: more than %d joints in '%s'", FT_MAX_LINKS, s);
	if (n <= 0)
		return ft_error("--at: '%s' is not a list J=V,..", s);
	for (int i = 0; i < n; i++) {
		char *eq = strchr(tok[i], '=');
		long j;
		if (!eq)
			return ft_error("--at: '%s' is not J=V", tok[i]);
		*eq = '\0';
		if (cli_parse_int("--at", tok[i], 1, FT_MAX_LINKS, &j))
			return -1;
		if (here[j - 1])
			return ft_error("--at: joint %ld given twice in '%s'", j, s);
		if (ft_parse_number(eq + 1, &at[j - 1]))
			return ft_error("--at: joint %ld: '%s' %s", j, eq + 1, ft_number_problem(eq + 1));
		here[j - 1] = given[j - 1] = true;
	}
	return 0;
}

int cli_one_measure(struct cli_cols *c, const char *arg)
{
	if (strchr(arg, ','))
		return ft_error("--measure: one measure at a time ('%s')", arg);
	return cli_cols_measures(c, arg);
}

struct ft_inverse *cli_read_inverse(const char *path)
{
	FILE *f = fopen(path, "r");
	struct ft_inverse *inv;

	if (!f) {
		ft_error_at(path, 0, "cannot open: %s", strerror(errno));
		return NULL;
	}
	inv = ft_inverse_read(f, path);
	fclose(f);
	return inv;
}

