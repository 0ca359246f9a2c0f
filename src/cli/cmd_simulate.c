/* ftanalyze simulate: track an end-effector path with the pseudoinverse or
 * with an inverse function (section VI of the paper, Figs. 8 and 9), and
 * with joints that lock on the way (--lock). */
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
#include "ftanalyze/jacobian.h"
#include "ftanalyze/path.h"
#include "ftanalyze/selfmotion.h"
#include "ftanalyze/simulate.h"

void cmd_simulate_usage(FILE *f)
{
	fputs("usage: ftanalyze [ROBOT OPTIONS] simulate --path FILE [OPTIONS]\n\n"
	      "Track an end-effector path (ftanalyze-path(5)): with the pseudoinverse,\n"
	      "theta-dot = J+ x-dot integrated by GSL's odeiv2; with the gradient method, the\n"
	      "pseudoinverse plus K (I - J+ J) grad m, the steepest ascent of a measure on the\n"
	      "null space; or with an inverse function (an inverse table of ftanalyze inverse,\n"
	      "or the optimum of kfm or dfm at each point).  One row every --dt and two at each\n"
	      "corner of the path (before and after the turn).  With --lock, joints lock on\n"
	      "the way: from then on the pseudoinverse of the joints left follows the path,\n"
	      "until it completes or the locked arm loses it.\n\n"
	      "      --path FILE       the path to follow (required)\n"
	      "      --method M        pinv (default), gradient or inverse\n"
	      "      --measure M       the measure the gradient method raises (km, dm, kfm,\n"
	      "                        dfm, rfm, sfm, sdfm, ekfm, edfm, erfm, esfm or esdfm)\n"
	      "                        or the inverse function without a table maximizes\n"
	      "                        (kfm or dfm); default kfm\n"
	      "      --null-gain K     the gradient method's gain, 1/s (default 1)\n"
	      "      --table FILE      the inverse table of --method inverse (without one, the\n"
	      "                        optimum at each row); for pinv and gradient it gives the\n"
	      "                        initial configuration (default: the kfm inverse)\n"
	      "      --initial A,..    pinv's or gradient's initial configuration instead (n\n"
	      "                        angles; required unless an inverse table gives the start,\n"
	      "                        or for 3 links the kfm inverse)\n"
	      "      --lock J@T        joint J (from 1) locks at time T, s; J+J2+..@T locks\n"
	      "                        several at once; repeat for one failure after another\n"
	      "      --gain K          pinv's closed-loop correction K (x_d - x), 1/s (default 0);\n"
	      "                        K dt / 5 steps between rows at most --max-steps\n"
	      "      --dt DT           output step, s (default 0.1)\n"
	      "      --tol TOL         odeiv2's absolute and relative tolerance, 1e-14 to 1e-2\n"
	      "                        (default 1e-10)\n"
	      "      --max-rows N      refuse a run of more than N rows (default 10000000)\n"
	      "      --max-steps N     stop if the integrator takes more than N steps between\n"
	      "                        two rows (default 100000)\n"
	      "  -m, --measures LIST   the measure columns (default km,kfm; as measure's)\n"
	      "  -k, --failures K      K joints locked at once for the fault measures and the\n"
	      "                        methods' kfm and dfm (default 1)\n"
	      "  -p, --per-failure     also each locked subset's value and the worst subset\n", f);
	cli_table_options_usage(f, 10, false);
}

struct run {
	cli_progress prog;
	double t0, t1;
	const ft_chain *c;
	const cli_cols *cols;
	ft_eval *e;
	FILE *f;
	double worst;           /* the largest tracking error */
	double prev[FT_MAX_LINKS];
	bool have_prev;
	bool locks;             /* the locked column */
	char *text;             /* the measure columns (cli_cols_text_max) */
};

/* A set of joints (bit j: joint j, 0-based) as "1+3", or "-" if empty. */
static void joints_label(char *buf, size_t size, unsigned long set, int n)
{
	size_t w = 0;

	snprintf(buf, size, "-");
	for (int j = 0; j < n && w < size; j++)
		if (set >> j & 1)
			w += (size_t)snprintf(buf + w, size - w, "%s%d", w ? "+" : "", j + 1);
}

