/* ftanalyze failure: follow a path up to time T with the pseudoinverse and,
 * given an inverse table, with its inverse function, then lock each joint
 * (or each set of K joints at once) there: the reachable workspace
 * afterwards, the guaranteed workspace, and whether the rest of the path can
 * be tracked (section VI, Fig. 10).  Any chain: the locked arm's annulus is
 * exact for every chain, and its part a limited base sweeps decided to
 * 1e-12 m (failure.h).  With --failure-mode free the failed
 * joints swing free instead (swing.h): no annulus, the tracking only. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"
#include "columns.h"
#include "ftanalyze/diag.h"
#include "ftanalyze/failure.h"
#include "ftanalyze/inverse.h"
#include "ftanalyze/io.h"
#include "ftanalyze/path.h"
#include "ftanalyze/selfmotion.h"
#include "ftanalyze/simulate.h"
#include "ftanalyze/swing.h"

#define GRID 1201       /* the guaranteed workspace's area on a 1201 x 1201 grid */

void cmd_failure_usage(FILE *f)
{
	fputs("usage: ftanalyze [ROBOT OPTIONS] failure --path FILE [--table FILE] [OPTIONS]\n\n"
	      "Follow the path with the pseudoinverse and, given an inverse table, with its\n"
	      "inverse function (as simulate does) up to time T, then lock each joint in turn\n"
	      "(or each set of K joints at once): the annulus the end effector still reaches,\n"
	      "the part of the rest of the path outside it, the guaranteed workspace\n"
	      "(reachable whichever joints lock), and a pseudoinverse simulation of the locked\n"
	      "arm along the rest of the path.  Any robot of 2 to 32 links; without --table\n"
	      "only the pseudoinverse is analysed.\n\n"
	      "      --path FILE       the path (required)\n"
	      "      --table FILE      an inverse table (from ftanalyze inverse): analyse its\n"
	      "                        inverse function too; the pseudoinverse starts from it\n"
	      "      --initial A,..    the pseudoinverse's initial configuration, n angles in\n"
	      "                        degrees (default: the table's, else for 3 links the kfm\n"
	      "                        inverse's; required for other robots without --table)\n"
	      "      --at T            the time of the failure, s (default 75)\n"
	      "  -k, --failures K      K joints locked at once, each set of K in turn, 1 to\n"
	      "                        n - 1 (default 1)\n"
	      "      --failure-mode M  locked (default): the failed joints lock; free: they swing\n"
	      "                        free with the dynamics, the healthy ones follow the rest\n"
	      "                        by resolved acceleration (no annulus, no workspace)\n"
	      "      --gains KP,KD     free mode: the feedback gains, 1/s^2 and 1/s (default 100,20)\n"
	      "      --max-error E     free mode: the end-effector error that loses the path, m\n"
	      "                        (default 0.01)\n"
	      "      --trace FILE      free mode: every row of each run (angles, rates, torques)\n"
	      "      --draw FILE       the arms at T, the annuli and the rest of the path, for gnuplot\n"
	      "      --grid FILE       the guaranteed workspace of each inverse on a grid, for gnuplot\n"
	      "  -P, --precision N     significant digits, 1 to 17 (default 10)\n"
	      "  -o, --output FILE     write the table to FILE, whole or not at all\n"
	      "      --no-header       omit the '#' header lines\n"
	      "  -h, --help            this help\n", f);
}

enum { OPT_PATH = OPT_CMD_FIRST, OPT_TABLE, OPT_INITIAL, OPT_AT, OPT_DRAW, OPT_GRID, OPT_MODE, OPT_GAINS,
       OPT_MAX_ERROR, OPT_TRACE };

struct opts {
	cli_cols cols;          /* cols.k: the joints locked at once */
	const char *pathfile, *table, *initial, *drawfile, *gridfile, *tracefile;
	double at;
	cli_swing swing;        /* the failure mode */
};

