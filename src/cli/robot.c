/* The robot options: --robot, --preset, --lengths, --masses, and the
 * robot line of '#' headers. */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <string.h>
#include <errno.h>
#include "cli.h"
#include "parse.h"
#include "ftanalyze/diag.h"
#include "ftanalyze/io.h"

bool cli_robot_option(cli_robot *r, int opt, const char *arg)
{
	switch (opt) {
	case OPT_ROBOT: r->robot = arg; return true;
	case OPT_PRESET: r->preset = arg; return true;
	case OPT_LENGTHS: r->lengths = arg; return true;
	case OPT_MASSES: r->masses = arg; return true;
	case OPT_LIMITS: r->limits = arg; return true;
	case OPT_PFAIL: r->pfail = arg; return true;
	case OPT_QUIET: r->progress = 0; return true;
	case OPT_PROGRESS: r->progress = 1; return true;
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

/* --limits: one LO:HI (degrees) or - per joint, comma-separated. */
static int override_limits(const char *list, ft_chain *c)
{
	char buf[4096], *save = NULL;
	int n = 0;

	if (strlen(list) >= sizeof buf) {
		ft_error("--limits: longer than %zu characters", sizeof buf - 1);
		return EXIT_USAGE;
	}
	if (!list[0] || strstr(list, ",,") || list[0] == ',' || list[strlen(list) - 1] == ',') {
		ft_error("--limits: empty entry in '%s'", list);
		return EXIT_USAGE;
	}
	strcpy(buf, list);
	for (char *t = strtok_r(buf, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
		const char *why;
		if (n == FT_MAX_LINKS) {
			ft_error("--limits: more than %d values", FT_MAX_LINKS);
			return EXIT_USAGE;
		}
		if (ft_parse_limit(t, &c->limited[n], &c->lo[n], &c->hi[n], &why)) {
			ft_error("--limits: joint %d: '%s' %s", n + 1, t, why);
			return EXIT_USAGE;
		}
		n++;
	}
	if (n != c->n) {
		ft_error("--limits: %d values but the robot has %d joints", n, c->n);
		return EXIT_USAGE;
	}
	return 0;
}

/* --failure-probability: one probability in [0, 1] per joint. */
static int override_pfail(const char *list, ft_chain *c)
{
	double v[FT_MAX_LINKS + 1];
	int n = ft_parse_list(list, v, FT_MAX_LINKS + 1, "--failure-probability");

	if (n < 0)
		return EXIT_USAGE;
	if (n != c->n) {
		ft_error("--failure-probability: %d values but the robot has %d joints", n, c->n);
		return EXIT_USAGE;
	}
	for (int i = 0; i < n; i++) {
		if (!(v[i] >= 0 && v[i] <= 1)) {
			ft_error("--failure-probability: joint %d: %g is not a probability in [0, 1]", i + 1, v[i]);
			return EXIT_USAGE;
		}
		c->pfail[i] = v[i];
	}
	c->pfail_given = true;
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
	if (c->n != n0) {
		c->com_given = c->inertia_given = false;
		if (ft_chain_limited(c) && !r->limits) {
			ft_error("--lengths: %d links but the robot has limits for %d joints: give --limits too", c->n, n0);
			return EXIT_USAGE;
		}
		if (c->pfail_given && !r->pfail) {
			ft_error("--lengths: %d links but the robot has failure probabilities for %d joints: give "
			         "--failure-probability too", c->n, n0);
			return EXIT_USAGE;
		}
	}
	if (r->limits && (rc = override_limits(r->limits, c)))
		return rc;
	if (r->pfail && (rc = override_pfail(r->pfail, c)))
		return rc;
	if (r->lengths || r->masses || r->limits || r->pfail) {
		char base[FT_NAME_MAX];
		snprintf(base, sizeof base, "%s", c->name);
		snprintf(c->name, sizeof c->name, "%.40s%s%s%s%s", base, r->lengths ? "+lengths" : "",
		         r->masses ? "+masses" : "", r->limits ? "+limits" : "", r->pfail ? "+pfail" : "");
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
	if (ft_chain_limited(c)) {
		fputs("; limits (degrees)", f);
		ft_limits_write(f, c);
	}
	if (c->pfail_given)
		print_row(f, "failure-probability", c->pfail, c->n);
	fputc('\n', f);
}

