/* ftanalyze optimum: the global maximum of a measure, or every local one. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"
#include "columns.h"
#include "ftanalyze/diag.h"
#include "ftanalyze/optimum.h"
#include "ftanalyze/regions.h"

void cmd_optimum_usage(FILE *f)
{
	fputs("usage: ftanalyze [ROBOT OPTIONS] optimum [OPTIONS]\n\n"
	      "The global maximum of a measure over c-space, or with --local every local\n"
	      "maximum: a grid scan, each grid peak refined by Nelder-Mead (GSL), checked to\n"
	      "be a true maximum, duplicates merged, mirror images (-theta2, ..) paired.\n\n"
	      "  -m, --measure M       the measure to maximize (default kfm)\n"
	      "  -k, --failures K      K joints locked at once for fault measures (default 1)\n"
	      "  -l, --local           every local maximum, best first\n"
	      "  -S, --scan P          grid points per angle (default 360 for 3 links)\n"
	      "  -d, --draw FILE       the arm at each maximum printed: joint positions for gnuplot\n", f);
	cli_table_options_usage(f, 15, true);
}

static void print_ties(FILE *f, const ft_peak *pk, const ft_eval *e, int k)
{
	if (pk->nties == 0) {
		fputc('-', f);
		return;
	}
	for (int t = 0; t < pk->nties; t++) {
		const int *j = ft_measure_eval_subset(e, pk->ties[t]);
		if (t)
			fputc('/', f);
		for (int q = 0; q < k; q++)
			fprintf(f, q ? "+%d" : "%d", j[q] + 1);
	}
}

static int draw(const char *path, const ft_chain *c, const ft_peaks *pk, int shown,
                ft_measure_id m, const cli_cols *cols)
{
	cli_out out;
	FILE *f = cli_out_open(&out, path);
	double scale = cols->radians ? 1 : 180 / FT_PI;

	if (!f)
		return EXIT_DATA;
	fprintf(f, "# ftanalyze %s optimum --draw: the arm at each maximum of %s, joint positions "
	        "(m) from the base; one block per maximum, two blank lines between\n",
	        FTANALYZE_VERSION, ft_measure_name(m));
	for (int q = 0; q < shown; q++) {
		double pos[2 * FT_MAX_LINKS + 2];
		ft_chain_positions(c, pk->peak[q].theta, pos, NULL);
		fprintf(f, "%s# rank %d: %s = %.*g at", q ? "\n\n" : "", q + 1, ft_measure_name(m),
		        cols->precision, pk->peak[q].value);
		for (int i = 0; i < c->n; i++)
			fprintf(f, " %.6g", pk->peak[q].theta[i] * scale);
		fputc('\n', f);
		for (int i = 0; i <= c->n; i++)
			fprintf(f, "%.17g %.17g\n", pos[2 * i], pos[2 * i + 1]);
	}
	return cli_out_close(&out, 0);
}

/* The '#' lines of the table. */
static void write_header(FILE *f, const cli_cols *cols, const ft_chain *chain, const ft_peaks *pk, long P,
                         bool local)
{
	ft_measure_id m = cols->measure[0];
	char sep = cli_cols_sep(cols);

	cli_cols_provenance(f, "optimum", cols, chain);
	fprintf(f, "# maxima of %s: grid of %ld points per angle over theta2..theta%d, %d grid "
	        "peaks refined by Nelder-Mead, %d true local maxima%s", ft_measure_name(m), P,
	        chain->n, pk->candidates, pk->count, pk->dropped ? "" : "\n");
	if (pk->dropped)
		fprintf(f, " (%d refinements dropped: no true maximum reached)\n", pk->dropped);
	fprintf(f, "# %s; theta1 = 0 (no measure depends on it); ties: the locked joints within "
	        "1e-7 of the minimum; mirror: the rank of (-theta2, ..); region: kfm/dfm region "
	        "(ftanalyze regions)\n", local ? "every local maximum, best first" : "the global maximum");
	if (cols->format != CLI_CSV)
		fputs("# ", f);
	fprintf(f, "rank%c%s", sep, ft_measure_name(m));
	for (int i = 0; i < chain->n; i++)
		fprintf(f, "%ctheta%d", sep, i + 1);
	fprintf(f, "%cr%cties%cmirror%cregion\n", sep, sep, sep, sep);
}