/* Why the inverse function has no configuration at a point (what, in the
 * message): outside the table's radii, outside the workspace, or the
 * evaluation's status. */
static void no_inverse(const char *where, const char *what, const ft_inverse *inv, ft_status st)
{
	if (st == FT_EINVAL && inv)
		ft_error_at(where, 0, "%s is outside the inverse table's radii", what);
	else if (st == FT_EINVAL)
		ft_error_at(where, 0, "%s has no kfm optimum (outside the workspace)", what);
	else
		ft_error_at(where, 0, "%s: the kfm inverse: %s", what, ft_strerror(st));
}

/* Progress inside the integration, so that a slow one still moves. */
static void sim_progress(void *ctx, double t)
{
	struct run *u = ctx;

	cli_progress_step(&u->prog, (long)(1000 * (t - u->t0)));
}

static int row_out(void *ctx, const ft_sim_row *row)
{
	struct run *u = ctx;
	const ft_chain *c = u->c;
	const cli_cols *cols = u->cols;
	double x[2], theta[FT_MAX_LINKS], scale = cols->radians ? 1 : 180 / FT_PI, q = 0;
	char sep = cli_cols_sep(cols), num[32];
	ft_result r;
	ft_status st;

	/* angles continuous in time, not wrapped */
	for (int i = 0; i < c->n; i++) {
		theta[i] = row->theta[i];
		if (u->have_prev)
			theta[i] = u->prev[i] + remainder(theta[i] - u->prev[i], 2 * FT_PI);
		u->prev[i] = theta[i];
		q += row->thetadot[i] * row->thetadot[i];
	}
	u->have_prev = true;
	cli_progress_step(&u->prog, (long)(1000 * (row->t - u->t0)));
	ft_chain_end(c, row->theta, x);
	if ((st = ft_measure_eval_run(u->e, row->theta, &r)) != FT_OK)
		return cli_eval_failed(NULL, 0, "", st, &r, c->n);
	double err = hypot(x[0] - row->xd[0], x[1] - row->xd[1]);
	u->worst = fmax(u->worst, err);
	double vals[6] = {row->t, (double)row->segment + 1, row->xd[0], row->xd[1], x[0], x[1]};
	for (int i = 0; i < 6; i++) {
		if (i == 1)
			snprintf(num, sizeof num, "%d", row->segment + 1);
		else
			cli_cols_number(num, cols, vals[i]);
		if (i)
			fputc(sep, u->f);
		fputs(num, u->f);
	}
	for (int i = 0; i < c->n; i++) {
		cli_cols_number(num, cols, theta[i] * scale);
		fprintf(u->f, "%c%s", sep, num);
	}
	cli_cols_number(num, cols, sqrt(q));    /* |theta-dot| in rad/s */
	fprintf(u->f, "%c%s", sep, num);
	size_t len = cli_cols_text(u->text, cols, u->e, x, &r);
	fwrite(u->text, 1, len, u->f);
	cli_cols_number(num, cols, err);
	fprintf(u->f, "%c%s", sep, num);
	if (u->locks) {
		char set[4 * FT_MAX_LINKS];
		joints_label(set, sizeof set, row->locked, c->n);
		fprintf(u->f, "%c%s", sep, set);
	}
	fputc('\n', u->f);
	return ferror(u->f) ? EXIT_DATA : 0;
}

enum { OPT_PATH = OPT_CMD_FIRST, OPT_METHOD, OPT_TABLE, OPT_INITIAL, OPT_LOCK, OPT_GAIN, OPT_DT, OPT_TOL,
       OPT_MAX_ROWS, OPT_MAX_STEPS, OPT_MEASURE, OPT_NULL_GAIN };

enum method { PINV, GRADIENT, INVERSE };
static const char *const method_name[] = {"pinv", "gradient", "inverse"};

/* One --lock option: its text, the joints (1-based, as given) and the time. */
struct lock_opt {
	const char *arg;
	long joint[FT_MAX_LINKS];
	int njoints;
	double t;
};

