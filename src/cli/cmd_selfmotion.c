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

#define DENSE 20000     /* samples of psi per curve before resampling */

/* v in the fewest significant digits that read back as v, into buf[32]. */
static const char *shortest(char *buf, double v)
{
	for (int p = 1; p <= 17; p++) {
		snprintf(buf, 32, "%.*g", p, v);
		if (strtod(buf, NULL) == v)
			break;
	}
	return buf;
}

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

/* A closed curve: dense samples of (psi, sigma) in order. */
typedef struct {
	double psi[2 * DENSE + 2];
	int sigma[2 * DENSE + 2];
	int n;
} curve;

/* The closed curves of radius r: per interval, branch +1 from lo to hi then
 * branch -1 back (they join at the ends), or each branch alone around a
 * whole circle. */
static int curves(const ft_chain *c, double r, curve *out)
{
	ft_psi_interval iv[2];
	int ni = ft_selfmotion_intervals(c, r, iv), nc = 0;

	for (int k = 0; k < ni; k++) {
		double lo = iv[k].lo, hi = iv[k].hi;
		if (iv[k].whole) {
			for (int s = 1; s >= -1; s -= 2, nc++) {
				out[nc].n = 0;
				for (int i = 0; i <= DENSE; i++) {
					out[nc].psi[out[nc].n] = lo + (hi - lo) * i / DENSE;
					out[nc].sigma[out[nc].n++] = s;
				}
			}
		} else {
			/* theta3 goes as the square root of the distance to an end of
			 * the interval: samples clustered there as (1 - cos) keep the
			 * curve's length between samples even */
			out[nc].n = 0;
			for (int i = 0; i <= DENSE; i++) {
				out[nc].psi[out[nc].n] = lo + (hi - lo) * (1 - cos(FT_PI * i / DENSE)) / 2;
				out[nc].sigma[out[nc].n++] = 1;
			}
			for (int i = DENSE; i >= 0; i--) {
				out[nc].psi[out[nc].n] = lo + (hi - lo) * (1 - cos(FT_PI * i / DENSE)) / 2;
				out[nc].sigma[out[nc].n++] = -1;
			}
			nc++;
		}
	}
	return nc;
}

static double step_length(const double *a, const double *b)
{
	return hypot(remainder(b[1] - a[1], 2 * FT_PI), remainder(b[2] - a[2], 2 * FT_PI));
}

