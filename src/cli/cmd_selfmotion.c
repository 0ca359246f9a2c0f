/* ftanalyze selfmotion: the self-motion set of a radius with measures on
 * it: for 3 links its closed curves sampled evenly along their length
 * (Fig. 5); for n >= 4 links the manifold of dimension n - 2 on a grid of
 * theta1 .. theta(n-2), both elbow branches of the last two links in closed
 * form; for 2 links the two elbows. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"
#include "columns.h"
#include "ftanalyze/angle.h"
#include "ftanalyze/diag.h"
#include "ftanalyze/io.h"
#include "ftanalyze/selfmotion.h"

#define MAX_ROWS 50000000L      /* n >= 4: rows of all radii and both branches */
#define DEFAULT_ROWS 100000     /* the default --step keeps a radius within this */

void cmd_selfmotion_usage(FILE *f)
{
	fputs("usage: ftanalyze [ROBOT OPTIONS] selfmotion (--radius R | --radii LIST) [OPTIONS]\n\n"
	      "The self-motion set of radius R: the configurations that put the end effector at\n"
	      "(R, 0), at distance R from the base.\n"
	      "3 links: each closed curve as an ordered list of points evenly spaced along its\n"
	      "length in the theta2-theta3 plane; columns r, theta1 .. theta3, the measures.\n"
	      "n >= 4 links: the manifold of dimension n - 2, parametrized by theta1 (psi, the\n"
	      "absolute angle of link 1, the end effector at (R, 0)) and theta2 .. theta(n-2),\n"
	      "each on a periodic grid of P = 360 / STEP points over [-180, 180), and both\n"
	      "elbow branches sigma = +1 and -1 of the last two links, theta(n-1) and theta(n)\n"
	      "in closed form (nan, and nan measures, where they cannot close: the grid point\n"
	      "is off the manifold).  Columns r, sigma, theta1 .. thetan, the measures; one\n"
	      "block per radius and branch (gnuplot index), two blank lines between blocks, a\n"
	      "blank line after each run of the innermost parameter theta(n-2); 2 P^(n-2) rows\n"
	      "a radius.\n"
	      "2 links: the two elbows, sigma = +1 and -1, as two blocks of one row.\n\n"
	      "  -R, --radius R        one radius (m)\n"
	      "      --radii LIST      several: R1,R2,.. or LO:HI:STEP\n"
	      "  -n, --points N        3 links: points per closed curve (default 361)\n"
	      "  -s, --step DEG        n >= 4 links: the grid step in degrees, dividing 360;\n"
	      "                        by default the finest divisor of 360 from 2 up that\n"
	      "                        keeps 2 P^(n-2) <= 100000 rows a radius: 2 for 4\n"
	      "                        links, 10 for 5, 30 for 6, 45 for 7, 60 for 8; at\n"
	      "                        most 50000000 rows in all\n"
	      "      --feasible-only   n >= 4 links: leave out the grid points off the manifold\n"
	      "                        (and the blank lines within blocks), for scatter plots\n", f);
	cli_measure_options_usage(f);
	fputs("  -f, --format FMT      text (default) or csv\n"
	      CLI_PROVENANCE_USAGE
	      "  -o, --output FILE     write to FILE, whole or not at all\n"
	      "  -h, --help            this help\n", f);
}

/* The points of one resampled curve, with the measures at each: a blank
 * line where an angle wraps; in csv, which has no blank lines, the curve's
 * number within its radius after r.  0 or the exit status after a
 * message. */
