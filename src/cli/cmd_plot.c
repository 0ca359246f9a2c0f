/* ftanalyze plot: the text output of any command drawn by gnuplot, in the
 * shared style (style.gp), as PNG, PDF or SVG: the options, the arm's
 * configurations, and the order of the jobs.  Its parts: plot_input.c
 * reads and checks the input, plot_script.c writes gnuplot's script,
 * plot_run.c owns the private directory and runs gnuplot (plot.h). */
#define _GNU_SOURCE             /* PATH_MAX (plot.h) */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include "cli.h"
#include "datadir.h"
#include "ftanalyze/diag.h"
#include "plot.h"

void cmd_plot_usage(FILE *f)
{
	fputs("usage: ftanalyze plot [OPTIONS] [INPUT]\n\n"
	      "Draw the text output of another command (INPUT, or standard input) with\n"
	      "gnuplot in the shared style: a sweep as a c-space map with labelled contours\n"
	      "and the singular lines of each failure (its kdet_* columns, or computed),\n"
	      "self-motion curves, a simulated path, the annuli of workspace and failure,\n"
	      "optima and regions as points, any other table as a measure against its\n"
	      "first column.\n\n"
	      "  -o, --output FILE     the image, whole or not at all (default: INPUT with\n"
	      "                        the format's suffix; - for standard output)\n"
	      "  -f, --format FMT      png, pdf or svg (default: -o's suffix, else png)\n"
	      "  -S, --size WxH        pixels for png and svg (default 900x700), inches or\n"
	      "                        cm for pdf: 6x4.5, 16cmx12cm (default 16cmx12cm)\n"
	      "  -m, --measure NAME    the column drawn (default: the first measure)\n"
	      "  -l, --levels L        contour levels: N (about N, chosen by gnuplot), a list\n"
	      "                        a,b,c, or LO:HI:STEP (default 8)\n"
	      "  -t, --title TEXT      the title (default: the command and the robot)\n"
	      "  -A, --arm CONFIGS     draw the arm at configurations t1,t2,..;t1,t2,..\n"
	      "                        (angles in the input's units): the arm itself in\n"
	      "                        the plane, the point (theta_i, theta_j) in c-space\n"
	      "  -h, --help            this help\n\n"
	      "gnuplot (Debian: gnuplot-nox) must be on PATH.\n", f);
}

static const char *const fmt_names[] = {"png", "pdf", "svg"};

/* --size WxH: units only for pdf (in, cm; inches without one). */
static int parse_size(const char *arg, struct opts *o)
{
	double v[2];
	char unit[2][3] = {"", ""};
	const char *s = arg;

	for (int i = 0; i < 2; i++) {
		char *end;
		errno = 0;
		v[i] = strtod(s, &end);
		if (end == s || errno || !isfinite(v[i]) || v[i] <= 0)
			goto bad;
		s = end;
		if (!strncmp(s, "cm", 2) || !strncmp(s, "in", 2)) {
			memcpy(unit[i], s, 2);
			s += 2;
		}
		if (i == 0 && *s++ != 'x')
			goto bad;
	}
	if (*s)
		goto bad;
	for (int i = 0; i < 2; i++) {
		double scale = !strcmp(unit[i], "cm") ? 1 : unit[i][0] ? 2.54 : 0;
		if (scale)
			v[i] *= scale;
		else
			v[i] = -v[i];   /* no unit: pixels, or inches for pdf (below) */
	}
	o->w = v[0];
	o->h = v[1];
	return 0;
bad:
	ft_error("--size: '%s' is not WxH (900x700; for pdf 6x4.5 inches or 16cmx12cm)", arg);
	return EXIT_USAGE;
}

static int take(void *ctx, int opt, const char *arg)
{
	struct opts *o = ctx;

	switch (opt) {
	case 'o': o->output = arg; return 0;
	case 'm': o->measure = arg; return 0;
	case 'l': o->levels = arg; return 0;
	case 't': o->title = arg; return 0;
	case 'A': o->arm = arg; return 0;
	case 'S': return parse_size(arg, o);
	case 'f':
		for (int i = 0; i < 3; i++)
			if (!strcmp(arg, fmt_names[i])) {
				o->format = i;
				return 0;
			}
		ft_error("--format: '%s' is not png, pdf or svg", arg);
		return EXIT_USAGE;
	}
	return CLI_UNKNOWN;
}