/* Row q: rank, value, angles, radius, ties, mirror, region. */
static void write_peak(FILE *f, const cli_cols *cols, const ft_chain *chain, const ft_peaks *pk, int q,
                       const ft_eval *e, const ft_regions *reg)
{
	const ft_peak *p = &pk->peak[q];
	double x[2], scale = cols->radians ? 1 : 180 / FT_PI;
	char sep = cli_cols_sep(cols), num[32];

	fprintf(f, "%d", q + 1);
	cli_cols_number(num, cols, p->value);
	fprintf(f, "%c%s", sep, num);
	for (int i = 0; i < chain->n; i++) {
		cli_cols_number(num, cols, p->theta[i] * scale);
		fprintf(f, "%c%s", sep, num);
	}
	ft_chain_end(chain, p->theta, x);
	cli_cols_number(num, cols, hypot(x[0], x[1]));
	fprintf(f, "%c%s%c", sep, num, sep);
	print_ties(f, p, e, cols->k);
	if (p->mirror == q)
		fprintf(f, "%cself", sep);
	else if (p->mirror >= 0)
		fprintf(f, "%c%d", sep, p->mirror + 1);
	else
		fprintf(f, "%c-", sep);
	int id = reg ? ft_regions_locate(reg, p->theta[1], p->theta[2]) : 0;
	if (id)
		fprintf(f, "%c%d\n", sep, id);
	else
		fprintf(f, "%c-\n", sep);
}

struct opts {
	cli_cols cols;
	bool local;
	long scan;
	const char *drawing;
};

static int take(void *ctx, int opt, const char *arg)
{
	struct opts *o = ctx;

	switch (opt) {
	case 'l': o->local = true; return 0;
	case 'S': return cli_parse_int("--scan", arg, 4, 100000, &o->scan) ? EXIT_USAGE : 0;
	case 'd': o->drawing = arg; return 0;
	default: return cli_measure_option(&o->cols, opt, arg);
	}
}

int cmd_optimum(int argc, char **argv, cli_robot *robot)
{
	static const struct option lo[] = {
		CLI_ROBOT_OPTIONS,
		{"measure", required_argument, NULL, 'm'},
		{"failures", required_argument, NULL, 'k'},
		{"local", no_argument, NULL, 'l'},
		{"scan", required_argument, NULL, 'S'},
		{"draw", required_argument, NULL, 'd'},
		CLI_OPT_RADIANS, CLI_OPT_PRECISION, CLI_OPT_FORMAT, CLI_OPT_OUTPUT, CLI_OPT_NO_HEADER, CLI_OPT_LAPACK, CLI_OPT_END,
	};
	static const cli_command cmd = {"optimum", ":m:k:lS:d:rP:f:o:h", lo, cmd_optimum_usage, false, NULL};
	struct opts o = {0};
	int rc;
	ft_chain chain;
	ft_peaks pk;
	double bad[FT_MAX_LINKS];

	cli_cols_init(&o.cols, "kfm", 15, true);
	if ((rc = cli_options(argc, argv, &cmd, robot, take, &o, &o.cols)) != CLI_GO_ON)
		return rc;
	cli_cols cols = o.cols;
	bool local = o.local;
	long scan = o.scan;
	const char *output = o.cols.output, *drawing = o.drawing;
	if (cols.nmeasures != 1) {              /* --measure all */
		ft_error("--measure: one measure at a time");
		return EXIT_USAGE;
	}
	if ((rc = cli_load_robot(robot, &chain)) || (rc = cli_cols_check(&cols, &chain)))
		return rc;
	int d = chain.n - 1;
	long P = scan ? scan : ft_optimum_scan_default(d);
	if (pow((double)P, d) > 2e8) {
		ft_error("--scan: %ld points per angle over %d angles is %.3g grid points; the limit is 2e8",
		         P, d, pow((double)P, d));
		return EXIT_USAGE;
	}
	ft_measure_id m = cols.measure[0];
	ft_status st = ft_optimum_find(&chain, m, cols.k, P, cols.lapack, &pk, bad);
	if (st != FT_OK)
		return cli_eval_failed(NULL, 0, "", st, NULL, chain.n);
	if (pk.count == 0) {
		ft_optimum_peaks_free(&pk);
		ft_error("%s has no maximum above zero on a grid of %ld points per angle",
		         ft_measure_name(m), P);
		return EXIT_DATA;
	}
	ft_regions *reg = cols.k == 1 && chain.n == 3 ? ft_regions_arm(&chain) : NULL;
	ft_eval *e = cli_cols_eval(&cols, &chain);
	cli_out out;
	FILE *f = e ? cli_out_open(&out, output) : NULL;
	if (!f) {
		ft_regions_free(reg);
		ft_measure_eval_free(e);
		ft_optimum_peaks_free(&pk);
		return EXIT_DATA;
	}
	int shown = local ? pk.count : 1;
	if (cols.header)
		write_header(f, &cols, &chain, &pk, P, local);
	for (int q = 0; q < shown; q++)
		write_peak(f, &cols, &chain, &pk, q, e, reg);
	rc = cli_out_close(&out, 0);
	if (rc == 0 && drawing)
		rc = draw(drawing, &chain, &pk, shown, m, &cols);
	ft_regions_free(reg);
	ft_measure_eval_free(e);
	ft_optimum_peaks_free(&pk);
	return rc;
}
