/* ftanalyze regions: the singularity-bounded regions of c-space, for chains
 * whose failure Jacobians are square (n - k = 2). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"
#include "columns.h"
#include "ftanalyze/diag.h"
#include "ftanalyze/io.h"
#include "ftanalyze/regions.h"

void cmd_regions_usage(FILE *f)
{
	fputs("usage: ftanalyze [ROBOT OPTIONS] regions [OPTIONS]\n\n"
	      "Label the regions of the plane of two joints that the singular lines of the\n"
	      "failure Jacobians bound (where kfm and dfm are positive), on the torus, for\n"
	      "robots with n - 2 joints locked (square failure Jacobians: the 3-link arm).\n"
	      "Ids are 1.. by decreasing area, ties by the first point in scan order.  With\n"
	      "joint limits, only the points within them, joined within them.\n\n"
	      "  -m, --measure M       the fault-tolerance measure whose maximum each region\n"
	      "                        reports: kfm (default), dfm or kdet\n"
	      "  -a, --axes I,J        the two joints of the plane (default 2,3)\n"
	      "  -t, --at J=V,..       the angles of the other joints (default 0)\n"
	      "  -s, --step S          grid spacing in degrees, dividing 360 (default 1)\n"
	      "  -g, --grid FILE       also write the region id of every grid point (0: singular,\n"
	      "                        -1: outside the joint limits)\n"
	      "  -P, --precision N     significant digits, 1 to 17 (default 10)\n"
	      "  -f, --format FMT      text (default) or csv\n"
	      CLI_PROVENANCE_USAGE
	      "  -o, --output FILE     write the table to FILE, whole or not at all\n"
	      "      --no-header       omit the '#' header lines (and the csv column names)\n"
	      "  -h, --help            this help\n", f);
}

/* The options of a run. */
struct opts {
	cli_cols cols;
	int axis[2];
	bool given[FT_MAX_LINKS], axes_given;
	double at[FT_MAX_LINKS], step;
	const char *gridfile;
	bool mid_base;          /* theta1, fixed, at the middle of its limits (0 is outside them) */
};

static int take(void *ctx, int opt, const char *arg)
{
	struct opts *o = ctx;

	switch (opt) {
	case 'a':
		o->axes_given = true;
		return cli_parse_axes(arg, o->axis) ? EXIT_USAGE : 0;
	case 't': return cli_parse_at(arg, o->at, o->given) ? EXIT_USAGE : 0;
	case 's': {
		if (ft_parse_number(arg, &o->step) || !(o->step > 0) ||
		    fabs(360 / o->step - nearbyint(360 / o->step)) > 1e-9 * (360 / o->step)) {
			ft_error("--step: '%s' is not a positive step that divides 360", arg);
			return EXIT_USAGE;
		}
		if (360 / o->step > FT_REGIONS_MAX_POINTS) {
			char cnt[CLI_COUNT_MAX];
			ft_error("--step: %s asks for %s x %s points; the limit is %d per axis", arg,
			         cli_count(cnt, 360 / o->step), cnt, FT_REGIONS_MAX_POINTS);
			return EXIT_USAGE;
		}
		return 0;
	}
	case 'g': o->gridfile = arg; return 0;
	default: return cli_measure_option(&o->cols, opt, arg);
	}
}

static void progress(void *ctx, long done)
{
	cli_progress_step(ctx, done);
}

/* The checks of a run against its robot.  0 or the exit status after a
 * message. */