static int print_curve(FILE *f, const cli_cols *cols, const ft_chain *c, ft_eval *e, double r, int curve,
                       const double (*pts)[3], long npts, char *buf)
{
	char sep = cli_cols_sep(cols);
	double scale = cols->radians ? 1 : 180 / FT_PI, last[3] = {0, NAN, NAN};

	for (long p = 0; p < npts; p++) {
		const double *th = pts[p];
		ft_result res;
		ft_status st;
		double x[2];
		if ((st = ft_measure_eval_run(e, th, &res)) != FT_OK)
			return cli_eval_failed(NULL, 0, "", st, &res, c->n);
		if (ft_chain_outside(c, th) >= 0)
			ft_measure_mark_outside(e, &res);       /* not a configuration of this arm */
		if (!isnan(last[1]) && (fabs(th[1] - last[1]) > FT_PI || fabs(th[2] - last[2]) > FT_PI))
			fputc('\n', f);
		memcpy(last, th, sizeof last);
		ft_chain_end(c, th, x);
		char num[4][32];
		cli_cols_number(num[0], cols, r);
		for (int q = 0; q < 3; q++)
			cli_cols_number(num[q + 1], cols, th[q] * scale);
		cli_cols_text(buf, cols, e, x, &res);
		if (cols->format == CLI_CSV)
			fprintf(f, "%s%c%d", num[0], sep, curve);
		else
			fputs(num[0], f);
		fprintf(f, "%c%s%c%s%c%s%s\n", sep, num[1], sep, num[2], sep, num[3], buf);
	}
	return 0;
}

/* Every radius on a self-motion curve, or a message saying why not: the
 * inner hole, out of reach, negative.  0 or EXIT_USAGE. */
static int check_radii(const ft_chain *c, const double *radii, int nr)
{
	double rmin, rmax;

	ft_selfmotion_workspace(c, &rmin, &rmax);
	for (int i = 0; i < nr; i++) {
		char a[32], b[32], d[32];
		if (radii[i] >= rmin && radii[i] <= rmax)      /* for 3 links: where a curve is */
			continue;
		cli_shortest(a, radii[i]);
		if (radii[i] >= 0 && radii[i] < rmin)
			ft_error("radius %s is inside the workspace's inner hole (radii %s to %s)", a, cli_shortest(b, rmin),
			         cli_shortest(d, rmax));
		else
			ft_error("radius %s is out of the workspace of this arm (%s)", a,
			         radii[i] > rmax ? "out of reach" : "radii are distances, at least 0");
		return EXIT_USAGE;
	}
	return 0;
}

/* The '#' lines of the 3-link curves. */
static void write_header(FILE *f, const cli_cols *cols, const ft_chain *chain, const ft_eval *e, long npts)
{
	char sep = cli_cols_sep(cols);

	cli_cols_provenance(f, "selfmotion", cols, chain);
	fprintf(f, "# self-motion curves: end effector at (r, 0); each closed curve %ld points evenly "
	        "spaced along its length in the theta2-theta3 plane, repeating its first point last; "
	        "%s\n", npts, cols->format == CLI_CSV ? "one row per point, no blank lines; curve: the curve's "
	        "number within its radius, 1 .. the curves of r" : "a blank line where an angle wraps at +-180, two "
	        "between curves");
	if (cols->format != CLI_CSV)
		fprintf(f, "# r%ctheta1", sep);
	else
		fprintf(f, "r%ccurve%ctheta1", sep, sep);
	fprintf(f, "%ctheta2%ctheta3", sep, sep);
	cli_cols_names(f, cols, e);
	fputc('\n', f);
}

/* The 3-link curves of every radius.  0 or the exit status after a
 * message. */
static int write_curves(FILE *f, const cli_cols *cols, const ft_chain *chain, ft_eval *e, const double *radii,
                        int nr, long npts)
{
	double (*pts)[3] = malloc(sizeof *pts * (size_t)npts);
	char *buf = malloc(cli_cols_text_max(cols, e) + 128);
	bool first = true;
	int rc = 0;

	if (cols->header)
		write_header(f, cols, chain, e, npts);
	for (int ri = 0; ri < nr && rc == 0; ri++) {
		double r = radii[ri], total;
		int nc = ft_selfmotion_ncurves(chain, r);
		for (int k = 0; k < nc && rc == 0; k++) {
			ft_status st = buf && pts ? ft_selfmotion_resample(chain, r, k, npts, pts, &total) : FT_ENOMEM;
			if (st != FT_OK) {
				ft_error("selfmotion: r = %.17g: curve %d: %s", r, k + 1, ft_strerror(st));
				rc = EXIT_DATA;
				break;
			}
			fprintf(f, "%s# r = %.17g: curve %d of %d, length %.17g rad in the theta2-theta3 plane\n",
			        first ? "" : "\n\n", r, k + 1, nc, total);
			first = false;
			rc = print_curve(f, cols, chain, e, r, k + 1, (const double (*)[3])pts, npts, buf);
		}
	}
	free(buf);
	free(pts);
	return rc;
}

