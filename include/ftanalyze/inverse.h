/* inverse: inverse-function tables r -> (theta2, theta3) of a 3-link arm, as
 * 'ftanalyze inverse' writes them (ftanalyze-inverse(5)), read back
 * and interpolated with GSL's Steffen interpolation (monotone between the
 * rows, so no overshoot), the angles unwrapped to be continuous in r. */
#ifndef FTANALYZE_INVERSE_H
#define FTANALYZE_INVERSE_H

#include <stdbool.h>
#include <stdio.h>
#include "ftanalyze/chain.h"
#include "ftanalyze/regions.h"
#include "ftanalyze/selfmotion.h"
#include "ftanalyze/status.h"

/* A header comment line containing this text makes a table's angles
 * radians; without one they are degrees. */
#define FT_INVERSE_RADIANS "angles in radians"

#define FT_INVERSE_SCAN 720     /* points scanned on each branch of a curve, by default */
#define FT_INVERSE_MAXIMA 256   /* maxima of one curve considered, at most */

typedef struct ft_inverse ft_inverse;

/* Read a table from f (named name in messages: "FILE:LINE: what").  At least
 * two rows, r strictly increasing.  Returns NULL after a message. */
ft_inverse *ft_inverse_read(FILE *f, const char *name);

/* The same for a chain of links = 3 .. FT_MAX_LINKS links: each row begins
 * r theta2 .. theta<links> (what follows is not read), the angles unwrapped
 * and interpolated one by one.  ft_inverse_read is links = 3. */
ft_inverse *ft_inverse_read_n(FILE *f, const char *name, int links);

/* The number of links of the chains the table is for. */
int ft_inverse_links(const ft_inverse *inv);

/* theta2 .. theta<links> (radians, in (-pi, pi]) at r into t[0 .. links -
 * 2]: FT_OK, or FT_EDOM outside the table's radii. */
ft_status ft_inverse_eval_all(const ft_inverse *inv, double r, double *t);
void ft_inverse_free(ft_inverse *inv);

/* theta2, theta3 (radians, in (-pi, pi]) at radius r: FT_OK, or FT_EDOM if
 * r is outside the table's range. */
ft_status ft_inverse_eval(const ft_inverse *inv, double r, double *t2, double *t3);
void ft_inverse_range(const ft_inverse *inv, double *rmin, double *rmax);

/* The whole configuration (radians) of 3-link chain c for the end effector
 * at x: theta2, theta3 interpolated at r = |x|, put back onto the
 * self-motion curve of r (interpolation between rows does not keep the
 * radius) at its point nearest the interpolated one in the theta2-theta3
 * plane: Newton's method on |x| = r, then steps along the curve; where that
 * does not converge (full reach, the inner radius), the nearest point of
 * the psi parametrization (selfmotion.h).  theta1 by eq. (17).  The end
 * effector is at x to round-off.  FT_OK, or FT_EDOM if r is outside the
 * table or has no self-motion curve.  For n >= 4 links (a table of n - 1
 * angles): the interpolated angles, theta1 by eq. (17), then moved onto
 * the self-motion manifold of x by Gauss-Newton steps (ft_manifold_project:
 * the least change of the angles to first order); FT_EINVAL if the table
 * is for another number of links. */
ft_status ft_inverse_config(const ft_inverse *inv, const ft_chain *c, const double x[2], double *theta);

/* The maximum an inverse function takes on the self-motion curve of r
 * (eq. 14): of the maxima of measure m (ft_selfmotion_maxima, scan points a
 * branch, at most FT_INVERSE_MAXIMA), those in the wanted regions (wanted[0
 * .. nwanted - 1], region ids of reg, by ft_regions_locate at (theta2,
 * theta3); every maximum if nwanted is 0), the largest, where values within
 * 1e-9 of it (relative to |value|) count as tied and the tie goes to the
 * larger theta3 (theta3 > 0 of a mirror pair), then to the larger theta2.
 * The maxima are taken largest first and each tied one replaces the choice
 * if it wins the tie-break.  *region is its region (0 if reg is NULL or it
 * lies on a singular line), or -1 if there is none (r out of the workspace,
 * or no maximum in the wanted regions), *out then untouched.  Returns FT_OK,
 * FT_EINVAL (nwanted > 0 without reg, or scan < 1), FT_ENOMEM, or a failed
 * evaluation's status. */
