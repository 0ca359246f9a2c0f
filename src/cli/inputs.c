/* Input files named by options: inverse tables and paths, opened with a
 * message that names the file. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "cli.h"
#include "ftanalyze/diag.h"
#include "ftanalyze/failure.h"
#include "ftanalyze/inverse.h"
#include "ftanalyze/io.h"
#include "ftanalyze/path.h"
#include "ftanalyze/simulate.h"
#include "ftanalyze/swing.h"

/* Open path, read it with the reader (links for inverse tables), close it:
 * NULL after a message. */
static void *read_file(const char *path, void *(*reader)(FILE *f, const char *name, int links), int links)
{
	FILE *f = fopen(path, "r");
	void *out;

	if (!f) {
		ft_error_at(path, 0, "cannot open: %s", strerror(errno));
		return NULL;
	}
	out = reader(f, path, links);
	fclose(f);
	return out;
}

static void *inverse_reader(FILE *f, const char *name, int links) { return ft_inverse_read_n(f, name, links); }
static void *path_reader(FILE *f, const char *name, int links) { (void)links; return ft_path_read(f, name); }

ft_inverse *cli_read_inverse(const char *path) { return read_file(path, inverse_reader, 3); }
ft_inverse *cli_read_inverse_n(const char *path, int links) { return read_file(path, inverse_reader, links); }
ft_path *cli_read_path(const char *path) { return read_file(path, path_reader, 0); }

int cli_table_config(const char *table, const ft_inverse *inv, const ft_chain *c, const double x[2], double *theta,
                     const char *what)
{
	ft_status st = ft_inverse_config(inv, c, x, theta);
	double y[2];

	if (st == FT_EDOM) {
		ft_error_at(table, 0, "the path leaves the table's radii");
		return EXIT_DATA;
	}
	if (st) {
		ft_error_at(table, 0, "the inverse table gives no configuration of this %d-link robot: %s", c->n,
		            ft_strerror(st));
		return EXIT_DATA;
	}
	/* an inverse API that does not take this robot gives one off the path */
	ft_chain_end(c, theta, y);
	double off = hypot(y[0] - x[0], y[1] - x[1]);
	if (!(off <= 1e-9 * fmax(1, ft_chain_reach(c)))) {
		ft_error_at(table, 0, "the inverse table's configuration %s is %g m off the path (a table for "
		            "another robot?)", what, off);
		return EXIT_DATA;
	}
	return 0;
}

int cli_start_config(const ft_chain *c, const double *initial, const char *pathfile, const char *table,
                     const ft_inverse *inv, ft_eval *kfm, const double x0[2], double *theta)
{
	double y[2];
	ft_status st;

	if (initial) {
		memcpy(theta, initial, sizeof(double) * (size_t)c->n);
		ft_chain_end(c, theta, y);
		double off = hypot(y[0] - x0[0], y[1] - x0[1]);
		if (!(off <= FT_TRACK_MAX_ERROR)) {
			ft_error("--initial: the end effector is at (%.10g, %.10g), %g m from the start of the path "
			         "(%.10g, %.10g)", y[0], y[1], off, x0[0], x0[1]);
			return EXIT_USAGE;
		}
		return 0;
	}
	if (inv)
		return cli_table_config(table, inv, c, x0, theta, "at the start");
	if ((st = ft_inverse_at(NULL, c, kfm, FT_KFM, x0, theta)) != FT_OK) {
		if (st == FT_EINVAL)
			ft_error_at(pathfile, 0, "the start of the path has no kfm optimum (outside the workspace)");
		else
			ft_error_at(pathfile, 0, "the start of the path: the kfm inverse: %s", ft_strerror(st));
		return EXIT_DATA;
	}
	return 0;
}

void cli_set_label(char *buf, size_t size, const int *set, int k)
{
	size_t w = 0;

	buf[0] = '\0';
	for (int i = 0; i < k && w < size; i++)
		w += (size_t)snprintf(buf + w, size - w, "%s%d", i ? "+" : "", set[i] + 1);
}

