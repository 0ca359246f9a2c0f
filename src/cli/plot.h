/* ftanalyze plot's parts (cmd_plot.c the command): plot_input.c reads and
 * checks the input and copies its rows, plot_script.c writes the gnuplot
 * script for its kind, plot_run.c owns the private directory and runs
 * gnuplot in it. */
#ifndef FT_CLI_PLOT_H
#define FT_CLI_PLOT_H
#include <limits.h>
#include <stdbool.h>
#include <stdio.h>
#include "ftanalyze/chain.h"
#include "ftanalyze/measure.h"

enum fmt { FMT_PNG, FMT_PDF, FMT_SVG };

struct opts {
	const char *output, *measure, *levels, *title, *arm;
	int format;             /* -1: from -o's suffix */
	double w, h;            /* pixels, or cm for pdf; 0: default */
};

/* What the input is and how to draw it. */
enum kind { K_MAP, K_CURVES, K_PATH, K_ANNULI, K_POINTS, K_SURVIVAL, K_XY };
#define MAX_COLS 1024
#define MAX_ROWS_KEPT 64        /* annuli: the rows' names, for the key */

struct input {
	const char *name;       /* for messages */
	char command[32];
	char robot[256];        /* the robot line after "# robot " */
	int links;              /* 0: no robot line */
	double length[FT_MAX_LINKS];
	bool radians;
	int ncols;
	char *cols[MAX_COLS];
	enum kind kind;
	int x, y, z;            /* 0-based columns; z: the measure, -1 none */
	int x2, y2;             /* K_PATH: the desired path; K_ANNULI: r_in, r_out;
	                         * K_SURVIVAL: survived, half */
	int label;              /* K_SURVIVAL: the joints column (the y tics) */
	int group;              /* K_XY: a column of words (failure's method),
	                         * one line per value in kept; -1 none */
	int nsing, sing[MAX_COLS];      /* K_MAP: the kdet_SET columns */
	char singlabel[MAX_COLS][48];   /* "joint 1", "joints 1+2" */
	/* a sweep without kdet columns, n - k = 2: the core's kdet per set at
	 * each row, in the file kdet (theta_i theta_j det...) */
	int k;                  /* joints locked at once (header), 0 unknown */
	double fixed[FT_MAX_LINKS];     /* the other joints' angles (header) */
	ft_eval *eval;
	FILE *kdet;
	double singmax[MAX_COLS];       /* the largest |kdet| of each */
	double lo[3], hi[3];    /* the range of x, y and z */
	double box[4];          /* K_PATH, K_ANNULI: what is drawn in the plane, x0 x1 y0 y1 */
	long rows;
	int nkept;
	char kept[MAX_ROWS_KEPT][64];  /* K_ANNULI's rows, K_XY's groups */
};

/* The files in the private directory (plot_run.c), by job. */
enum { PLOT_DATA, PLOT_CONT, PLOT_ARM, PLOT_IMAGE, PLOT_KDET, PLOT_NTMP };
extern char plot_tmppaths[PLOT_NTMP][PATH_MAX + 8];

/* plot_input.c */
bool plot_is_theta(const char *name, int *joint);
void plot_extend(struct input *in, double x, double y);
int plot_read_input(FILE *f, struct input *in, const struct opts *o);

/* plot_script.c */
int plot_levels(const char *arg, char *buf, size_t size);
void plot_script(FILE *g, const struct input *in, const struct opts *o, const char *style, const char *labels,
                 const char *lv, bool arm);

/* plot_run.c */
int plot_tmpdir_make(void);
void plot_tmpdir_end(void);
int plot_run_gnuplot(const struct input *in, const struct opts *o, const char *style, const char *labels,
                     const char *lv, bool arm);
int plot_publish(const char *output);
#endif