struct opts {
	cli_cols cols;
	const char *pathfile, *table, *initial;
	enum method method;
	bool pinv;              /* the method integrates the pseudoinverse (pinv, gradient) */
	ft_measure_id measure;  /* --measure */
	bool measure_set, null_gain_set;
	double gain, dt, tol, null_gain;
	long max_rows, max_steps;
	struct lock_opt lock[FT_MAX_LINKS];
	int nlocks;
};

/* --lock J@T, J+J2+..@T: the joints (positive integers, none twice) and a
 * finite time; their range and the time against the path are checked once
 * the robot and the path are read (sim_locks).  0 or EXIT_USAGE, after a
 * message. */
static int parse_lock(const char *arg, struct lock_opt *k)
{
	const char *at = strchr(arg, '@'), *p = arg;

	k->arg = arg;
	k->njoints = 0;
	if (!at) {
		ft_error("--lock: '%s' is not JOINT@TIME (such as 2@40, or 1+3@40 for two joints at once)", arg);
		return EXIT_USAGE;
	}
	for (;;) {
		char *end = (char *)p;
		long j = 0;
		errno = 0;
		if (*p >= '0' && *p <= '9')     /* no sign, no blanks */
			j = strtol(p, &end, 10);
		if (end == p || (*end != '+' && end != at) || errno) {
			const char *stop = strchr(p, '+');
			int len = (int)((stop && stop < at ? stop : at) - p);
			ft_error("--lock: '%s': '%.*s' is not a joint number", arg, len, p);
			return EXIT_USAGE;
		}
		if (j < 1) {
			ft_error("--lock: '%s': joint %ld is not a joint (they are numbered from 1)", arg, j);
			return EXIT_USAGE;
		}
		for (int i = 0; i < k->njoints; i++)
			if (k->joint[i] == j) {
				ft_error("--lock: '%s': joint %ld given twice", arg, j);
				return EXIT_USAGE;
			}
		if (k->njoints == FT_MAX_LINKS) {
			ft_error("--lock: '%s': more than %d joints", arg, FT_MAX_LINKS);
			return EXIT_USAGE;
		}
		k->joint[k->njoints++] = j;
		if (end == at)
			break;
		p = end + 1;
	}
	if (ft_parse_number(at + 1, &k->t)) {
		ft_error("--lock: '%s': time '%s' %s", arg, at + 1, ft_number_problem(at + 1));
		return EXIT_USAGE;
	}
	return 0;
}

static int take(void *ctx, int opt, const char *arg)
{
	struct opts *o = ctx;

	switch (opt) {
	case OPT_PATH: o->pathfile = arg; return 0;
	case OPT_METHOD:
		for (int m = PINV; m <= INVERSE; m++)
			if (!strcmp(arg, method_name[m])) {
				o->method = m;
				o->pinv = m != INVERSE;
				return 0;
			}
		ft_error("--method: unknown method '%s' (pinv, gradient or inverse)", arg);
		return EXIT_USAGE;
	case OPT_MEASURE:
		o->measure_set = true;
		return cli_parse_method_measure(arg, &o->measure);
	case OPT_NULL_GAIN:
		o->null_gain_set = true;
		return cli_parse_null_gain(arg, &o->null_gain);
	case OPT_TABLE: o->table = arg; return 0;
	case OPT_INITIAL: o->initial = arg; return 0;
	case OPT_LOCK:
		if (o->nlocks == FT_MAX_LINKS) {
			ft_error("--lock: more than %d locks (a joint locks at most once)", FT_MAX_LINKS);
			return EXIT_USAGE;
		}
		return parse_lock(arg, &o->lock[o->nlocks++]);
	case OPT_GAIN:
		if (ft_parse_number(arg, &o->gain) || o->gain < 0) {
			ft_error("--gain: '%s' is not a number at least 0", arg);
			return EXIT_USAGE;
		}
		return 0;
	case OPT_DT:
		if (ft_parse_number(arg, &o->dt) || !(o->dt > 0)) {
			ft_error("--dt: '%s' is not a positive number", arg);
			return EXIT_USAGE;
		}
		return 0;
	case OPT_TOL: return cli_parse_tol(arg, &o->tol);
	case OPT_MAX_ROWS:
		return cli_parse_int("--max-rows", arg, 1, 1000000000000000L, &o->max_rows) ? EXIT_USAGE : 0;
	case OPT_MAX_STEPS:
		return cli_parse_int("--max-steps", arg, 1, 1000000000L, &o->max_steps) ? EXIT_USAGE : 0;
	default: return cli_measure_option(&o->cols, opt, arg);
	}
}

