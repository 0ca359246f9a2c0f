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
#include "ftanalyze/manifold.h"
#include "ftanalyze/regions.h"
#include "ftanalyze/selfmotion.h"

void cmd_inverse_usage(FILE *f)
{
	fputs("usage: ftanalyze [ROBOT OPTIONS] inverse [OPTIONS]\n\n"
	      "The optimal inverse function: for each radius r, the configuration (theta2 ..\n"
	      "thetan) on the self-motion manifold of r where a measure is largest.  3 links: a\n"
	      "scan of each curve refined by golden section (GSL); more: a Sobol multistart over\n"
	      "the manifold with local searches, the best maximum followed from radius to radius\n"
	      "and every jump to another branch reported.  The table it prints is an inverse\n"
	      "table (ftanalyze-inverse(5)) for --table, simulate, failure, survival.\n\n"
	      "  -m, --measure M       the measure to maximize (default kfm)\n"
	      "  -k, --failures K      K joints locked at once for fault measures (default 1)\n"
	      "      --radii LIST      R1,R2,.. or LO:HI:STEP, sorted, repeats once (default the\n"
	      "                        workspace, inner radius to the reach, in 300 steps)\n"
	      "      --region IDS      3 links: the best maximum within these regions (ftanalyze\n"
	      "                        regions), comma-separated: a continuous inverse in one region\n"
	      "      --start A2,..     4 links or more: the branch of local maxima followed from\n"
	      "                        the configuration (theta2 .. thetan) nearest these angles\n"
	      "      --scan N          3 links: points scanned on each branch of a curve (default 720)\n"
	      "      --starts N        4 links or more: Sobol starts on each manifold (default\n"
	      "                        4096 (n - 2), at most 32768)\n"
	      "      --point X,Y       print the whole configuration for the end effector at (X, Y)\n"
	      "      --table FILE      with --point: interpolate this inverse table instead\n", f);
	cli_table_options_usage(f, 15, true);
}

struct mode {
	int regions[64], nregions;
	int scan;
	long starts;            /* n >= 4: 0 for the default */
	bool follow;            /* n >= 4: --start given */
	double start[FT_MAX_LINKS];     /* its angles, radians, theta2 .. at [1 ..] */
	int nstart;
	ft_measure_id m;
};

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

/* The command's work once its options are read. */
struct job {
	const ft_chain *chain;
	cli_cols *cols;
	struct mode *md;
	double *radii;          /* owned by the caller, who frees it */
	int nr;
	double pt[2];
	bool point;
	const char *table;
	ft_eval *e;             /* these three too */
	ft_regions *reg;
	ft_inverse *inv;
};

/* Refuse radii without a self-motion curve, saying why: the inner hole, out
 * of reach, negative.  0 or EXIT_USAGE. */
static int check_radii(const struct job *j, double rmin, double rmax)
{
	for (int i = 0; i < j->nr; i++) {
		ft_psi_interval iv[2];
		char what[128], a[32], b[32], d[32];
		double r = j->radii[i];
		if (j->chain->n == 3 ? ft_selfmotion_intervals(j->chain, r, iv) > 0 : r >= rmin && r <= rmax)
			continue;
		if (j->point)
			snprintf(what, sizeof what, "--point: (%s, %s) is %.17g m from the base", cli_shortest(a, j->pt[0]),
			         cli_shortest(b, j->pt[1]), r);
		else
			snprintf(what, sizeof what, "--radii: radius %s", cli_shortest(a, r));
		if (r >= 0 && r < rmin)
			ft_error("%s%s inside the workspace's inner hole (radii %s to %s)", what, j->point ? "," : " is",
			         cli_shortest(b, rmin), cli_shortest(d, rmax));
		else if (j->point)
			ft_error("%s, out of the workspace of this arm", what);
		else
			ft_error("%s is out of the workspace of this arm (%s)", what,
			         r > rmax ? "out of reach" : "radii are distances, at least 0");
		return EXIT_USAGE;
	}
	return 0;
}