/* The configurations of --arm: "a,b,c;a,b,c", n angles each. */
static int parse_arm(const char *arg, int n, double **out, int *count)
{
	double *q = NULL;
	int m = 0;
	const char *s = arg;

	while (*s) {
		double *nq = realloc(q, (size_t)(m + 1) * (size_t)n * sizeof *q);
		if (!nq) {
			free(q);
			return ft_error("out of memory"), EXIT_DATA;
		}
		q = nq;
		for (int i = 0; i < n; i++) {
			char *end;
			errno = 0;
			q[m * n + i] = strtod(s, &end);
			if (end == s || errno || !isfinite(q[m * n + i]) ||
			    (*end != (i < n - 1 ? ',' : ';') && !(i == n - 1 && *end == '\0'))) {
				free(q);
				ft_error("--arm: '%s' is not configurations of %d angles each (t1,..,t%d;t1,..)", arg, n, n);
				return EXIT_USAGE;
			}
			s = end + (*end != '\0');
		}
		m++;
	}
	if (!m) {
		ft_error("--arm: no configuration");
		return EXIT_USAGE;
	}
	*out = q;
	*count = m;
	return 0;
}

/* The arm file: in the plane, the joints of each configuration (a blank
 * line between); in c-space, the point of the two axes and its number. */
static int write_arm(struct input *in, const double *q, int m, bool plane)
{
	FILE *f = fopen(plot_tmppaths[PLOT_ARM], "w");
	ft_chain c;
	int jx = 0, jy = 0;

	if (!f)
		return ft_error_at(plot_tmppaths[PLOT_ARM], 0, "cannot create: %s", strerror(errno)), EXIT_DATA;
	memset(&c, 0, sizeof c);
	c.n = in->links;
	memcpy(c.length, in->length, sizeof c.length);
	if (!plane && !(plot_is_theta(in->cols[in->x], &jx) && plot_is_theta(in->cols[in->y], &jy))) {
		fclose(f);
		return ft_error("--arm: %s's plot has no joint angles to mark", in->command), EXIT_USAGE;
	}
	for (int k = 0; k < m; k++) {
		double th[FT_MAX_LINKS], pos[2 * FT_MAX_LINKS + 2];
		for (int i = 0; i < c.n; i++)
			th[i] = in->radians ? q[k * c.n + i] : q[k * c.n + i] * M_PI / 180;
		if (plane) {
			ft_chain_positions(&c, th, pos, NULL);
			for (int i = 0; i <= c.n; i++) {
				fprintf(f, "%.17g %.17g %d\n", pos[2 * i], pos[2 * i + 1], k + 1);
				plot_extend(in, pos[2 * i], pos[2 * i + 1]);
			}
			fputs("\n\n", f);
		} else {
			fprintf(f, "%.17g %.17g %d\n", q[k * c.n + jx - 1], q[k * c.n + jy - 1], k + 1);
		}
	}
	if (fclose(f) != 0)
		return ft_error_at(plot_tmppaths[PLOT_ARM], 0, "write error: %s", strerror(errno)), EXIT_DATA;
	return 0;
}