static int take(void *ctx, int opt, const char *arg)
{
	struct opts *o = ctx;
	long v;

	switch (opt) {
	case OPT_PATH: o->pathfile = arg; return 0;
	case OPT_TABLE: o->table = arg; return 0;
	case OPT_INITIAL: o->initial = arg; return 0;
	case OPT_AT:
		if (ft_parse_number(arg, &o->at)) {
			ft_error("--at: '%s' %s", arg, ft_number_problem(arg));
			return EXIT_USAGE;
		}
		return 0;
	case 'k':
		if (cli_parse_int("--failures", arg, 1, FT_MAX_LINKS - 1, &v))
			return EXIT_USAGE;
		o->cols.k = (int)v;
		return 0;
	case OPT_DRAW: o->drawfile = arg; return 0;
	case OPT_GRID: o->gridfile = arg; return 0;
	case OPT_MODE: return cli_parse_failure_mode(arg, &o->swing);
	case OPT_GAINS: return cli_parse_gains(arg, &o->swing);
	case OPT_MAX_ERROR: return cli_parse_max_error(arg, &o->swing);
	case OPT_TRACE: o->tracefile = arg; return 0;
	default: return cli_measure_option(&o->cols, opt, arg);
	}
}

/* What the helpers share: the robot, the path, the table and the kfm
 * evaluator (owned, freed by cmd_failure), and at T the configurations of
 * the methods (0 pinv, 1 inverse; methods is 1 without a table), the sets
 * of locked joints (nsub sets of k, 0-based, in lexicographic order), each
 * method's locked arms (nsub each) and guaranteed workspace. */
struct failure {
	ft_chain chain;
	ft_path *path;
	ft_inverse *inv;
	ft_eval *kfm;
	int methods, k;
	long nsub;
	int *sets;
	ft_locked *lk[2];
	double init[FT_MAX_LINKS + 1];
	double reach;
	double conf[2][FT_MAX_LINKS];
	double rate[2][FT_MAX_LINKS];   /* free mode: the methods' joint rates at T */
	double area[2];
};

/* Has some locked arm's base joint (its first free one) a limit? */
static bool base_limited(const struct failure *s)
{
	for (int m = 0; m < s->methods; m++)
		for (long q = 0; q < s->nsub; q++)
			if (s->lk[m][q].reduced.n > 0 && s->lk[m][q].reduced.limited[0])
				return true;
	return false;
}

/* Check the options, load the robot, --initial's angles, the path and the
 * table into s, and check K and T.  0 or the exit status, after a message. */
static int failure_load(const struct opts *o, cli_robot *robot, struct failure *s)
{
	int rc, n, k = o->cols.k;

	if (!o->pathfile) {
		ft_error("failure: give the path (--path FILE)");
		return EXIT_USAGE;
	}
	if ((rc = cli_load_robot(robot, &s->chain)))
		return rc;
	n = s->chain.n;
	if (k > n - 1) {
		ft_error("--failures: %d locked joints leave no free joint of the %d (at most %d for this robot)", k, n,
		         n - 1);
		return EXIT_USAGE;
	}
	if ((s->nsub = ft_measure_subset_count(n, k)) < 0) {
		ft_error("--failures: C(%d, %d) locked-joint subsets exceed the limit of %ld", n, k, FT_MAX_SUBSETS);
		return EXIT_USAGE;
	}
	if (o->initial) {
		int ninit = ft_parse_list(o->initial, s->init, FT_MAX_LINKS + 1, "--initial");
		if (ninit < 0)
			return EXIT_USAGE;
		if (ninit != n) {
			ft_error("--initial: %d angles for a robot of %d joints", ninit, n);
			return EXIT_USAGE;
		}
	} else if (n != 3 && !o->table) {
		ft_error("failure: --initial is required for a robot of %d joints unless an inverse table gives the start",
		         n);
		return EXIT_USAGE;
	}
	if (!(s->path = cli_read_path(o->pathfile)) || (o->table && !(s->inv = cli_read_inverse_n(o->table, n))))
		return EXIT_DATA;
	double t0 = s->path->t[0], t1 = s->path->t[s->path->n - 1];
	if (!(o->at > t0 && o->at < t1)) {
		ft_error("--at: %g is not inside the path's time %g to %g", o->at, t0, t1);
		return EXIT_USAGE;
	}
	if (!o->initial && !o->table && ft_measure_eval_create(&s->chain, 1, 1u << FT_KFM, &s->kfm) != FT_OK) {
		ft_error("out of memory");
		return EXIT_DATA;
	}
	s->methods = o->table ? 2 : 1;
	s->k = k;
	return 0;
}

/* The pseudoinverse's configuration at the start: --initial's, the table's
 * or the kfm inverse's (cli_start_config).  0 or the exit status, after a
 * message. */
static int failure_start(const struct opts *o, struct failure *s, const double x0[2])
{
	double init[FT_MAX_LINKS];

	for (int i = 0; o->initial && i < s->chain.n; i++)
		init[i] = ft_angle_to_rad(s->init[i], false);
	return cli_start_config(&s->chain, o->initial ? init : NULL, o->pathfile, o->table, s->inv, s->kfm, x0,
	                        s->conf[0]);
}

