/* ftanalyze failure: lock each joint in turn at time T of the simulation of
 * a path, with the pseudoinverse and with an inverse function: the
 * reachable workspace afterwards, the guaranteed workspace, and whether the
 * rest of the path can be tracked (section VI, Fig. 10). */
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

#define GRID 1201       /* the guaranteed workspace's area on a 1201 x 1201 grid */

void cmd_failure_usage(FILE *f)
{
	fputs("usage: ftanalyze [ROBOT OPTIONS] failure --path FILE --table FILE [OPTIONS]\n\n"
	      "Follow the path with the pseudoinverse and with the inverse function of the\n"
	      "table (as simulate does) up to time T, then lock each joint in turn: the\n"
	      "annulus the end effector still reaches, the part of the rest of the path\n"
	      "outside it, the guaranteed workspace (reachable whichever joint locks), and\n"
	      "a pseudoinverse simulation of the locked arm along the rest of the path.\n\n"
	      "      --path FILE       the path (required)\n"
	      "      --table FILE      the inverse table (required; from ftanalyze inverse)\n"
	      "      --at T            the time of the failure, s (default 75)\n"
	      "      --draw FILE       the arms at T, the annuli and the rest of the path, for gnuplot\n"
	      "      --grid FILE       the guaranteed workspace of each inverse on a grid, for gnuplot\n"
	      "  -P, --precision N     significant digits, 1 to 17 (default 10)\n"
	      "  -o, --output FILE     write the table to FILE, whole or not at all\n"
	      "      --no-header       omit the '#' header lines\n"
	      "  -h, --help            this help\n", f);
}

enum { OPT_PATH = OPT_CMD_FIRST, OPT_TABLE, OPT_AT, OPT_DRAW, OPT_GRID };

struct opts {
	cli_cols cols;
	const char *pathfile, *table, *drawfile, *gridfile;
	double at;
};

static int take(void *ctx, int opt, const char *arg)
{
	struct opts *o = ctx;

	switch (opt) {
	case OPT_PATH: o->pathfile = arg; return 0;
	case OPT_TABLE: o->table = arg; return 0;
	case OPT_AT:
		if (ft_parse_number(arg, &o->at)) {
			ft_error("--at: '%s' %s", arg, ft_number_problem(arg));
			return EXIT_USAGE;
		}
		return 0;
	case OPT_DRAW: o->drawfile = arg; return 0;
	case OPT_GRID: o->gridfile = arg; return 0;
	default: return cli_measure_option(&o->cols, opt, arg);
	}
}

/* What the helpers share: the robot, the path and the table, and at T the two
 * configurations (0 pinv, 1 inverse), their locked arms and the guaranteed
 * workspace of each.  The path and the table are owned, freed by cmd_failure. */
struct failure {
	ft_chain chain;
	ft_path *path;
	ft_inverse *inv;
	double reach;
	double conf[2][FT_MAX_LINKS];
	ft_locked lk[2][FT_MAX_LINKS];
	double area[2];
};

/* Check the options, load the robot (3 links), the path and the table into s,
 * and check that T is inside the path's time.  0 or the exit status, after a
 * message. */
static int failure_load(const struct opts *o, cli_robot *robot, struct failure *s)
{
	int rc;

	if (!o->pathfile || !o->table) {
		ft_error("failure: give the path (--path FILE) and the inverse table (--table FILE)");
		return EXIT_USAGE;
	}
	if ((rc = cli_load_robot(robot, &s->chain)))
		return rc;
	if (s->chain.n != 3) {
		ft_error("failure: the inverse functions are for 3-link arms; this robot has %d", s->chain.n);
		return EXIT_USAGE;
	}
	if (!(s->path = cli_read_path(o->pathfile)) || !(s->inv = cli_read_inverse(o->table)))
		return EXIT_DATA;
	double t0 = s->path->t[0], t1 = s->path->t[s->path->n - 1];
	if (!(o->at > t0 && o->at < t1)) {
		ft_error("--at: %g is not inside the path's time %g to %g", o->at, t0, t1);
		return EXIT_USAGE;
	}
	return 0;
}

/* The two configurations at T (the pseudoinverse followed from the inverse
 * function's start, and the inverse function), each joint of each locked in
 * turn, and the guaranteed workspaces.  0 or EXIT_DATA, after a message. */
