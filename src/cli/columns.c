#define __STDC_WANT_IEC_60559_BFP_EXT__ 1
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"
#include "columns.h"
#include "number.h"
#include "ftanalyze/diag.h"
#include "ftanalyze/io.h"
#include "ftanalyze/linalg.h"


void cli_cols_init(cli_cols *c, const char *measures, int precision, bool one_measure)
{
	memset(c, 0, sizeof *c);
	c->k = 1;
	c->precision = precision;
	c->header = true;
	c->one_measure = one_measure;
	c->progress = -1;
	cli_cols_measures(c, measures);
}

int cli_cols_measures(cli_cols *c, const char *list)
{
	char buf[256], *tok[FT_NMEASURES + 1];
	int n;

	if (strlen(list) >= sizeof buf)
		return ft_error("--measures: longer than %zu characters", sizeof buf - 1);
	strcpy(buf, list);
	n = ft_split_fields(buf, tok, FT_NMEASURES + 1);
	if (n <= 0 || n > FT_NMEASURES)
		return ft_error("--measures: '%s' is not a list of measures", list);
	for (int i = 0; i < n && n > 1; i++)
		if (strcmp(tok[i], "all") == 0)
			return ft_error("--measures: 'all' stands alone (it is every measure but kdet, rfm, sfm, "
			                "sdfm and the expected ones)");
	c->nmeasures = 0;
	c->want = 0;
	if (n == 1 && strcmp(tok[0], "all") == 0) {
		/* not kdet, only defined for square failure Jacobians, nor rfm, nan
		 * at every singular configuration a grid holds (and 'all' meant
		 * these eight before rfm came), nor the free-swinging sfm and sdfm
		 * (the same eight still), nor the expected measures (likewise) */
		for (int m = 0; m < FT_NMEASURES; m++)
			if (m != FT_KDET && m != FT_RFM && m != FT_SFM && m != FT_SDFM && !ft_measure_expected(m)) {
				c->measure[c->nmeasures++] = m;
				c->want |= 1u << m;
			}
		return 0;
	}
	for (int i = 0; i < n; i++) {
		int m = ft_measure_lookup(tok[i]);
		if (m < 0)
			return ft_error("--measures: unknown measure '%s' (km, dm, kfm, dfm, manip, "
			                "dmanip, cond, dcond, kdet, rfm, sfm, sdfm, ekfm, edfm, erfm, esfm, esdfm "
			                "or all)", tok[i]);
		if (c->want & 1u << m)
			return ft_error("--measures: '%s' given twice", tok[i]);
		c->want |= 1u << m;
		c->measure[c->nmeasures++] = m;
	}
	return 0;
}

int cli_cols_format_name(cli_cols *c, const char *name, bool binary_ok)
{
	if (strcmp(name, "text") == 0)
		c->format = CLI_TEXT;
	else if (strcmp(name, "csv") == 0)
		c->format = CLI_CSV;
	else if (binary_ok && strcmp(name, "binary") == 0)
		c->format = CLI_BINARY;
	else
		return ft_error("--format: unknown format '%s' (%s)", name,
		                binary_ok ? "text, csv or binary" : "text or csv");
	return 0;
}