/* What the helpers share: the robot, the path, the table and the kfm
 * evaluator (owned, freed by cmd_simulate with the rows' evaluator), the
 * angles of --initial, the initial configuration in radians, the output and
 * the rows' context. */
struct sim {
	ft_chain chain;
	ft_path *path;
	ft_inverse *inv;
	ft_eval *ie;            /* the inverse function's evaluator without a table (and the 3-link start's) */
	ft_measure_id im;       /* its measure */
	ft_grad *grad;          /* the gradient method's */
	double init[FT_MAX_LINKS + 1];
	double theta0[FT_MAX_LINKS];
	ft_sim_lock locks[FT_MAX_LINKS];        /* --lock's, in time, those at one time merged */
	int nlocks;
	cli_out out;
	struct run u;
};

/* The options that go together, before anything is read.  0 or EXIT_USAGE,
 * after a message. */
static int sim_check(const struct opts *o)
{
	if (!o->pathfile) {
		ft_error("simulate: give the path to follow with --path FILE");
		return EXIT_USAGE;
	}
	if (!o->pinv && o->initial) {
		ft_error("--initial goes with --method pinv or gradient: the inverse function fixes every configuration");
		return EXIT_USAGE;
	}
	if (o->method == INVERSE && o->measure != FT_KFM && o->measure != FT_DFM) {
		ft_error("--measure: the inverse function maximizes kfm or dfm, not %s", ft_measure_name(o->measure));
		return EXIT_USAGE;
	}
	if (o->method == INVERSE && o->table && o->measure_set) {
		ft_error("--measure with --table: the table is the inverse function (of the measure it was made with)");
		return EXIT_USAGE;
	}
	if (o->method == PINV && o->measure_set) {
		ft_error("--measure goes with --method gradient or inverse; the pseudoinverse optimizes nothing");
		return EXIT_USAGE;
	}
	if (o->method != GRADIENT && o->null_gain_set) {
		ft_error("--null-gain goes with --method gradient");
		return EXIT_USAGE;
	}
	bool pinv = o->pinv || o->nlocks;       /* the pseudoinverse runs, if only after a lock */
	/* the tracking error decays as exp(-K t): stiff for rk8pd, which is
	 * explicit and takes steps of at most about 5 / K */
	/* the null-space climb is as stiff as K_n times the measure's
	 * curvature, about 1 per radian squared: the same bound */
	if (o->method == GRADIENT && o->null_gain * o->dt / FT_SIM_STABLE > (double)o->max_steps) {
		ft_error("--null-gain: %g with --dt %g asks for about %.3g integrator steps between rows (null gain x dt / "
		         "5); the limit is %ld (use a smaller --null-gain or --dt, or raise --max-steps)", o->null_gain,
		         o->dt, o->null_gain * o->dt / FT_SIM_STABLE, o->max_steps);
		return EXIT_USAGE;
	}
	if (pinv && o->gain * o->dt / FT_SIM_STABLE > (double)o->max_steps) {
		ft_error("--gain: %g with --dt %g asks for about %.3g integrator steps between rows (gain x dt / 5); "
		         "the limit is %ld (use a smaller --gain or --dt, or raise --max-steps)", o->gain, o->dt,
		         o->gain * o->dt / FT_SIM_STABLE, o->max_steps);
		return EXIT_USAGE;
	}
	return 0;
}

/* Load into s the robot, --initial's angles, the path (inside the reach, not
 * too many rows), the table if given and, for 3 links, the kfm evaluator.
 * 0 or the exit status, after a message. */