/* The radii (the workspace's annulus in 300 steps by default, sorted, or
 * the point's), the evaluator, the regions, the table: 0 or the exit
 * status after a message. */
static int prepare(struct job *j)
{
	double rmin, rmax;
	int rc;

	int n = j->chain->n;
	if (n < 3) {
		ft_error("inverse: a robot of %d links has no redundancy: its configurations at a radius are two "
		         "elbows, not a manifold to optimize over", n);
		return EXIT_USAGE;
	}
	if (n == 3 && (j->md->follow || j->md->starts)) {
		ft_error("%s: for 4 links or more; the curves of a 3-link arm are scanned (--scan, --region)",
		         j->md->follow ? "--start" : "--starts");
		return EXIT_USAGE;
	}
	if (n > 3 && j->md->nregions) {
		ft_error("--region: the regions of inverse functions are those of 3-link arms; "
		         "for %d links follow a branch with --start", n);
		return EXIT_USAGE;
	}
	if (j->md->follow && j->md->nstart != n - 1) {
		ft_error("--start: %d angles for a robot of %d joints: give theta2 .. theta%d", j->md->nstart, n, n);
		return EXIT_USAGE;
	}
	if (j->md->follow && j->point) {
		ft_error("--start goes with a table of radii, not --point");
		return EXIT_USAGE;
	}
	ft_selfmotion_workspace(j->chain, &rmin, &rmax);
	if (!j->radii) {
		j->nr = 301;
		if (!(j->radii = malloc(sizeof *j->radii * (size_t)j->nr))) {
			ft_error("out of memory");
			return EXIT_DATA;
		}
		for (int i = 0; i < j->nr; i++)
			j->radii[i] = i == j->nr - 1 ? rmax : rmin + (rmax - rmin) * i / (j->nr - 1);
	}
	if (j->point) {
		j->nr = 1;
		j->radii[0] = hypot(j->pt[0], j->pt[1]);
	} else {
		j->nr = sort_radii(j->radii, j->nr);
	}
	if ((rc = check_radii(j, rmin, rmax)))
		return rc;
	j->md->m = j->cols->measure[0];
	/* a table's rows hold theta2 .. thetan: theta1 follows from where the
	 * end effector points (eq. 17), its limits are not the table's */
	ft_chain ec = *j->chain;
	if (!j->point)
		ec.limited[0] = false;
	j->e = cli_cols_eval(j->cols, &ec);
	if (n == 3 && j->cols->k == 1 && !(j->reg = ft_regions_arm(j->chain))) {
		ft_error("out of memory");
		return EXIT_DATA;
	}
	if (!j->e)
		return EXIT_DATA;
	if (j->md->nregions && !j->reg) {
		ft_error("--region needs the regions of one locked joint (--failures 1)");
		return EXIT_USAGE;
	}
	for (int i = 0; i < j->md->nregions; i++)
		if (j->md->regions[i] > ft_regions_count(j->reg)) {
			ft_error("--region: there is no region %d: this arm has %d (ftanalyze regions)", j->md->regions[i],
			         ft_regions_count(j->reg));
			return EXIT_USAGE;
		}
	if (j->table && !(j->inv = cli_read_inverse_n(j->table, n)))
		return EXIT_DATA;
	return 0;
}

