/* ftanalyze workspace: the reachable workspace, the workspace before a
 * failure inside artificial joint limits, after given joints lock, and the
 * failure-tolerant workspace, each a union of annuli with its area
 * bracketed; with --optimize the artificial limits that make the
 * failure-tolerant area largest (workspace.h).  Where joint 1 is limited
 * (or joint 1 locks before a limited joint) the annuli do not apply and
 * the sets come as certified cells instead (wsgrid.h), --optimize too. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"
#include "columns.h"
#include "ftanalyze/diag.h"
#include "ftanalyze/io.h"
#include "ftanalyze/sweep.h"
#include "ftanalyze/workspace.h"
#include "ftanalyze/wsgrid.h"

void cmd_workspace_usage(FILE *f)
{
	fputs("usage: ftanalyze [ROBOT OPTIONS] workspace [OPTIONS]\n\n"
	      "The reachable workspace, the workspace inside artificial joint limits (before a\n"
	      "failure), the workspace after given joints lock, and the failure-tolerant\n"
	      "workspace: the points reachable inside the artificial limits that stay reachable\n"
	      "whichever K joints lock, wherever inside their artificial ranges, the other\n"
	      "joints then using their physical ranges.  Where joint 1 turns freely every\n"
	      "workspace is a union of annuli, given with its radii and area, exact where\n"
	      "closed forms apply and certified brackets otherwise; else (or with --method\n"
	      "grid) certified quadtree cells give each area as a bracket.  Any robot of 3 to\n"
	      "32 links.\n\n"
	      "      --artificial L    artificial limits, one LO:HI (degrees, LO <= HI) or - (the\n"
	      "                        physical range) per joint, comma-separated (default: -)\n"
	      "      --optimize        find the artificial limits that maximize the\n"
	      "                        failure-tolerant area (instead of --artificial; on the\n"
	      "                        cells every joint's, for area(IN) at depth D - 1, the\n"
	      "                        rows at D, and --artificial is a start)\n"
	      "      --starts N        the optimizer's starting points, 1 to 100000 (default 16;\n"
	      "                        8 on the cells)\n"
	      "      --optimizer M     gradient (default: the simplex's best polished by a\n"
	      "                        projected gradient ascent) or simplex (Nelder-Mead only)\n"
	      "  -T, --threads N       threads for the optimizer's starts (default: every processor)\n"
	      "  -k, --failures K      K joints lock at once, 1 to n - 2 (default 1)\n"
	      "      --lock J@A,..     also the workspace after joints J lock at angles A (degrees)\n"
	      "      --boundary FILE   the boundary circles (cells: the IN and UNKNOWN cells), for gnuplot\n"
	      "      --method M        annuli, grid (certified cells) or auto (default: annuli\n"
	      "                        where they apply, else grid)\n"
	      "      --depth D         the cells' quadtree depth, 1 to 14 (default 8)\n"
	      "  -f, --format F        text (default) or csv\n"
	      CLI_PROVENANCE_USAGE
	      "  -P, --precision N     significant digits, 1 to 17 (default 10)\n"
	      "  -o, --output FILE     write the table to FILE, whole or not at all\n"
	      "      --no-header       omit the '#' header lines\n"
	      "  -h, --help            this help\n", f);
}

enum { OPT_ARTIFICIAL = OPT_CMD_FIRST, OPT_OPTIMIZE, OPT_STARTS, OPT_LOCK, OPT_BOUNDARY, OPT_METHOD, OPT_DEPTH, OPT_OPTIMIZER };
enum { METHOD_AUTO, METHOD_ANNULI, METHOD_GRID };

struct opts {
	cli_cols cols;
	const char *artificial, *lock, *boundary;
	bool optimize, optimizer_given;
	long starts, depth, threads;
	int method;
	ft_ws_opt_method optimizer;
};

static int take(void *ctx, int opt, const char *arg)
{
	struct opts *o = ctx;

	switch (opt) {
	case OPT_ARTIFICIAL: o->artificial = arg; return 0;
	case OPT_OPTIMIZE: o->optimize = true; return 0;
	case OPT_STARTS: return cli_parse_int("--starts", arg, 1, 100000, &o->starts) ? EXIT_USAGE : 0;
	case OPT_LOCK: o->lock = arg; return 0;
	case 'T': return cli_parse_int("--threads", arg, 1, 64, &o->threads) ? EXIT_USAGE : 0;
	case OPT_BOUNDARY: o->boundary = arg; return 0;
	case OPT_DEPTH: return cli_parse_int("--depth", arg, 1, FT_WSG_DEPTH_MAX, &o->depth) ? EXIT_USAGE : 0;
	case OPT_OPTIMIZER:
		o->optimizer_given = true;
		if (!strcmp(arg, "gradient") || !strcmp(arg, "simplex")) {
			o->optimizer = arg[0] == 'g' ? FT_WS_OPT_GRADIENT : FT_WS_OPT_SIMPLEX;
			return 0;
		}
		ft_error("--optimizer: '%s' is not gradient or simplex", arg);
		return EXIT_USAGE;
	case OPT_METHOD:
		if (!strcmp(arg, "auto") || !strcmp(arg, "annuli") || !strcmp(arg, "grid")) {
			o->method = arg[0] == 'a' ? (arg[1] == 'u' ? METHOD_AUTO : METHOD_ANNULI) : METHOD_GRID;
			return 0;
		}
		ft_error("--method: '%s' is not annuli, grid or auto", arg);
		return EXIT_USAGE;
	default: return cli_measure_option(&o->cols, opt, arg);       /* -k, -f, -P, -o, --no-header */
	}
}