static int sim_load(const struct opts *o, cli_robot *robot, struct sim *s)
{
	int rc, ninit;

	if ((rc = cli_load_robot(robot, &s->chain)) || (rc = cli_cols_check(&o->cols, &s->chain)))
		return rc;
	if (o->initial) {
		if ((ninit = ft_parse_list(o->initial, s->init, FT_MAX_LINKS + 1, "--initial")) < 0)
			return EXIT_USAGE;
		if (ninit != s->chain.n) {
			ft_error("--initial: %d angles for a robot of %d joints", ninit, s->chain.n);
			return EXIT_USAGE;
		}
	}
	if (s->chain.n != 3 && o->pinv && !o->initial && !o->table) {
		ft_error("simulate: --initial is required for a robot of %d joints unless an inverse table gives the "
		         "start", s->chain.n);
		return EXIT_USAGE;
	}
	if (!(s->path = cli_read_path(o->pathfile)))
		return EXIT_DATA;
	const ft_path *path = s->path;
	double reach = ft_chain_reach(&s->chain);
	for (int i = 0; i < path->n; i++)
		if (hypot(path->x[i], path->y[i]) > reach) {
			ft_error_at(o->pathfile, 0, "point %d, (%g, %g), is %g m from the base, beyond the reach of %g m",
			            i + 1, path->x[i], path->y[i], hypot(path->x[i], path->y[i]), reach);
			return EXIT_DATA;
		}
	double rows = ft_simulate_rows(path, o->dt);
	if (rows > (double)o->max_rows) {
		ft_error("--dt: a path of %g s in steps of %g s asks for %.0f rows; the limit is %ld (use a larger --dt "
		         "or raise --max-rows)", path->t[path->n - 1] - path->t[0], o->dt, rows, o->max_rows);
		return EXIT_USAGE;
	}
	if (o->table && !(s->inv = cli_read_inverse_n(o->table, s->chain.n)))
		return EXIT_DATA;
	/* the inverse function's measure: --measure's for --method inverse,
	 * else kfm, whose 3-link inverse is the default start */
	bool inverse = o->method == INVERSE;
	if (inverse && !s->inv && s->chain.n < 3) {
		ft_error("--method inverse: a robot of %d links has no redundancy: its configurations at a point are two "
		         "elbows, no optimum to choose among", s->chain.n);
		return EXIT_USAGE;
	}
	s->im = inverse ? o->measure : FT_KFM;
	int k = inverse ? o->cols.k : 1;
	ft_status st;
	if ((s->chain.n == 3 || (inverse && !s->inv)) &&
	    (st = ft_measure_eval_create(&s->chain, k, 1u << s->im, &s->ie)) != FT_OK)
		return cli_eval_failed(NULL, 0, "--measure", st, NULL, s->chain.n);
	if (o->method == GRADIENT && (st = ft_grad_create(&s->chain, o->measure, o->cols.k, &s->grad)) != FT_OK) {
		if (st == FT_EINVAL && cli_grad_impossible(&s->chain, o->measure, o->cols.k))
			return EXIT_DATA;
		if (st == FT_EINVAL)
			ft_error("--failures: %d joints locked at once leave %s of a %d-link arm undefined (1 to %d)",
			         o->cols.k, ft_measure_name(o->measure), s->chain.n, s->chain.n - 2);
		else
			cli_eval_failed(NULL, 0, "--measure", st, NULL, s->chain.n);
		return st == FT_EINVAL ? EXIT_USAGE : EXIT_DATA;
	}
	return 0;
}

/* --lock's joints against the robot and times against the path, no joint
 * locked twice; into s->locks in time order, the locks at one time made
 * one.  0 or EXIT_USAGE, after a message. */