/* Free mode: the methods' joint rates at T, as their rows there have them:
 * the pseudoinverse's J+ x'_d (open loop), the inverse function's central
 * differences along x'_d, (theta(x_d + h x'_d) - theta(x_d - h x'_d)) / 2h,
 * h = 1e-6 s (ft_simulate_inverse's).  0 or EXIT_DATA, after a message. */
static int failure_rates(const struct opts *o, struct failure *s, const double xT[2], const double vT[2])
{
	const ft_chain *c = &s->chain;
	ft_status st = ft_simulate_pinv_rates(c, s->conf[0], vT, s->rate[0]);

	if (st) {
		ft_error("failure: the pseudoinverse's rates at t = %g: %s", o->at, ft_strerror(st));
		return EXIT_DATA;
	}
	if (s->inv) {
		const double h = 1e-6;
		double xp[2] = {xT[0] + h * vT[0], xT[1] + h * vT[1]}, xm[2] = {xT[0] - h * vT[0], xT[1] - h * vT[1]};
		double tp[FT_MAX_LINKS], tm[FT_MAX_LINKS];
		int rc;
		if ((rc = cli_table_config(o->table, s->inv, c, xp, tp, "at --at")) ||
		    (rc = cli_table_config(o->table, s->inv, c, xm, tm, "at --at")))
			return rc;
		for (int i = 0; i < c->n; i++)
			s->rate[1][i] = remainder(tp[i] - tm[i], 2 * FT_PI) / (2 * h);
	}
	return 0;
}

/* The configurations at T (the pseudoinverse followed from its start, and
 * the table's inverse function), each set of K joints of each locked, and
 * the guaranteed workspaces.  0 or the exit status, after a message. */
static int failure_configure(const struct opts *o, struct failure *s)
{
	const ft_path *path = s->path;
	double x0[2] = {path->x[0], path->y[0]}, xT[2], vT[2], when = path->t[0];
	int rc, k = s->k;

	s->reach = ft_chain_reach(&s->chain);
	ft_path_on(path, ft_path_segment(path, o->at), o->at, xT, vT);
	if ((rc = failure_start(o, s, x0)))
		return rc;
	if (s->inv && (rc = cli_table_config(o->table, s->inv, &s->chain, xT, s->conf[1], "at --at")))
		return rc;
	double th[FT_MAX_LINKS];
	ft_status st = ft_failure_pinv_config(&s->chain, path, s->conf[0], o->at, 0.1, 1e-10, th, &when);
	if (st == FT_ESINGULAR || st == FT_EMAXITER) {
		ft_error("failure: the pseudoinverse simulation failed at t = %g", when);
		return EXIT_DATA;
	}
	if (st == FT_EDOM) {    /* the pseudoinverse's only domain error: a joint limit */
		ft_error("failure: the pseudoinverse leaves the joint limits at t = %.10g, before the failure at t = %g: "
		         "the task is not feasible for it inside the limits", when, o->at);
		return EXIT_DATA;
	}
	if (st) {
		ft_error("failure: %s", ft_strerror(st));
		return EXIT_DATA;
	}
	memcpy(s->conf[0], th, sizeof(double) * (size_t)s->chain.n);
	if (o->swing.free && (rc = failure_rates(o, s, xT, vT)))
		return rc;
	if (!(s->sets = malloc(sizeof(int) * (size_t)(s->nsub * k))) ||
	    !(s->lk[0] = malloc(sizeof(ft_locked) * (size_t)(s->methods * s->nsub)))) {
		ft_error("out of memory");
		return EXIT_DATA;
	}
	s->lk[1] = s->lk[0] + s->nsub;
	for (int i = 0; i < k; i++)
		s->sets[i] = i;
	for (long q = 1; q < s->nsub; q++) {
		memcpy(s->sets + q * k, s->sets + (q - 1) * k, sizeof(int) * (size_t)k);
		ft_measure_next_subset(s->sets + q * k, k, s->chain.n);
	}
	for (int m = 0; m < s->methods && st == FT_OK && !o->swing.free; m++) {
		for (long q = 0; q < s->nsub; q++)
			ft_failure_lock_set(&s->chain, s->conf[m], s->sets + q * k, k, &s->lk[m][q]);
		/* the guaranteed workspace: inside every annulus, on a grid */
		st = ft_failure_guaranteed_area(s->lk[m], (int)s->nsub, s->reach, GRID, &s->area[m]);
	}
	if (st) {
		ft_error("failure: %s", ft_strerror(st));
		return EXIT_DATA;
	}
	return 0;
}