/* The header's comment lines: provenance, then how the inverse was made. */
static void describe(FILE *f, const struct job *j)
{
	cli_cols_provenance(f, "inverse", j->cols, j->chain);
	if (j->chain->n > 3) {
		fprintf(f, "# inverse of %s: %s; each self-motion manifold sampled at %ld Sobol points of "
		        "theta1 .. theta%d on both elbows of the last two links, local maxima climbed on the manifold "
		        "(ftanalyze(1), OPTIMA ON A MANIFOLD)%s%s\n", ft_measure_name(j->md->m),
		        j->md->follow ? "the branch of local maxima followed from --start" :
		        "the global maximum per radius, ties to the one nearest the previous radius's",
		        j->md->starts ? j->md->starts : ft_manifold_starts_default(j->chain->n), j->chain->n - 2,
		        j->inv ? "; interpolated in the inverse table " : "", j->inv ? j->table : "");
		if (!j->point)
			fputs(j->cols->format == CLI_CSV ? "# branch: 1, then one more at each '# jump' line, where the best "
			      "maximum moves to another branch between two radii\n" : "# '# jump' lines: where the best "
			      "maximum moves to another branch between two radii\n", f);
		return;
	}
	fprintf(f, "# inverse of %s: %s per radius, each self-motion curve scanned at %d points a "
	        "branch, maxima refined by golden section", ft_measure_name(j->md->m),
	        j->md->nregions ? "the best maximum in regions" : "the global maximum", j->md->scan);
	for (int i = 0; i < j->md->nregions; i++)
		fprintf(f, "%s%d", i ? "," : " ", j->md->regions[i]);
	if (j->inv)
		fprintf(f, "; interpolated in the inverse table %s", j->table);
	fputc('\n', f);
}

/* ft_inverse_best failed at radius r: the message for its status. */
static int best_failed(const struct job *j, double r, ft_status st)
{
	char what[64];
	ft_result res = {.bad_joint = 0};

	snprintf(what, sizeof what, "inverse: r = %.17g: ", r);
	if (st == FT_ERANGE || st == FT_ELAPACK)
		return cli_eval_failed(NULL, 0, what, st, &res, j->chain->n);
	ft_error("%s%s", what, ft_strerror(st));
	return EXIT_DATA;
}

/* Whether the table has csv's column branch (n >= 4 links): where the text
 * has a '# jump' line, csv, which has no comment lines, counts branches. */
static bool branch_column(const struct job *j)
{
	return j->cols->format == CLI_CSV && j->chain->n > 3;
}

/* Copy text (len bytes, a last line ending in a newline) to f, the last
 * line with one more csv field, field, before its newline. */
static void append_field(FILE *f, const char *text, size_t len, const char *field)
{
	if (len && text[len - 1] == '\n')
		len--;
	fwrite(text, 1, len, f);
	fprintf(f, ",%s\n", field);
}

/* The table's header (unless --no-header): describe()'s provenance, then
 * the column names for the robot's links (and branch).  0 or EXIT_DATA
 * after a message. */
static int table_header(FILE *f, const struct job *j, const ft_inverse_style *style)
{
	char *prov = NULL, *head = NULL;
	size_t len = 0, hlen = 0;
	FILE *mem, *hmem = NULL;

	if (!j->cols->header)
		return 0;
	if (!(mem = open_memstream(&prov, &len)) || !(hmem = open_memstream(&head, &hlen))) {
		if (mem)
			fclose(mem);
		free(prov);
		ft_error("out of memory");
		return EXIT_DATA;
	}
	describe(mem, j);
	int bad = fclose(mem) || ft_inverse_write_header_n(hmem, style, prov, ft_measure_name(j->md->m), j->chain->n);
	bad |= fclose(hmem) != 0;
	if (!bad && branch_column(j))
		append_field(f, head, hlen, "branch");
	else if (!bad)
		fwrite(head, 1, hlen, f);
	free(prov);
	free(head);
	if (bad) {
		ft_error("inverse: cannot write the table's header");
		return EXIT_DATA;
	}
	return 0;
}

/* The ties column of a peak: the locked sets tied at the minimum, "1/3"
 * or "1+2/3+4". */
static void ties_text(const ft_eval *e, int k, const ft_peak *pk, char *buf, size_t size)
{
	size_t len = 0;

	buf[0] = 0;
	for (int t = 0; t < pk->nties && len + 1 < size; t++) {
		const int *js = ft_measure_eval_subset(e, pk->ties[t]);
		for (int q = 0; q < k && len + 1 < size; q++)
			len += (size_t)snprintf(buf + len, size - len, q ? "+%d" : t ? "/%d" : "%d", js[q] + 1);
	}
}

