/* ftanalyze inverse: optimal fault-tolerant inverse functions of a 3-link
 * arm, r -> (theta2, theta3) maximizing a measure on each self-motion curve
 * (eq. 14), and whole configurations for end-effector points (eq. 17). */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"
#include "columns.h"
#include "ftanalyze/diag.h"
#include "ftanalyze/inverse.h"
#include "ftanalyze/io.h"
#include "ftanalyze/regions.h"
#include "ftanalyze/selfmotion.h"

#define MAXIMA 256

void cmd_inverse_usage(FILE *f)
{
	fputs("usage: ftanalyze [ROBOT OPTIONS] inverse [OPTIONS]\n\n"
	      "The optimal inverse function of a 3-link arm: for each radius r, the configuration\n"
	      "(theta2, theta3) on the self-motion curve of r where a measure is largest, found\n"
	      "on a scan of each curve and refined by golden section (GSL).  The table it prints\n"
	      "is an inverse table (ftanalyze(1)) that --table and simulate read.\n\n"
	      "  -m, --measure M       the measure to maximize (default kfm)\n"
	      "      --radii LIST      R1,R2,.. or LO:HI:STEP, sorted, repeats once (default the\n"
	      "                        workspace, inner radius to the reach, in 300 steps)\n"
	      "      --region IDS      the best maximum within these regions (ftanalyze regions),\n"
	      "                        comma-separated: a continuous inverse in one region or a chain\n"
	      "      --scan N          points scanned on each branch of a curve (default 720)\n"
	      "      --point X,Y       print the whole configuration for the end effector at (X, Y)\n"
	      "      --table FILE      with --point: interpolate this inverse table instead\n"
	      "  -r, --radians         angles in radians (default degrees)\n"
	      "  -P, --precision N     significant digits, 1 to 17 (default 15)\n"
	      "  -f, --format FMT      text (default) or csv\n"
	      "  -o, --output FILE     write to FILE, whole or not at all\n"
	      "      --no-header       omit the '#' header lines (and the csv column names)\n"
	      "      --lapack          LAPACK for every matrix instead of the fast path\n"
	      "  -h, --help            this help\n", f);
}

struct mode {
	int regions[64], nregions;
	int scan;
	ft_measure_id m;
};

static bool wanted(const struct mode *md, int id)
{
	if (md->nregions == 0)
		return true;
	for (int i = 0; i < md->nregions; i++)
		if (md->regions[i] == id)
			return true;
	return false;
}

/* The chosen maximum at radius r: the best (in the wanted regions), values
 * within 1e-9 counting as tied, ties to theta3 > 0 then the larger theta2.
 * Returns 1 with *out and *region, 0 if none, -1 on failure. */
static int choose(ft_eval *e, ft_regions *reg, const struct mode *md, double r,
                  ft_curve_max *out, int *region)
{
	ft_curve_max mx[MAXIMA];
	int n = ft_selfmotion_maxima(e, md->m, r, md->scan, mx, MAXIMA), best = -1, best_id = 0;

	if (n < 0)
		return -1;
	for (int i = 0; i < n; i++) {
		int id = reg ? ft_regions_locate(reg, mx[i].theta[1], mx[i].theta[2]) : 0;
		if (!wanted(md, id))
			continue;
		if (best >= 0) {
			double tol = 1e-9 * fmax(fabs(mx[best].value), 1e-300);
			if (mx[i].value < mx[best].value - tol)
				continue;
			if (mx[i].value <= mx[best].value + tol &&
			    (mx[i].theta[2] < mx[best].theta[2] || (mx[i].theta[2] == mx[best].theta[2] && mx[i].theta[1] <= mx[best].theta[1])))
				continue;
		}
		best = i;
		best_id = id;
	}
	if (best < 0)
		return 0;
	*out = mx[best];
	*region = best_id;
	return 1;
}

static void print_ties(FILE *f, const ft_curve_max *c, const ft_eval *e)
{
	if (!c->nties) {
		fputc('-', f);
		return;
	}
	for (int t = 0; t < c->nties; t++)
		fprintf(f, t ? "/%d" : "%d", ft_eval_subset(e, c->ties[t])[0] + 1);
}