int cmd_plot(int argc, char **argv, cli_robot *robot)
{
	static const struct option lo[] = {
		CLI_ROBOT_OPTIONS,
		CLI_OPT_OUTPUT,
		CLI_OPT_FORMAT,
		{"size", required_argument, NULL, 'S'},
		{"measure", required_argument, NULL, 'm'},
		{"levels", required_argument, NULL, 'l'},
		{"title", required_argument, NULL, 't'},
		{"arm", required_argument, NULL, 'A'},
		CLI_OPT_END,
	};
	static const cli_command cmd = {"plot", ":o:f:S:m:l:t:A:h", lo, cmd_plot_usage, true, NULL};
	struct opts o = {.format = -1};
	static struct input in;
	char lv[4096], *derived = NULL, *style = NULL, *labels = NULL;
	double *q = NULL;
	int nq = 0, rc;
	FILE *f;

	if ((rc = cli_options(argc, argv, &cmd, robot, take, &o, NULL)) != CLI_GO_ON)
		return rc;
	/* the robot drawn is the input's: a robot option would be ignored */
	const char *given = robot->robot ? "--robot" : robot->preset ? "--preset" : robot->lengths ? "--lengths" :
	                    robot->masses ? "--masses" : robot->limits ? "--limits" :
	                    robot->pfail ? "--failure-probability" : NULL;
	if (given) {
		ft_error("plot: %s is not taken: the robot is the input's (its '# robot' line)", given);
		return EXIT_USAGE;
	}
	if (argc - optind > 1) {
		ft_error("plot: one input at most, not '%s' too (ftanalyze help plot)", argv[optind + 1]);
		return EXIT_USAGE;
	}
	in.name = optind < argc && strcmp(argv[optind], "-") ? argv[optind] : "<stdin>";
	if (o.format < 0 && o.output) {
		const char *dot = strrchr(o.output, '.');
		for (int i = 0; i < 3 && dot; i++)
			if (!strcasecmp(dot + 1, fmt_names[i]))
				o.format = i;
	}
	if (o.format < 0)
		o.format = FMT_PNG;
	if (o.format != FMT_PDF && ((o.w > 0 || o.h > 0) || o.w != (double)(long)o.w || o.h != (double)(long)o.h ||
	                            o.w < -20000 || o.h < -20000)) {
		ft_error("--size: %s takes whole pixels, at most 20000 (WxH without a unit)", fmt_names[o.format]);
		return EXIT_USAGE;
	}
	if (o.format != FMT_PDF && o.w && (o.w > -16 || o.h > -16)) {
		ft_error("--size: at least 16x16 pixels");
		return EXIT_USAGE;
	}
	if (o.format == FMT_PDF && o.w && (fabs(o.w) * (o.w < 0 ? 2.54 : 1) < 1 || fabs(o.w) * (o.w < 0 ? 2.54 : 1) > 500 ||
	                                   fabs(o.h) * (o.h < 0 ? 2.54 : 1) < 1 || fabs(o.h) * (o.h < 0 ? 2.54 : 1) > 500)) {
		ft_error("--size: a pdf page from 1 cm to 5 m a side");
		return EXIT_USAGE;
	}
	if (!o.output) {
		if (!strcmp(in.name, "<stdin>")) {
			ft_error("plot: -o FILE is needed when the input is standard input");
			return EXIT_USAGE;
		}
		const char *base = strrchr(in.name, '/') ? strrchr(in.name, '/') + 1 : in.name;
		const char *dot = strrchr(base, '.');
		size_t stem = dot && dot != base ? (size_t)(dot - in.name) : strlen(in.name);
		if (!(derived = malloc(stem + 5)))
			return ft_error("out of memory"), EXIT_DATA;
		snprintf(derived, stem + 5, "%.*s.%s", (int)stem, in.name, fmt_names[o.format]);
		if (!strcmp(derived, in.name)) {
			ft_error("plot: the image would replace its input '%s': give -o", in.name);
			free(derived);
			return EXIT_USAGE;
		}
		o.output = derived;
	}
	if (strcmp(in.name, "<stdin>") && cli_same_output(in.name, o.output)) {
		ft_error("-o: '%s' is also the input", o.output);
		free(derived);
		return EXIT_USAGE;
	}
	if ((rc = plot_levels(o.levels, lv, sizeof lv))) {
		free(derived);
		return rc;
	}
	if (!(style = cli_datafile("plot", "style.gp")) || !(labels = cli_datafile("plot", "labels.awk"))) {
		free(style);
		free(derived);
		return EXIT_DATA;
	}
	if (!strcmp(in.name, "<stdin>")) {
		f = stdin;
	} else if (!(f = fopen(in.name, "r"))) {
		rc = (ft_error_at(in.name, 0, "cannot open: %s", strerror(errno)), EXIT_DATA);
		goto out;
	}
	if ((rc = plot_tmpdir_make()))
		goto out;
	rc = plot_read_input(f, &in, &o);
	if (f != stdin)
		fclose(f);
	if (!rc && o.arm) {
		if (!in.links)
			rc = (ft_error("--arm: %s has no robot line", in.name), EXIT_DATA);
		else if (!(rc = parse_arm(o.arm, in.links, &q, &nq)))
			rc = write_arm(&in, q, nq, in.kind == K_PATH || in.kind == K_ANNULI);
	}
	if (!rc)
		rc = plot_run_gnuplot(&in, &o, style, labels, lv, o.arm != NULL);
	if (!rc)
		rc = plot_publish(o.output);
	plot_tmpdir_end();
out:
	for (int i = 0; i < in.ncols; i++)
		free(in.cols[i]);
	free(q);
	free(style);
	free(labels);
	free(derived);
	return rc;
}