static double relative_distance(int n, const double *a, const double *b)
{
	double m = 0;

	for (int i = 1; i < n; i++)
		m = fmax(m, fabs(remainder(a[i] - b[i], 2 * FT_PI)));
	return m;
}

/* The best maximum at r for n >= 4 links: of the global maxima (within
 * 1e-9 of the best), the one nearest prev (relative angles), or the first
 * with prev NULL.  *jump: whether the branch of prev (climbed to r) ends
 * elsewhere, 1e-3 rad or more away, with *cont its value.  1 with *out, 0
 * if r has no maximum, 2 if no start on its manifold is inside the joint
 * limits, -1 after a message (*rc). */
static int best_n(const struct job *j, double r, const ft_peak *prev, ft_peak *out, bool *jump, double *cont,
                  int *rc)
{
	int n = j->chain->n;
	double x[2] = {r, 0};
	ft_manifold_opts mo = {j->md->starts, false};
	ft_manifold_peaks pk;
	ft_status st;

	*jump = false;
	if (j->md->follow) {
		st = ft_manifold_climb(j->e, j->md->m, x, prev->theta, out);
		if (st == FT_EDOM || st == FT_EMAXITER)
			return 0;
		if (st != FT_OK) {
			*rc = best_failed(j, r, st);
			return -1;
		}
		return 1;
	}
	if ((st = ft_manifold_maxima(j->e, j->md->m, x, &mo, &pk)) != FT_OK) {
		*rc = best_failed(j, r, st);
		return -1;
	}
	if (pk.count == 0) {
		int none = ft_chain_limited(ft_measure_eval_chain(j->e)) && pk.feasible == 0 ? 2 : 0;
		ft_manifold_peaks_free(&pk);
		return none;
	}
	int pick = 0;
	if (prev) {
		double top = pk.peak[0].value, dbest = INFINITY;
		for (int q = 0; q < pk.count && pk.peak[q].value >= top - 1e-9 * fabs(top); q++) {
			double d = relative_distance(n, pk.peak[q].theta, prev->theta);
			if (d < dbest) {
				dbest = d;
				pick = q;
			}
		}
		ft_peak c;
		if (ft_manifold_climb(j->e, j->md->m, x, prev->theta, &c) == FT_OK &&
		    relative_distance(n, c.theta, pk.peak[pick].theta) >= 1e-3) {
			*jump = true;
			*cont = c.value;
		}
	}
	*out = pk.peak[pick];
	ft_manifold_peaks_free(&pk);
	return 1;
}

/* The table for n >= 4 links: a row per radius, '# jump' comment lines
 * between rows where the best maximum changes branch (csv: the column
 * branch, 1 at the first row, one more at each jump). */
static int write_table_n(FILE *f, const struct job *j)
{
	ft_inverse_style style = {j->cols->radians, j->cols->precision, cli_cols_sep(j->cols), j->cols->header};
	char ties[FT_MAX_LINKS * 40];
	int n = j->chain->n, rc, branch = 1;
	ft_peak prev, cur;
	bool have = false;

	if ((rc = table_header(f, j, &style)))
		return rc;
	if (j->md->follow) {
		memset(&prev, 0, sizeof prev);
		memcpy(prev.theta, j->md->start, sizeof prev.theta);
		have = true;
	}
	cli_progress prog;
	cli_progress_start(&prog, j->cols->progress, "inverse", "radii", j->nr);
	for (int i = 0; i < j->nr; i++) {
		bool jump;
		double cont = 0, r = j->radii[i];
		cli_progress_step(&prog, i);
		int got = best_n(j, r, have ? &prev : NULL, &cur, &jump, &cont, &rc);
		if (got < 0)
			break;
		if (got == 2) {
			fprintf(f, "# r = %.17g: no configuration inside the joint limits on its self-motion manifold\n", r);
			have = false;
			continue;
		}
		if (got == 0) {
			fprintf(f, j->md->follow ? "# r = %.17g: the branch followed ends (no local maximum reached)\n"
			                         : "# r = %.17g: no maximum found\n", r);
			if (j->md->follow)
				break;
			have = false;
			continue;
		}
		if (jump)
			fprintf(f, "# jump between r = %.17g and r = %.17g: the best maximum moves to another branch; "
			        "the previous branch continues at %s = %.17g\n", j->radii[i - 1], r,
			        ft_measure_name(j->md->m), cont);
		ties_text(j->e, j->cols->k, &cur, ties, sizeof ties);
		branch += jump;
		if (branch_column(j)) {
			char *row = NULL, num[16];
			size_t len = 0;
			FILE *mem = open_memstream(&row, &len);
			if (!mem) {
				ft_error("out of memory");
				rc = EXIT_DATA;
				break;
			}
			ft_inverse_write_row_n(mem, &style, r, cur.theta + 1, n, cur.value, 0, ties);
			fclose(mem);
			snprintf(num, sizeof num, "%d", branch);
			append_field(f, row, len, num);
			free(row);
		} else {
			ft_inverse_write_row_n(f, &style, r, cur.theta + 1, n, cur.value, 0, ties);
		}
		prev = cur;
		have = true;
	}
	cli_progress_end(&prog);
	return rc;
}