ft_status ft_inverse_best(ft_eval *e, ft_measure_id m, double r, int scan, const ft_regions *reg,
                          const int *wanted, int nwanted, ft_curve_max *out, int *region);

/* Joint limits (e's chain): ft_inverse_best takes only maxima within the
 * limits of theta2 and theta3 (ft_selfmotion_maxima); _at, for the end
 * effector at angle phi, within theta1's too (phi NaN: as
 * ft_inverse_best).  *region is -2 where the curve of r has no point
 * inside the limits (ft_selfmotion_maxima_at found none). */
ft_status ft_inverse_best_at(ft_eval *e, ft_measure_id m, double r, double phi, int scan, const ft_regions *reg,
                             const int *wanted, int nwanted, ft_curve_max *out, int *region);

/* The configuration (radians) of an inverse function for the end effector
 * of 3-link chain c at x: ft_inverse_config of table inv if inv is not
 * NULL, else the best maximum of measure m (ft_inverse_best, FT_INVERSE_SCAN,
 * every region) on the curve of r = |x| by evaluator e (of c), theta1 by
 * eq. (17); for n >= 4 links, the global maximum on the self-motion
 * manifold of x (ft_manifold_maxima, the default starts).  theta holds c->n
 * angles.  With joint limits (c's), the maxima are those inside them,
 * theta1's included (ft_inverse_best_at at x's angle; for n >= 4 the
 * manifold search within limits); a table's configuration is not checked.
 * Returns FT_OK, FT_EINVAL if r is outside the table's radii or
 * has no self-motion curve (or no maximum, or none inside the limits), or
 * a failed evaluation's status. */
ft_status ft_inverse_at(const ft_inverse *inv, const ft_chain *c, ft_eval *e, ft_measure_id m,
                        const double x[2], double *theta);

/* One row of an inverse table as 'ftanalyze inverse' writes it. */
typedef struct {
	double r;                       /* m */
	double theta2, theta3;          /* radians */
	double value;                   /* of the measure maximized */
	int region;                     /* its region id, 0 for none */
	int ties[FT_MAX_LINKS], nties;  /* the locked joints (1-based) tied at the minimum */
} ft_inverse_row;

/* How a table is written: every number as printf's "%.*g" of precision
 * significant digits (1 to 17), fields separated by sep (' ' for text, ','
 * for csv, whose column names are not a comment). */
typedef struct {
	bool radians;           /* angles in radians, else degrees */
	int precision;
	char sep;
	bool header;            /* write the provenance and the column names */
} ft_inverse_style;

/* The header of an inverse table: provenance, comment lines ("# ...\n"
 * each) saying how it was made, then the column names "r theta2 theta3
 * <measure> region ties".  The provenance must carry FT_INVERSE_RADIANS on
 * a comment line exactly when s->radians; with radians and no marker, the
 * writer adds the line "# angles in radians".  Nothing if !s->header.
 * Returns FT_OK, or FT_EINVAL if the provenance has the marker for degrees
 * or is not comment lines; write errors are left in ferror(f). */
ft_status ft_inverse_write_header(FILE *f, const ft_inverse_style *s, const char *provenance,
                                  const char *measure);

/* One row: r theta2 theta3 value region ties, the angles in the style's
 * unit, region '-' for 0, ties as "1/3" or '-'.  Write errors are left in
 * ferror(f). */
void ft_inverse_write_row(FILE *f, const ft_inverse_style *s, const ft_inverse_row *row);

/* The header and a row of a table for a chain of links links (>= 3):
 * columns r theta2 .. theta<links> <measure> region ties; theta holds the
 * links - 1 angles (radians), ties the text of the ties column ("1/3",
 * "1+2/3+4"; NULL or empty for '-'). */
ft_status ft_inverse_write_header_n(FILE *f, const ft_inverse_style *s, const char *provenance,
                                    const char *measure, int links);
void ft_inverse_write_row_n(FILE *f, const ft_inverse_style *s, double r, const double *theta, int links,
                            double value, int region, const char *ties);

/* A whole table: header and rows, n >= 0.  As ft_inverse_write_header. */
ft_status ft_inverse_write(FILE *f, const ft_inverse_style *s, const char *provenance, const char *measure,
                           const ft_inverse_row *rows, int n);

#endif