/* The table (to -o or standard output): the header, then for each method and
 * set of locked joints the annulus, where the rest of the path leaves it,
 * and the locked arm's tracking.  0 or the exit status, after a message. */
static int failure_table(const struct opts *o, const struct failure *s)
{
	static const char *name[2] = {"pinv", "inverse"};
	const cli_cols *cols = &o->cols;
	const ft_chain *chain = &s->chain;
	double scale = 180 / FT_PI;
	char num[32], label[4 * FT_MAX_LINKS], which[64];
	int rc = 0, k = s->k;
	cli_out out;
	FILE *f = cli_out_open(&out, cols->output);

	if (!f)                 /* the open said why */
		return EXIT_DATA;
	if (k == 1)
		snprintf(which, sizeof which, "each joint locked");
	else
		snprintf(which, sizeof which, "each set of %d joints locked at once (%ld sets)", k, s->nsub);
	if (cols->header) {
		cli_cols_provenance(f, "failure", cols, chain);
		if (s->inv)
			fprintf(f, "# path %s, inverse table %s; %s at t = %g\n", o->pathfile, o->table, which, o->at);
		else
			fprintf(f, "# path %s, no inverse table: the pseudoinverse only (no inverse rows); %s at t = %g\n",
			        o->pathfile, which, o->at);
		fprintf(f, "# the pseudoinverse from %s at the start of the path\n",
		        o->initial ? "the configuration given (--initial)" : s->inv ? "the inverse table's configuration"
		        : "the kfm inverse's configuration");
		for (int m = 0; m < s->methods; m++) {
			fprintf(f, "# %s at t = %g: theta =", name[m], o->at);
			for (int i = 0; i < chain->n; i++)
				fprintf(f, " %.10g", remainder(s->conf[m][i], 2 * FT_PI) * scale);
			fprintf(f, " degrees; guaranteed workspace %.4g m^2 (grid of %d x %d points)\n", s->area[m], GRID,
			        GRID);
		}
		fprintf(f, "# joint: the locked joint%s; locked: %s, degrees; centre, r_min, r_max: the annulus reached "
		        "after the failure%s; unreachable: the first time the path leaves it; outside: the fraction of the "
		        "rest of the path outside it; tracking: the locked arm's pseudoinverse along the rest\n",
		        k == 1 ? "" : "s, joined by '+'", k == 1 ? "its angle" : "their angles, joined by ','",
		        base_limited(s) ? " (where the locked arm's base joint has limits, the part of it they sweep)" : "");
		fputs("# method joint locked centre_x centre_y r_min r_max unreachable outside tracking\n", f);
	}
	for (int m = 0; m < s->methods && rc == 0; m++) {
		for (long q = 0; q < s->nsub; q++) {
			const ft_locked *lk = &s->lk[m][q];
			const int *set = s->sets + q * k;
			ft_outside rest;
			ft_track tr;
			ft_status st;
			if ((st = ft_failure_outside(lk, s->path, o->at, 100000, &rest)) ||
			    (st = ft_failure_track(lk, s->path, o->at, 0.01, 1e-10, &tr))) {
				ft_error("failure: %s", ft_strerror(st));
				rc = EXIT_DATA;
				break;
			}
			cli_set_label(label, sizeof label, set, k);
			fprintf(f, "%s %s ", name[m], label);
			for (int i = 0; i < k; i++) {
				cli_cols_number(num, cols, remainder(s->conf[m][set[i]], 2 * FT_PI) * scale);
				fprintf(f, "%s%s", i ? "," : "", num);
			}
			double vals[4] = {lk->cx, lk->cy, lk->rmin, lk->rmax};
			for (int i = 0; i < 4; i++) {
				cli_cols_number(num, cols, vals[i]);
				fprintf(f, " %s", num);
			}
			if (!rest.leaves) {
				fputs(" -", f);
			} else {
				cli_cols_number(num, cols, rest.first);
				fprintf(f, " %s", num);
			}
			cli_cols_number(num, cols, rest.fraction);
			fprintf(f, " %s", num);
			if (tr.end == FT_TRACK_COMPLETES)
				fputs(" completes\n", f);
			else
				fprintf(f, " fails:%.6g:%s\n", tr.t, tr.end == FT_TRACK_SINGULAR ? "singular" :
				        tr.end == FT_TRACK_UNREACHABLE ? "unreachable" : tr.end == FT_TRACK_LIMIT ? "limit" : "off-path");
		}
	}
	return cli_out_close(&out, rc);
}

