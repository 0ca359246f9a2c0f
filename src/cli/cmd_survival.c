/* ftanalyze survival: which failures a task survives (issue 14).  One run
 * of the method along the whole path gives its configuration at each
 * failure time; at each of them each joint (or each set of K joints) locks
 * there, and the locked arm's pseudoinverse follows the rest of the path
 * (survival.h); with --failure-mode free the failed joints swing free
 * instead (swing.h).  The table, the summary and the map are the CLI's;
 * the events are the core's. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"
#include "columns.h"
#include "ftanalyze/diag.h"
#include "ftanalyze/failure.h"
#include "ftanalyze/gradient.h"
#include "ftanalyze/inverse.h"
#include "ftanalyze/io.h"
#include "ftanalyze/path.h"
#include "ftanalyze/simulate.h"
#include "ftanalyze/survival.h"
#include "ftanalyze/sweep.h"

#define MAX_EVENTS 10000000L    /* events of one run: time x sets */
#define MAX_ROWS 1e9            /* the locked arms' rows of one run, in all */

void cmd_survival_usage(FILE *f)
{
	fputs("usage: ftanalyze [ROBOT OPTIONS] survival --path FILE [OPTIONS]\n\n"
	      "Follow the path once with a method (as simulate does, no failures), then for\n"
	      "each failure time on a grid along it (every --every s; not the start, not the\n"
	      "end) and each joint (or each set of K joints at once) lock the joints at the\n"
	      "method's configuration there and follow the rest of the path with the locked\n"
	      "arm's pseudoinverse: does it complete the path, and if not when and why does it\n"
	      "lose it?  One row per event, or with --summary the fraction of events survived\n"
	      "per set of joints and the worst time to fail.\n\n"
	      "      --path FILE       the path (required)\n"
	      "      --method M        pinv (default): the pseudoinverse, open loop; gradient:\n"
	      "                        the pseudoinverse plus K d, d the steepest ascent of\n"
	      "                        --measure on the null space; or inverse: the inverse\n"
	      "                        function of --table\n"
	      "      --measure M       the measure the gradient method raises: km, dm, kfm\n"
	      "                        (default), dfm, rfm, sfm, sdfm, ekfm, edfm, erfm, esfm\n"
	      "                        or esdfm, those of sets with K joints locked\n"
	      "      --null-gain K     the gradient method's gain, 1/s (default 1)\n"
	      "      --table FILE      the inverse table: needed by --method inverse; for pinv it\n"
	      "                        gives the initial configuration (default: the kfm inverse)\n"
	      "      --initial A,..    pinv's or gradient's initial configuration instead (n\n"
	      "                        angles; required unless an inverse table gives the\n"
	      "                        start, or for 3 links the kfm inverse)\n"
	      "  -k, --failures K      K joints locked at once, each set of K in turn, 1 to\n"
	      "                        n - 1 (default 1)\n"
	      "      --failure-mode M  locked (default): the failed joints lock; free: they swing\n"
	      "                        free with the dynamics from the method's rates, the\n"
	      "                        healthy ones follow by resolved acceleration\n"
	      "      --gains KP,KD     free mode: the feedback gains, 1/s^2 and 1/s (default 100,20)\n"
	      "      --max-error E     free mode: the end-effector error that loses the path, m\n"
	      "                        (default 0.01)\n"
	      "      --every DT        the spacing of the failure times, s (default 1)\n"
	      "      --dt DT           the locked arm's rows, each checked, s (default 0.01)\n"
	      "      --tol TOL         odeiv2's tolerance, 1e-14 to 1e-2 (default 1e-10)\n"
	      "  -T, --threads N       threads computing events (default: every processor)\n"
	      "      --summary         print the summary table instead of the events\n"
	      "      --map FILE        the survival map for gnuplot (scripts/figures/survival.gp)\n", f);
	cli_table_options_usage(f, 10, false);
}

enum { OPT_PATH = OPT_CMD_FIRST, OPT_METHOD, OPT_TABLE, OPT_INITIAL, OPT_EVERY, OPT_DT, OPT_TOL, OPT_SUMMARY,
       OPT_MAP, OPT_MEASURE, OPT_NULL_GAIN, OPT_MODE, OPT_GAINS, OPT_MAX_ERROR };

