/* ftanalyze selfmotion: the self-motion curves of a 3-link arm, sampled
 * evenly along their length, with measures along them (Fig. 5). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"
#include "columns.h"
#include "ftanalyze/diag.h"
#include "ftanalyze/selfmotion.h"

void cmd_selfmotion_usage(FILE *f)
{
	fputs("usage: ftanalyze [ROBOT OPTIONS] selfmotion (--radius R | --radii LIST) [OPTIONS]\n\n"
	      "The self-motion curves of a 3-link arm: the configurations (theta2, theta3) that\n"
	      "put the end effector at distance R from the base, each closed curve as an ordered\n"
	      "list of points evenly spaced along its length in the theta2-theta3 plane.\n\n"
	      "  -R, --radius R        one radius (m)\n"
	      "      --radii LIST      several: R1,R2,.. or LO:HI:STEP\n"
	      "  -n, --points N        points per closed curve (default 361)\n", f);
	cli_measure_options_usage(f);
	fputs("  -f, --format FMT      text (default) or csv\n"
	      "  -o, --output FILE     write to FILE, whole or not at all\n"
	      "  -h, --help            this help\n", f);
}

/* The points of one resampled curve, with the measures at each: a blank
 * line where an angle wraps.  0 or the exit status after a message. */
static int print_curve(FILE *f, const cli_cols *cols, const ft_chain *c, ft_eval *e, double r,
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
		if (!isnan(last[1]) && (fabs(th[1] - last[1]) > FT_PI || fabs(th[2] - last[2]) > FT_PI))
			fputc('\n', f);
		memcpy(last, th, sizeof last);
		ft_chain_end(c, th, x);
		char num[4][32];
		cli_cols_number(num[0], cols, r);
		for (int q = 0; q < 3; q++)
			cli_cols_number(num[q + 1], cols, th[q] * scale);
		cli_cols_text(buf, cols, e, x, &res);
		fprintf(f, "%s%c%s%c%s%c%s%s\n", num[0], sep, num[1], sep, num[2], sep, num[3], buf);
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
		ft_psi_interval iv[2];
		char a[32], b[32], d[32];
		if (ft_selfmotion_intervals(c, radii[i], iv) > 0)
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

/* The '#' lines. */
static void write_header(FILE *f, const cli_cols *cols, const ft_chain *chain, const ft_eval *e, long npts)
{
	char sep = cli_cols_sep(cols);

	cli_cols_provenance(f, "selfmotion", cols, chain);
	fprintf(f, "# self-motion curves: end effector at (r, 0); each closed curve %ld points evenly "
	        "spaced along its length in the theta2-theta3 plane, repeating its first point last; "
	        "a blank line where an angle wraps at +-180, two between curves\n", npts);
	if (cols->format != CLI_CSV)
		fputs("# ", f);
	fprintf(f, "r%ctheta1%ctheta2%ctheta3", sep, sep, sep);
	cli_cols_names(f, cols, e);
	fputc('\n', f);
}

enum { OPT_RADII = OPT_CMD_FIRST };

struct opts {
	cli_cols cols;
	double *radii;
	int nr, radii_opt;
	long npts;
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
	case 'n': return cli_parse_int("--points", arg, 2, 1000000, &o->npts) ? EXIT_USAGE : 0;
	default: return cli_measure_option(&o->cols, opt, arg);
	}
}

int cmd_selfmotion(int argc, char **argv, cli_robot *robot)
{
	static const struct option lo[] = {
		CLI_ROBOT_OPTIONS,
		CLI_MEASURE_OPTIONS,
		{"radius", required_argument, NULL, 'R'},
		{"radii", required_argument, NULL, OPT_RADII},
		{"points", required_argument, NULL, 'n'},
		CLI_OPT_FORMAT, CLI_OPT_OUTPUT, CLI_OPT_END,
	};
	static const cli_command cmd = {"selfmotion", ":" CLI_MEASURE_SHORT "R:n:f:o:h", lo, cmd_selfmotion_usage,
	                                false, NULL};
	struct opts o = {.npts = 361};
	int rc;
	ft_chain chain;
	double (*pts)[3] = NULL;
	ft_eval *e = NULL;

	cli_cols_init(&o.cols, "kfm", 10, false);
	if ((rc = cli_options(argc, argv, &cmd, robot, take, &o, &o.cols)) != CLI_GO_ON) {
		free(o.radii);
		return rc;
	}
	rc = 0;
	cli_cols cols = o.cols;
	double *radii = o.radii;
	int nr = o.nr;
	long npts = o.npts;
	const char *output = o.cols.output;
	if (rc == 0 && !radii) {
		ft_error("selfmotion: give --radius R or --radii LIST");
		rc = EXIT_USAGE;
	}
	if (rc || (rc = cli_load_robot(robot, &chain)) || (rc = cli_cols_check(&cols, &chain)))
		goto done;
	if (chain.n != 3) {
		ft_error("selfmotion: self-motion curves in the theta2-theta3 plane need a 3-link arm; this robot has %d",
		         chain.n);
		rc = EXIT_USAGE;
		goto done;
	}
	if ((rc = check_radii(&chain, radii, nr)))
		goto done;
	pts = malloc(sizeof *pts * (size_t)npts);
	e = cli_cols_eval(&cols, &chain);
	if (!pts && e)
		ft_error("out of memory");
	cli_out out;
	FILE *f = pts && e ? cli_out_open(&out, output) : NULL;
	if (!f) {
		rc = EXIT_DATA;
		goto done;
	}
	char *buf = malloc(cli_cols_text_max(&cols, e) + 128);
	if (cols.header)
		write_header(f, &cols, &chain, e, npts);
	bool first = true;
	for (int ri = 0; ri < nr && rc == 0; ri++) {
		double r = radii[ri], total;
		int nc = ft_selfmotion_ncurves(&chain, r);
		for (int k = 0; k < nc && rc == 0; k++) {
			ft_status st = buf ? ft_selfmotion_resample(&chain, r, k, npts, pts, &total) : FT_ENOMEM;
			if (st != FT_OK) {
				ft_error("selfmotion: r = %.17g: curve %d: %s", r, k + 1, ft_strerror(st));
				rc = EXIT_DATA;
				break;
			}
			fprintf(f, "%s# r = %.17g: curve %d of %d, length %.17g rad in the theta2-theta3 plane\n",
			        first ? "" : "\n\n", r, k + 1, nc, total);
			first = false;
			rc = print_curve(f, &cols, &chain, e, r, (const double (*)[3])pts, npts, buf);
		}
	}
	free(buf);
	rc = cli_out_close(&out, rc);
done:
	free(radii);
	free(pts);
	ft_measure_eval_free(e);
	return rc;
}