/* The inverse table, a row per radius (ft_inverse_best; a comment line
 * where there is no maximum in the regions asked for). */
static int write_table(FILE *f, const struct job *j)
{
	if (j->chain->n > 3)
		return write_table_n(f, j);
	ft_inverse_style style = {j->cols->radians, j->cols->precision, cli_cols_sep(j->cols), j->cols->header};
	int rc;

	if ((rc = table_header(f, j, &style)))
		return rc;
	cli_progress prog;
	cli_progress_start(&prog, j->cols->progress, "inverse", "radii", j->nr);
	for (int i = 0; i < j->nr && rc == 0; i++) {
		ft_curve_max c;
		int id;
		ft_status st;
		cli_progress_step(&prog, i);
		st = ft_inverse_best(j->e, j->md->m, j->radii[i], j->md->scan, j->reg, j->md->regions, j->md->nregions,
		                     &c, &id);
		if (st != FT_OK) {
			rc = best_failed(j, j->radii[i], st);
			break;
		}
		if (id == -2) {
			fprintf(f, "# r = %.17g: no configuration inside the joint limits on its self-motion curve\n",
			        j->radii[i]);
			continue;
		}
		if (id < 0) {
			fprintf(f, "# r = %.17g: no maximum in the regions asked for\n", j->radii[i]);
			continue;
		}
		ft_inverse_row row = {j->radii[i], c.theta[1], c.theta[2], c.value, id, {0}, c.nties};
		for (int t = 0; t < c.nties; t++)
			row.ties[t] = ft_measure_eval_subset(j->e, c.ties[t])[0] + 1;
		ft_inverse_write_row(f, &style, &row);
	}
	cli_progress_end(&prog);
	return rc;
}

/* The configuration for --point: interpolated in the table and put back on
 * the curve, or the inverse's best maximum there; theta1 by eq. (17).
 * Returns 1 with theta and its value, 0 if no maximum is in the regions, 2
 * if none is inside the joint limits (the table's configuration is
 * outside them, or no point of the curve is inside), or -1 after a message
 * (*rc its exit status). */