static int parse_regions(const char *s, struct mode *md)
{
	char buf[512], *tok[64];
	int n;

	snprintf(buf, sizeof buf, "%s", s);
	n = ft_split_fields(buf, tok, 64);
	if (n <= 0)
		return ft_error("--region: '%s' is not a list of region ids", s);
	for (int i = 0; i < n; i++) {
		long id;
		if (cli_parse_int("--region", tok[i], 1, 1000000, &id))
			return -1;
		md->regions[md->nregions++] = (int)id;
	}
	return 0;
}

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

static int by_radius(const void *pa, const void *pb)
{
	double a = *(const double *)pa, b = *(const double *)pb;

	return (a > b) - (a < b);
}

/* The radii in increasing order, each once, as an inverse table must have
 * them; returns the new count. */
static int sort_radii(double *r, int n)
{
	int m = 0;

	qsort(r, (size_t)n, sizeof *r, by_radius);
	for (int i = 0; i < n; i++)
		if (m == 0 || r[i] != r[m - 1])
			r[m++] = r[i];
	return m;
}

int cmd_inverse(int argc, char **argv, cli_robot *robot)
{
	static const char so[] = ":m:rP:f:o:h";
	enum { OPT_RADII = OPT_CMD_FIRST, OPT_REGION, OPT_SCAN, OPT_POINT, OPT_TABLE };
	static const struct option lo[] = {
		CLI_ROBOT_OPTIONS,
		{"measure", required_argument, NULL, 'm'},
		{"radii", required_argument, NULL, OPT_RADII},
		{"region", required_argument, NULL, OPT_REGION},
		{"scan", required_argument, NULL, OPT_SCAN},
		{"point", required_argument, NULL, OPT_POINT},
		{"table", required_argument, NULL, OPT_TABLE},
		{"radians", no_argument, NULL, 'r'},
		{"precision", required_argument, NULL, 'P'},
		{"format", required_argument, NULL, 'f'},
		{"output", required_argument, NULL, 'o'},
		{"no-header", no_argument, NULL, OPT_NO_HEADER},
		{"lapack", no_argument, NULL, OPT_LAPACK},
		{"help", no_argument, NULL, 'h'},
		{NULL, 0, NULL, 0},
	};
	cli_cols cols;
	struct mode md = {.scan = 720};
	double *radii = NULL, pt[2];
	int nr = 0, opt, rc = 0;
	long v;
	bool point = false;
	const char *output = NULL, *table = NULL;
	ft_chain chain;
	ft_eval *e = NULL;
	ft_regions *reg = NULL;
	ft_inverse *inv = NULL;

	cli_cols_init(&cols);
	cols.precision = 15;
	cli_cols_measures(&cols, "kfm");
	while (rc == 0 && (opt = getopt_long(argc, argv, so, lo, NULL)) != -1) {
		if (cli_robot_option(robot, opt, optarg))
			continue;
		switch (opt) {
		case 'm':
			rc = cli_one_measure(&cols, optarg) ? EXIT_USAGE : 0;
			break;
		case OPT_RADII:
			free(radii);
			rc = cli_parse_radii("--radii", optarg, &radii, &nr) ? EXIT_USAGE : 0;
			break;
		case OPT_REGION: rc = parse_regions(optarg, &md) ? EXIT_USAGE : 0; break;
		case OPT_SCAN:
			rc = cli_parse_int("--scan", optarg, 8, 10000000, &v) ? EXIT_USAGE : 0;
			md.scan = (int)v;
			break;
		case OPT_POINT:
			if ((v = ft_parse_list(optarg, pt, 3, "--point")) != 2) {
				if (v >= 0)     /* else ft_parse_list said why */
					ft_error("--point: '%s' is not X,Y", optarg);
				rc = EXIT_USAGE;
			}
			point = true;
			break;
		case OPT_TABLE: table = optarg; break;
		case 'o': output = optarg; break;
		case 'f': rc = cli_cols_format_name(&cols, optarg, false) ? EXIT_USAGE : 0; break;
		case 'h':
			cmd_inverse_usage(stdout);
			return cli_finish_stdout();
		default:
			rc = cli_measure_option(&cols, opt, optarg);
			if (rc < 0)
				rc = cli_bad_option("inverse", opt, argv);
		}
	}
	if (rc == 0 && optind < argc) {
		ft_error("inverse: unexpected argument '%s'", argv[optind]);
		rc = EXIT_USAGE;
	}
	if (rc == 0 && point && radii) {
		ft_error("--point and --radii exclude each other");
		rc = EXIT_USAGE;
	}
	if (rc == 0 && table && !point) {
		ft_error("--table goes with --point");
		rc = EXIT_USAGE;
	}
	if (rc || (rc = cli_load_robot(robot, &chain)) || (rc = cli_cols_check(&cols, &chain)))
		goto done;
	if (chain.n != 3) {
		ft_error("inverse: inverse functions r -> (theta2, theta3) need a 3-link arm; this robot has %d", chain.n);
		rc = EXIT_USAGE;
		goto done;
	}
	double rmin, rmax;
	ft_selfmotion_workspace(&chain, &rmin, &rmax);
	if (!radii) {           /* the workspace's annulus in 300 steps */
		nr = 301;
		if (!(radii = malloc(sizeof *radii * (size_t)nr))) {
			ft_error("out of memory");
			rc = EXIT_DATA;
			goto done;
		}
		for (int i = 0; i < nr; i++)
			radii[i] = i == nr - 1 ? rmax : rmin + (rmax - rmin) * i / (nr - 1);
	}
	if (point) {
		nr = 1;
		radii[0] = hypot(pt[0], pt[1]);
	} else {
		nr = sort_radii(radii, nr);
	}
	for (int i = 0; i < nr; i++) {
		ft_psi_interval iv[2];
		char what[128], a[32], b[32], d[32];
		if (ft_selfmotion_intervals(&chain, radii[i], iv) > 0)
			continue;
		if (point)
			snprintf(what, sizeof what, "--point: (%s, %s) is %.17g m from the base", shortest(a, pt[0]),
			         shortest(b, pt[1]), radii[0]);
		else
			snprintf(what, sizeof what, "--radii: radius %s", shortest(a, radii[i]));
		if (radii[i] >= 0 && radii[i] < rmin)
			ft_error("%s%s inside the workspace's inner hole (radii %s to %s)", what, point ? "," : " is",
			         shortest(b, rmin), shortest(d, rmax));
		else if (point)
			ft_error("%s, out of the workspace of this arm", what);
		else
			ft_error("%s is out of the workspace of this arm (%s)", what,
			         radii[i] > rmax ? "out of reach" : "radii are distances, at least 0");
		rc = EXIT_USAGE;
		goto done;
	}
	md.m = cols.measure[0];
	e = cli_cols_eval(&cols, &chain);
	double zero[FT_MAX_LINKS] = {0};
	if (cols.k == 1 && !(reg = ft_regions_label(&chain, 1, 2, zero, 360))) {
		ft_error("out of memory");
		rc = EXIT_DATA;
		goto done;
	}
	if (!e) {
		rc = EXIT_DATA;
		goto done;
	}
	if (md.nregions && !reg) {
		ft_error("--region needs the regions of one locked joint (--failures 1)");
		rc = EXIT_USAGE;
		goto done;
	}
	for (int i = 0; i < md.nregions; i++)
		if (md.regions[i] > ft_regions_count(reg)) {
			ft_error("--region: there is no region %d: this arm has %d (ftanalyze regions)", md.regions[i],
			         ft_regions_count(reg));
			rc = EXIT_USAGE;
			goto done;
		}
	if (table && !(inv = cli_read_inverse(table))) {
		rc = EXIT_DATA;
		goto done;
	}
	cli_out out;
	FILE *f = cli_out_open(&out, output);
	char sep = cli_cols_sep(&cols), num[32];
	double scale = cols.radians ? 1 : 180 / FT_PI;
	if (!f) {
		rc = EXIT_DATA;
		goto done;
	}
	if (cols.header) {
		cli_cols_provenance(f, "inverse", &cols, &chain);
		fprintf(f, "# inverse of %s: %s per radius, each self-motion curve scanned at %d points a "
		        "branch, maxima refined by golden section", ft_measure_name(md.m),
		        md.nregions ? "the best maximum in regions" : "the global maximum", md.scan);
		for (int i = 0; i < md.nregions; i++)
			fprintf(f, "%s%d", i ? "," : " ", md.regions[i]);
		if (inv)
			fprintf(f, "; interpolated in the inverse table %s", table);
		fputc('\n', f);
		if (cols.format != CLI_CSV)
			fputs("# ", f);
		if (point)
			fprintf(f, "x%cy%ctheta1%ctheta2%ctheta3%c%s\n", sep, sep, sep, sep, sep, ft_measure_name(md.m));
		else
			fprintf(f, "r%ctheta2%ctheta3%c%s%cregion%cties\n", sep, sep, sep, ft_measure_name(md.m), sep, sep);
	}
	cli_progress prog;
	cli_progress_start(&prog, "inverse", "radii", nr);
	for (int i = 0; i < nr && rc == 0; i++) {
		ft_curve_max c;
		cli_progress_step(&prog, i);
		int id = 0, got;
		double t1 = 0, t2, t3, val;
		if (inv) {      /* with --point: put back on the curve of |p|, theta1 by eq. (17) */
			double th[3], lo_r, hi_r;
			ft_inverse_range(inv, &lo_r, &hi_r);
			if (!(radii[i] >= lo_r && radii[i] <= hi_r) || ft_inverse_config(inv, &chain, pt, th)) {
				ft_error_at(table, 0, "radius %.17g is outside the table's %.17g to %.17g", radii[i], lo_r, hi_r);
				rc = EXIT_DATA;
				break;
			}
			t1 = th[0];
			t2 = th[1];
			t3 = th[2];
			ft_result res;
			if (ft_eval_run(e, th, &res) != FT_OK) {
				rc = cli_eval_failed(NULL, 0, "", FT_EINERTIA, &res, chain.n);
				break;
			}
			val = res.value[md.m];
			got = 1;
		} else {
			got = choose(e, reg, &md, radii[i], &c, &id);
			if (got < 0) {
				ft_result res = {.bad_joint = 0};
				rc = cli_eval_failed(NULL, 0, "", FT_EINERTIA, &res, chain.n);
				break;
			}
			t2 = c.theta[1];
			t3 = c.theta[2];
			val = c.value;
		}
		if (!got) {
			fprintf(f, "# r = %.17g: no maximum in the regions asked for\n", radii[i]);
			continue;
		}
		if (point) {
			if (!inv)
				t1 = ft_theta1(&chain, atan2(pt[1], pt[0]), t2, t3);
			double xs[5] = {pt[0], pt[1], t1 * scale, t2 * scale, t3 * scale};
			for (int q = 0; q < 5; q++) {
				cli_cols_number(num, &cols, xs[q]);
				if (q)
					fputc(sep, f);
				fputs(num, f);
			}
			cli_cols_number(num, &cols, val);
			fprintf(f, "%c%s\n", sep, num);
			continue;
		}
		cli_cols_number(num, &cols, radii[i]);
		fputs(num, f);
		double xs[3] = {t2 * scale, t3 * scale, val};
		for (int q = 0; q < 3; q++) {
			cli_cols_number(num, &cols, xs[q]);
			fprintf(f, "%c%s", sep, num);
		}
		if (id)
			fprintf(f, "%c%d%c", sep, id, sep);
		else
			fprintf(f, "%c-%c", sep, sep);
		print_ties(f, &c, e);
		fputc('\n', f);
	}
	cli_progress_end(&prog);
	rc = cli_out_close(&out, rc);
done:
	free(radii);
	ft_eval_free(e);
	ft_regions_free(reg);
	ft_inverse_free(inv);
	return rc;
}