static int check_run(struct opts *o, const ft_chain *chain)
{
	if (!ft_measure_fault(o->cols.measure[0])) {
		ft_error("regions: --measure %s: regions are bounded by the singular failure Jacobians, so they report "
		         "a fault-tolerance measure (kfm, dfm or kdet)", ft_measure_name(o->cols.measure[0]));
		return EXIT_USAGE;
	}
	if (o->cols.measure[0] == FT_RFM) {
		ft_error("regions: --measure rfm: its region maxima lie where J itself is singular (rfm nan there, "
		         "near its bound at the regions' corners), not inside the regions; use kfm, dfm or kdet");
		return EXIT_USAGE;
	}
	if (o->cols.measure[0] == FT_SFM || o->cols.measure[0] == FT_SDFM) {
		/* the regions' boundaries are where a locked arm's FJ is singular;
		 * a free-swinging failure's are elsewhere */
		ft_error("regions: --measure %s: regions are bounded where the locked arms' Jacobians are singular, "
		         "not the free-swinging ones; use kfm, dfm or kdet", ft_measure_name(o->cols.measure[0]));
		return EXIT_USAGE;
	}
	if (chain->n < 3) {
		ft_error("regions need a redundant arm of 3 or more joints; this robot has %d", chain->n);
		return EXIT_USAGE;
	}
	if (!o->axes_given && chain->n != 3) {
		ft_error("regions: give --axes for a robot of %d joints (the regions lie in a plane of two)", chain->n);
		return EXIT_USAGE;
	}
	if (cli_check_grid_joints(chain, o->axis, o->given))
		return EXIT_USAGE;
	o->cols.k = chain->n - 2;       /* square failure Jacobians */
	return cli_cols_check(&o->cols, chain);
}

/* The fixed joints' angles against their limits: a given angle must be
 * within them, as must the default 0 of any joint but the first, which no
 * measure depends on and which, like optimum's, then takes the middle of
 * its limits.  0 or EXIT_USAGE after a message. */
static int check_fixed(struct opts *o, const ft_chain *chain)
{
	for (int j = 0; j < chain->n; j++) {
		if (j == o->axis[0] || j == o->axis[1] || ft_chain_joint_within(chain, j, ft_angle_from_deg(o->at[j])))
			continue;
		double lo = chain->lo[j] * (180 / FT_PI), hi = chain->hi[j] * (180 / FT_PI);
		if (o->given[j]) {
			ft_error("regions: --at: theta%d = %g is outside joint %d's limits (%g to %g degrees)", j + 1,
			         o->at[j], j + 1, lo, hi);
			return EXIT_USAGE;
		}
		if (j > 0) {
			ft_error("regions: theta%d is fixed at 0 (the default of --at), outside joint %d's limits (%g to %g "
			         "degrees): give --at %d=V within them", j + 1, j + 1, lo, hi, j + 1);
			return EXIT_USAGE;
		}
		o->at[j] = (lo + hi) / 2;
		o->mid_base = true;
	}
	return 0;
}

/* The header line of a robot with limits: the points within them, the
 * meaning of the bound column, the fixed joints' angles. */
static void write_limits(FILE *f, const struct opts *o, const ft_chain *chain, const ft_regions *g)
{
	long P = ft_regions_size(g);

	fprintf(f, "# within the limits: %ld of the %ld x %ld grid points within those of theta%d and "
	        "theta%d; a region is made of points within them, joined within them (fraction: of the "
	        "torus); its maximum is within them; bound: the joints of the maximum at a limit, %d- at its "
	        "lower, %d+ at its upper, - none", ft_regions_inside(g), P, P, o->axis[0] + 1, o->axis[1] + 1,
	        o->axis[0] + 1, o->axis[1] + 1);
	for (int j = 0, any = 0; j < chain->n; j++) {
		if (j == o->axis[0] || j == o->axis[1])
			continue;
		fprintf(f, "%s theta%d = %.10g", any++ ? "," : "; fixed:", j + 1, o->at[j]);
		if (j == 0 && o->mid_base)
			fputs(" (the middle of its limits; no measure depends on it)", f);
	}
	fputc('\n', f);
}

/* The bound column: the plane's joints at a limit, in joint order, as
 * optimum's. */