int cli_cols_check(const cli_cols *c, const ft_chain *chain)
{
	int n = chain->n;
	ft_eval_problem why;
	const char *no;

	if (c->lapack && !ft_linalg_lapack(&no)) {
		ft_error("--lapack: LAPACK cannot be loaded: %s", no);
		return EXIT_DATA;
	}
	if (ft_measure_eval_check(chain, c->k, c->want, &why) == FT_OK)
		return 0;
	switch (why) {
	case FT_EVAL_K_RANGE:
		if (n == 2) {
			/* name the fault measures asked for: "kfm and dfm", "kdet" */
			char names[128] = "";
			int count = 0, total = 0;
			for (int m = 0; m < FT_NMEASURES; m++)
				total += (c->want >> m & 1) && ft_measure_subsets(m);
			for (int m = 0; m < FT_NMEASURES; m++)
				if ((c->want >> m & 1) && ft_measure_subsets(m)) {
					size_t w = strlen(names);
					snprintf(names + w, sizeof names - w, "%s%s", count == 0 ? "" :
					         count == total - 1 ? " and " : ", ", ft_measure_name(m));
					count++;
				}
			ft_error("%s need%s a redundant arm of 3 or more joints; this robot has 2 "
			         "(--measures km,dm,manip,dmanip,cond,dcond work)", names, total == 1 ? "s" : "");
		} else
			ft_error("--failures: %d locked joint%s leave%s fewer than 2 of the %d joints "
			         "(at most %d for this robot)", c->k, c->k == 1 ? "" : "s",
			         c->k == 1 ? "s" : "", n, n - 2);
		return EXIT_USAGE;
	case FT_EVAL_KDET_SQUARE:
		ft_error("kdet needs square failure Jacobians: %d locked joint%s of %d leave%s %d, not 2 "
		         "(use --failures %d)", c->k, c->k == 1 ? "" : "s", n, c->k == 1 ? "s" : "",
		         n - c->k, n - 2);
		return EXIT_USAGE;
	case FT_EVAL_SUBSETS:
		ft_error("--failures: C(%d, %d) locked-joint subsets exceed the limit of %ld",
		         n, c->k, FT_MAX_SUBSETS);
		return EXIT_USAGE;
	case FT_EVAL_MASSLESS:
		for (int i = 0; i < c->nmeasures; i++)
			if (ft_measure_dynamic(c->measure[i]))
				return ft_error_at(chain->name, 0, "link %d has neither mass nor inertia, so the "
				                   "inertia matrix is singular and %s is undefined", n,
				                   ft_measure_name(c->measure[i])), EXIT_DATA;
		break;
	case FT_EVAL_IMPOSSIBLE:
		for (int i = 0; i < c->nmeasures; i++)
			if (ft_measure_expected(c->measure[i]))
				return (c->k == 1 ? ft_error_at(chain->name, 0, "every failure probability is 0: no joint "
				                                "can fail, so %s is undefined", ft_measure_name(c->measure[i]))
				        : ft_error_at(chain->name, 0, "no %d joints can fail together with these failure "
				                      "probabilities (fewer than %d with p > 0, or more than %d with p = 1), "
				                      "so %s is undefined", c->k, c->k, c->k, ft_measure_name(c->measure[i]))),
				       EXIT_DATA;
		break;
	}
	return EXIT_DATA;
}

ft_eval *cli_cols_eval(const cli_cols *c, const ft_chain *chain)
{
	ft_eval *e;
	ft_status st = ft_measure_eval_create(chain, c->k, c->want, &e);

	if (st != FT_OK) {
		ft_error("%s", ft_strerror(st));
		return NULL;
	}
	ft_measure_eval_set_lapack(e, c->lapack);
	return e;
}

char cli_cols_sep(const cli_cols *c)
{
	return c->format == CLI_CSV ? ',' : ' ';
}

void cli_cols_provenance(FILE *f, const char *cmd, const cli_cols *c, const ft_chain *chain)
{
	fprintf(f, "# ftanalyze %s %s\n", FTANALYZE_VERSION, cmd);
	cli_print_robot_header(f, chain);
	fprintf(f, "# angles in %s; %d joint%s locked at once for fault-tolerance measures; %s\n",
	        c->radians ? "radians" : "degrees", c->k, c->k == 1 ? "" : "s",
	        c->lapack ? "LAPACK path" : "fast path");
	if (c->want & 1u << FT_RFM)
		fprintf(f, "# rfm is at most sqrt(C(%d, %d) / C(%d, %d)) = %.*g for %d joints and %d locked, and nan "
		        "where J is singular; near there it loses accuracy as km falls: print km beside it\n",
		        chain->n - 2, c->k, chain->n, c->k, c->precision, ft_measure_rfm_bound(chain->n, c->k),
		        chain->n, c->k);
	if (ft_chain_limited(chain))
		fputs("# joint limits in force: a configuration outside them has every measure nan (and worst subset -)\n",
		      f);
}

static void subset_name(FILE *f, const char *measure, const ft_eval *e, int s, int k)
{
	const int *j = ft_measure_eval_subset(e, s);

	fputs(measure, f);
	for (int i = 0; i < k; i++)
		fprintf(f, "_%d", j[i] + 1);
}

static bool expanded(const cli_cols *c, int m)
{
	return c->per_failure && ft_measure_fault(m);
}

void cli_cols_names(FILE *f, const cli_cols *c, const ft_eval *e)
{
	char sep = cli_cols_sep(c);

	if (c->end)
		fprintf(f, "%cx%cy%cr", sep, sep, sep);
	for (int i = 0; i < c->nmeasures; i++) {
		int m = c->measure[i];
		fprintf(f, "%c%s", sep, ft_measure_name(m));
		if (expanded(c, m)) {
			for (int s = 0; s < ft_measure_eval_nsubsets(e); s++) {
				fputc(sep, f);
				subset_name(f, ft_measure_name(m), e, s, c->k);
			}
			fprintf(f, "%c%s_worst", sep, ft_measure_name(m));
		}
	}
}

