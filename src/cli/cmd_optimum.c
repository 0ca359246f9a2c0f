/* ftanalyze optimum: the global maximum of a measure, or every local one. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"
#include "columns.h"
#include "ftanalyze/diag.h"
#include "ftanalyze/io.h"
#include "ftanalyze/manifold.h"
#include "ftanalyze/optimum.h"
#include "ftanalyze/selfmotion.h"
#include "ftanalyze/regions.h"
#include "ftanalyze/sweep.h"

void cmd_optimum_usage(FILE *f)
{
	fputs("usage: ftanalyze [ROBOT OPTIONS] optimum [OPTIONS]\n\n"
	      "The global maximum of a measure over c-space, or with --local every local\n"
	      "maximum.  Up to 4 links a grid scan, each grid peak refined; beyond, a Sobol\n"
	      "multistart, the best starts refined.  Refined by Nelder-Mead (GSL) and, beyond\n"
	      "3 links, epsilon-steepest ascent; each checked first-order stationary,\n"
	      "duplicates merged, mirror images (-theta2, ..) paired.\n\n"
	      "  -m, --measure M       the measure to maximize (default kfm)\n"
	      "  -k, --failures K      K joints locked at once for fault measures (default 1)\n"
	      "  -l, --local           every local maximum, best first\n"
	      "  -S, --scan P          the grid, P points per angle (default 360 for 3 links)\n"
	      "      --point X,Y       the maxima on the self-motion manifold of the end effector\n"
	      "                        at (X, Y), any n >= 3: a Sobol multistart over the manifold\n"
	      "      --radius R        the same anywhere at distance R (the end effector at (R, 0))\n"
	      "      --starts N        Sobol starts: over c-space the multistart (default 32768\n"
	      "                        from 5 links); with --point or --radius (default 4096 (n - 2),\n"
	      "                        at most 32768)\n"
	      "  -T, --threads N       threads refining (default: every processor)\n"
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

/* The bound column: the joints at a limit (optimum.h, at_lo and at_hi). */
static void print_bound(FILE *f, char sep, const ft_peak *pk, int n)
{
	bool any = false;

	fputc(sep, f);
	for (int i = 0; i < n; i++)
		if ((pk->at_lo | pk->at_hi) >> i & 1) {
			fprintf(f, "%s%d%c", any ? "/" : "", i + 1, pk->at_lo >> i & 1 ? '-' : '+');
			any = true;
		}
	if (!any)
		fputc('-', f);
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

/* The column names. */
static void write_names(FILE *f, const cli_cols *cols, const ft_chain *chain)
{
	char sep = cli_cols_sep(cols);

	if (cols->format != CLI_CSV)
		fputs("# ", f);
	fprintf(f, "rank%c%s", sep, ft_measure_name(cols->measure[0]));
	for (int i = 0; i < chain->n; i++)
		fprintf(f, "%ctheta%d", sep, i + 1);
	fprintf(f, "%cr%cties%cmirror%cregion", sep, sep, sep, sep);
	if (ft_chain_limited(chain))
		fprintf(f, "%cbound", sep);
	fputc('\n', f);
}

/* The header's last lines: what the table holds (what: after the search's
 * name), the meaning of ties, mirror (image: the mirror configuration;
 * note: said after its rank with --local) and region, the column names. */
static void write_legend(FILE *f, const cli_cols *cols, const ft_chain *chain, bool local, const char *what,
                         const char *image, const char *note)
{
	ft_measure_id m = cols->measure[0];
	/* the free-swinging measures' joints fail free, not locked */
	fprintf(f, "# %s%s; ties: the %s joints within 1e-7 of the minimum; mirror: ",
	        local ? "every local maximum, best first" : "the global maximum", what,
	        m == FT_SFM || m == FT_SDFM ? "failed" : "locked");
	if (local)
		fprintf(f, "the rank of %s, %s", image, note);
	else
		fprintf(f, "yes if %s is an equal maximum, self if it is the maximum itself", image);
	fputs("; region: kfm/dfm region (ftanalyze regions)", f);
	if (ft_chain_limited(chain))
		fputs("; bound: the joints at a limit, 2- at its lower, 3+ at its upper, - none (a maximum "
		      "within the limits, constrained where some are: the measure's derivative points out of "
		      "the limits there)", f);
	fputc('\n', f);
	write_names(f, cols, chain);
}

/* The '#' lines of a table of maxima on the manifold of the point at. */
static void write_header_manifold(FILE *f, const cli_cols *cols, const ft_chain *chain,
                                  const ft_manifold_peaks *mp, bool local, const double *at)
{
	ft_measure_id m = cols->measure[0];
	char a[32], b[32], over[32];

	cli_cols_provenance(f, "optimum", cols, chain);
	if (chain->n == 3)
		snprintf(over, sizeof over, "theta1");
	else
		snprintf(over, sizeof over, "theta1..theta%d", chain->n - 2);
	fprintf(f, "# maxima of %s on the self-motion manifold of the end effector at (%s, %s): %ld Sobol "
	        "starts over %s on both elbows, %ld on the manifold, %d local searches, %d of them reaching the "
	        "best value (within 1e-9 relative), %d local maxima", ft_measure_name(m), cli_shortest(a, at[0]),
	        cli_shortest(b, at[1]), mp->starts, over, mp->feasible, mp->searches, mp->reached, mp->count);
	if (mp->dropped)
		fprintf(f, " (%d searches dropped: no stationary point reached)", mp->dropped);
	fputc('\n', f);
	if (ft_chain_limited(chain) && mp->unconstrained)
		fputs("# joint limits in force: the search above ran without them, and its best maximum is inside "
		      "them; only the maxima inside them are kept\n", f);
	else if (ft_chain_limited(chain))
		fputs("# joint limits in force: starts and searches inside them only, the starts outside not counted "
		      "as on the manifold; a joint that reaches a bound is held there and the search goes on over the "
		      "others (constrained maxima: the derivative points out of the limits)\n", f);
	write_legend(f, cols, chain, local, " (ftanalyze(1), OPTIMA ON A MANIFOLD); r: the distance of the end effector",
	             "(2 phi - theta1, -theta2, ..)", "phi the point's angle");
}

/* The '#' lines of the table. */
static void write_header(FILE *f, const cli_cols *cols, const ft_chain *chain, const ft_peaks *pk, long P,
                         bool local)
{
	ft_measure_id m = cols->measure[0];

	cli_cols_provenance(f, "optimum", cols, chain);
	if (P)
		fprintf(f, "# maxima of %s: grid of %ld points per angle over theta2..theta%d, %d grid "
		        "peaks refined by Nelder-Mead%s, %d true local maxima", ft_measure_name(m), P,
		        chain->n, pk->candidates, chain->n > 3 ? " and epsilon-steepest ascent" : "", pk->count);
	else
		fprintf(f, "# maxima of %s: %ld Sobol starts over theta2..theta%d, %d refined by "
		        "Nelder-Mead and epsilon-steepest ascent, %d of them to the end, %d of those reaching "
		        "the best value (within 1e-9 relative), %d true local maxima", ft_measure_name(m),
		        pk->starts, chain->n, pk->candidates, pk->finished, pk->reached, pk->count);
	if (pk->dropped)
		fprintf(f, " (%d refinements dropped: no true maximum reached)", pk->dropped);
	fputc('\n', f);
	if (ft_chain_limited(chain)) {
		fprintf(f, "# joint limits in force: only maxima inside them, %d of the above", pk->inside);
		if (pk->boxed)
			fprintf(f, ", and the same search within the limits (theta = mid + half sin y on each limited "
			        "joint): %d points refined, %d dropped (no constrained maximum reached)",
			        pk->box_candidates, pk->box_dropped);
		else
			fputs(" (the global maximum without limits is inside them)", f);
		fputc('\n', f);
	}
	write_legend(f, cols, chain, local, chain->limited[0] && !ft_chain_joint_within(chain, 0, 0)
	             ? "; theta1 the middle of its limits (no measure depends on it)"
	             : "; theta1 = 0 (no measure depends on it)", "(-theta2, ..)",
	             "self if it is the maximum itself");
}

/* Row q: rank, value, angles, radius, ties, mirror, region. */
static void write_peak(FILE *f, const cli_cols *cols, const ft_chain *chain, const ft_peaks *pk, int q,
                       bool local, const ft_eval *e, const ft_regions *reg)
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
	/* without --local the mirror's rank may not be printed: whether it is
	 * an equal maximum (it is one by symmetry, so '-' is rare) */
	if (p->mirror == q)
		fprintf(f, "%cself", sep);
	else if (p->mirror >= 0 && local)
		fprintf(f, "%c%d", sep, p->mirror + 1);
	else if (p->mirror >= 0 && fabs(pk->peak[p->mirror].value - p->value) <= 1e-9 * fabs(p->value))
		fprintf(f, "%cyes", sep);
	else
		fprintf(f, "%c-", sep);
	int id = reg ? ft_regions_locate(reg, p->theta[1], p->theta[2]) : 0;
	if (id)
		fprintf(f, "%c%d", sep, id);
	else
		fprintf(f, "%c-", sep);
	if (ft_chain_limited(chain))
		print_bound(f, sep, p, chain->n);
	fputc('\n', f);
}