static int sim_locks(const struct opts *o, struct sim *s)
{
	const struct lock_opt *by[FT_MAX_LINKS];
	const struct lock_opt *who[FT_MAX_LINKS] = {NULL};
	double t0 = s->path->t[0], t1 = s->path->t[s->path->n - 1];
	int n = s->chain.n;

	for (int i = 0; i < o->nlocks; i++) {
		const struct lock_opt *k = &o->lock[i];
		for (int q = 0; q < k->njoints; q++) {
			long j = k->joint[q];
			if (j > n) {
				ft_error("--lock: '%s': joint %ld is not a joint of this robot (1 to %d)", k->arg, j, n);
				return EXIT_USAGE;
			}
			if (who[j - 1]) {
				ft_error("--lock: joint %ld locks twice ('%s' and '%s')", j, who[j - 1]->arg, k->arg);
				return EXIT_USAGE;
			}
			who[j - 1] = k;
		}
		if (!(k->t > t0 && k->t < t1)) {
			ft_error("--lock: '%s': time %g is not inside the path's time %g to %g", k->arg, k->t, t0, t1);
			return EXIT_USAGE;
		}
		/* in time order, stable: insertion */
		int at = i;
		while (at > 0 && by[at - 1]->t > k->t) {
			by[at] = by[at - 1];
			at--;
		}
		by[at] = k;
	}
	for (int i = 0; i < o->nlocks; i++) {
		unsigned long set = 0;
		for (int q = 0; q < by[i]->njoints; q++)
			set |= 1UL << (by[i]->joint[q] - 1);
		if (s->nlocks && s->locks[s->nlocks - 1].t == by[i]->t)
			s->locks[s->nlocks - 1].joints |= set;
		else
			s->locks[s->nlocks++] = (ft_sim_lock){by[i]->t, set};
	}
	return 0;
}

/* The joints locked at time t: those of the locks at or before it. */
static unsigned long locked_at(const struct sim *s, double t)
{
	unsigned long set = 0;

	for (int i = 0; i < s->nlocks && s->locks[i].t <= t; i++)
		set |= s->locks[i].joints;
	return set;
}

/* The initial configuration s->theta0: --initial's angles, or the inverse
 * function's (the table's, else the kfm inverse's) at the start of the path.
 * 0 or EXIT_DATA, after a message. */
static int sim_initial(const struct opts *o, struct sim *s)
{
	double x0[2] = {s->path->x[0], s->path->y[0]};
	ft_status st;

	if (o->initial) {
		for (int i = 0; i < s->chain.n; i++)
			s->theta0[i] = ft_angle_to_rad(s->init[i], o->cols.radians);
	} else if ((st = ft_inverse_at(s->inv, &s->chain, s->ie, s->im, x0, s->theta0)) != FT_OK) {
		no_inverse(o->pathfile, "the start of the path", s->inv, st);
		return EXIT_DATA;
	}
	return 0;
}

/* The '#' header lines on f: provenance, the method, the locks, the rows and
 * the column names. */
static void sim_header(FILE *f, const struct opts *o, const struct sim *s)
{
	const ft_chain *chain = &s->chain;
	char sep = cli_cols_sep(&o->cols), set[4 * FT_MAX_LINKS];

	cli_cols_provenance(f, "simulate", &o->cols, chain);
	const char *from = o->initial ? "the configuration given" : o->table ? "the inverse table's configuration"
	                                                                   : "the kfm inverse's configuration";
	if (o->method == PINV)
		fprintf(f, "# path %s: the pseudoinverse, theta-dot = J+ (x-dot_d + %g (x_d - x)), GSL odeiv2 "
		        "rk8pd, tolerance %g; from %s\n", o->pathfile, o->gain, o->tol, from);
	else if (o->method == GRADIENT)
		fprintf(f, "# path %s: the gradient method, theta-dot = J+ (x-dot_d + %g (x_d - x)) + %g d, d the "
		        "steepest ascent of %s on the null space of J (the projected gradient; where pieces tie, the "
		        "least-norm element of their hull, offsets weighted: ftanalyze(1), GRADIENT METHOD), GSL odeiv2 "
		        "rk8pd, tolerance %g; from %s\n", o->pathfile, o->gain, o->null_gain, ft_measure_name(o->measure),
		        o->tol, from);
	else if (o->table)
		fprintf(f, "# path %s: the inverse function of the table %s, theta1 by eq. (17), joint rates by "
		        "central differences along the path\n", o->pathfile, o->table);
	else
		fprintf(f, "# path %s: the %s inverse function, the global maximum of %s at each point (on the "
		        "self-motion %s of x_d), joint rates by central differences along the path\n", o->pathfile,
		        ft_measure_name(s->im), ft_measure_name(s->im), s->chain.n == 3 ? "curve" : "manifold");
	if (s->nlocks) {
		fputs("# locks:", f);
		for (int i = 0; i < s->nlocks; i++) {
			char t[CLI_COUNT_MAX];
			joints_label(set, sizeof set, s->locks[i].joints, chain->n);
			fprintf(f, "%s joint%s %s at t = %s", i ? ";" : "", strchr(set, '+') ? "s" : "", set,
			        cli_shortest(t, s->locks[i].t));
		}
		fprintf(f, "; from each on the pseudoinverse of the joints left, theta-dot = J_free+ (x-dot_d + %g "
		        "(x_d - x)), the locked joints' rates 0 and angles frozen, GSL odeiv2 rk8pd, tolerance %g, "
		        "until the locked arm loses the path (x_d outside its annulus by 1e-12 m, or |x_d - x| > "
		        "%g m, or a singular configuration)\n", o->gain, o->tol, FT_TRACK_MAX_ERROR);
		fputs("# the row at a lock's time comes twice: with the joints locked before, then with the new ones; "
		      "locked: the joints locked at the row ('-' for none)\n", f);
	}
	fprintf(f, "# one row every %g s and two at each corner; qdot: |theta-dot| in rad/s; err: |x_d - x| in m\n",
	        o->dt);
	if (o->cols.format != CLI_CSV)
		fputs("# ", f);
	fprintf(f, "t%csegment%cxd%cyd%cx%cy", sep, sep, sep, sep, sep);
	for (int i = 0; i < chain->n; i++)
		fprintf(f, "%ctheta%d", sep, i + 1);
	fprintf(f, "%cqdot", sep);
	cli_cols_names(f, &o->cols, s->u.e);
	fprintf(f, "%cerr", sep);
	if (s->nlocks)
		fprintf(f, "%clocked", sep);
	fputc('\n', f);
}