/* Free mode: the rows of a run to --trace (or none), and the first row's
 * sigma_min(SJ_F). */
struct trace {
	FILE *f;
	const char *method, *label;
	int n;
	double sigma;
	bool first;
};

static int trace_row(void *ctx, const ft_swing_row *r)
{
	struct trace *u = ctx;
	double scale = 180 / FT_PI;

	if (u->first) {
		u->sigma = r->sigma;
		u->first = false;
	}
	if (!u->f)
		return 0;
	fprintf(u->f, "%s %s %.10g", u->method, u->label, r->t);
	for (int i = 0; i < u->n; i++)
		fprintf(u->f, " %.10g", r->theta[i] * scale);
	for (int i = 0; i < u->n; i++)
		fprintf(u->f, " %.10g", r->thetadot[i] * scale);
	for (int i = 0; i < u->n; i++)
		fprintf(u->f, " %.10g", r->tau[i]);
	fprintf(u->f, " %.10g %.10g %.10g\n", r->err, r->sigma, r->energy);
	return 0;
}

/* Free mode: the table and the --trace file.  For each method and set the
 * failed joints' angles and rates at T, sigma_min(SJ_F) there, and the
 * tracking of the rest.  0 or the exit status, after a message. */
static int failure_free(const struct opts *o, const struct failure *s)
{
	static const char *name[2] = {"pinv", "inverse"};
	const cli_cols *cols = &o->cols;
	const ft_chain *chain = &s->chain;
	double scale = 180 / FT_PI;
	char num[32], label[4 * FT_MAX_LINKS];
	int rc = 0, k = s->k, n = chain->n;
	ft_swing_opts so = {o->swing.kp, o->swing.kd, o->swing.max_error, 0.01, 1e-10, FT_SIM_MAX_STEPS};
	cli_out out, tout;
	FILE *f = cli_out_open(&out, cols->output), *t = NULL;

	if (!f)
		return EXIT_DATA;
	if (o->tracefile && !(t = cli_out_open(&tout, o->tracefile)))
		return cli_out_close(&out, EXIT_DATA);
	if (cols->header) {
		cli_cols_provenance(f, "failure", cols, chain);
		fprintf(f, "# path %s, %s; %s at t = %g\n", o->pathfile, s->inv ? "inverse table" : "no inverse table: "
		        "the pseudoinverse only (no inverse rows)", k == 1 ? "each joint failed" : "each set of joints "
		        "failed at once", o->at);
		if (s->inv)
			fprintf(f, "# inverse table %s\n", o->table);
		fprintf(f, "# the pseudoinverse from %s at the start of the path\n",
		        o->initial ? "the configuration given (--initial)" : s->inv ? "the inverse table's configuration"
		        : "the kfm inverse's configuration");
		for (int m = 0; m < s->methods; m++) {
			fprintf(f, "# %s at t = %g: theta =", name[m], o->at);
			for (int i = 0; i < n; i++)
				fprintf(f, " %.10g", remainder(s->conf[m][i], 2 * FT_PI) * scale);
			fputs(" degrees, rates", f);
			for (int i = 0; i < n; i++)
				fprintf(f, " %.10g", s->rate[m][i] * scale);
			fputs(" degrees/s\n", f);
		}
		cli_swing_header(f, &o->swing, so.dt, so.tol, s->reach);
		fprintf(f, "# joint: the failed joint%s; angle, rate: %s at the failure (degrees, degrees/s%s); sigma: "
		        "sigma_min(SJ_F) there, m; tracking: the healthy joints along the rest; error: the largest "
		        "end-effector error over its rows, m (no annulus, unreachable or outside columns: a free-swinging "
		        "arm has no fixed workspace)\n", k == 1 ? "" : "s, joined by '+'",
		        k == 1 ? "the failed joint's" : "the failed joints'", k == 1 ? "" : ", joined by ','");
		fputs("# method joint angle rate sigma tracking error\n", f);
	}
	if (t) {
		fprintf(t, "# ftanalyze %s failure --trace: a block per method and set of failed joints, a row every %g "
		        "s; angles in degrees, rates in degrees/s, torques in N m (the failed joints' 0 to rounding), "
		        "error and sigma_min(SJ_F) in m, the kinetic energy in J\n# method joint t", FTANALYZE_VERSION,
		        so.dt);
		for (int i = 1; i <= n; i++)
			fprintf(t, " theta%d", i);
		for (int i = 1; i <= n; i++)
			fprintf(t, " rate%d", i);
		for (int i = 1; i <= n; i++)
			fprintf(t, " tau%d", i);
		fputs(" error sigma energy\n", t);
	}
	for (int m = 0; m < s->methods && rc == 0; m++) {
		for (long q = 0; q < s->nsub; q++) {
			const int *set = s->sets + q * k;
			unsigned long failed = 0;
			for (int i = 0; i < k; i++)
				failed |= 1UL << set[i];
			cli_set_label(label, sizeof label, set, k);
			struct trace u = {t, name[m], label, n, NAN, true};
			ft_track tr;
			ft_status st = ft_swing_track(chain, s->path, o->at, s->conf[m], s->rate[m], failed, &so, trace_row, &u,
			                              &tr);
			if (st == FT_EINERTIA) {
				ft_error("failure: --failure-mode free: joint%s %s cannot swing free: the links beyond %s no "
				         "mass or inertia (M_ff is singular)", k == 1 ? "" : "s", label, k == 1 ? "it have" :
				         "them have");
				rc = EXIT_DATA;
				break;
			}
			if (st) {
				ft_error("failure: %s", ft_strerror(st));
				rc = EXIT_DATA;
				break;
			}
			if (t)
				fputc('\n', t);
			fprintf(f, "%s %s ", name[m], label);
			for (int i = 0; i < k; i++) {
				cli_cols_number(num, cols, remainder(s->conf[m][set[i]], 2 * FT_PI) * scale);
				fprintf(f, "%s%s", i ? "," : "", num);
			}
			for (int i = 0; i < k; i++) {
				cli_cols_number(num, cols, s->rate[m][set[i]] * scale);
				fprintf(f, "%s%s", i ? "," : " ", num);
			}
			cli_cols_number(num, cols, u.sigma);
			fprintf(f, " %s", num);
			if (tr.end == FT_TRACK_COMPLETES)
				fputs(" completes", f);
			else
				fprintf(f, " fails:%.6g:%s", tr.t, tr.end == FT_TRACK_SINGULAR ? "singular" :
				        tr.end == FT_TRACK_LIMIT ? "limit" : "off-path");
			cli_cols_number(num, cols, tr.err);
			fprintf(f, " %s\n", num);
		}
	}
	if (t)
		rc = cli_out_close(&tout, rc);
	return cli_out_close(&out, rc);
}