static int point_config(const struct job *j, double *theta, double *val, int *rc)
{
	ft_result res;
	ft_status st;
	double r = j->radii[0];

	if (j->inv) {
		double lo_r, hi_r;
		ft_inverse_range(j->inv, &lo_r, &hi_r);
		if (!(r >= lo_r && r <= hi_r) || ft_inverse_config(j->inv, j->chain, j->pt, theta)) {
			ft_error_at(j->table, 0, "radius %.17g is outside the table's %.17g to %.17g", r, lo_r, hi_r);
			*rc = EXIT_DATA;
			return -1;
		}
		if ((st = ft_measure_eval_run(j->e, theta, &res)) != FT_OK) {
			*rc = cli_eval_failed(NULL, 0, "", st, &res, j->chain->n);
			return -1;
		}
		*val = res.value[j->md->m];
		return ft_chain_outside(j->chain, theta) >= 0 ? 2 : 1;
	}
	if (j->chain->n > 3) {
		ft_manifold_opts mo = {j->md->starts, false};
		ft_manifold_peaks pk;
		if ((st = ft_manifold_maxima(j->e, j->md->m, j->pt, &mo, &pk)) != FT_OK) {
			*rc = best_failed(j, r, st);
			return -1;
		}
		int got = pk.count > 0 ? 1 : ft_chain_limited(j->chain) && pk.feasible == 0 ? 2 : 0;
		if (got == 1) {
			memcpy(theta, pk.peak[0].theta, sizeof(double) * (size_t)j->chain->n);
			*val = pk.peak[0].value;
		}
		ft_manifold_peaks_free(&pk);
		return got;
	}
	ft_curve_max c;
	int id;
	double phi = ft_chain_limited(j->chain) ? atan2(j->pt[1], j->pt[0]) : NAN;
	st = ft_inverse_best_at(j->e, j->md->m, r, phi, j->md->scan, j->reg, j->md->regions, j->md->nregions, &c,
	                        &id);
	if (st != FT_OK) {
		*rc = best_failed(j, r, st);
		return -1;
	}
	if (id == -2)
		return 2;
	if (id < 0)
		return 0;
	theta[1] = c.theta[1];
	theta[2] = c.theta[2];
	theta[0] = ft_selfmotion_theta1(j->chain, atan2(j->pt[1], j->pt[0]), theta[1], theta[2]);
	*val = c.value;
	return 1;
}

/* --point: one row, x y theta1 .. thetan and the measure. */
static int write_point(FILE *f, const struct job *j)
{
	char sep = cli_cols_sep(j->cols), num[32];
	double scale = j->cols->radians ? 1 : 180 / FT_PI, th[FT_MAX_LINKS], val;
	int rc = 0, got, n = j->chain->n;

	if (j->cols->header) {
		describe(f, j);
		if (j->cols->format != CLI_CSV)
			fputs("# ", f);
		fprintf(f, "x%cy", sep);
		for (int i = 1; i <= n; i++)
			fprintf(f, "%ctheta%d", sep, i);
		fprintf(f, "%c%s\n", sep, ft_measure_name(j->md->m));
	}
	cli_progress prog;
	cli_progress_start(&prog, j->cols->progress, "inverse", "radii", 1);
	cli_progress_step(&prog, 0);
	got = point_config(j, th, &val, &rc);
	cli_progress_end(&prog);
	if (got == 0)
		fprintf(f, "# r = %.17g: no maximum in the regions asked for\n", j->radii[0]);
	if (got == 2)
		fprintf(f, "# r = %.17g: no configuration inside the joint limits %s\n", j->radii[0],
		        j->inv ? "from the table (its configuration there is outside them)" : "on its self-motion curve");
	if (got <= 0 || got == 2)
		return rc;
	double xs[FT_MAX_LINKS + 2] = {j->pt[0], j->pt[1]};
	for (int i = 0; i < n; i++)
		xs[i + 2] = th[i] * scale;
	for (int q = 0; q < n + 2; q++) {
		cli_cols_number(num, j->cols, xs[q]);
		if (q)
			fputc(sep, f);
		fputs(num, f);
	}
	cli_cols_number(num, j->cols, val);
	fprintf(f, "%c%s\n", sep, num);
	return 0;
}

enum { OPT_RADII = OPT_CMD_FIRST, OPT_REGION, OPT_SCAN, OPT_POINT, OPT_TABLE, OPT_START, OPT_STARTS };

struct opts {
	cli_cols cols;
	struct mode md;
	double *radii, pt[2];
	int nr;
	bool point;
	const char *table;
};