int cli_cols_count(const cli_cols *c, const ft_eval *e)
{
	int n = c->end ? 3 : 0;

	for (int i = 0; i < c->nmeasures; i++)
		n += 1 + (expanded(c, c->measure[i]) ? ft_measure_eval_nsubsets(e) + 1 : 0);
	return n;
}

size_t cli_cols_text_max(const cli_cols *c, const ft_eval *e)
{
	/* %.17g takes at most 24 characters; a worst subset 3 per joint; the
	 * last number's scratch (cli_number_g_room) */
	return (size_t)cli_cols_count(c, e) * (26 + 3 * (size_t)c->k) + 1 + CLI_NUMBER_ROOM;
}

size_t cli_cols_number(char *buf, const cli_cols *c, double v)
{
	return cli_number_g(buf, v + 0.0, c->precision);       /* + 0.0: no "-0" */
}

/* A separator and a number, with room for cli_number_g_room's scratch
 * (cli_cols_text_max). */
static char *put(char *p, const cli_cols *c, char sep, double v)
{
	*p++ = sep;
	return p + cli_number_g_room(p, v + 0.0, c->precision);
}

size_t cli_cols_text(char *buf, const cli_cols *c, const ft_eval *e, const double x[2],
                     const ft_result *r)
{
	char sep = cli_cols_sep(c), *p = buf;

	if (c->end) {
		p += cli_number_g_pair(p, sep, x[0] + 0.0, x[1] + 0.0, c->precision);
		p = put(p, c, sep, hypot(x[0], x[1]));
	}
	for (int i = 0; i < c->nmeasures; i++) {
		int m = c->measure[i];
		if (i + 1 < c->nmeasures && !expanded(c, m) && !expanded(c, c->measure[i + 1])) {
			/* two plain columns at once (+ 0.0: no "-0") */
			p += cli_number_g_pair(p, sep, r->value[m] + 0.0, r->value[c->measure[i + 1]] + 0.0,
			                       c->precision);
			i++;
			continue;
		}
		p = put(p, c, sep, r->value[m]);
		if (expanded(c, m)) {
			for (int s = 0; s < ft_measure_eval_nsubsets(e); s++)
				p = put(p, c, sep, r->each[m][s]);
			*p++ = sep;
			if (r->worst[m] < 0)    /* outside the joint limits: no worst subset */
				*p++ = '-';
			for (int q = 0; r->worst[m] >= 0 && q < c->k; q++)
				p += sprintf(p, q ? "+%d" : "%d", ft_measure_eval_subset(e, r->worst[m])[q] + 1);
		}
	}
	*p = '\0';
	return (size_t)(p - buf);
}

void cli_cols_values(double *out, const cli_cols *c, const ft_eval *e, const double x[2],
                     const ft_result *r)
{
	if (c->end) {
		*out++ = x[0];
		*out++ = x[1];
		*out++ = hypot(x[0], x[1]);
	}
	for (int i = 0; i < c->nmeasures; i++) {
		int m = c->measure[i];
		*out++ = r->value[m];
		if (expanded(c, m)) {
			for (int s = 0; s < ft_measure_eval_nsubsets(e); s++)
				*out++ = r->each[m][s];
			*out++ = r->worst[m] >= 0 ? r->worst[m] + 1 : NAN;
		}
	}
}

int cli_eval_failed(const char *where, long line, const char *what, ft_status st,
                    const ft_result *r, int n)
{
	if (st == FT_EINERTIA && r && r->bad_joint > 0) {
		char links[32];
		snprintf(links, sizeof links, r->bad_joint < n ? "links %d to %d" : "link %d",
		         r->bad_joint, n);
		ft_error_at(where, line, "%sinertia matrix singular at this configuration (its leading "
		            "minor of order %d vanishes to working precision): check the masses and "
		            "inertias of %s", what, r->bad_joint, links);
	} else if (st == FT_ERANGE) {
		ft_error_at(where, line, "%sa measure is beyond the range of a double for this robot: "
		            "give its lengths and masses in other units", what);
	} else if (st == FT_EINERTIA) {
		ft_error_at(where, line, "%sinertia matrix singular at some configuration: check the masses "
		            "and inertias", what);
	} else {
		ft_error_at(where, line, "%s%s", what, ft_strerror(st));
	}
	return EXIT_DATA;
}