/* --artificial: like --limits, and LO = HI holds a joint at one angle. */
static int parse_artificial(const char *list, const ft_chain *c, ft_ranges *r)
{
	char buf[4096], *save = NULL;
	int n = 0;

	ft_ranges_physical(c, r);
	if (strlen(list) >= sizeof buf) {
		ft_error("--artificial: longer than %zu characters", sizeof buf - 1);
		return EXIT_USAGE;
	}
	if (!list[0] || strstr(list, ",,") || list[0] == ',' || list[strlen(list) - 1] == ',') {
		ft_error("--artificial: empty entry in '%s'", list);
		return EXIT_USAGE;
	}
	strcpy(buf, list);
	for (char *t = strtok_r(buf, ",", &save); t; t = strtok_r(NULL, ",", &save), n++) {
		const char *why;
		bool lim;
		double lo, hi;
		if (n == c->n) {
			ft_error("--artificial: more values than the robot's %d joints", c->n);
			return EXIT_USAGE;
		}
		char *colon = strchr(t, ':');
		if (colon && !strchr(colon + 1, ':') && strcmp(t, "-")) {
			*colon = 0;
			double a, b;
			if (!ft_parse_number(t, &a) && !ft_parse_number(colon + 1, &b) && a == b && fabs(a) <= 360) {
				r->lo[n] = r->hi[n] = a * (FT_PI / 180);
				continue;
			}
			*colon = ':';
		}
		if (ft_parse_limit(t, &lim, &lo, &hi, &why)) {
			ft_error("--artificial: joint %d: '%s' %s", n + 1, t, why);
			return EXIT_USAGE;
		}
		if (lim) {
			r->lo[n] = lo;
			r->hi[n] = hi;
		}
	}
	if (n != c->n) {
		ft_error("--artificial: %d values but the robot has %d joints", n, c->n);
		return EXIT_USAGE;
	}
	return 0;
}