/* The grid of the self-motion manifold of an n-link arm, n = 2 or n >= 4:
 * m = n - 2 parameters u[0] = theta1 .. u[m - 1] = theta(n-2), each at the
 * P points -180 + 360 i / P degrees (i = 0 .. P - 1; step = 360 / P). */
struct grid {
	int m;
	long P;                 /* 1 for n = 2 */
	double step;            /* degrees */
	bool feasible_only;
};

/* The divisors of 360 that a default step is taken from. */
static const double default_steps[] = {2, 3, 4, 5, 6, 8, 9, 10, 12, 15, 18, 20, 24, 30, 36, 40, 45, 60, 72, 90,
                                       120, 180, 360};

/* The rows of one radius: 2 P^m. */
static double grid_rows(double P, int m)
{
	return 2 * pow(P, m);
}

/* The finest default step whose grid keeps a radius within DEFAULT_ROWS rows. */
static double default_step(int m)
{
	size_t i = 0, n = sizeof default_steps / sizeof *default_steps;

	while (i + 1 < n && grid_rows(360 / default_steps[i], m) > DEFAULT_ROWS)
		i++;
	return default_steps[i];
}

/* The grid for the arm from --step (step > 0, or 0 for the default), in
 * *g; checked against MAX_ROWS for nr radii.  0 or EXIT_USAGE after a
 * message. */
static int make_grid(struct grid *g, const ft_chain *chain, double step, int nr)
{
	g->m = chain->n - 2;
	g->step = step > 0 ? step : g->m > 0 ? default_step(g->m) : 360;
	double P = nearbyint(360 / g->step), per = grid_rows(P, g->m), all = per * nr;
	if (!(all <= MAX_ROWS)) {
		char s[CLI_COUNT_MAX], p[CLI_COUNT_MAX], a[CLI_COUNT_MAX], t[CLI_COUNT_MAX];
		cli_shortest(s, g->step);
		cli_count(p, P);
		cli_count(a, per);
		if (nr == 1)
			ft_error("selfmotion: --step %s makes 2 x %s^%d = %s rows; the limit is %ld (use a coarser "
			         "--step)", s, p, g->m, a, MAX_ROWS);
		else
			ft_error("selfmotion: --step %s makes 2 x %s^%d = %s rows a radius, %s for %d radii; the limit is "
			         "%ld (use a coarser --step or fewer radii)", s, p, g->m, a, cli_count(t, all), nr, MAX_ROWS);
		return EXIT_USAGE;
	}
	g->P = (long)P;
	g->step = 360 / P;
	return 0;
}

/* The parameters for the header: "theta1 (psi, the absolute angle of link
 * 1), theta2" or "theta1 (..) .. theta<m>". */
static void param_names(FILE *f, int m)
{
	fputs("theta1 (psi, the absolute angle of link 1)", f);
	if (m == 2)
		fputs(", theta2", f);
	else if (m > 2)
		fprintf(f, " .. theta%d", m);
}