struct survival;
struct opts;

/* A method: its name, whether it needs an inverse table and whether it
 * starts from a configuration (--initial), its line in the header, and
 * its run along the whole path with rows every o->every to out. */
typedef struct {
	const char *name;
	bool table, start;
	void (*header)(FILE *f, const struct opts *o);
	ft_status (*run)(const struct survival *s, const struct opts *o, ft_sim_out out, void *ctx,
	                 ft_sim_fail *fail);
} method;

struct opts {
	cli_cols cols;          /* cols.k: the joints locked at once */
	const char *pathfile, *table, *initial, *mapfile;
	const method *m;
	double every, dt, tol;
	long threads;
	bool summary;
	ft_measure_id measure;  /* the gradient method's */
	double null_gain;
	bool measure_set, null_gain_set;
	cli_swing swing;        /* the failure mode */
};

/* What the helpers share: the robot, the path, the table and the kfm
 * evaluator (owned), the start, the failure times and the method's
 * configurations there, the sets of locked joints, the events. */
struct survival {
	ft_chain chain;
	ft_path *path;
	ft_inverse *inv;
	ft_eval *kfm;
	ft_grad *grad;          /* the gradient method's evaluator */
	double init[FT_MAX_LINKS + 1];
	double theta0[FT_MAX_LINKS];
	double *times, *theta, *thetadot;      /* thetadot: the free mode's */
	long ntimes, nsets;
	int *sets;
	double *weight;         /* the sets' P(F | k failed), with failure probabilities only */
	ft_survival_event *ev;
};

static void pinv_header(FILE *f, const struct opts *o)
{
	fprintf(f, "# method pinv: the pseudoinverse, open loop, GSL odeiv2 rk8pd, tolerance %g; from %s\n", o->tol,
	        o->initial ? "the configuration given" : o->table ? "the inverse table's configuration"
	        : "the kfm inverse's configuration");
}

static ft_status pinv_run(const struct survival *s, const struct opts *o, ft_sim_out out, void *ctx,
                          ft_sim_fail *fail)
{
	ft_sim_opts so = {.gain = 0, .dt = o->every, .tol = o->tol, .max_steps = FT_SIM_MAX_STEPS};

	return ft_simulate_pinv(&s->chain, s->path, s->theta0, &so, out, ctx, fail);
}

static void gradient_header(FILE *f, const struct opts *o)
{
	fprintf(f, "# method gradient: the pseudoinverse plus %g d, d the steepest ascent of %s on the null space of J, "
	        "open loop, GSL odeiv2 rk8pd, tolerance %g; from %s\n", o->null_gain, ft_measure_name(o->measure), o->tol,
	        o->initial ? "the configuration given" : o->table ? "the inverse table's configuration"
	        : "the kfm inverse's configuration");
}

static ft_status gradient_run(const struct survival *s, const struct opts *o, ft_sim_out out, void *ctx,
                              ft_sim_fail *fail)
{
	ft_sim_opts so = {.gain = 0, .dt = o->every, .tol = o->tol, .max_steps = FT_SIM_MAX_STEPS, .null = s->grad,
	                  .null_gain = o->null_gain};

	return ft_simulate_pinv(&s->chain, s->path, s->theta0, &so, out, ctx, fail);
}

static void inverse_header(FILE *f, const struct opts *o)
{
	fprintf(f, "# method inverse: the inverse function of the table %s\n", o->table);
}

static ft_status inverse_run(const struct survival *s, const struct opts *o, ft_sim_out out, void *ctx,
                             ft_sim_fail *fail)
{
	return ft_simulate_inverse(&s->chain, s->kfm, s->inv, s->path, o->every, out, ctx, fail);
}

static const method methods[] = {
	{"pinv", false, true, pinv_header, pinv_run},
	{"gradient", false, true, gradient_header, gradient_run},
	{"inverse", true, false, inverse_header, inverse_run},
};
#define NMETHODS (int)(sizeof methods / sizeof methods[0])