static int failure_configure(const struct opts *o, struct failure *s)
{
	const ft_path *path = s->path;
	double x0[2] = {path->x[0], path->y[0]}, xT[2], vT[2], when = path->t[0];

	ft_path_on(path, ft_path_segment(path, o->at), o->at, xT, vT);
	if (ft_inverse_config(s->inv, &s->chain, x0, s->conf[0]) ||
	    ft_inverse_config(s->inv, &s->chain, xT, s->conf[1])) {
		ft_error_at(o->table, 0, "the path leaves the table's radii");
		return EXIT_DATA;
	}
	double th[FT_MAX_LINKS];
	ft_status st = ft_failure_pinv_config(&s->chain, path, s->conf[0], o->at, 0.1, 1e-10, th, &when);
	if (st == FT_ESINGULAR || st == FT_EMAXITER) {
		ft_error("failure: the pseudoinverse simulation failed at t = %g", when);
		return EXIT_DATA;
	}
	memcpy(s->conf[0], th, sizeof(double) * (size_t)s->chain.n);
	s->reach = ft_chain_reach(&s->chain);
	for (int m = 0; m < 2 && st == FT_OK; m++) {
		for (int j = 0; j < s->chain.n; j++)
			ft_failure_lock(&s->chain, s->conf[m], j, &s->lk[m][j]);
		/* the guaranteed workspace: inside every annulus, on a grid */
		st = ft_failure_guaranteed_area(s->lk[m], s->chain.n, s->reach, GRID, &s->area[m]);
	}
	if (st) {
		ft_error("failure: %s", ft_strerror(st));
		return EXIT_DATA;
	}
	return 0;
}

/* The table (to -o or standard output): the header, then for each method and
 * locked joint the annulus, where the rest of the path leaves it, and the
 * locked arm's tracking.  0 or the exit status, after a message. */
static int failure_table(const struct opts *o, const struct failure *s)
{
	static const char *name[2] = {"pinv", "inverse"};
	const cli_cols *cols = &o->cols;
	const ft_chain *chain = &s->chain;
	double scale = 180 / FT_PI;
	char num[32];
	int rc = 0;
	cli_out out;
	FILE *f = cli_out_open(&out, cols->output);

	if (!f)                 /* the open said why */
		return EXIT_DATA;
	if (cols->header) {
		cli_cols_provenance(f, "failure", cols, chain);
		fprintf(f, "# path %s, inverse table %s; each joint locked at t = %g\n", o->pathfile, o->table, o->at);
		for (int m = 0; m < 2; m++) {
			fprintf(f, "# %s at t = %g: theta =", name[m], o->at);
			for (int i = 0; i < chain->n; i++)
				fprintf(f, " %.10g", remainder(s->conf[m][i], 2 * FT_PI) * scale);
			fprintf(f, " degrees; guaranteed workspace %.4g m^2 (grid of %d x %d points)\n", s->area[m], GRID,
			        GRID);
		}
		fputs("# locked: the locked joint's angle; centre, r_min, r_max: the annulus reached after the failure; "
		      "unreachable: the first time the path leaves it; outside: the fraction of the rest of the path "
		      "outside it; tracking: the locked arm's pseudoinverse along the rest\n", f);
		fputs("# method joint locked centre_x centre_y r_min r_max unreachable outside tracking\n", f);
	}
	for (int m = 0; m < 2 && rc == 0; m++) {
		for (int j = 0; j < chain->n; j++) {
			const ft_locked *k = &s->lk[m][j];
			ft_outside rest;
			ft_track tr;
			ft_status st;
			if ((st = ft_failure_outside(k, s->path, o->at, 100000, &rest)) ||
			    (st = ft_failure_track(k, s->path, o->at, 0.01, 1e-10, &tr))) {
				ft_error("failure: %s", ft_strerror(st));
				rc = EXIT_DATA;
				break;
			}
			fprintf(f, "%s %d", name[m], j + 1);
			double lockang = s->conf[m][j];
			double vals[5] = {remainder(lockang, 2 * FT_PI) * scale, k->cx, k->cy, k->rmin, k->rmax};
			for (int q = 0; q < 5; q++) {
				cli_cols_number(num, cols, vals[q]);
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
				        tr.end == FT_TRACK_UNREACHABLE ? "unreachable" : "off-path");
		}
	}
	return cli_out_close(&out, rc);
}