/* With three free joints or more and the pivot at joint 2 of the locked
 * arm (ft_locked): the circles of radii dlo and dhi about the pivot at the
 * base's two limits, and the arcs the base's range sweeps with the pivot's
 * annulus straight on and folded back. */
static void draw_pivot_arcs(FILE *d, int m, const char *label, const ft_locked *k)
{
	const ft_chain *c = &k->reduced;
	double a = c->length[0], lo0 = c->lo[0], hi0 = c->hi[0], rad[2] = {k->dhi, k->dlo};

	for (int r = 0; r < 2; r++) {
		if (r && (k->dlo <= 1e-9 || k->dlo == k->dhi))
			continue;       /* no inner circle, or one drawn already */
		for (int e = 0; e < 2; e++) {
			for (int i = 0; i <= 360; i++) {
				double t0 = lo0 + (hi0 - lo0) * i / 360;
				fprintf(d, "arc %d %s %.10g %.10g\n", m, label, k->cx + a * cos(t0) + rad[r] * cos(t0 + e * FT_PI),
				        k->cy + a * sin(t0) + rad[r] * sin(t0 + e * FT_PI));
			}
			fputc('\n', d);
		}
		for (int e = 0; e < 2; e++) {
			double t0 = e ? hi0 : lo0;
			for (int i = 0; i <= 360; i++)
				fprintf(d, "arc %d %s %.10g %.10g\n", m, label, k->cx + a * cos(t0) + rad[r] * cos(i * FT_PI / 180),
				        k->cy + a * sin(t0) + rad[r] * sin(i * FT_PI / 180));
			fputc('\n', d);
		}
	}
}

/* The curves that bound the reach of a locked arm whose base joint has a
 * limit, with one or two free joints: the elbow circles at the base's two
 * limits, and the arcs the base's range sweeps with the elbow at its
 * limits, straight and folded (where its range allows); with more,
 * draw_pivot_arcs. */