static int take(void *ctx, int opt, const char *arg)
{
	struct opts *o = ctx;
	long v;

	switch (opt) {
	case OPT_PATH: o->pathfile = arg; return 0;
	case OPT_METHOD:
		for (int i = 0; i < NMETHODS; i++)
			if (!strcmp(arg, methods[i].name)) {
				o->m = &methods[i];
				return 0;
			}
		ft_error("--method: unknown method '%s' (pinv, gradient or inverse)", arg);
		return EXIT_USAGE;
	case OPT_TABLE: o->table = arg; return 0;
	case OPT_INITIAL: o->initial = arg; return 0;
	case 'k':
		if (cli_parse_int("--failures", arg, 1, FT_MAX_LINKS - 1, &v))
			return EXIT_USAGE;
		o->cols.k = (int)v;
		return 0;
	case OPT_EVERY:
	case OPT_DT:
		if (ft_parse_number(arg, opt == OPT_EVERY ? &o->every : &o->dt) ||
		    !((opt == OPT_EVERY ? o->every : o->dt) > 0)) {
			ft_error("%s: '%s' is not a positive number", opt == OPT_EVERY ? "--every" : "--dt", arg);
			return EXIT_USAGE;
		}
		return 0;
	case OPT_TOL: return cli_parse_tol(arg, &o->tol);
	case 'T': return cli_parse_int("--threads", arg, 1, FT_SURVIVAL_MAX_THREADS, &o->threads) ? EXIT_USAGE : 0;
	case OPT_SUMMARY: o->summary = true; return 0;
	case OPT_MEASURE:
		o->measure_set = true;
		return cli_parse_method_measure(arg, &o->measure);
	case OPT_NULL_GAIN:
		o->null_gain_set = true;
		return cli_parse_null_gain(arg, &o->null_gain);
	case OPT_MAP: o->mapfile = arg; return 0;
	case OPT_MODE: return cli_parse_failure_mode(arg, &o->swing);
	case OPT_GAINS: return cli_parse_gains(arg, &o->swing);
	case OPT_MAX_ERROR: return cli_parse_max_error(arg, &o->swing);
	default: return cli_measure_option(&o->cols, opt, arg);
	}
}

/* The options that go together, before anything is read.  0 or the exit
 * status, after a message. */
static int survival_check(const struct opts *o)
{
	int rc;

	if (!o->pathfile) {
		ft_error("survival: give the path (--path FILE)");
		return EXIT_USAGE;
	}
	if (o->m->table && !o->table) {
		ft_error("--method %s needs an inverse table (--table FILE, from ftanalyze inverse)", o->m->name);
		return EXIT_USAGE;
	}
	if (!o->m->start && o->initial) {
		ft_error("--initial goes with --method pinv or gradient: the inverse function fixes every configuration");
		return EXIT_USAGE;
	}
	if (o->m->run != gradient_run && (o->measure_set || o->null_gain_set)) {
		ft_error("%s goes with --method gradient", o->measure_set ? "--measure" : "--null-gain");
		return EXIT_USAGE;
	}
	if (cli_swing_check(&o->swing))
		return EXIT_USAGE;
	if ((rc = cli_cols_side_output(&o->cols, "--map", o->mapfile)))
		return rc;
	return 0;
}

/* Load the robot, --initial, the path, the table and (3 links) the kfm
 * evaluator; the failure times and the sets.  0 or the exit status, after
 * a message. */
