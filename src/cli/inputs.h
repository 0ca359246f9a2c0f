/* Input files named by options, opened and read with a message naming the
 * file on failure (NULL then); what the path commands (failure, survival)
 * take from them: the start of the pseudoinverse, an inverse table's
 * configurations; and the sets of locked joints. */
#ifndef FTANALYZE_CLI_INPUTS_H
#define FTANALYZE_CLI_INPUTS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>
#include "ftanalyze/chain.h"
#include "ftanalyze/inverse.h"
#include "ftanalyze/measure.h"
#include "ftanalyze/path.h"

ft_inverse *cli_read_inverse(const char *path);
ft_inverse *cli_read_inverse_n(const char *path, int links);       /* a table for links links */
ft_path *cli_read_path(const char *path);

/* The configuration theta of the inverse table inv (the file table) at x,
 * the path's point at what (for messages): a point outside the table's
 * radii, a table the inverse API does not take for c, and a configuration
 * more than 1e-9 (the reach, at least 1) m off x (a table for another
 * robot) are errors.  0 or EXIT_DATA, after a message. */
int cli_table_config(const char *table, const ft_inverse *inv, const ft_chain *c, const double x[2], double *theta,
                     const char *what);

/* The pseudoinverse's configuration theta at the start x0 of the path (the
 * file pathfile): initial (n angles, radians) if not NULL, its end effector
 * within FT_TRACK_MAX_ERROR of x0 (else EXIT_USAGE); else the table's
 * (cli_table_config); else the kfm inverse's (kfm, an evaluator of c).  0
 * or the exit status, after a message. */
int cli_start_config(const ft_chain *c, const double *initial, const char *pathfile, const char *table,
                     const ft_inverse *inv, ft_eval *kfm, const double x0[2], double *theta);


/* The options of the path-following methods that simulate and survival
 * share: --measure (km, dm, kfm, dfm, rfm, sfm, sdfm or an expected
 * measure, those of ft_grad_create), --null-gain (finite, >= 0) and
 * --tol (FT_SIM_TOL_MIN to 1e-2).  0 or EXIT_USAGE, after a message. */
int cli_parse_method_measure(const char *arg, ft_measure_id *m);
/* Is the gradient method's expected measure m undefined for chain c with
 * k failures because no k joints can fail together (ft_measure_weights)?
 * Then true, after a message naming the robot. */
bool cli_grad_impossible(const ft_chain *c, ft_measure_id m, int k);
int cli_parse_null_gain(const char *arg, double *k);
int cli_parse_tol(const char *arg, double *tol);

/* The failure mode of failure and survival: --failure-mode locked (the
 * default) or free (swing.h), and the free mode's --gains KP,KD (finite,
 * >= 0) and --max-error E (m, finite, > 0).  0 or EXIT_USAGE, after a
 * message; cli_swing_check refuses the free mode's options in locked mode. */
typedef struct {
	bool free;
	double kp, kd, max_error;
	const char *given;      /* a free-mode option given, for the message */
} cli_swing;

void cli_swing_init(cli_swing *w);
int cli_parse_failure_mode(const char *arg, cli_swing *w);
int cli_parse_gains(const char *arg, cli_swing *w);
int cli_parse_max_error(const char *arg, cli_swing *w);
int cli_swing_check(const cli_swing *w);

/* The '#' line that says how free-swinging failures are followed. */
void cli_swing_header(FILE *f, const cli_swing *w, double dt, double tol, double reach);

/* A set of k locked joints (0-based) as "1+3" (1-based) in buf. */
void cli_set_label(char *buf, size_t size, const int *set, int k);

#endif