static void draw_arcs(FILE *d, int m, const char *label, const ft_locked *k)
{
	const ft_chain *c = &k->reduced;
	double a = c->length[0], b = c->n > 1 ? c->length[1] : 0;
	double lo0 = c->lo[0], hi0 = c->hi[0], lo1 = -FT_PI, hi1 = FT_PI, elbow[4];
	int ne = 0;

	if (c->n > 2) {
		draw_pivot_arcs(d, m, label, k);
		return;
	}

	if (c->n > 1 && c->limited[1]) {
		lo1 = c->lo[1];
		hi1 = c->hi[1];
		elbow[ne++] = lo1;
		elbow[ne++] = hi1;
	}
	for (int e = 0; e < 2; e++) {   /* straight (0) and folded (pi), if inside the elbow's range */
		double w = fmod(e * FT_PI - lo1, 2 * FT_PI);
		if (w < 0)
			w += 2 * FT_PI;
		if (c->n > 1 && lo1 + w <= hi1)
			elbow[ne++] = e * FT_PI;
	}
	if (c->n == 1)
		elbow[ne++] = 0;
	for (int e = 0; e < ne; e++) {
		for (int i = 0; i <= 360; i++) {
			double t0 = lo0 + (hi0 - lo0) * i / 360;
			fprintf(d, "arc %d %s %.10g %.10g\n", m, label, k->cx + a * cos(t0) + b * cos(t0 + elbow[e]),
			        k->cy + a * sin(t0) + b * sin(t0 + elbow[e]));
		}
		fputc('\n', d);
	}
	for (int e = 0; c->n > 1 && e < 2; e++) {
		double t0 = e ? hi0 : lo0;
		for (int i = 0; i <= 360; i++) {
			double q = lo1 + (hi1 - lo1) * i / 360;
			fprintf(d, "arc %d %s %.10g %.10g\n", m, label, k->cx + a * cos(t0) + b * cos(t0 + q),
			        k->cy + a * sin(t0) + b * sin(t0 + q));
		}
		fputc('\n', d);
	}
}

/* --draw FILE: the arms at T, the circles of the annuli and the rest of the
 * path, for gnuplot.  0 or EXIT_DATA, after a message. */
static int failure_draw(const struct opts *o, const struct failure *s)
{
	const ft_chain *chain = &s->chain;
	double t1 = s->path->t[s->path->n - 1];
	char label[4 * FT_MAX_LINKS];
	cli_out out;
	FILE *d = cli_out_open(&out, o->drawfile);

	if (!d)
		return EXIT_DATA;
	fprintf(d, "# ftanalyze %s failure --draw: kind method joint x y; blank lines between curves\n",
	        FTANALYZE_VERSION);
	for (int m = 0; m < s->methods; m++) {
		double pos[2 * FT_MAX_LINKS + 2];
		ft_chain_positions(chain, s->conf[m], pos, NULL);
		for (int i = 0; i <= chain->n; i++)
			fprintf(d, "arm %d 0 %.10g %.10g\n", m, pos[2 * i], pos[2 * i + 1]);
		fputc('\n', d);
		for (long q = 0; q < s->nsub; q++) {
			const ft_locked *k = &s->lk[m][q];
			cli_set_label(label, sizeof label, s->sets + q * s->k, s->k);
			/* a limited base: arcs, but with the pivot beyond joint 2
			 * the circles of the annulus that bounds the reach */
			if (k->reduced.n > 0 && k->reduced.limited[0] && (k->reduced.n <= 2 || k->pivot == 1)) {
				draw_arcs(d, m, label, k);
				continue;
			}
			for (int b = 0; b < 2; b++) {
				double rr = b ? k->rmax : k->rmin;
				if (rr <= 1e-9 || (b && k->rmax == k->rmin))
					continue;       /* no inner circle, or a circle drawn once */
				for (int a = 0; a <= 360; a++)
					fprintf(d, "circle %d %s %.10g %.10g\n", m, label, k->cx + rr * cos(a * FT_PI / 180),
					        k->cy + rr * sin(a * FT_PI / 180));
				fputc('\n', d);
			}
		}
	}
	for (int i = 0; i <= 2000; i++) {
		double t = o->at + (t1 - o->at) * i / 2000, x[2], v[2];
		ft_path_on(s->path, ft_path_segment(s->path, t), t, x, v);
		fprintf(d, "path 0 0 %.10g %.10g\n", x[0], x[1]);
	}
	return cli_out_close(&out, 0);
}

/* --grid FILE: 1 where each configuration at T reaches whichever joints
 * lock, on a grid over the reach and a margin, for gnuplot.  0 or
 * EXIT_DATA, after a message. */