FILE *cli_cols_open(cli_out *o, const cli_cols *c)
{
	if (c->format == CLI_CSV)
		return cli_out_open_csv(o, c->output, c->provenance);
	return cli_out_open(o, c->output);
}

int cli_cols_check_provenance(const cli_cols *c)
{
	if (!c->provenance)
		return 0;
	if (c->format != CLI_CSV)
		ft_error("--provenance: only with --format csv (text keeps its '#' lines)");
	else if (!c->header)
		ft_error("--provenance: not with --no-header, which writes no '#' lines");
	else if (cli_same_output(c->output, c->provenance))
		ft_error("--provenance and --output name the same file");
	else
		return 0;
	return EXIT_USAGE;
}

int cli_cols_side_output(const cli_cols *c, const char *opt, const char *path)
{
	const char *which;

	if (!path)
		return 0;
	if (cli_same_output(c->output, path))
		which = "-o";
	else if (c->provenance && cli_same_output(c->provenance, path))
		which = "--provenance";
	else
		return 0;
	ft_error("%s: '%s' is also %s's file: each output needs its own", opt, path, which);
	return EXIT_USAGE;
}

void cli_table_options_usage(FILE *f, int precision, bool lapack)
{
	fprintf(f, "  -r, --radians         angles in radians (default degrees)\n"
	        "  -P, --precision N     significant digits, 1 to 17 (default %d)\n"
	        "  -f, --format FMT      text (default) or csv\n"
	        "  -o, --output FILE     write to FILE, whole or not at all\n"
	        CLI_PROVENANCE_USAGE
	        "      --no-header       omit the '#' header lines (and the csv column names)\n", precision);
	if (lapack)
		fputs("      --lapack          LAPACK for every matrix instead of the fast path\n", f);
	fputs("  -h, --help            this help\n", f);
}

void cli_measure_options_usage(FILE *f)
{
	fputs("  -m, --measures LIST   measures to print (default km,dm,kfm,dfm; 'all', alone, for\n"
	      "                        every one but kdet, rfm, sfm and sdfm, nor the expected\n"
	      "                        ones e.., weighed by the failure probabilities):\n", f);
	for (int i = 0; i < FT_NMEASURES; i++)
		fprintf(f, "                          %-7s %s\n", ft_measure_name(i), ft_measure_title(i));
	fputs("  -k, --failures K      K joints locked at once for the fault measures (default 1)\n"
	      "  -p, --per-failure     also each locked subset's value and the worst subset\n"
	      "  -e, --end-effector    also the end-effector position x, y and radius r (m)\n"
	      "  -r, --radians         angles in radians (default degrees)\n"
	      "  -P, --precision N     significant digits, 1 to 17 (default 10)\n"
	      "      --no-header       omit the '#' header lines (and the csv column names)\n"
	      "      --lapack          LAPACK (dgesvd, dpotrf) for every matrix instead of the fast path\n", f);
}

/* --measure M: exactly one measure.  Returns 0 or -1 after a message. */
static int cli_one_measure(struct cli_cols *c, const char *arg)
{
	if (strchr(arg, ','))
		return ft_error("--measure: one measure at a time ('%s')", arg);
	return cli_cols_measures(c, arg);
}

int cli_measure_option(cli_cols *c, int opt, const char *arg)
{
	long v;

	switch (opt) {
	case 'm': return (c->one_measure ? cli_one_measure(c, arg) : cli_cols_measures(c, arg)) ? EXIT_USAGE : 0;
	case 'o': c->output = arg; return 0;
	case OPT_PROVENANCE: c->provenance = arg; return 0;
	case 'f': return cli_cols_format_name(c, arg, c->binary_ok) ? EXIT_USAGE : 0;
	case 'k':
		if (cli_parse_int("--failures", arg, 1, FT_MAX_LINKS - 2, &v))
			return EXIT_USAGE;
		c->k = (int)v;
		return 0;
	case 'P':
		if (cli_parse_int("--precision", arg, 1, 17, &v))
			return EXIT_USAGE;
		c->precision = (int)v;
		return 0;
	case 'p': c->per_failure = true; return 0;
	case 'e': c->end = true; return 0;
	case 'r': c->radians = true; return 0;
	case OPT_NO_HEADER: c->header = false; return 0;
	case OPT_LAPACK: c->lapack = true; return 0;
	}
	return -1;
}