/* --draw FILE: the arms at T, the circles of the annuli and the rest of the
 * path, for gnuplot.  0 or EXIT_DATA, after a message. */
static int failure_draw(const struct opts *o, const struct failure *s)
{
	const ft_chain *chain = &s->chain;
	double t1 = s->path->t[s->path->n - 1];
	cli_out out;
	FILE *d = cli_out_open(&out, o->drawfile);

	if (!d)
		return EXIT_DATA;
	fprintf(d, "# ftanalyze %s failure --draw: kind method joint x y; blank lines between curves\n",
	        FTANALYZE_VERSION);
	for (int m = 0; m < 2; m++) {
		double pos[2 * FT_MAX_LINKS + 2];
		ft_chain_positions(chain, s->conf[m], pos, NULL);
		for (int i = 0; i <= chain->n; i++)
			fprintf(d, "arm %d 0 %.10g %.10g\n", m, pos[2 * i], pos[2 * i + 1]);
		fputc('\n', d);
		for (int j = 0; j < chain->n; j++)
			for (int b = 0; b < 2; b++) {
				const ft_locked *k = &s->lk[m][j];
				double rr = b ? k->rmax : k->rmin;
				if (rr <= 1e-9)
					continue;
				for (int a = 0; a <= 360; a++)
					fprintf(d, "circle %d %d %.10g %.10g\n", m, j + 1, k->cx + rr * cos(a * FT_PI / 180),
					        k->cy + rr * sin(a * FT_PI / 180));
				fputc('\n', d);
			}
	}
	for (int i = 0; i <= 2000; i++) {
		double t = o->at + (t1 - o->at) * i / 2000, x[2], v[2];
		ft_path_on(s->path, ft_path_segment(s->path, t), t, x, v);
		fprintf(d, "path 0 0 %.10g %.10g\n", x[0], x[1]);
	}
	return cli_out_close(&out, 0);
}

/* --grid FILE: 1 where each configuration at T reaches whichever joint locks,
 * on a grid over the reach and a margin, for gnuplot.  0 or EXIT_DATA, after
 * a message. */
static int failure_grid(const struct opts *o, const struct failure *s)
{
	cli_out out;
	FILE *g = cli_out_open(&out, o->gridfile);

	if (!g)
		return EXIT_DATA;
	/* the reach and a margin of 1/15 of it: [-3.2, 3.2] for the paper's arm */
	const int G = 321;
	double half = s->reach * 16 / 15, h = 2 * half / (G - 1);
	fprintf(g, "# ftanalyze %s failure --grid: x y over [-%.10g, %.10g]^2, and 1 where pinv's and the "
	        "inverse's configurations at t = %g reach whichever joint locks\n# x y pinv inverse\n",
	        FTANALYZE_VERSION, half, half, o->at);
	for (int a = 0; a < G; a++) {
		for (int b = 0; b < G; b++) {
			double x = -half + a * h, y = -half + b * h;
			fprintf(g, "%.6g %.6g %d %d\n", x, y, ft_failure_guaranteed(s->lk[0], s->chain.n, x, y),
			        ft_failure_guaranteed(s->lk[1], s->chain.n, x, y));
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
		{"at", required_argument, NULL, OPT_AT},
		{"draw", required_argument, NULL, OPT_DRAW},
		{"grid", required_argument, NULL, OPT_GRID},
		CLI_OPT_PRECISION, CLI_OPT_OUTPUT, CLI_OPT_NO_HEADER, CLI_OPT_END,
	};
	static const cli_command cmd = {"failure", ":P:o:h", lo, cmd_failure_usage, false, NULL};
	struct opts o = {.at = 75};
	struct failure s = {0};
	int rc;

	cli_cols_init(&o.cols, "km", 10, false);
	if ((rc = cli_options(argc, argv, &cmd, robot, take, &o, &o.cols)) != CLI_GO_ON)
		return rc;
	if (!(rc = failure_load(&o, robot, &s)) && !(rc = failure_configure(&o, &s)) &&
	    !(rc = failure_table(&o, &s)) && o.drawfile)
		rc = failure_draw(&o, &s);
	if (rc == 0 && o.gridfile)
		rc = failure_grid(&o, &s);
	ft_path_free(s.path);
	ft_inverse_free(s.inv);
	return rc;
}