/* --lock J@A,..: the joints (1-based in the option) and angles. */
static int parse_lock(const char *list, const ft_chain *c, int *joints, double *angles, int *k)
{
	char buf[4096], *save = NULL;

	*k = 0;
	if (strlen(list) >= sizeof buf || !list[0]) {
		ft_error("--lock: give J@A,.. (joints, 1 to %d, and their angles in degrees)", c->n);
		return EXIT_USAGE;
	}
	strcpy(buf, list);
	for (char *t = strtok_r(buf, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
		char *at = strchr(t, '@'), whole[64];
		double j, a;
		snprintf(whole, sizeof whole, "%s", t);
		if (!at || (*at = 0, ft_parse_number(t, &j)) || ft_parse_number(at + 1, &a) || j != floor(j) || j < 1 ||
		    j > c->n) {
			ft_error("--lock: '%s' is not J@A with a joint 1 to %d and an angle in degrees", whole, c->n);
			return EXIT_USAGE;
		}
		for (int i = 0; i < *k; i++)
			if (joints[i] == (int)j - 1) {
				ft_error("--lock: joint %d given twice", (int)j);
				return EXIT_USAGE;
			}
		if (*k == c->n - 2) {
			ft_error("--lock: more than %d joints locked leave no workspace of area (the robot has %d)", c->n - 2,
			         c->n);
			return EXIT_USAGE;
		}
		joints[*k] = (int)j - 1;
		angles[(*k)++] = a * (FT_PI / 180);
	}
	return 0;
}

/* The message for a workspace status: 0 or the exit code. */
static int ws_failed(ft_status st, ft_ws_why why, int joint, const ft_chain *c, int K)
{
	switch (why) {
	case FT_WS_OK: break;
	case FT_WS_BASE_LIMITED:
		ft_error("workspace: joint 1 has limits (physical or --artificial): the workspace is computed for arms "
		         "whose first joint turns freely, where every workspace is a union of annuli about the base");
		return EXIT_USAGE;
	case FT_WS_OUTSIDE:
		ft_error("workspace: joint %d: the artificial range (or the lock angle) is not inside the joint's physical "
		         "limits", joint + 1);
		return EXIT_USAGE;
	case FT_WS_K_RANGE:
		ft_error("--failures: %d joints locked of %d leave no workspace of area (1 to %d for this robot)", K, c->n,
		         c->n - 2);
		return EXIT_USAGE;
	case FT_WS_LOCKED_BASE:
		ft_error("workspace: when joint 1 locks, joint %d becomes the locked arm's base, and it has physical limits: "
		         "that workspace is not an annulus, which this command does not compute yet", joint + 1);
		return EXIT_USAGE;
	case FT_WS_SUBSETS:
		ft_error("--failures: C(%d, %d) failure sets exceed the limit of %ld", c->n, K, FT_MAX_SUBSETS);
		return EXIT_USAGE;
	}
	if (st == FT_OK || st == FT_ELIMIT)
		return 0;
	ft_error("workspace: %s", ft_strerror(st));
	return EXIT_DATA;
}

static void range_text(FILE *f, const ft_ranges *r, const ft_ranges *phys, int n)
{
	for (int j = 0; j < n; j++) {
		if (r->lo[j] == phys->lo[j] && r->hi[j] == phys->hi[j])
			fputs(" -", f);
		else
			fprintf(f, " %.10g:%.10g", r->lo[j] * (180 / FT_PI), r->hi[j] * (180 / FT_PI));
	}
}

static void put(FILE *f, const cli_cols *cols, double v)
{
	char num[40];

	cli_cols_number(num, cols, v);
	fprintf(f, "%c%s", cli_cols_sep(cols), num);
}

static void rows(FILE *f, const cli_cols *cols, const char *name, const ft_ws_set *s)
{
	if (s->count == 0) {
		fprintf(f, "%s%c0", name, cli_cols_sep(cols));
		put(f, cols, 0);
		put(f, cols, 0);
		put(f, cols, NAN);
		put(f, cols, NAN);
		put(f, cols, 0);
		put(f, cols, s->area.hi);
		fputc('\n', f);
	}
	for (int i = 0; i < s->count; i++) {
		const ft_annulus *a = &s->a[i];
		double lo = FT_PI * (a->rout.lo * a->rout.lo - a->rin.hi * a->rin.hi);
		double hi = FT_PI * (a->rout.hi * a->rout.hi - a->rin.lo * a->rin.lo);
		fprintf(f, "%s%c%d", name, cli_cols_sep(cols), i + 1);
		put(f, cols, a->cx);
		put(f, cols, a->cy);
		put(f, cols, (a->rin.lo + a->rin.hi) / 2);
		put(f, cols, (a->rout.lo + a->rout.hi) / 2);
		put(f, cols, (lo + hi) / 2);
		put(f, cols, (hi - lo) / 2);
		fputc('\n', f);
	}
}

static double mid(ft_span s) { return (s.lo + s.hi) / 2; }

static void circles(FILE *d, const char *name, const ft_ws_set *s)
{
	for (int i = 0; i < s->count; i++)
		for (int b = 0; b < 2; b++) {
			double r = mid(b ? s->a[i].rout : s->a[i].rin);
			if (r <= 0)
				continue;
			for (int t = 0; t <= 360; t++)
				fprintf(d, "%s %d %.10g %.10g\n", name, i + 1, s->a[i].cx + r * cos(t * FT_PI / 180),
				        s->a[i].cy + r * sin(t * FT_PI / 180));
			fputc('\n', d);
		}
}

/* Do the annuli apply: joint 1 free (physically and artificially), and,
 * where joint 1 can lock (a failure or --lock), the first free joint after
 * the locked ones without physical limits? */
static bool annuli_apply(const ft_chain *c, const ft_ranges *art, int K, const int *locks, int nlock)
{
	if (c->limited[0] || art->hi[0] - art->lo[0] < 2 * FT_PI * (1 - 1e-15))
		return false;
	/* a failure set with joint 1 may hold joints 1..K, the first free one K + 1
	 * or any later one: every joint 2..K+1 must be free (as ft_ws_tolerant asks) */
	for (int j = 1; j <= K && j < c->n; j++)
		if (c->limited[j])
			return false;
	unsigned mask = 0;
	for (int i = 0; i < nlock; i++)
		mask |= 1u << locks[i];
	if (mask & 1) {
		int j = 0;
		while (j < c->n && (mask >> j & 1))
			j++;
		if (j < c->n && c->limited[j])
			return false;
	}
	return true;
}

static void grid_row(FILE *f, const cli_cols *cols, const char *name, const ft_wsg_set *s)
{
	fprintf(f, "%s", name);
	put(f, cols, (s->area.lo + s->area.hi) / 2);
	put(f, cols, (s->area.hi - s->area.lo) / 2);
	put(f, cols, s->area.lo);
	put(f, cols, s->area.hi);
	fprintf(f, "%c%ld%c%ld\n", cli_cols_sep(cols), s->n_in, cli_cols_sep(cols), s->n_unknown);
}

static void grid_cells(FILE *d, const char *name, const ft_wsg_set *s)
{
	for (long i = 0; i < s->ncells; i++)
		fprintf(d, "%s %s %.10g %.10g %.10g\n", name, s->cells[i].in ? "in" : "unknown", s->cells[i].x,
		        s->cells[i].y, s->cells[i].h);
}

/* The sets as certified cells (wsgrid.h): one row each; with --optimize
 * (oo not NULL) at the optimal limits, found first into *art. */
static int grid_run(const struct opts *o, const ft_chain *c, ft_ranges *art, const ft_ranges *phys, int K,
                    const int *locks, const double *angles, int nlock, ft_ws_opt *oo)
{
	ft_wsg_opts go = {(int)o->depth, o->boundary != NULL};
	ft_wsg_set set[4];
	const char *name[4] = {"reachable", "prefailure", "locked", "tolerant"};
	ft_ws_why why;
	int joint = -1, rc = 0;
	ft_status st = FT_OK;

	memset(set, 0, sizeof set);
	/* coarse to fine: the starts two levels coarser than the rows, the
	 * polish one (the defaults 6 and 7: tens of seconds on a 3-link arm) */
	ft_wsg_search plan = {go.depth > 2 ? go.depth - 2 : 1, go.depth > 1 ? go.depth - 1 : 1, 0, NULL, 0, false};
	ft_ranges start = *art;
	if (oo && o->artificial)
		plan.start = &start;
	if (oo)
		st = ft_wsg_optimize(c, K, oo, &go, &plan, art, &set[3], &why, &joint);
	if (oo && !st) {
		/* the rows for the limits as printed: read back through
		 * --artificial they give these bytes (a cell may turn at the 11th
		 * digit) */
		char text[4096];
		FILE *m = fmemopen(text, sizeof text, "w");
		ft_ranges r;
		if (!m)
			return ft_error("workspace: out of memory"), EXIT_DATA;
		range_text(m, art, phys, c->n);
		fclose(m);
		for (char *t = text; *t; t++)
			*t = *t == ' ' ? ',' : *t;
		if (parse_artificial(text + 1, c, &r))
			return EXIT_DATA;
		if (memcmp(&r, art, sizeof r)) {
			*art = r;
			ft_wsg_set_free(&set[3]);
			st = ft_wsg_tolerant(c, art, K, &go, &set[3], &why, &joint);
		}
	}
	if (!st)
		st = ft_wsg_reachable(c, phys, &go, &set[0], &why, &joint);
	bool same = true;
	for (int j = 0; j < c->n; j++)
		same = same && art->lo[j] == phys->lo[j] && art->hi[j] == phys->hi[j];
	if (!st && same) {
		/* no artificial limits: the pre-failure set is the reachable one */
		set[1] = set[0];
		set[1].cells = NULL;
		if (set[0].ncells) {
			set[1].cells = malloc(sizeof *set[1].cells * (size_t)set[0].ncells);
			if (set[1].cells)
				memcpy(set[1].cells, set[0].cells, sizeof *set[1].cells * (size_t)set[0].ncells);
			else
				st = FT_ENOMEM, set[1].ncells = 0;
		}
	} else if (!st) {
		st = ft_wsg_reachable(c, art, &go, &set[1], &why, &joint);
	}
	if (!st && nlock)
		st = ft_wsg_locked(c, nlock, locks, angles, &go, &set[2], &why, &joint);
	if (!st && !oo)
		st = ft_wsg_tolerant(c, art, K, &go, &set[3], &why, &joint);
	if (st && (rc = ws_failed(st, why, joint, c, K)) == 0)
		rc = EXIT_DATA;
	if (rc)
		goto out;
	cli_out out;
	FILE *f = cli_cols_open(&out, &o->cols);
	if (!f) {
		rc = EXIT_DATA;
		goto out;
	}
	if (o->cols.header) {
		double side = 2 * set[0].half / (1 << set[0].depth);
		fprintf(f, "# ftanalyze %s workspace\n", FTANALYZE_VERSION);
		cli_print_robot_header(f, c);
		fputs("# artificial limits (degrees; - for the physical range):", f);
		range_text(f, art, phys, c->n);
		fprintf(f, "%s\n", oo ? " (optimal, --optimize)" : "");
		if (oo)
			fprintf(f, "# optimizer: on the cells, every joint's limits: a Nelder-Mead simplex multistart on sin^2 "
			        "maps of the ranges, maximizing area(IN) at depth %d, its best polished at depth %d%s, from %d "
			        "Halton starts; %ld trial sets evaluated; optimal for that figure as far as the search "
			        "found, not certified: the rows below certify these limits' sets at depth %d%s\n",
			        plan.explored, plan.polish,
			        oo->method == FT_WS_OPT_SIMPLEX ? " by restarted simplices" :
			        " by restarted simplices and a compass search", oo->starts, oo->evals, set[0].depth,
			        !plan.start ? "" : plan.kept_start ? "; the --artificial start kept (the search certified less)" :
			        "; --artificial a start too");
		fprintf(f, "# %d joint%s lock%s at once (%ld failure sets), anywhere inside their artificial ranges\n", K,
		        K == 1 ? "" : "s", K == 1 ? "s" : "", ft_measure_subset_count(c->n, K));
		if (nlock) {
			fputs("# locked:", f);
			for (int i = 0; i < nlock; i++)
				fprintf(f, " joint %d at %.10g", locks[i] + 1, angles[i] * (180 / FT_PI));
			fputs(" degrees\n", f);
		}
		fprintf(f, "# method: certified cells, a quadtree of depth %d over [-%.10g, %.10g]^2 (finest cells %.4g m "
		        "a side), %ld cells classified; area = the middle of the bracket [area(IN), area(IN) + "
		        "area(UNKNOWN)], area_error its half-width (the error bound)\n", set[0].depth, set[0].half,
		        set[0].half, side, set[0].classified + set[1].classified + set[2].classified + set[3].classified);
		char sep = cli_cols_sep(&o->cols);
		fprintf(f, "%sset%carea%carea_error%carea_lo%carea_hi%cin_cells%cunknown_cells\n",
		        o->cols.format == CLI_CSV ? "" : "# ", sep, sep, sep, sep, sep, sep);
	}
	for (int i = 0; i < 4; i++)
		if (i != 2 || nlock)
			grid_row(f, &o->cols, name[i], &set[i]);
	if (o->cols.header) {
		ft_span t = set[3].area, r = set[0].area;
		fprintf(f, "# failure-tolerant area %.10g m^2 (bracket %.10g to %.10g, error bound %.4g), %.4g to %.4g %% "
		        "of the reachable workspace\n", (t.lo + t.hi) / 2, t.lo, t.hi, (t.hi - t.lo) / 2,
		        r.hi > 0 ? 100 * t.lo / r.hi : 0, r.lo > 0 ? 100 * t.hi / r.lo : 0);
	}
	rc = cli_out_close(&out, 0);
	if (rc == 0 && o->boundary) {
		cli_out bo;
		FILE *d = cli_out_open(&bo, o->boundary);
		if (!d) {
			rc = EXIT_DATA;
			goto out;
		}
		fprintf(d, "# ftanalyze %s workspace --boundary: set state x y half (the IN and UNKNOWN cells, centre and "
		        "half-side; gnuplot: using 3:4:5:5 with boxxyerror)\n", FTANALYZE_VERSION);
		for (int i = 0; i < 4; i++)
			if (i != 2 || nlock)
				grid_cells(d, name[i], &set[i]);
		rc = cli_out_close(&bo, 0);
	}
out:
	for (int i = 0; i < 4; i++)
		ft_wsg_set_free(&set[i]);
	return rc;
}

int cmd_workspace(int argc, char **argv, cli_robot *robot)
{
	static const struct option lo[] = {
		CLI_ROBOT_OPTIONS,
		{"artificial", required_argument, NULL, OPT_ARTIFICIAL},
		{"optimize", no_argument, NULL, OPT_OPTIMIZE},
		{"starts", required_argument, NULL, OPT_STARTS},
		{"optimizer", required_argument, NULL, OPT_OPTIMIZER},
		{"threads", required_argument, NULL, 'T'},
		{"failures", required_argument, NULL, 'k'},
		{"lock", required_argument, NULL, OPT_LOCK},
		{"boundary", required_argument, NULL, OPT_BOUNDARY},
		{"method", required_argument, NULL, OPT_METHOD},
		{"depth", required_argument, NULL, OPT_DEPTH},
		CLI_OPT_FORMAT, CLI_OPT_PROVENANCE, CLI_OPT_PRECISION, CLI_OPT_OUTPUT, CLI_OPT_NO_HEADER, CLI_OPT_END,
	};
	static const cli_command cmd = {"workspace", ":k:T:f:P:o:h", lo, cmd_workspace_usage, false, NULL};
	struct opts o = {.depth = FT_WSG_DEPTH_DEFAULT};
	ft_chain c;
	ft_ranges art, phys;
	ft_ws_set reach, pre, tol, lk;
	ft_ws_why why;
	int rc, joint = -1, locks[FT_MAX_LINKS], nlock = 0;
	double angles[FT_MAX_LINKS];
	unsigned worst = 0;
	ft_status st;

	cli_cols_init(&o.cols, "km", 10, false);
	if ((rc = cli_options(argc, argv, &cmd, robot, take, &o, &o.cols)) != CLI_GO_ON)
		return rc;
	if ((rc = cli_cols_side_output(&o.cols, "--boundary", o.boundary)))
		return rc;
	if (o.optimizer_given && !o.optimize) {
		ft_error("workspace: --optimizer chooses --optimize's method: give --optimize too");
		return EXIT_USAGE;
	}
	if ((rc = cli_load_robot(robot, &c)))
		return rc;
	if (c.n < 3) {
		ft_error("workspace: a robot of %d links keeps no workspace of area after a failure (3 to %d links)", c.n,
		         FT_MAX_LINKS);
		return EXIT_USAGE;
	}
	int K = o.cols.k;
	ft_ranges_physical(&c, &phys);
	art = phys;
	if (o.artificial && (rc = parse_artificial(o.artificial, &c, &art)))
		return rc;
	if (o.lock && (rc = parse_lock(o.lock, &c, locks, angles, &nlock)))
		return rc;
	if (o.method == METHOD_GRID || (o.method == METHOD_AUTO && !annuli_apply(&c, &art, K, locks, nlock))) {
		/* 8 starts by default on the cells: each trial set there costs tens of
		 * milliseconds at depth 6 */
		ft_ws_opt go = {.starts = o.starts ? (int)o.starts : 8, .method = o.optimizer,
		                .threads = o.threads ? (int)o.threads : ft_sweep_processors()};
		return grid_run(&o, &c, &art, &phys, K, locks, angles, nlock, o.optimize ? &go : NULL);
	}
	if (o.optimize && o.artificial) {
		ft_error("workspace: --optimize finds the artificial limits: give it or --artificial, not both (on the "
		         "annuli; on the certified cells --artificial is a start)");
		return EXIT_USAGE;
	}
	/* each status read after its call: the order of a call's arguments is unspecified */
	st = ft_ws_reachable(&c, &phys, &reach, &why, &joint);
	if ((rc = ws_failed(st, why, joint, &c, K)))
		return rc;
	ft_ws_opt oo = {.starts = o.starts ? (int)o.starts : 16, .method = o.optimizer,
	                .threads = o.threads ? (int)o.threads : ft_sweep_processors(), .fine = true};
	if (o.optimize) {
		st = ft_ws_optimize_with(&c, K, &oo, &art, &tol, &why, &joint);
		if ((rc = ws_failed(st, why, joint, &c, K)))
			return rc;
	}
	st = ft_ws_reachable(&c, &art, &pre, &why, &joint);
	if ((rc = ws_failed(st, why, joint, &c, K)))
		return rc;
	st = ft_ws_tolerant(&c, &art, K, &tol, &worst, &why, &joint);
	if ((rc = ws_failed(st, why, joint, &c, K)))
		return rc;
	if (nlock) {
		st = ft_ws_locked(&c, nlock, locks, angles, &lk, &why, &joint);
		if ((rc = ws_failed(st, why, joint, &c, K)))
			return rc;
	}

	cli_out out;
	FILE *f = cli_cols_open(&out, &o.cols);
	if (!f)
		return EXIT_DATA;
	bool exact = reach.exact && pre.exact && tol.exact && (!nlock || lk.exact);
	if (o.cols.header) {
		fprintf(f, "# ftanalyze %s workspace\n", FTANALYZE_VERSION);
		cli_print_robot_header(f, &c);
		fputs("# artificial limits (degrees; - for the physical range):", f);
		range_text(f, &art, &phys, c.n);
		fprintf(f, "%s\n", o.optimize ? " (optimal, --optimize)" : "");
		if (o.optimize)
			fprintf(f, "# optimizer: %s from %d Halton starts; %ld trial areas evaluated\n",
			        oo.method == FT_WS_OPT_SIMPLEX ? "Nelder-Mead simplex (GSL nmsimplex2) on sin^2 maps of the ranges" :
			        "Nelder-Mead simplex multistart, its best polished by a projected gradient ascent on the limits "
			        "(gradient sampling at kinks, a compass search last)", oo.starts, oo.evals);
		fprintf(f, "# %d joint%s lock%s at once (%ld failure sets), anywhere inside their artificial ranges; joint 1 "
		        "turns freely, so each workspace is a union of annuli\n", K, K == 1 ? "" : "s", K == 1 ? "s" : "",
		        ft_measure_subset_count(c.n, K));
		fprintf(f, "# radii %s; area_error: half the width of the area's bracket\n",
		        exact ? "by closed forms, exact to round-off" :
		        "from certified brackets (branch and bound with Taylor bounds); each radius is the middle of its "
		        "bracket");
		if (nlock) {
			fputs("# locked:", f);
			for (int i = 0; i < nlock; i++)
				fprintf(f, " joint %d at %.10g", locks[i] + 1, angles[i] * (180 / FT_PI));
			fputs(" degrees\n", f);
		}
		char sep = cli_cols_sep(&o.cols);
		fprintf(f, "%sset%cannulus%ccentre_x%ccentre_y%cr_in%cr_out%carea%carea_error\n",
		        o.cols.format == CLI_CSV ? "" : "# ", sep, sep, sep, sep, sep, sep, sep);
	}
	rows(f, &o.cols, "reachable", &reach);
	rows(f, &o.cols, "prefailure", &pre);
	if (nlock)
		rows(f, &o.cols, "locked", &lk);
	rows(f, &o.cols, "tolerant", &tol);
	if (o.cols.header) {
		double share = mid(reach.area) > 0 ? 100 * mid(tol.area) / mid(reach.area) : 0;
		fprintf(f, "# failure-tolerant area %.10g m^2 (bracket %.10g to %.10g), %.4g %% of the reachable workspace",
		        mid(tol.area), tol.area.lo, tol.area.hi, share);
		if (worst) {
			fputs("; most restrictive failure: joint", f);
			for (int j = 0, first = 1; j < c.n; j++)
				if (worst >> j & 1) {
					fprintf(f, "%s%d", first ? " " : "+", j + 1);
					first = 0;
				}
		}
		fputc('\n', f);
	}
	rc = cli_out_close(&out, 0);
	if (rc == 0 && o.boundary) {
		cli_out bo;
		FILE *d = cli_out_open(&bo, o.boundary);
		if (!d)
			return EXIT_DATA;
		fprintf(d, "# ftanalyze %s workspace --boundary: set annulus x y; blank lines between circles\n",
		        FTANALYZE_VERSION);
		circles(d, "reachable", &reach);
		circles(d, "prefailure", &pre);
		if (nlock)
			circles(d, "locked", &lk);
		circles(d, "tolerant", &tol);
		rc = cli_out_close(&bo, 0);
	}
	return rc;
}