static int survival_load(const struct opts *o, cli_robot *robot, struct survival *s)
{
	int rc, n, k = o->cols.k, ninit;

	if ((rc = cli_load_robot(robot, &s->chain)))
		return rc;
	n = s->chain.n;
	if (k > n - 1) {
		ft_error("--failures: %d locked joints leave no free joint of the %d (at most %d for this robot)", k, n,
		         n - 1);
		return EXIT_USAGE;
	}
	if ((s->nsets = ft_measure_subset_count(n, k)) < 0) {
		ft_error("--failures: C(%d, %d) locked-joint subsets exceed the limit of %ld", n, k, FT_MAX_SUBSETS);
		return EXIT_USAGE;
	}
	/* the expected fraction's weights (ft_measure_weights), in the sets' lexicographic order */
	if (s->chain.pfail_given) {
		ft_status ws = (s->weight = malloc(sizeof(double) * (size_t)s->nsets)) ? ft_measure_weights(&s->chain, k, s->weight)
		               : FT_ENOMEM;
		if (ws == FT_EINVAL)
			return (k == 1 ? ft_error_at(s->chain.name, 0, "every failure probability is 0: no joint can fail")
			        : ft_error_at(s->chain.name, 0, "no %d joints can fail together with these failure probabilities "
			                      "(fewer than %d with p > 0, or more than %d with p = 1)", k, k, k)), EXIT_DATA;
		if (ws != FT_OK) {
			ft_error("survival: %s", ft_strerror(ws));
			return EXIT_DATA;
		}
	}
	if (o->initial) {
		if ((ninit = ft_parse_list(o->initial, s->init, FT_MAX_LINKS + 1, "--initial")) < 0)
			return EXIT_USAGE;
		if (ninit != n) {
			ft_error("--initial: %d angles for a robot of %d joints", ninit, n);
			return EXIT_USAGE;
		}
	} else if (o->m->start && n != 3 && !o->table) {
		ft_error("survival: --initial is required for a robot of %d joints unless an inverse table gives the "
		         "start", n);
		return EXIT_USAGE;
	}
	if (!(s->path = cli_read_path(o->pathfile)))
		return EXIT_DATA;
	const ft_path *p = s->path;
	double t0 = p->t[0], t1 = p->t[p->n - 1], count = ft_survival_times(p, o->every, NULL, 0);
	if (count < 1) {
		ft_error("--every: %g s leaves no failure time inside the path's %g to %g", o->every, t0, t1);
		return EXIT_USAGE;
	}
	if (count * (double)s->nsets > (double)MAX_EVENTS) {
		char c[CLI_COUNT_MAX];
		ft_error("--every: %s failure events (%g s apart, %ld sets of joints); the limit is %ld (use a larger "
		         "--every)", cli_count(c, count * (double)s->nsets), o->every, s->nsets, MAX_EVENTS);
		return EXIT_USAGE;
	}
	/* the locked arms' rows, counted before any is made: the rest of the
	 * path from each failure time, every --dt (some 5 microseconds a row
	 * on the 3-link arm) */
	double per = (t1 - t0) / o->dt, total = count * (double)s->nsets * (t1 - t0 - o->every * (count - 1) / 2) / o->dt;
	if (per > (double)FT_SIM_MAX_ROWS || total > MAX_ROWS) {
		char c[CLI_COUNT_MAX];
		ft_error("--dt: the locked arms' rows every %g s over the rest of the path come to about %s in all (up to "
		         "%.3g an event); the limit is %.3g an event and %.3g in all (use a larger --dt or --every)", o->dt,
		         cli_count(c, total), per, (double)FT_SIM_MAX_ROWS, MAX_ROWS);
		return EXIT_USAGE;
	}
	if (o->table && !(s->inv = cli_read_inverse_n(o->table, n)))
		return EXIT_DATA;
	if (n == 3 && ft_measure_eval_create(&s->chain, 1, 1u << FT_KFM, &s->kfm) != FT_OK) {
		ft_error("out of memory");
		return EXIT_DATA;
	}
	ft_status st;
	if (o->m->run == gradient_run && (st = ft_grad_create(&s->chain, o->measure, k, &s->grad)) != FT_OK) {
		if (st == FT_EINVAL && cli_grad_impossible(&s->chain, o->measure, k))
			return EXIT_DATA;
		if (st == FT_EINVAL)
			ft_error("--measure: %s with %d locked joints needs 1 to %d for this %d-link robot (--failures)",
			         ft_measure_name(o->measure), k, n - 2, n);
		else
			cli_eval_failed(NULL, 0, "--measure", st, NULL, n);
		return st == FT_EINVAL ? EXIT_USAGE : EXIT_DATA;
	}
	long max = (long)count + 1;
	s->times = malloc(sizeof(double) * (size_t)max);
	s->sets = malloc(sizeof(int) * (size_t)(s->nsets * k));
	if (!s->times || !s->sets) {
		ft_error("out of memory");
		return EXIT_DATA;
	}
	s->ntimes = (long)ft_survival_times(p, o->every, s->times, max);
	s->theta = malloc(sizeof(double) * (size_t)(s->ntimes * n));
	s->ev = malloc(sizeof *s->ev * (size_t)(s->ntimes * s->nsets));
	if (o->swing.free)
		s->thetadot = malloc(sizeof(double) * (size_t)(s->ntimes * n));
	if (!s->theta || !s->ev || (o->swing.free && !s->thetadot)) {
		ft_error("out of memory");
		return EXIT_DATA;
	}
	for (int i = 0; i < k; i++)
		s->sets[i] = i;
	for (long q = 1; q < s->nsets; q++) {
		memcpy(s->sets + q * k, s->sets + (q - 1) * k, sizeof(int) * (size_t)k);
		ft_measure_next_subset(s->sets + q * k, k, n);
	}
	return 0;
}