static int failure_grid(const struct opts *o, const struct failure *s)
{
	cli_out out;
	FILE *g = cli_out_open(&out, o->gridfile);
	int nsub = (int)s->nsub;

	if (!g)
		return EXIT_DATA;
	/* the reach and a margin of 1/15 of it: [-3.2, 3.2] for the paper's arm */
	const int G = 321;
	double half = s->reach * 16 / 15, h = 2 * half / (G - 1);
	fprintf(g, "# ftanalyze %s failure --grid: x y over [-%.10g, %.10g]^2, and 1 where %s at t = %g "
	        "reach%s whichever %s\n# x y pinv%s\n", FTANALYZE_VERSION, half, half,
	        s->inv ? "pinv's and the inverse's configurations" : "pinv's configuration (no inverse table)", o->at,
	        s->inv ? "" : "es", s->k == 1 ? "joint locks" : "set of joints locks", s->inv ? " inverse" : "");
	for (int a = 0; a < G; a++) {
		for (int b = 0; b < G; b++) {
			double x = -half + a * h, y = -half + b * h;
			fprintf(g, "%.6g %.6g %d", x, y, ft_failure_guaranteed(s->lk[0], nsub, x, y));
			if (s->inv)
				fprintf(g, " %d", ft_failure_guaranteed(s->lk[1], nsub, x, y));
			fputc('\n', g);
		}
		fputc('\n', g);
	}
	return cli_out_close(&out, 0);
}

int cmd_failure(int argc, char **argv, cli_robot *robot)
{
	static const struct option lo[] = {
		CLI_ROBOT_OPTIONS,
		{"path", required_argument, NULL, OPT_PATH},
		{"table", required_argument, NULL, OPT_TABLE},
		{"initial", required_argument, NULL, OPT_INITIAL},
		{"at", required_argument, NULL, OPT_AT},
		{"failures", required_argument, NULL, 'k'},
		{"draw", required_argument, NULL, OPT_DRAW},
		{"grid", required_argument, NULL, OPT_GRID},
		{"failure-mode", required_argument, NULL, OPT_MODE},
		{"gains", required_argument, NULL, OPT_GAINS},
		{"max-error", required_argument, NULL, OPT_MAX_ERROR},
		{"trace", required_argument, NULL, OPT_TRACE},
		CLI_OPT_PRECISION, CLI_OPT_OUTPUT, CLI_OPT_NO_HEADER, CLI_OPT_END,
	};
	static const cli_command cmd = {"failure", ":k:P:o:h", lo, cmd_failure_usage, false, NULL};
	struct opts o = {.at = 75};
	struct failure s = {0};
	int rc;

	cli_cols_init(&o.cols, "km", 10, false);
	cli_swing_init(&o.swing);
	if ((rc = cli_options(argc, argv, &cmd, robot, take, &o, &o.cols)) != CLI_GO_ON)
		return rc;
	if ((rc = cli_swing_check(&o.swing)))
		return rc;
	if (!o.swing.free && o.tracefile) {
		ft_error("--trace goes with --failure-mode free");
		return EXIT_USAGE;
	}
	if (o.swing.free && (o.drawfile || o.gridfile)) {
		ft_error("%s goes with --failure-mode locked: a free-swinging arm has no annulus or guaranteed workspace",
		         o.drawfile ? "--draw" : "--grid");
		return EXIT_USAGE;
	}
	const char *outs[4] = {o.cols.output, o.drawfile, o.gridfile, o.tracefile};
	const char *names[4] = {"-o", "--draw", "--grid", "--trace"};
	for (int a = 0; a < 4; a++)
		for (int b = a + 1; b < 4; b++)
			if ((a == 0 || outs[a]) && outs[b] && cli_same_output(outs[a], outs[b])) {
				ft_error("%s: '%s' is also %s's file: each output needs its own", names[b], outs[b], names[a]);
				return EXIT_USAGE;
			}
	if (!(rc = failure_load(&o, robot, &s)) && !(rc = failure_configure(&o, &s)) && o.swing.free)
		rc = failure_free(&o, &s);
	else if (rc == 0 && !(rc = failure_table(&o, &s)) && o.drawfile)
		rc = failure_draw(&o, &s);
	if (rc == 0 && o.gridfile)
		rc = failure_grid(&o, &s);
	ft_path_free(s.path);
	ft_inverse_free(s.inv);
	ft_measure_eval_free(s.kfm);
	free(s.sets);
	free(s.lk[0]);
	return rc;
}