static void print_bound(FILE *f, char sep, const int *axis, const ft_region_max *mx)
{
	int first = axis[0] < axis[1] ? 0 : 1;
	bool any = false;

	fputc(sep, f);
	for (int q = 0; q < 2; q++) {
		int w = q ? 1 - first : first;
		if (mx->bound[w]) {
			fprintf(f, "%s%d%c", any ? "/" : "", axis[w] + 1, mx->bound[w] < 0 ? '-' : '+');
			any = true;
		}
	}
	if (!any)
		fputc('-', f);
}

/* The table: a row per region, its signs, its maximum and representative. */
static void write_table(FILE *f, const struct opts *o, const ft_chain *chain, const ft_regions *g,
                        const ft_eval *e, const ft_region_max *best)
{
	const cli_cols *cols = &o->cols;
	const int *axis = o->axis;
	int count = ft_regions_count(g), nf = ft_measure_eval_nsubsets(e);
	long P = ft_regions_size(g);
	char sep = cli_cols_sep(cols), num[32];

	if (cols->header) {
		cli_cols_provenance(f, "regions", cols, chain);
		fprintf(f, "# %d region%s bounded by the singular lines of the %d failure Jacobians, in the "
		        "plane of theta%d and theta%d on a periodic grid of %ld x %ld points (step %g degrees)\n",
		        count, count == 1 ? "" : "s", nf, axis[0] + 1, axis[1] + 1, P, P, o->step);
		fprintf(f, "# id by decreasing area; signs: of det FJ for each locked set in order; max of %s "
		        "in the region (the grid's best point refined) and where; rep: the grid point farthest "
		        "from singular\n", ft_measure_name(cols->measure[0]));
		if (ft_chain_limited(chain))
			write_limits(f, o, chain, g);
		if (cols->format != CLI_CSV)
			fputs("# ", f);
		fprintf(f, "id%cpoints%cfraction%csigns%cmax%ctheta%d%ctheta%d%crep_theta%d%crep_theta%d",
		        sep, sep, sep, sep, sep, axis[0] + 1, sep, axis[1] + 1, sep, axis[0] + 1, sep, axis[1] + 1);
		fputs(ft_chain_limited(chain) ? (sep == ',' ? ",bound\n" : " bound\n") : "\n", f);
	}
	for (int r = 1; r <= count; r++) {
		const ft_region *rg = ft_regions_get(g, r);
		fprintf(f, "%d%c%ld%c", r, sep, rg->points, sep);
		cli_cols_number(num, cols, rg->fraction);
		fprintf(f, "%s%c", num, sep);
		for (int s = 0; s < nf; s++)
			fputc(rg->sign[s] > 0 ? '+' : '-', f);
		double where[4] = {best[r].theta[0], best[r].theta[1], ft_regions_angle(g, rg->deepest / P),
		                   ft_regions_angle(g, rg->deepest % P)};
		cli_cols_number(num, cols, best[r].value);
		fprintf(f, "%c%s", sep, num);
		for (int q = 0; q < 4; q++) {
			double deg = where[q] * 180 / FT_PI;
			if (q < 2 && best[r].bound[q]) {
				/* on a limit: the limit itself in degrees, wrapped in degrees
				 * (exact) so that 60 is printed for a limit of -300 */
				int j = axis[q];
				deg = (best[r].bound[q] < 0 ? chain->lo[j] : chain->hi[j]) * (180 / FT_PI);
				deg -= 360 * floor((deg + 180) / 360);
			}
			cli_cols_number(num, cols, deg);
			fprintf(f, "%c%s", sep, num);
		}
		if (ft_chain_limited(chain))
			print_bound(f, sep, axis, &best[r]);
		fputc('\n', f);
	}
}

/* --grid: the region id of every grid point, the row and column at +180
 * repeating -180. */