int cli_parse_method_measure(const char *arg, ft_measure_id *m)
{
	int id = ft_measure_lookup(arg);

	/* the measures ft_grad_create takes (gradient.h): the inverse
	 * function's kfm or dfm is simulate's own check */
	if (id != FT_KM && id != FT_DM && id != FT_KFM && id != FT_DFM && id != FT_RFM && id != FT_SFM &&
	    id != FT_SDFM && !(id >= 0 && ft_measure_expected(id))) {
		ft_error("--measure: '%s' is not km, dm, kfm, dfm, rfm, sfm, sdfm, ekfm, edfm, erfm, esfm or esdfm", arg);
		return EXIT_USAGE;
	}
	*m = id;
	return 0;
}

bool cli_grad_impossible(const ft_chain *c, ft_measure_id m, int k)
{
	ft_eval_problem why;

	if (ft_measure_eval_check(c, k, 1u << m, &why) != FT_EINVAL || why != FT_EVAL_IMPOSSIBLE)
		return false;
	if (k == 1)
		ft_error_at(c->name, 0, "every failure probability is 0: no joint can fail, so %s is undefined",
		            ft_measure_name(m));
	else
		ft_error_at(c->name, 0, "no %d joints can fail together with these failure probabilities (fewer than "
		            "%d with p > 0, or more than %d with p = 1), so %s is undefined", k, k, k, ft_measure_name(m));
	return true;
}

int cli_parse_null_gain(const char *arg, double *k)
{
	if (ft_parse_number(arg, k) || !(*k >= 0) || !isfinite(*k)) {
		ft_error("--null-gain: '%s' is not a finite number at least 0", arg);
		return EXIT_USAGE;
	}
	return 0;
}

int cli_parse_tol(const char *arg, double *tol)
{
	/* below 1e-14 the steps shrink toward an ulp of t without ever meeting it */
	if (ft_parse_number(arg, tol) || !(*tol >= FT_SIM_TOL_MIN) || *tol > 1e-2) {
		ft_error("--tol: '%s' is not a tolerance between 1e-14 and 1e-2", arg);
		return EXIT_USAGE;
	}
	return 0;
}

void cli_swing_init(cli_swing *w)
{
	*w = (cli_swing){false, FT_SWING_KP, FT_SWING_KD, FT_SWING_MAX_ERROR, NULL};
}

int cli_parse_failure_mode(const char *arg, cli_swing *w)
{
	if (strcmp(arg, "locked") && strcmp(arg, "free")) {
		ft_error("--failure-mode: unknown mode '%s' (locked or free)", arg);
		return EXIT_USAGE;
	}
	w->free = !strcmp(arg, "free");
	return 0;
}

int cli_parse_gains(const char *arg, cli_swing *w)
{
	double g[3];
	int n = ft_parse_list(arg, g, 3, "--gains");

	if (n < 0)
		return EXIT_USAGE;
	if (n != 2 || !(g[0] >= 0 && g[1] >= 0) || !isfinite(g[0]) || !isfinite(g[1])) {
		ft_error("--gains: '%s' is not two finite gains KP,KD at least 0", arg);
		return EXIT_USAGE;
	}
	w->kp = g[0];
	w->kd = g[1];
	w->given = "--gains";
	return 0;
}

int cli_parse_max_error(const char *arg, cli_swing *w)
{
	if (ft_parse_number(arg, &w->max_error) || !(w->max_error > 0) || !isfinite(w->max_error)) {
		ft_error("--max-error: '%s' is not a positive finite number of metres", arg);
		return EXIT_USAGE;
	}
	w->given = "--max-error";
	return 0;
}

int cli_swing_check(const cli_swing *w)
{
	if (!w->free && w->given) {
		ft_error("%s goes with --failure-mode free", w->given);
		return EXIT_USAGE;
	}
	return 0;
}

void cli_swing_header(FILE *f, const cli_swing *w, double dt, double tol, double reach)
{
	fprintf(f, "# failure mode free: the failed joints swing free (no torque) from the method's configuration and "
	        "rates at the failure, the full dynamics without gravity (Coriolis terms included); the healthy "
	        "joints by resolved acceleration, theta''_a = SJ_F+ (Kd (x'_d - x') + Kp (x_d - x) - J' theta' + J_f "
	        "M_ff^-1 h_f), Kp %g 1/s^2, Kd %g 1/s; GSL odeiv2 rk8pd, tolerance %g, rows every %g s: completes if "
	        "every row is within %g m of the path; else off-path, singular (sigma_min(SJ_F) below %g m, 1e-4 of "
	        "the reach, or the integration stops) or limit\n", w->kp, w->kd, tol, dt, w->max_error, FT_SWING_MIN_SIGMA * reach);
}