enum { OPT_POINT = OPT_CMD_FIRST, OPT_RADIUS, OPT_STARTS };

struct opts {
	cli_cols cols;
	bool local;
	int where;              /* OPT_POINT, OPT_RADIUS or 0 (c-space) */
	double pt[2];
	long starts;
	long scan, threads;
	const char *drawing;
};

static int take(void *ctx, int opt, const char *arg)
{
	struct opts *o = ctx;

	switch (opt) {
	case 'l': o->local = true; return 0;
	case 'S': return cli_parse_int("--scan", arg, 4, 100000, &o->scan) ? EXIT_USAGE : 0;
	case 'd': o->drawing = arg; return 0;
	case OPT_POINT: {
		int v = ft_parse_list(arg, o->pt, 3, "--point");
		if (v != 2) {
			if (v >= 0)     /* else ft_parse_list said why */
				ft_error("--point: '%s' is not X,Y", arg);
			return EXIT_USAGE;
		}
		o->where = opt;
		return 0;
	}
	case OPT_RADIUS:
		if (ft_parse_number(arg, &o->pt[0]) || !(o->pt[0] >= 0) || !isfinite(o->pt[0])) {
			ft_error("--radius: '%s' is not a distance (a finite number, at least 0)", arg);
			return EXIT_USAGE;
		}
		o->pt[1] = 0;
		o->where = opt;
		return 0;
	case OPT_STARTS: return cli_parse_int("--starts", arg, 1, 10000000, &o->starts) ? EXIT_USAGE : 0;
	case 'T': return cli_parse_int("--threads", arg, 1, FT_OPTIMUM_MAX_THREADS, &o->threads) ? EXIT_USAGE : 0;
	default: return cli_measure_option(&o->cols, opt, arg);
	}
}