static int take(void *ctx, int opt, const char *arg)
{
	struct opts *o = ctx;
	long v;

	switch (opt) {
	case OPT_RADII:
		free(o->radii);
		return cli_parse_radii("--radii", arg, &o->radii, &o->nr) ? EXIT_USAGE : 0;
	case OPT_REGION: return parse_regions(arg, &o->md) ? EXIT_USAGE : 0;
	case OPT_SCAN:
		if (cli_parse_int("--scan", arg, 8, 10000000, &v))
			return EXIT_USAGE;
		o->md.scan = (int)v;
		return 0;
	case OPT_POINT:
		o->point = true;
		if ((v = ft_parse_list(arg, o->pt, 3, "--point")) != 2) {
			if (v >= 0)     /* else ft_parse_list said why */
				ft_error("--point: '%s' is not X,Y", arg);
			return EXIT_USAGE;
		}
		return 0;
	case OPT_TABLE: o->table = arg; return 0;
	case OPT_STARTS:
		return cli_parse_int("--starts", arg, 1, 10000000, &o->md.starts) ? EXIT_USAGE : 0;
	case OPT_START:
		o->md.follow = true;
		if ((v = ft_parse_list(arg, o->md.start + 1, FT_MAX_LINKS, "--start")) < 0)
			return EXIT_USAGE;
		o->md.nstart = (int)v;         /* in the user's unit until every option is read */
		return 0;
	default: return cli_measure_option(&o->cols, opt, arg);
	}
}

int cmd_inverse(int argc, char **argv, cli_robot *robot)
{
	static const struct option lo[] = {
		CLI_ROBOT_OPTIONS,
		{"measure", required_argument, NULL, 'm'},
		{"radii", required_argument, NULL, OPT_RADII},
		{"region", required_argument, NULL, OPT_REGION},
		{"scan", required_argument, NULL, OPT_SCAN},
		{"point", required_argument, NULL, OPT_POINT},
		{"table", required_argument, NULL, OPT_TABLE},
		{"start", required_argument, NULL, OPT_START},
		{"starts", required_argument, NULL, OPT_STARTS},
		{"failures", required_argument, NULL, 'k'},
		CLI_OPT_RADIANS, CLI_OPT_PRECISION, CLI_OPT_FORMAT, CLI_OPT_PROVENANCE, CLI_OPT_OUTPUT, CLI_OPT_NO_HEADER, CLI_OPT_LAPACK, CLI_OPT_END,
	};
	static const cli_command cmd = {"inverse", ":m:k:rP:f:o:h", lo, cmd_inverse_usage, false, NULL};
	struct opts o = {.md = {.scan = FT_INVERSE_SCAN}};
	int rc;
	ft_chain chain;
	ft_eval *e = NULL;
	ft_regions *reg = NULL;
	ft_inverse *inv = NULL;

	cli_cols_init(&o.cols, "kfm", 15, true);
	if ((rc = cli_options(argc, argv, &cmd, robot, take, &o, &o.cols)) != CLI_GO_ON) {
		free(o.radii);
		return rc;
	}
	rc = 0;
	cli_cols cols = o.cols;
	struct mode md = o.md;
	for (int i = 1; i <= md.nstart; i++)
		md.start[i] = ft_angle_to_rad(md.start[i], cols.radians);
	double *radii = o.radii, *pt = o.pt;
	int nr = o.nr;
	bool point = o.point;
	const char *table = o.table;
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
	struct job j = {&chain, &cols, &md, radii, nr, {pt[0], pt[1]}, point, table, NULL, NULL, NULL};
	rc = prepare(&j);
	radii = j.radii;
	e = j.e;
	reg = j.reg;
	inv = j.inv;
	if (rc)
		goto done;
	cli_out out;
	FILE *f = cli_cols_open(&out, &cols);
	if (!f) {
		rc = EXIT_DATA;
		goto done;
	}
	rc = point ? write_point(f, &j) : write_table(f, &j);
	rc = cli_out_close(&out, rc);
done:
	free(radii);
	ft_measure_eval_free(e);
	ft_regions_free(reg);
	ft_inverse_free(inv);
	return rc;
}