/* Run the method from s->theta0, a row to s->u.f each --dt, with progress;
 * report why it stopped early.  0 or the exit status (row_out's, or
 * EXIT_DATA). */
static int sim_run(const struct opts *o, struct sim *s)
{
	ft_sim_opts opts = {.gain = o->gain, .dt = o->dt, .tol = o->tol, .max_steps = o->max_steps, .progress = sim_progress,
	                    .null = s->grad, .null_gain = o->null_gain, .inverse_dfm = s->im == FT_DFM};
	ft_sim_fail fail;
	struct run *u = &s->u;
	int rc = 0;

	u->t0 = s->path->t[0];
	u->t1 = s->path->t[s->path->n - 1];
	cli_progress_start(&u->prog, o->cols.progress, "simulate", "ms of path", (long)(1000 * (u->t1 - u->t0)));
	ft_status sst = ft_simulate_locks(&s->chain, !o->pinv, s->ie, s->inv, s->path, s->theta0, &opts, s->locks,
	                                  s->nlocks, row_out, u, &fail);
	unsigned long locked = locked_at(s, fail.t);
	char set[4 * FT_MAX_LINKS];
	joints_label(set, sizeof set, locked, s->chain.n);
	const char *js = strchr(set, '+') ? "s" : "";
	cli_progress_end(&u->prog);
	if (sst == FT_ESTOPPED) {
		rc = fail.code;         /* row_out said why */
	} else if (sst == FT_EMAXITER) {
		ft_error("simulate: the integrator needed more than %ld steps between t = %.10g and t = %.10g (%s or --tol "
		         "too demanding, or --max-steps too low?)", o->max_steps, fail.from, fail.to,
		         o->method == GRADIENT ? "--gain, --null-gain" : "--gain");
	} else if (sst == FT_ESINGULAR && locked) {
		ft_error("simulate: the integration failed at t = %.17g (a singular configuration of the arm with "
		         "joint%s %s locked?)", fail.t, js, set);
	} else if (sst == FT_ESINGULAR) {
		ft_error("simulate: the integration failed at t = %.17g (a singular configuration?)", fail.t);
	} else if (sst == FT_EDOM && fail.lost == FT_SIM_UNREACHABLE) {
		ft_error("simulate: t = %.17g: the path leaves the workspace of the arm with joint%s %s locked", fail.t,
		         js, set);
	} else if (sst == FT_EDOM && fail.lost == FT_SIM_LIMIT) {
		const ft_chain *c = &s->chain;
		int j = fail.joint;
		ft_error("simulate: joint %d leaves its limits (%.17g to %.17g degrees) between t = %.17g and t = %.17g "
		         "(%.17g degrees there)", j + 1, c->lo[j] * (180 / FT_PI), c->hi[j] * (180 / FT_PI), fail.from,
		         fail.to, remainder(fail.angle, 2 * FT_PI) * (180 / FT_PI));
	} else if (sst == FT_EDOM && fail.lost == FT_SIM_OFF_PATH) {
		ft_error("simulate: t = %.17g: the arm with joint%s %s locked is %.3g m off the path, beyond %g m",
		         fail.t, js, set, fail.err, FT_TRACK_MAX_ERROR);
	} else if (sst == FT_EDOM) {
		char when[64];
		snprintf(when, sizeof when, "simulate: t = %.17g", fail.t);
		no_inverse(NULL, when, s->inv, fail.why);
	} else if (sst != FT_OK) {
		ft_error("simulate: %s", ft_strerror(sst));
	}
	if (sst != FT_OK && !rc)
		rc = EXIT_DATA;
	return rc;
}