/* The table of pk (the best maximum, every one with --local) to --output,
 * its header that of the manifold search mp (at its point) or, with mp
 * NULL, of the grid of P points per angle; then --draw.  e evaluates the
 * ties.  0 or the exit status. */
static int report(const struct opts *o, const cli_cols *cols, const ft_chain *chain, const ft_peaks *pk,
                  const ft_eval *e, const ft_manifold_peaks *mp, long P)
{
	ft_regions *reg = cols->k == 1 && chain->n == 3 ? ft_regions_arm(chain) : NULL;
	cli_out out;
	FILE *f = cli_cols_open(&out, cols);
	int rc = EXIT_DATA;

	if (f) {
		int shown = o->local ? pk->count : 1;
		if (cols->header && mp)
			write_header_manifold(f, cols, chain, mp, o->local, o->pt);
		else if (cols->header)
			write_header(f, cols, chain, pk, P, o->local);
		for (int q = 0; q < shown; q++)
			write_peak(f, cols, chain, pk, q, o->local, e, reg);
		rc = cli_out_close(&out, 0);
		if (rc == 0 && o->drawing)
			rc = draw(o->drawing, chain, pk, shown, cols->measure[0], cols);
	}
	ft_regions_free(reg);
	return rc;
}

/* --point and --radius: the maxima on the self-motion manifold
 * (ft_manifold_maxima), as the c-space table.  0 or the exit status, after
 * a message. */
