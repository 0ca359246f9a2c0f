/* Option values: lists of radii, --axes, --at, and counts in messages. */
#define _DEFAULT_SOURCE
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"
#include "parse.h"
#include "ftanalyze/diag.h"
#include "ftanalyze/io.h"

#define CLI_MAX_RADII 1000000   /* in a list LO:HI:STEP */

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
		char num[CLI_COUNT_MAX];
		if (!(want <= CLI_MAX_RADII))
			return ft_error("%s: '%s' asks for %s radii; the limit is %d", opt, s, cli_count(num, want),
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


const char *cli_count(char buf[CLI_COUNT_MAX], double n)
{
	if (isinf(n))
		snprintf(buf, CLI_COUNT_MAX, "more than %.3g", DBL_MAX);
	else
		snprintf(buf, CLI_COUNT_MAX, n > 1e15 ? "%.3g" : "%.0f", n);
	return buf;
}


int cli_check_grid_joints(const ft_chain *c, const int axis[2], const bool given[FT_MAX_LINKS])
{
	for (int a = 0; a < 2; a++)
		if (axis[a] >= c->n)
			return ft_error("--axes: joint %d is out of range: the robot has %d joints", axis[a] + 1, c->n);
	for (int j = 0; j < FT_MAX_LINKS; j++) {
		if (given[j] && j >= c->n)
			return ft_error("--at: joint %d is out of range: the robot has %d joints", j + 1, c->n);
		if (given[j] && (j == axis[0] || j == axis[1]))
			return ft_error("--at: joint %d is swept, not fixed", j + 1);
	}
	return 0;
}

const char *cli_shortest(char buf[CLI_COUNT_MAX], double v)
{
	int p = 1, e10 = v != 0 && isfinite(v) ? (int)floor(log10(fabs(v))) : 0;

	if (e10 >= 0 && e10 < 17)
		p = e10 + 1;    /* no exponent for a number that %g would write without one */
	for (; p <= 17; p++) {
		snprintf(buf, CLI_COUNT_MAX, "%.*g", p, v);
		if (strtod(buf, NULL) == v)
			break;
	}
	return buf;
}