static void write_grid(FILE *f, const struct opts *o, const ft_chain *chain, const ft_regions *g)
{
	long P = ft_regions_size(g);

	fprintf(f, "# ftanalyze %s regions --grid: the region id of every point (0 on a singular line%s), "
	        "one block per theta%d; the row and column at +180 repeat -180\n# theta%d theta%d id\n",
	        FTANALYZE_VERSION, ft_chain_limited(chain) ? ", -1 outside the joint limits" : "",
	        o->axis[0] + 1, o->axis[0] + 1, o->axis[1] + 1);
	for (long i = 0; i <= P; i++) {
		for (long j = 0; j <= P; j++)
			fprintf(f, "%.10g %.10g %d\n", -180 + o->step * (double)i, -180 + o->step * (double)j,
			        ft_regions_id(g, i % P, j % P));
		fputc('\n', f);
	}
}

/* The regions, their signs and maxima, and the grid of ids. */
static int run(struct opts *o, cli_robot *robot)
{
	ft_chain chain;
	double theta[FT_MAX_LINKS], bad[2];
	int rc;

	if ((rc = cli_load_robot(robot, &chain)) || (rc = check_run(o, &chain)) || (rc = check_fixed(o, &chain)))
		return rc;
	for (int j = 0; j < chain.n; j++)
		theta[j] = ft_angle_from_deg(o->at[j]);
	long P = (long)nearbyint(360 / o->step);
	ft_regions *g = ft_regions_label(&chain, o->axis[0], o->axis[1], theta, P);
	ft_eval *e = cli_cols_eval(&o->cols, &chain);
	int count = g ? ft_regions_count(g) : 0;
	ft_region_max *best = calloc((size_t)count + 1, sizeof *best);
	cli_out out, grid;
	FILE *f;
	if (!g || !e || !best) {
		ft_error("out of memory");
		rc = EXIT_DATA;
		goto done;
	}
	cli_progress prog;
	cli_progress_start(&prog, o->cols.progress, "regions", "points", P * P);
	ft_status st = ft_regions_maxima(g, e, o->cols.measure[0], best, progress, &prog, bad);
	cli_progress_end(&prog);
	if (st != FT_OK) {
		char what[96];
		snprintf(what, sizeof what, "theta%d = %g, theta%d = %g: ", o->axis[0] + 1, bad[0] * 180 / FT_PI,
		         o->axis[1] + 1, bad[1] * 180 / FT_PI);
		rc = cli_eval_failed(NULL, 0, what, st, NULL, chain.n);
		goto done;
	}
	if (!(f = cli_cols_open(&out, &o->cols))) {
		rc = EXIT_DATA;
		goto done;
	}
	write_table(f, o, &chain, g, e, best);
	if ((rc = cli_out_close(&out, 0)) || !o->gridfile)
		goto done;
	if (!(f = cli_out_open(&grid, o->gridfile))) {
		rc = EXIT_DATA;
		goto done;
	}
	write_grid(f, o, &chain, g);
	rc = cli_out_close(&grid, 0);
done:
	free(best);
	ft_measure_eval_free(e);
	ft_regions_free(g);
	return rc;
}

int cmd_regions(int argc, char **argv, cli_robot *robot)
{
	static const struct option lo[] = {
		CLI_ROBOT_OPTIONS,
		{"measure", required_argument, NULL, 'm'},
		{"axes", required_argument, NULL, 'a'},
		{"at", required_argument, NULL, 't'},
		{"step", required_argument, NULL, 's'},
		{"grid", required_argument, NULL, 'g'},
		CLI_OPT_PRECISION, CLI_OPT_FORMAT, CLI_OPT_PROVENANCE, CLI_OPT_OUTPUT, CLI_OPT_NO_HEADER, CLI_OPT_END,
	};
	static const cli_command cmd = {"regions", ":m:a:t:s:g:P:f:o:h", lo, cmd_regions_usage, false, NULL};
	struct opts o = {.axis = {1, 2}, .step = 1};
	int rc;

	cli_cols_init(&o.cols, "kfm", 10, true);
	if ((rc = cli_options(argc, argv, &cmd, robot, take, &o, &o.cols)) != CLI_GO_ON)
		return rc;
	if ((rc = cli_cols_side_output(&o.cols, "--grid", o.gridfile)))
		return rc;
	return run(&o, robot);
}