static int on_manifold(const struct opts *o, const cli_cols *cols, const ft_chain *chain)
{
	const char *name = o->where == OPT_POINT ? "--point" : "--radius";
	double rmin, rmax, r = hypot(o->pt[0], o->pt[1]);
	char a[32], b[32], c[32];
	int rc = EXIT_DATA;

	if (chain->n < 3) {
		ft_error("%s: a robot of %d links has no redundancy: its configurations at a point are two elbows, "
		         "not a manifold to optimize over", name, chain->n);
		return EXIT_USAGE;
	}
	if (o->scan) {
		ft_error("%s: --scan is for the c-space grid; on a manifold the search is set by --starts", name);
		return EXIT_USAGE;
	}
	ft_selfmotion_workspace(chain, &rmin, &rmax);
	if (!(r >= rmin && r <= rmax)) {
		ft_error("%s: the end effector at %s m from the base is out of the workspace of this arm (radii %s to %s)",
		         name, cli_shortest(a, r), cli_shortest(b, rmin), cli_shortest(c, rmax));
		return EXIT_USAGE;
	}
	ft_eval *e = cli_cols_eval(cols, chain);
	if (!e)
		return EXIT_DATA;
	ft_manifold_opts mo = {o->starts, o->local};
	ft_manifold_peaks mp;
	ft_measure_id m = cols->measure[0];
	ft_status st = ft_manifold_maxima(e, m, o->pt, &mo, &mp);
	if (st != FT_OK) {
		ft_measure_eval_free(e);
		return cli_eval_failed(NULL, 0, "", st, NULL, chain->n);
	}
	if (mp.count == 0 && ft_chain_limited(chain) && mp.feasible == 0)
		ft_error("%s: no configuration inside the joint limits on the manifold: none of %ld starts on it, "
		         "both elbows, is inside them", name, mp.starts);
	else if (mp.count == 0)
		ft_error("%s: %s has no maximum above zero on the manifold from %ld starts", name, ft_measure_name(m),
		         mp.starts);
	else
		rc = report(o, cols, chain, &(ft_peaks){.peak = mp.peak, .count = mp.count}, e, &mp, 0);
	ft_measure_eval_free(e);
	ft_manifold_peaks_free(&mp);
	return rc;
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
		{"point", required_argument, NULL, OPT_POINT},
		{"radius", required_argument, NULL, OPT_RADIUS},
		{"starts", required_argument, NULL, OPT_STARTS},
		{"threads", required_argument, NULL, 'T'},
		CLI_OPT_RADIANS, CLI_OPT_PRECISION, CLI_OPT_FORMAT, CLI_OPT_PROVENANCE, CLI_OPT_OUTPUT, CLI_OPT_NO_HEADER, CLI_OPT_LAPACK, CLI_OPT_END,
	};
	static const cli_command cmd = {"optimum", ":m:k:lS:T:d:rP:f:o:h", lo, cmd_optimum_usage, false, NULL};
	struct opts o = {0};
	int rc;
	ft_chain chain;
	ft_peaks pk;
	double bad[FT_MAX_LINKS];

	cli_cols_init(&o.cols, "kfm", 15, true);
	if ((rc = cli_options(argc, argv, &cmd, robot, take, &o, &o.cols)) != CLI_GO_ON)
		return rc;
	if ((rc = cli_cols_side_output(&o.cols, "--draw", o.drawing)))
		return rc;
	cli_cols cols = o.cols;
	long scan = o.scan;
	if (cols.nmeasures != 1) {              /* --measure all */
		ft_error("--measure: one measure at a time");
		return EXIT_USAGE;
	}
	if ((rc = cli_load_robot(robot, &chain)) || (rc = cli_cols_check(&cols, &chain)))
		return rc;
	int d = chain.n - 1;
	if (o.where)
		return on_manifold(&o, &cols, &chain);
	if (o.starts && scan) {
		ft_error("--scan and --starts: one search at a time (the grid or the multistart)");
		return EXIT_USAGE;
	}
	/* the grid up to FT_OPTIMUM_GRID_MAX angles (its results for 3-link
	 * arms are the paper's), the multistart beyond */
	long P = scan ? scan : !o.starts && d <= FT_OPTIMUM_GRID_MAX ? ft_optimum_scan_default(d) : 0;
	if (P && pow((double)P, d) > 2e8) {
		ft_error("--scan: %ld points per angle over %d angles is %.3g grid points; the limit is 2e8",
		         P, d, pow((double)P, d));
		return EXIT_USAGE;
	}
	ft_measure_id m = cols.measure[0];
	ft_optimum_opts opt = {P, P ? 0 : o.starts ? o.starts : ft_optimum_starts_default(d), o.local, cols.lapack,
	                       o.threads ? (int)o.threads : ft_sweep_processors()};
	ft_status st = ft_optimum_search(&chain, m, cols.k, &opt, &pk, bad);
	if (st != FT_OK)
		return cli_eval_failed(NULL, 0, "", st, NULL, chain.n);
	if (pk.count == 0) {
		ft_optimum_peaks_free(&pk);
		if (P)
			ft_error("%s has no maximum above zero on a grid of %ld points per angle",
			         ft_measure_name(m), P);
		else
			ft_error("%s has no maximum above zero from %ld starts", ft_measure_name(m), opt.starts);
		return EXIT_DATA;
	}
	ft_eval *e = cli_cols_eval(&cols, &chain);
	rc = e ? report(&o, &cols, &chain, &pk, e, NULL, P) : EXIT_DATA;
	ft_measure_eval_free(e);
	ft_optimum_peaks_free(&pk);
	return rc;
}