/* The method's run: its configurations at the failure times, each checked
 * on the path.  0 or EXIT_DATA (EXIT_USAGE for a bad --initial), after a
 * message. */
static int survival_method(const struct opts *o, struct survival *s)
{
	const ft_path *p = s->path;
	double x0[2] = {p->x[0], p->y[0]}, init[FT_MAX_LINKS];
	ft_survival_rate_recorder rec = {{s->chain.n, s->ntimes, 0, s->times, s->theta}, s->thetadot};
	ft_sim_fail fail;
	int rc;

	if (o->m->start) {
		for (int i = 0; o->initial && i < s->chain.n; i++)
			init[i] = ft_angle_to_rad(s->init[i], o->cols.radians);
		if ((rc = cli_start_config(&s->chain, o->initial ? init : NULL, o->pathfile, o->table, s->inv, s->kfm,
		                           x0, s->theta0)))
			return rc;
	}
	ft_status st = s->thetadot ? o->m->run(s, o, ft_survival_record_rates, &rec, &fail)
	               : o->m->run(s, o, ft_survival_record, &rec.rec, &fail);
	if (st == FT_EDOM && fail.why == FT_EINVAL && s->inv) {
		ft_error_at(o->table, 0, "the path leaves the inverse table's radii at t = %.10g (--method %s)", fail.t,
		            o->m->name);
		return EXIT_DATA;
	}
	if (st == FT_EDOM && fail.lost == FT_SIM_LIMIT) {
		const ft_chain *c = &s->chain;
		ft_error("survival: --method %s: joint %d leaves its limits (%.10g to %.10g degrees) between t = %.10g and "
		         "t = %.10g, before any failure: the task is not feasible for this method inside the limits",
		         o->m->name, fail.joint + 1, c->lo[fail.joint] * (180 / FT_PI), c->hi[fail.joint] * (180 / FT_PI),
		         fail.from, fail.to);
		return EXIT_DATA;
	}
	if (st == FT_EMAXITER || st == FT_ESINGULAR || st == FT_EDOM) {
		ft_error("survival: --method %s fails at t = %.10g: %s", o->m->name, fail.t,
		         st == FT_EDOM ? ft_strerror(fail.why) : st == FT_EMAXITER ? "too many integrator steps"
		         : "a singular configuration");
		return EXIT_DATA;
	}
	if (st) {
		ft_error("survival: %s", ft_strerror(st));
		return EXIT_DATA;
	}
	/* the method itself follows the path, or the events mean nothing */
	for (long i = 0; i < s->ntimes; i++) {
		double x[2], v[2], y[2], t = s->times[i];
		ft_path_on(p, ft_path_segment(p, t), t, x, v);
		ft_chain_end(&s->chain, s->theta + i * s->chain.n, y);
		double off = hypot(y[0] - x[0], y[1] - x[1]);
		if (!(off <= FT_TRACK_MAX_ERROR)) {
			ft_error_at(o->pathfile, 0, "--method %s is %g m off the path at t = %.10g, beyond %g m (the path "
			            "beyond the reach?)", o->m->name, off, t, FT_TRACK_MAX_ERROR);
			return EXIT_DATA;
		}
	}
	return 0;
}