int cmd_selfmotion(int argc, char **argv, cli_robot *robot)
{
	static const char so[] = ":" CLI_MEASURE_SHORT "R:n:f:o:h";
	enum { OPT_RADII = OPT_CMD_FIRST };
	static const struct option lo[] = {
		CLI_ROBOT_OPTIONS,
		CLI_MEASURE_OPTIONS,
		{"radius", required_argument, NULL, 'R'},
		{"radii", required_argument, NULL, OPT_RADII},
		{"points", required_argument, NULL, 'n'},
		{"format", required_argument, NULL, 'f'},
		{"output", required_argument, NULL, 'o'},
		{"help", no_argument, NULL, 'h'},
		{NULL, 0, NULL, 0},
	};
	cli_cols cols;
	double *radii = NULL;
	int nr = 0, opt, rc = 0, radii_opt = 0;
	long npts = 361;
	const char *output = NULL;
	ft_chain chain;
	curve *cv = NULL;
	ft_eval *e = NULL;

	cli_cols_init(&cols);
	cli_cols_measures(&cols, "kfm");
	while (rc == 0 && (opt = getopt_long(argc, argv, so, lo, NULL)) != -1) {
		if (cli_robot_option(robot, opt, optarg))
			continue;
		switch (opt) {
		case 'R':
		case OPT_RADII:
			if (radii_opt && radii_opt != opt) {    /* a repeated one overrides */
				ft_error("--radius and --radii exclude each other");
				rc = EXIT_USAGE;
				break;
			}
			radii_opt = opt;
			free(radii);
			rc = cli_parse_radii(opt == 'R' ? "--radius" : "--radii", optarg, &radii, &nr) ? EXIT_USAGE : 0;
			if (rc == 0 && opt == 'R' && nr != 1) {
				ft_error("--radius: one radius ('%s'); use --radii for several", optarg);
				rc = EXIT_USAGE;
			}
			break;
		case 'n': rc = cli_parse_int("--points", optarg, 2, 1000000, &npts) ? EXIT_USAGE : 0; break;
		case 'o': output = optarg; break;
		case 'f': rc = cli_cols_format_name(&cols, optarg, false) ? EXIT_USAGE : 0; break;
		case 'h':
			cmd_selfmotion_usage(stdout);
			return cli_finish_stdout();
		default:
			rc = cli_measure_option(&cols, opt, optarg);
			if (rc < 0)
				rc = cli_bad_option("selfmotion", opt, argv);
		}
	}
	if (rc == 0 && optind < argc) {
		ft_error("selfmotion: unexpected argument '%s'", argv[optind]);
		rc = EXIT_USAGE;
	}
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
	double rmin, rmax;
	ft_selfmotion_workspace(&chain, &rmin, &rmax);
	for (int i = 0; i < nr; i++) {
		ft_psi_interval iv[2];
		char a[32], b[32], d[32];
		if (ft_selfmotion_intervals(&chain, radii[i], iv) > 0)
			continue;
		shortest(a, radii[i]);
		if (radii[i] >= 0 && radii[i] < rmin)
			ft_error("radius %s is inside the workspace's inner hole (radii %s to %s)", a, shortest(b, rmin),
			         shortest(d, rmax));
		else
			ft_error("radius %s is out of the workspace of this arm (%s)", a,
			         radii[i] > rmax ? "out of reach" : "radii are distances, at least 0");
		rc = EXIT_USAGE;
		goto done;
	}
	cv = malloc(sizeof *cv * 4);
	e = cli_cols_eval(&cols, &chain);
	cli_out out;
	FILE *f = cv && e ? cli_out_open(&out, output) : NULL;
	if (!f) {
		rc = EXIT_DATA;
		goto done;
	}
	char sep = cli_cols_sep(&cols), *buf = malloc(cli_cols_text_max(&cols, e) + 128);
	double scale = cols.radians ? 1 : 180 / FT_PI;
	if (cols.header) {
		cli_cols_provenance(f, "selfmotion", &cols, &chain);
		fprintf(f, "# self-motion curves: end effector at (r, 0); each closed curve %ld points evenly "
		        "spaced along its length in the theta2-theta3 plane, repeating its first point last; "
		        "a blank line where an angle wraps at +-180, two between curves\n", npts);
		if (cols.format != CLI_CSV)
			fputs("# ", f);
		fprintf(f, "r%ctheta1%ctheta2%ctheta3", sep, sep, sep);
		cli_cols_names(f, &cols, e);
		fputc('\n', f);
	}
	bool first = true;
	for (int ri = 0; ri < nr && rc == 0; ri++) {
		double r = radii[ri];
		int nc = curves(&chain, r, cv);
		for (int k = 0; k < nc && rc == 0; k++) {
			curve *u = &cv[k];
			double *len = malloc(sizeof(double) * (size_t)u->n), prev[3], th[3];
			if (!len) {
				rc = EXIT_DATA;
				break;
			}
			len[0] = 0;
			ft_selfmotion_config(&chain, r, u->psi[0], u->sigma[0], prev);
			for (int i = 1; i < u->n; i++) {
				ft_selfmotion_config(&chain, r, u->psi[i], u->sigma[i], th);
				len[i] = len[i - 1] + step_length(prev, th);
				memcpy(prev, th, sizeof th);
			}
			double total = len[u->n - 1], last[3] = {0, NAN, NAN};
			fprintf(f, "%s# r = %.17g: curve %d of %d, length %.17g rad in the theta2-theta3 plane\n",
			        first ? "" : "\n\n", r, k + 1, nc, total);
			first = false;
			int j = 0;
			for (long p = 0; p < npts; p++) {
				/* the point at arc length total * p / (npts - 1), between dense samples */
				double s = total * (double)p / (double)(npts - 1), psi;
				int sg;
				while (j < u->n - 2 && len[j + 1] < s)
					j++;
				if (total == 0 || len[j + 1] == len[j] || u->sigma[j] != u->sigma[j + 1]) {
					psi = u->psi[len[j + 1] - s < s - len[j] ? j + 1 : j];
					sg = u->sigma[len[j + 1] - s < s - len[j] ? j + 1 : j];
				} else {
					double w = (s - len[j]) / (len[j + 1] - len[j]);
					psi = u->psi[j] + w * (u->psi[j + 1] - u->psi[j]);
					sg = u->sigma[j];
				}
				ft_result res;
				double x[2];
				ft_selfmotion_config(&chain, r, psi, sg, th);
				if (ft_eval_run(e, th, &res) != FT_OK) {
					rc = cli_eval_failed(NULL, 0, "", FT_EINERTIA, &res, chain.n);
					break;
				}
				if (!isnan(last[1]) && (fabs(th[1] - last[1]) > FT_PI || fabs(th[2] - last[2]) > FT_PI))
					fputc('\n', f);
				memcpy(last, th, sizeof th);
				ft_chain_end(&chain, th, x);
				char num[4][32];
				cli_cols_number(num[0], &cols, r);
				for (int q = 0; q < 3; q++)
					cli_cols_number(num[q + 1], &cols, th[q] * scale);
				cli_cols_text(buf, &cols, e, x, &res);
				fprintf(f, "%s%c%s%c%s%c%s%s\n", num[0], sep, num[1], sep, num[2], sep, num[3], buf);
			}
			free(len);
		}
	}
	free(buf);
	rc = cli_out_close(&out, rc);
done:
	free(radii);
	free(cv);
	ft_eval_free(e);
	return rc;
}