/* The '#' lines of the grid. */
static void grid_header(FILE *f, const cli_cols *cols, const ft_chain *chain, const ft_eval *e,
                        const struct grid *g)
{
	char sep = cli_cols_sep(cols), step[CLI_COUNT_MAX];
	int n = chain->n;

	cli_cols_provenance(f, "selfmotion", cols, chain);
	if (g->m == 0) {
		fprintf(f, "# self-motion set of a 2-link arm: the two elbows, end effector at (r, 0), theta1 the "
		        "absolute angle of link 1, theta2 = sigma acos((r^2 - l1^2 - l2^2) / (2 l1 l2)), sigma = +1 "
		        "then -1\n");
		if (cols->format == CLI_CSV)
			fputs("# layout: one row per point, no blank lines: r outer, then sigma\n", f);
		else
			fputs("# layout: one block per radius and branch, one row each, two blank lines between "
			      "blocks (gnuplot index 2 i + (1 - sigma) / 2 for the i-th radius, from 0)\n", f);
	} else {
		fprintf(f, "# self-motion manifold of dimension n - 2 = %d: end effector at (r, 0); parameters ", g->m);
		param_names(f, g->m);
		fprintf(f, ", each on a periodic grid of %ld point%s over [-180, 180) (step %s degrees); theta%d and "
		        "theta%d in closed form on both elbow branches, sigma = +1 then -1, of links %d and %d; ",
		        g->P, g->P == 1 ? "" : "s", cli_shortest(step, g->step), n - 1, n, n - 1, n);
		if (g->feasible_only)
			fputs("grid points where they cannot close (off the manifold) left out\n", f);
		else
			fprintf(f, "nan in theta%d, theta%d and the measures where they cannot close (the grid point is "
			        "off the manifold)\n", n - 1, n);
		if (cols->format == CLI_CSV)
			fprintf(f, "# layout: one row per point, no blank lines: r outer, then sigma, then theta1 .. "
			        "theta%d, theta%d varying fastest\n", g->m, g->m);
		else
			fprintf(f, "# layout: one block per radius and branch, two blank lines between blocks (gnuplot "
			        "index 2 i + (1 - sigma) / 2 for the i-th radius, from 0); in a block theta1 varies "
			        "slowest and theta%d fastest, %s\n", g->m,
			        g->feasible_only ? "no blank lines" : "a blank line after each of its runs (gnuplot's grid layout)");
	}
	if (cols->format != CLI_CSV)
		fputs("# ", f);
	fprintf(f, "r%csigma", sep);
	for (int i = 0; i < n; i++)
		fprintf(f, "%ctheta%d", sep, i + 1);
	cli_cols_names(f, cols, e);
	fputc('\n', f);
}

/* One row: r, sigma, the angles (theta NULL: u's, then nan), the columns
 * of the measures (nan without theta). */
static void grid_row(FILE *f, const cli_cols *cols, ft_eval *e, const ft_chain *c, double r, int sigma,
                     const double *user, const double *theta, const ft_result *res, char *buf)
{
	char sep = cli_cols_sep(cols), *p = buf;
	double scale = cols->radians ? 1 : 180 / FT_PI;
	int n = c->n, m = n - 2;

	p += cli_cols_number(p, cols, r);
	p += sprintf(p, "%c%d", sep, sigma);
	for (int i = 0; i < m; i++) {
		*p++ = sep;
		p += cli_cols_number(p, cols, user[i]);
	}
	if (theta) {
		double x[2];
		for (int i = m; i < n; i++) {
			*p++ = sep;
			p += cli_cols_number(p, cols, theta[i] * scale);
		}
		ft_chain_end(c, theta, x);
		p += cli_cols_text(p, cols, e, x, res);
	} else {
		for (int i = m, k = cli_cols_count(cols, e); i < n + k; i++)
			p += sprintf(p, "%cnan", sep);
	}
	*p++ = '\n';
	fwrite(buf, 1, (size_t)(p - buf), f);
}

/* Report a failed evaluation at a grid point.  Returns EXIT_DATA. */
static int grid_failed(const cli_cols *cols, double r, int sigma, const double *user, int m, ft_status st,
                       const ft_result *res, int n)
{
	char what[64 + 40 * FT_MAX_LINKS];
	int len = snprintf(what, sizeof what, "selfmotion: r = %.17g, sigma = %+d", r, sigma);

	for (int i = 0; i < m; i++)
		len += snprintf(what + len, sizeof what - (size_t)len, ", theta%d = %.17g", i + 1, user[i]);
	snprintf(what + len, sizeof what - (size_t)len, "%s: ", cols->radians ? "" : " degrees");
	return cli_eval_failed(NULL, 0, what, st, res, n);
}

/* Every radius's grid, both branches.  0 or the exit status after a
 * message. */