int cmd_simulate(int argc, char **argv, cli_robot *robot)
{
	static const struct option lo[] = {
		CLI_ROBOT_OPTIONS,
		{"path", required_argument, NULL, OPT_PATH},
		{"method", required_argument, NULL, OPT_METHOD},
		{"table", required_argument, NULL, OPT_TABLE},
		{"initial", required_argument, NULL, OPT_INITIAL},
		{"lock", required_argument, NULL, OPT_LOCK},
		{"gain", required_argument, NULL, OPT_GAIN},
		{"dt", required_argument, NULL, OPT_DT},
		{"tol", required_argument, NULL, OPT_TOL},
		{"max-rows", required_argument, NULL, OPT_MAX_ROWS},
		{"max-steps", required_argument, NULL, OPT_MAX_STEPS},
		{"measure", required_argument, NULL, OPT_MEASURE},
		{"null-gain", required_argument, NULL, OPT_NULL_GAIN},
		{"measures", required_argument, NULL, 'm'},
		{"failures", required_argument, NULL, 'k'},
		{"per-failure", no_argument, NULL, 'p'},
		CLI_OPT_RADIANS, CLI_OPT_PRECISION, CLI_OPT_FORMAT, CLI_OPT_PROVENANCE, CLI_OPT_OUTPUT, CLI_OPT_NO_HEADER, CLI_OPT_END,
	};
	static const cli_command cmd = {"simulate", ":m:k:prP:f:o:h", lo, cmd_simulate_usage, false, NULL};
	struct opts o = {.pinv = true, .measure = FT_KFM, .null_gain = 1, .dt = 0.1, .tol = 1e-10, .max_rows = FT_SIM_MAX_ROWS,
	                 .max_steps = FT_SIM_MAX_STEPS};
	struct sim s = {0};
	int rc;

	cli_cols_init(&o.cols, "km,kfm", 10, false);
	if ((rc = cli_options(argc, argv, &cmd, robot, take, &o, &o.cols)) != CLI_GO_ON)
		return rc;
	if (!(rc = sim_check(&o)) && !(rc = sim_load(&o, robot, &s)) && !(rc = sim_locks(&o, &s)) &&
	    !(rc = sim_initial(&o, &s))) {
		s.u.c = &s.chain;
		s.u.cols = &o.cols;
		s.u.locks = s.nlocks > 0;
		s.u.e = cli_cols_eval(&o.cols, &s.chain);
		s.u.text = s.u.e ? malloc(cli_cols_text_max(&o.cols, s.u.e)) : NULL;
		s.u.f = s.u.text ? cli_cols_open(&s.out, &o.cols) : NULL;
		if (!s.u.f) {
			rc = EXIT_DATA;
		} else {
			if (o.cols.header)
				sim_header(s.u.f, &o, &s);
			rc = cli_out_close(&s.out, sim_run(&o, &s));
		}
	}
	ft_path_free(s.path);
	ft_inverse_free(s.inv);
	ft_measure_eval_free(s.ie);
	ft_grad_free(s.grad);
	ft_measure_eval_free(s.u.e);
	free(s.u.text);
	return rc;
}