static const char *verdict(ft_track_end e)
{
	return e == FT_TRACK_COMPLETES ? "survived" : e == FT_TRACK_UNREACHABLE ? "unreachable"
	       : e == FT_TRACK_OFF_PATH ? "off-path" : e == FT_TRACK_LIMIT ? "limit" : "singular";
}

/* The '#' lines that say how the events were made. */
static void survival_header(FILE *f, const struct opts *o, const struct survival *s)
{
	const ft_path *p = s->path;
	char a[CLI_COUNT_MAX], b[CLI_COUNT_MAX];

	cli_cols_provenance(f, "survival", &o->cols, &s->chain);
	fprintf(f, "# path %s, t = %s to %s s\n", o->pathfile, cli_shortest(a, p->t[0]), cli_shortest(b, p->t[p->n - 1]));
	o->m->header(f, o);
	const char *how = o->swing.free ? "failed" : "locked";
	if (o->cols.k == 1)
		fprintf(f, "# events: each joint %s", how);
	else
		fprintf(f, "# events: each set of %d joints %s at once (%ld sets)", o->cols.k, how, s->nsets);
	fprintf(f, " at each of %ld failure times t = t0 + i %g s (not the start or the end; a corner within 1e-9 of "
	        "the spacing replaces the time), at the method's configuration there (one run, rows every %g s)\n",
	        s->ntimes, o->every, o->every);
	if (o->swing.free) {
		cli_swing_header(f, &o->swing, o->dt, o->tol, ft_chain_reach(&s->chain));
		return;
	}
	fprintf(f, "# then the locked arm's pseudoinverse, open loop, rows every %g s, tolerance %g: survived if it "
	        "completes the path; else it loses the path where x_d leaves its annulus by 1e-12 m (unreachable), "
	        "the end effector is more than %g m off (off-path), or the integration stops (singular)%s\n", o->dt,
	        o->tol, FT_TRACK_MAX_ERROR, ft_chain_limited(&s->chain) ? ", or a joint leaves its limits (limit)" : "");
}

/* The summary: a row per set and one for all, and the longest stretch,
 * prefixed by pre ("" for the table, "# " after the events).  0 or
 * EXIT_DATA, after a message. */
static int survival_summary(FILE *f, const struct opts *o, const struct survival *s, const char *pre)
{
	const cli_cols *cols = &o->cols;
	char sep = cli_cols_sep(cols), num[32], label[4 * FT_MAX_LINKS];
	ft_survival_tally all, *per = malloc(sizeof *per * (size_t)s->nsets);
	ft_survival_stretch st;

	if (!per) {
		ft_error("out of memory");
		return EXIT_DATA;
	}
	ft_survival_summarize(s->ev, s->ntimes, s->nsets, &all, per, &st);
	if (cols->header) {
		if (st.first < 0) {
			fprintf(f, "# longest stretch survived by every set: none (no failure time survived by all)\n");
		} else {
			fprintf(f, "# longest stretch survived by every set: t = ");
			cli_cols_number(num, cols, s->times[st.first]);
			fprintf(f, "%s to ", num);
			cli_cols_number(num, cols, s->times[st.last]);
			fprintf(f, "%s, ", num);
			cli_cols_number(num, cols, st.length);
			long count = st.last - st.first + 1;
			fprintf(f, "%s s (%ld failure time%s)\n", num, count, count == 1 ? "" : "s");
		}
		fprintf(f, "# worst: the event that lost the most time (ties: the earliest), '-' if none lost the path\n");
		fprintf(f, "%s%s%cevents%csurvived%cfraction%cworst_t%cworst_joints%cworst_lost_at%cworst_lost\n",
		        cols->format == CLI_CSV && !*pre ? "" : "# ", "joints", sep, sep, sep, sep, sep, sep, sep);
	}
	for (long q = 0; q <= s->nsets; q++) {
		const ft_survival_tally *t = q < s->nsets ? &per[q] : &all;
		if (q < s->nsets)
			cli_set_label(label, sizeof label, s->sets + q * o->cols.k, o->cols.k);
		else
			snprintf(label, sizeof label, "all");
		fprintf(f, "%s%s%c%ld%c%ld%c", pre, label, sep, t->events, sep, t->survived, sep);
		cli_cols_number(num, cols, t->fraction);
		fputs(num, f);
		if (t->worst < 0) {
			fprintf(f, "%c-%c-%c-%c-\n", sep, sep, sep, sep);
			continue;
		}
		const ft_survival_event *w = &s->ev[t->worst];
		cli_set_label(label, sizeof label, s->sets + w->set * o->cols.k, o->cols.k);
		cli_cols_number(num, cols, w->t);
		fprintf(f, "%c%s%c%s", sep, num, sep, label);
		cli_cols_number(num, cols, w->lost_at);
		fprintf(f, "%c%s", sep, num);
		cli_cols_number(num, cols, w->lost);
		fprintf(f, "%c%s\n", sep, num);
	}
	if (s->weight) {        /* the fraction of events survived, each set weighed by its likelihood */
		double e = 0;
		for (long q = 0; q < s->nsets; q++)
			e += s->weight[q] * per[q].fraction;
		cli_cols_number(num, cols, e);
		fprintf(f, "%sexpected%c-%c-%c%s%c-%c-%c-%c-\n", pre, sep, sep, sep, num, sep, sep, sep, sep);
	}
	free(per);
	return 0;
}