static int write_grid(FILE *f, const cli_cols *cols, const ft_chain *c, ft_eval *e, const double *radii, int nr,
                      const struct grid *g)
{
	int n = c->n, m = g->m;
	long per = (long)grid_rows((double)g->P, m) / 2, done = 0;
	char *buf = malloc(cli_cols_text_max(cols, e) + 32 * (size_t)(n + 2) + 64);
	bool text = cols->format != CLI_CSV, first = true;
	int blank = 0;          /* blank lines just written */
	cli_progress prog;

	if (!buf)
		return ft_error("out of memory"), EXIT_DATA;
	if (cols->header)
		grid_header(f, cols, c, e, g);
	cli_progress_start(&prog, cols->progress, "selfmotion", "rows", per * 2 * nr);
	for (int ri = 0; ri < nr && !ferror(f); ri++)
		for (int sigma = 1; sigma >= -1 && !ferror(f); sigma -= 2) {
			long idx[FT_MAX_LINKS] = {0};
			double user[FT_MAX_LINKS], u[FT_MAX_LINKS], theta[FT_MAX_LINKS];
			if (text)       /* two blank lines between blocks: gnuplot's index */
				fprintf(f, "%s# r = %.17g: branch sigma = %+d\n", first ? "" : blank ? "\n" : "\n\n",
				        radii[ri], sigma);
			first = false;
			for (long q = 0; q < per; q++) {
				for (int i = 0; i < m; i++) {
					double deg = -180 + 360.0 * (double)idx[i] / (double)g->P;
					u[i] = ft_angle_from_deg(deg);
					user[i] = cols->radians ? u[i] : deg;
				}
				ft_result res;
				blank = 0;
				if (ft_selfmotion_config_n(c, radii[ri], u, sigma, theta)) {
					ft_status st = ft_measure_eval_run(e, theta, &res);
					if (st != FT_OK) {
						cli_progress_end(&prog);
						free(buf);
						return grid_failed(cols, radii[ri], sigma, user, m, st, &res, n);
					}
					if (ft_chain_outside(c, theta) >= 0)
						ft_measure_mark_outside(e, &res);
					grid_row(f, cols, e, c, radii[ri], sigma, user, theta, &res, buf);
				} else if (!g->feasible_only) {
					grid_row(f, cols, e, c, radii[ri], sigma, user, NULL, NULL, buf);
				}
				/* the next grid point: the last parameter fastest */
				int i = m - 1;
				while (i >= 0 && ++idx[i] == g->P)
					idx[i--] = 0;
				if (m > 0 && idx[m - 1] == 0) {
					if (text && !g->feasible_only)
						blank = fputc('\n', f) == '\n';
					cli_progress_step(&prog, done + q + 1);
				}
			}
			done += per;
		}
	cli_progress_end(&prog);
	free(buf);
	return 0;
}

enum { OPT_RADII = OPT_CMD_FIRST, OPT_FEASIBLE };

struct opts {
	cli_cols cols;
	double *radii, step;    /* step 0: the default */
	int nr, radii_opt;
	long npts;
	bool have_points, feasible_only, have_measures;
};

static int take(void *ctx, int opt, const char *arg)
{
	struct opts *o = ctx;

	switch (opt) {
	case 'R':
	case OPT_RADII:
		if (o->radii_opt && o->radii_opt != opt) {      /* a repeated one overrides */
			ft_error("--radius and --radii exclude each other");
			return EXIT_USAGE;
		}
		o->radii_opt = opt;
		free(o->radii);
		if (cli_parse_radii(opt == 'R' ? "--radius" : "--radii", arg, &o->radii, &o->nr))
			return EXIT_USAGE;
		if (opt == 'R' && o->nr != 1) {
			ft_error("--radius: one radius ('%s'); use --radii for several", arg);
			return EXIT_USAGE;
		}
		return 0;
	case 'n':
		o->have_points = true;
		return cli_parse_int("--points", arg, 2, 1000000, &o->npts) ? EXIT_USAGE : 0;
	case 's':
		if (ft_parse_number(arg, &o->step)) {
			ft_error("--step: '%s' %s", arg, ft_number_problem(arg));
			return EXIT_USAGE;
		}
		if (!(o->step > 0 && o->step <= 360)) {
			ft_error("--step: '%s' is not a step in degrees above 0 and at most 360", arg);
			return EXIT_USAGE;
		}
		if (fabs(360 / o->step - nearbyint(360 / o->step)) > 1e-9 * (360 / o->step)) {
			ft_error("--step: '%s' does not divide 360 degrees", arg);
			return EXIT_USAGE;
		}
		return 0;
	case OPT_FEASIBLE: o->feasible_only = true; return 0;
	case 'm': o->have_measures = true; return cli_measure_option(&o->cols, opt, arg);
	default: return cli_measure_option(&o->cols, opt, arg);
	}
}