/* The table: the events in order (time, then set), or the summary. */
static int survival_table(const struct opts *o, const struct survival *s)
{
	const cli_cols *cols = &o->cols;
	char sep = cli_cols_sep(cols), num[32], label[4 * FT_MAX_LINKS];
	cli_out out;
	FILE *f = cli_cols_open(&out, cols);

	if (!f)
		return EXIT_DATA;
	if (cols->header)
		survival_header(f, o, s);
	if (o->summary)
		return cli_out_close(&out, survival_summary(f, o, s, ""));
	if (cols->header) {
		fputs("# t: the failure time; joints: those locked; lost_at: when the locked arm lost the path ('-' if "
		      "it survived); lost: the path's end - lost_at (0 if survived); remaining: (end - t) / (end - "
		      "start), the part of the path by time left at the failure\n", f);
		fprintf(f, "%st%cjoints%cverdict%clost_at%clost%cremaining\n", cols->format == CLI_CSV ? "" : "# ", sep,
		        sep, sep, sep, sep);
	}
	for (long e = 0; e < s->ntimes * s->nsets; e++) {
		const ft_survival_event *v = &s->ev[e];
		cli_cols_number(num, cols, v->t);
		cli_set_label(label, sizeof label, s->sets + v->set * cols->k, cols->k);
		fprintf(f, "%s%c%s%c%s%c", num, sep, label, sep, verdict(v->end), sep);
		if (v->end == FT_TRACK_COMPLETES) {
			fputc('-', f);
		} else {
			cli_cols_number(num, cols, v->lost_at);
			fputs(num, f);
		}
		cli_cols_number(num, cols, v->lost);
		fprintf(f, "%c%s", sep, num);
		cli_cols_number(num, cols, v->remaining);
		fprintf(f, "%c%s\n", sep, num);
	}
	return cli_out_close(&out, cols->header ? survival_summary(f, o, s, "# ") : 0);
}

/* --map FILE: a block per set (row 1, 2, ..), a line per failure time. */
static int survival_map(const struct opts *o, const struct survival *s)
{
	const ft_path *p = s->path;
	double dur = p->t[p->n - 1] - p->t[0];
	char label[4 * FT_MAX_LINKS];
	cli_out out;
	FILE *m = cli_out_open(&out, o->mapfile);

	if (!m)
		return EXIT_DATA;
	fprintf(m, "# ftanalyze %s survival --map: --method %s, path %s; a block per set of locked joints, a blank "
	        "line between\n# t: the failure time; row: the set's number; survived: 1 or 0; remaining: the part "
	        "of the path (by time) left at t; unfinished: the part left when the locked arm lost it (0 if it "
	        "survived); half: half the spacing of the failure times, s\n"
	        "# t row joints survived remaining unfinished half\n", FTANALYZE_VERSION, o->m->name, o->pathfile);
	for (long q = 0; q < s->nsets; q++) {
		cli_set_label(label, sizeof label, s->sets + q * o->cols.k, o->cols.k);
		for (long i = 0; i < s->ntimes; i++) {
			const ft_survival_event *v = &s->ev[i * s->nsets + q];
			int P = o->cols.precision;
			fprintf(m, "%.*g %ld %s %d %.*g %.*g %.*g\n", P, v->t, q + 1, label, v->end == FT_TRACK_COMPLETES,
			        P, v->remaining, P, v->lost / dur, P, o->every / 2);
		}
		fputc('\n', m);
	}
	return cli_out_close(&out, 0);
}