/* The options that only some arms take.  0 or EXIT_USAGE after a message. */
static int check_arm_options(const struct opts *o, int n)
{
	if (o->have_points && n != 3) {
		ft_error("selfmotion: --points is for 3-link arms, whose self-motion curves it samples; this robot has "
		         "%d links%s", n, n == 2 ? ", whose self-motion set is two configurations" : " (use --step)");
		return EXIT_USAGE;
	}
	if (o->step > 0 && n < 4) {
		ft_error("selfmotion: --step is for arms of 4 or more links, whose self-motion manifolds it samples on "
		         "a grid; this robot has %d links%s", n, n == 3 ? " (use --points)" :
		         ", whose self-motion set is two configurations");
		return EXIT_USAGE;
	}
	if (o->feasible_only && n < 4) {
		ft_error("selfmotion: --feasible-only is for arms of 4 or more links, where grid points can be off the "
		         "manifold; this robot has %d links", n);
		return EXIT_USAGE;
	}
	return 0;
}

int cmd_selfmotion(int argc, char **argv, cli_robot *robot)
{
	static const struct option lo[] = {
		CLI_ROBOT_OPTIONS,
		CLI_MEASURE_OPTIONS,
		{"radius", required_argument, NULL, 'R'},
		{"radii", required_argument, NULL, OPT_RADII},
		{"points", required_argument, NULL, 'n'},
		{"step", required_argument, NULL, 's'},
		{"feasible-only", no_argument, NULL, OPT_FEASIBLE},
		CLI_OPT_FORMAT, CLI_OPT_PROVENANCE, CLI_OPT_OUTPUT, CLI_OPT_END,
	};
	static const cli_command cmd = {"selfmotion", ":" CLI_MEASURE_SHORT "R:n:s:f:o:h", lo, cmd_selfmotion_usage,
	                                false, NULL};
	struct opts o = {.npts = 361};
	struct grid g = {0};
	int rc;
	ft_chain chain;
	ft_eval *e = NULL;

	cli_cols_init(&o.cols, "kfm", 10, false);
	if ((rc = cli_options(argc, argv, &cmd, robot, take, &o, &o.cols)) != CLI_GO_ON) {
		free(o.radii);
		return rc;
	}
	rc = 0;
	cli_cols cols = o.cols;
	if (!o.radii) {
		ft_error("selfmotion: give --radius R or --radii LIST");
		rc = EXIT_USAGE;
	}
	if (rc || (rc = cli_load_robot(robot, &chain)))
		goto done;
	if (chain.n == 2 && !o.have_measures)   /* kfm, the default, needs redundancy */
		cli_cols_measures(&cols, "km");
	if ((rc = cli_cols_check(&cols, &chain)) || (rc = check_arm_options(&o, chain.n)) ||
	    (rc = check_radii(&chain, o.radii, o.nr)))
		goto done;
	g.feasible_only = o.feasible_only;
	if (chain.n != 3 && (rc = make_grid(&g, &chain, o.step, o.nr)))
		goto done;
	cli_out out;
	FILE *f = (e = cli_cols_eval(&cols, &chain)) ? cli_cols_open(&out, &cols) : NULL;
	if (!f) {
		rc = EXIT_DATA;
		goto done;
	}
	if (chain.n == 3)
		rc = write_curves(f, &cols, &chain, e, o.radii, o.nr, o.npts);
	else
		rc = write_grid(f, &cols, &chain, e, o.radii, o.nr, &g);
	rc = cli_out_close(&out, rc);
done:
	free(o.radii);
	ft_measure_eval_free(e);
	return rc;
}