/* The events, on the threads. */
static int survival_events(const struct opts *o, struct survival *s)
{
	ft_swing_opts sw = {o->swing.kp, o->swing.kd, o->swing.max_error, o->dt, o->tol, FT_SIM_MAX_STEPS};
	ft_survival_opts so = {o->dt, o->tol, (int)o->threads};
	ft_status st = o->swing.free ? ft_survival_run_free(&s->chain, s->path, s->times, s->theta, s->thetadot,
	                                                    s->ntimes, s->sets, o->cols.k, s->nsets, &so, &sw, s->ev)
	               : ft_survival_run(&s->chain, s->path, s->times, s->theta, s->ntimes, s->sets, o->cols.k,
	                                 s->nsets, &so, s->ev);

	if (st == FT_EINERTIA) {
		ft_error("survival: --failure-mode free: a set of joints cannot swing free: the links beyond it have no "
		         "mass or inertia (M_ff is singular)");
		return EXIT_DATA;
	}
	if (st) {
		ft_error("survival: %s", ft_strerror(st));
		return EXIT_DATA;
	}
	return 0;
}

int cmd_survival(int argc, char **argv, cli_robot *robot)
{
	static const struct option lo[] = {
		CLI_ROBOT_OPTIONS,
		{"path", required_argument, NULL, OPT_PATH},
		{"method", required_argument, NULL, OPT_METHOD},
		{"table", required_argument, NULL, OPT_TABLE},
		{"initial", required_argument, NULL, OPT_INITIAL},
		{"failures", required_argument, NULL, 'k'},
		{"every", required_argument, NULL, OPT_EVERY},
		{"dt", required_argument, NULL, OPT_DT},
		{"tol", required_argument, NULL, OPT_TOL},
		{"threads", required_argument, NULL, 'T'},
		{"summary", no_argument, NULL, OPT_SUMMARY},
		{"map", required_argument, NULL, OPT_MAP},
		{"measure", required_argument, NULL, OPT_MEASURE},
		{"null-gain", required_argument, NULL, OPT_NULL_GAIN},
		{"failure-mode", required_argument, NULL, OPT_MODE},
		{"gains", required_argument, NULL, OPT_GAINS},
		{"max-error", required_argument, NULL, OPT_MAX_ERROR},
		CLI_OPT_RADIANS, CLI_OPT_PRECISION, CLI_OPT_FORMAT, CLI_OPT_PROVENANCE, CLI_OPT_OUTPUT, CLI_OPT_NO_HEADER, CLI_OPT_END,
	};
	static const cli_command cmd = {"survival", ":k:T:rP:f:o:h", lo, cmd_survival_usage, false, NULL};
	struct opts o = {.m = &methods[0], .every = 1, .dt = 0.01, .tol = 1e-10, .measure = FT_KFM, .null_gain = 1};
	struct survival s = {0};
	int rc;

	cli_cols_init(&o.cols, "km", 10, false);
	cli_swing_init(&o.swing);
	o.threads = ft_sweep_processors();
	if ((rc = cli_options(argc, argv, &cmd, robot, take, &o, &o.cols)) != CLI_GO_ON)
		return rc;
	if (!(rc = survival_check(&o)) && !(rc = survival_load(&o, robot, &s)) && !(rc = survival_method(&o, &s)) &&
	    !(rc = survival_events(&o, &s)) && !(rc = survival_table(&o, &s)) && o.mapfile)
		rc = survival_map(&o, &s);
	ft_path_free(s.path);
	ft_inverse_free(s.inv);
	ft_measure_eval_free(s.kfm);
	ft_grad_free(s.grad);
	free(s.times);
	free(s.theta);
	free(s.thetadot);
	free(s.sets);
	free(s.weight);
	free(s.ev);
	return rc;
}
