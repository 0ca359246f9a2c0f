/* ftanalyze sweep: the measures over a grid of two joints (Figs. 1-3),
 * streamed row by row in order, rows computed in parallel, the output the
 * same byte for byte whatever the number of threads. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"
#include "columns.h"
#include "ftanalyze/diag.h"
#include "ftanalyze/io.h"
#include "ftanalyze/sweep.h"

#define BINARY_BLOCK 4096

void cmd_sweep_usage(FILE *f)
{
	fputs("usage: ftanalyze [ROBOT OPTIONS] sweep [OPTIONS]\n\n"
	      "Print the measures over a grid of two joints: one block per value of the\n"
	      "first axis, a blank line between blocks (gnuplot's grid layout).\n\n"
	      "  -a, --axes I,J        the two joints swept, I the outer (default 2,3)\n"
	      "  -t, --at J=V,..       fixed angles of the other joints (default 0)\n"
	      "  -R, --range LO:HI[,LO:HI]  range of both axes, or of each (default -180:180)\n"
	      "  -s, --step S[,S]      spacing (default 1 degree); the last point does not pass HI\n"
	      "  -n, --points N[,N]    number of points instead, both ends included\n", f);
	cli_measure_options_usage(f);
	fputs("  -f, --format FMT      text (default), csv, or binary (float64, see ftanalyze(1))\n"
	      CLI_PROVENANCE_USAGE
	      "  -o, --output FILE     write to FILE, whole or not at all (default standard output)\n"
	      "  -T, --threads N       threads computing rows (default: every processor)\n"
	      "      --shard K/N       only the K-th of N parts of the rows; the parts concatenated\n"
	      "                        in order are the whole output, byte for byte\n"
	      "  -h, --help            this help\n", f);
}

struct grid {
	int axis[2];                    /* 0-based joints */
	ft_axis ax[2];
	double at[FT_MAX_LINKS];        /* fixed angles, the user's unit */
};

/* Split "a,b" into one or two values for the two axes. */
static int pair(const char *opt, const char *s, char out[2][128])
{
	const char *comma = strchr(s, ',');
	size_t len = comma ? (size_t)(comma - s) : strlen(s);

	if (len >= 128 || (comma && strlen(comma + 1) >= 128) || (comma && strchr(comma + 1, ',')))
		return ft_error("%s: '%s' is not one value or two separated by a comma", opt, s);
	memcpy(out[0], s, len);
	out[0][len] = '\0';
	snprintf(out[1], 128, "%s", comma ? comma + 1 : out[0]);
	return 0;
}

static int parse_range(const char *s, double lohi[2][2])
{
	char v[2][128];

	if (pair("--range", s, v))
		return -1;
	for (int a = 0; a < 2; a++) {
		char *colon = strchr(v[a], ':');
		if (!colon)
			return ft_error("--range: '%s' is not LO:HI", v[a]);
		*colon = '\0';
		if (ft_parse_number(v[a], &lohi[a][0]) || ft_parse_number(colon + 1, &lohi[a][1]))
			return ft_error("--range: '%s:%s' is not LO:HI with finite numbers", v[a], colon + 1);
	}
	return 0;
}

/* --step S[,S] (points false) or --points N[,N] (points true), per axis. */
static int parse_axis_counts(const char *opt, const char *s, bool points, double step[2], long count[2])
{
	char v[2][128];

	if (pair(opt, s, v))
		return -1;
	for (int a = 0; a < 2; a++) {
		if (points && cli_parse_int(opt, v[a], 2, FT_AXIS_MAX_POINTS, &count[a]))
			return -1;
		if (!points && ft_parse_number(v[a], &step[a]))
			return ft_error("%s: '%s' %s", opt, v[a], ft_number_problem(v[a]));
	}
	return 0;
}

static void describe_axis(FILE *f, const struct grid *g, int a, const char *role)
{
	const ft_axis *x = &g->ax[a];

	fprintf(f, "theta%d = %.17g:%.17g ", g->axis[a] + 1, x->lo, x->hi);
	if (x->by_points)
		fprintf(f, "in %ld points", x->count);
	else
		fprintf(f, "step %.17g (%ld points, last %.17g)", x->step, x->count,
		        ft_sweep_axis_value(x, x->count - 1));
	fprintf(f, ", %s", role);
}

/* The '#' header: provenance, the grid, the layout, the columns. */
static void header(FILE *f, const cli_cols *c, const ft_chain *chain, const struct grid *g,
                   const ft_eval *e, const char *path, int ncols)
{
	char sep = cli_cols_sep(c);
	bool fixed = false;

	cli_cols_provenance(f, "sweep", c, chain);
	fputs("# grid: ", f);
	describe_axis(f, g, 0, "outer; ");
	describe_axis(f, g, 1, "inner");
	for (int j = 0; j < chain->n; j++) {
		if (j == g->axis[0] || j == g->axis[1])
			continue;
		fprintf(f, "%s theta%d = %.17g", fixed ? "," : "; fixed:", j + 1, g->at[j]);
		fixed = true;
	}
	fputc('\n', f);
	if (c->format == CLI_TEXT)
		fprintf(f, "# layout: one block per theta%d, theta%d varying within it, blank line "
		        "between blocks\n", g->axis[0] + 1, g->axis[1] + 1);
	else if (c->format == CLI_CSV)
		fprintf(f, "# layout: one row per point, theta%d varying fastest\n", g->axis[1] + 1);
	else {
		uint16_t one = 1;
		fprintf(f, "# layout: binary: %ld x %ld records of %d float64 (%s-endian), theta%d "
		        "varying fastest, after a header of HEADERBYTES bytes\n",
		        g->ax[0].count, g->ax[1].count, ncols, *(uint8_t *)&one ? "little" : "big",
		        g->axis[1] + 1);
		fprintf(f, "# gnuplot: splot '%s' binary skip=HEADERBYTES record=(%ld,%ld) "
		        "format='%%%dfloat64' using 1:2:3\n", path ? path : "FILE", g->ax[1].count,
		        g->ax[0].count, ncols);
	}
	if (c->format != CLI_CSV)
		fputs("# ", f);
	fprintf(f, "theta%d%ctheta%d", g->axis[0] + 1, sep, g->axis[1] + 1);
	cli_cols_names(f, c, e);
	fputc('\n', f);
}

/* The binary header: the text header padded with blanks to a whole number
 * of 4096-byte blocks, its length written into it. */
static int binary_header(FILE *out, const cli_cols *c, const ft_chain *chain,
                         const struct grid *g, const ft_eval *e, const char *path, int ncols)
{
	char *text = NULL, *fixed;
	size_t len = 0, total;
	FILE *m = open_memstream(&text, &len);
	int rc = 0;

	if (!m)
		return ft_error("out of memory");
	header(m, c, chain, g, e, path, ncols);
	fclose(m);
	total = (len + 64 + BINARY_BLOCK - 1) / BINARY_BLOCK * BINARY_BLOCK;
	if (!(fixed = malloc(total + 1))) {
		free(text);
		return ft_error("out of memory");
	}
	/* replace each HEADERBYTES by the size, keeping the rest */
	char *src = text, *dst = fixed, *hit, num[32];
	int nl = snprintf(num, sizeof num, "%zu", total);
	while ((hit = strstr(src, "HEADERBYTES"))) {
		memcpy(dst, src, (size_t)(hit - src));
		dst += hit - src;
		memcpy(dst, num, (size_t)nl);
		dst += nl;
		src = hit + strlen("HEADERBYTES");
	}
	strcpy(dst, src);
	dst += strlen(src);
	memset(dst, ' ', total - (size_t)(dst - fixed) - 1);
	fixed[total - 1] = '\n';
	if (fwrite(fixed, 1, total, out) != total)
		rc = -1;
	free(text);
	free(fixed);
	return rc;
}

/* The command's side of the sweep: how a point and a row look. */
struct fmt {
	const cli_cols *c;
	const ft_eval *probe;           /* for the column layout only */
	char *const *inner;             /* the inner axis values as text */
	size_t record;                  /* bytes of a binary record */
	char outer[32];                 /* a worker's current outer value as text */
	size_t olen;
};

struct run {
	struct fmt f;           /* each worker starts from a copy */
	FILE *out;
	long first;
	cli_progress prog;
};

static void *fmt_start(void *arg)
{
	struct fmt *w = malloc(sizeof *w);

	if (w)
		*w = ((const struct run *)arg)->f;
	return w;
}

static size_t fmt_row_start(void *state, long i, double a, char *p)
{
	struct fmt *w = state;

	(void)i;
	(void)p;
	w->olen = cli_cols_number(w->outer, w->c, a);
	return 0;
}

static size_t fmt_point(void *state, long j, double a, double b, const double x[2],
                        const ft_result *r, char *p)
{
	struct fmt *w = state;
	char *q = p;

	if (w->c->format == CLI_BINARY) {
		double *v = (double *)(void *)p;
		v[0] = a;
		v[1] = b;
		cli_cols_values(v + 2, w->c, w->probe, x, r);
		return w->record;
	}
	memcpy(q, w->outer, w->olen);
	q += w->olen;
	*q++ = cli_cols_sep(w->c);
	q = stpcpy(q, w->inner[j]);
	q += cli_cols_text(q, w->c, w->probe, x, r);
	*q++ = '\n';
	return (size_t)(q - p);
}

/* fmt_point's binary records for n points at once (ft_grid_sweep's
 * points): the same bytes, without a call and an ft_result per point. */
static size_t fmt_points(void *state, long j0, long n, double a, const double *b, const double *v,
                         char *p)
{
	const struct fmt *w = state;
	const int nm = w->c->nmeasures, *ms = w->c->measure;
	double *out = (double *)(void *)p;

	(void)j0;
	for (long j = 0; j < n; j++, v += FT_NMEASURES) {
		*out++ = a;
		*out++ = b[j];
		for (int i = 0; i < nm; i++)
			*out++ = v[ms[i]];
	}
	return (size_t)n * w->record;
}

static size_t fmt_row_end(void *state, char *p)
{
	const struct fmt *w = state;

	if (w->c->format != CLI_TEXT)
		return 0;
	*p = '\n';             /* gnuplot's blank line between blocks */
	return 1;
}

static int sink_write(void *arg, long i, const char *buf, size_t len)
{
	struct run *k = arg;

	if (fwrite(buf, 1, len, k->out) != len)
		return 1;       /* the write error is reported when the output closes */
	cli_progress_step(&k->prog, i + 1 - k->first);
	return 0;
}

/* Rows first .. last - 1 of the grid (a shard, or all of it). */
static int sweep(FILE *out, const cli_cols *c, const ft_chain *chain, const struct grid *ug,
                 int threads, long first, long last)
{
	ft_grid grid = {chain, {ug->axis[0], ug->axis[1]}, {ug->ax[0], ug->ax[1]}, {0}, c->radians}, *g = &grid;
	long cols = g->ax[1].count;
	int rc = 0;
	char **inner = NULL;
	ft_eval *probe = cli_cols_eval(c, chain);
	struct run u = {.f = {.c = c, .probe = probe}, .out = out, .first = first};
	struct fmt *f = &u.f;
	ft_grid_failure fail;

	for (int j = 0; j < chain->n; j++)
		grid.at[j] = ft_angle_to_rad(ug->at[j], c->radians);
	if (!probe)
		return EXIT_DATA;
	int ncols = 2 + cli_cols_count(c, probe);
	f->record = sizeof(double) * (size_t)ncols;
	size_t rowcap = (size_t)cols * (c->format == CLI_BINARY ? f->record
	                : 2 * 26 + cli_cols_text_max(c, probe) + 2) + 2;
	if (c->format != CLI_BINARY) {
		if (!(inner = calloc((size_t)cols, sizeof *inner)))
			rc = EXIT_DATA;
		for (long j = 0; inner && j < cols; j++)
			if ((inner[j] = malloc(32)))
				cli_cols_number(inner[j], c, ft_sweep_axis_value(&g->ax[1], j));
			else
				rc = EXIT_DATA;
		if (rc) {
			ft_error("out of memory for rows of %ld points", cols);
			goto out;
		}
	}
	f->inner = inner;
	ft_grid_sweep s = {g, c->k, c->want, c->lapack, c->end, c->per_failure, first, last, threads, rowcap,
	                   fmt_start, free, fmt_row_start, fmt_point, fmt_row_end, sink_write, &u,
	                   c->format == CLI_BINARY && !c->per_failure && !c->end ? fmt_points : NULL};
	cli_progress_start(&u.prog, c->progress, "sweep", "rows", last - first);
	ft_status st = ft_sweep_grid_run(&s, &fail);
	cli_progress_end(&u.prog);
	if (st == FT_ENOMEM) {
		ft_error("out of memory for rows of %ld points", cols);
		rc = EXIT_DATA;
	} else if (st == FT_ESTOPPED) {
		rc = EXIT_DATA;
	} else if (st != FT_OK) {
		char what[128];
		ft_result r = {.bad_joint = fail.bad_joint};
		snprintf(what, sizeof what, "theta%d = %.17g, theta%d = %.17g: ", g->axis[0] + 1,
		         ft_sweep_axis_value(&g->ax[0], fail.row), g->axis[1] + 1, ft_sweep_axis_value(&g->ax[1], fail.col));
		rc = cli_eval_failed(NULL, 0, what, st, &r, chain->n);
	}
out:
	ft_measure_eval_free(probe);
	for (long j = 0; inner && j < cols; j++)
		free(inner[j]);
	free(inner);
	return rc;
}

/* The options of a run. */
struct opts {
	cli_cols cols;
	struct grid g;
	bool at_given[FT_MAX_LINKS], have_range, have_step, have_points;
	double lohi[2][2], step[2];
	long points[2], threads, shard, nshards;
};

/* --shard K/N */
static int parse_shard(const char *s, long *shard, long *nshards)
{
	char k[32], *slash = strchr(s, '/');

	if (!slash || (size_t)(slash - s) >= sizeof k)
		return ft_error("--shard: '%s' is not K/N", s);
	memcpy(k, s, (size_t)(slash - s));
	k[slash - s] = '\0';
	if (cli_parse_int("--shard", slash + 1, 1, 100000, nshards) || cli_parse_int("--shard", k, 1, *nshards, shard))
		return -1;
	return 0;
}

static int take(void *ctx, int opt, const char *arg)
{
	struct opts *o = ctx;
	int rc;

	switch (opt) {
	case 'a': rc = cli_parse_axes(arg, o->g.axis); break;
	case 't': rc = cli_parse_at(arg, o->g.at, o->at_given); break;
	case 'R': rc = parse_range(arg, o->lohi); o->have_range = true; break;
	case 's': rc = parse_axis_counts("--step", arg, false, o->step, NULL); o->have_step = true; break;
	case 'n': rc = parse_axis_counts("--points", arg, true, NULL, o->points); o->have_points = true; break;
	case 'T': rc = cli_parse_int("--threads", arg, 1, 256, &o->threads); break;
	case OPT_CMD_FIRST: rc = parse_shard(arg, &o->shard, &o->nshards); break;
	default: return cli_measure_option(&o->cols, opt, arg);
	}
	return rc ? EXIT_USAGE : 0;
}

/* The grid's axes for the robot, checked against every limit.  Returns 0
 * or EXIT_USAGE after a message. */
static int make_axes(struct opts *o, const ft_chain *chain)
{
	struct grid *g = &o->g;
	double full = o->cols.radians ? FT_PI : 180;

	if (g->axis[0] < 0) {
		g->axis[0] = chain->n >= 3 ? 1 : 0;
		g->axis[1] = g->axis[0] + 1;
	}
	if (cli_check_grid_joints(chain, g->axis, o->at_given))
		return EXIT_USAGE;
	for (int a = 0; a < 2; a++) {
		double l = o->have_range ? o->lohi[a][0] : -full, h = o->have_range ? o->lohi[a][1] : full;
		double step = o->have_step ? o->step[a] : full / 180;
		ft_status st = o->have_points ? ft_sweep_axis_by_points(&g->ax[a], l, h, o->points[a])
		             : ft_sweep_axis_by_step(&g->ax[a], l, h, step);
		if (st == FT_ELIMIT && !o->have_points) {
			char cnt[CLI_COUNT_MAX];
			ft_error("--step: theta%d from %g to %g in steps of %g asks for %s points; the limit "
			         "is %ld per axis", g->axis[a] + 1, l, h, step,
			         cli_count(cnt, ft_sweep_axis_requested(l, h, step)), FT_AXIS_MAX_POINTS);
			return EXIT_USAGE;
		}
		if (st != FT_OK) {      /* --points are at least 2 and at most the limit already */
			bool empty = !(h > l);
			ft_error("%s: the axis of theta%d %s", o->have_points ? "--points" : empty ? "--range" : "--step",
			         g->axis[a] + 1, empty ? "is empty: HI must exceed LO" : "needs a step that is positive and finite");
			return EXIT_USAGE;
		}
	}
	double total = (double)g->ax[0].count * (double)g->ax[1].count;
	if (total > FT_GRID_MAX_POINTS) {
		ft_error("a grid of %ld x %ld = %.0f points was asked for; the limit is %ld (use a "
		         "coarser --step or fewer --points)", g->ax[0].count, g->ax[1].count, total,
		         FT_GRID_MAX_POINTS);
		return EXIT_USAGE;
	}
	if (o->nshards > g->ax[0].count) {
		ft_error("--shard: %ld shards for %ld row%s of theta%d", o->nshards, g->ax[0].count,
		         g->ax[0].count == 1 ? "" : "s", g->axis[0] + 1);
		return EXIT_USAGE;
	}
	return 0;
}

int cmd_sweep(int argc, char **argv, cli_robot *robot)
{
	static const struct option lo[] = {
		CLI_ROBOT_OPTIONS,
		CLI_MEASURE_OPTIONS,
		{"axes", required_argument, NULL, 'a'},
		{"at", required_argument, NULL, 't'},
		{"range", required_argument, NULL, 'R'},
		{"step", required_argument, NULL, 's'},
		{"points", required_argument, NULL, 'n'},
		CLI_OPT_FORMAT, CLI_OPT_PROVENANCE, CLI_OPT_OUTPUT,
		{"threads", required_argument, NULL, 'T'},
		{"shard", required_argument, NULL, OPT_CMD_FIRST},
		CLI_OPT_END,
	};
	static const cli_command cmd = {"sweep", ":" CLI_MEASURE_SHORT "a:t:R:s:n:f:o:T:h", lo, cmd_sweep_usage,
	                                false, " (the grid is given by options)"};
	struct opts o = {.g = {.axis = {-1, -1}}, .shard = 1, .nshards = 1};
	const cli_cols *cols = &o.cols;
	int rc;
	ft_chain chain;
	cli_out out;
	FILE *f;

	o.threads = ft_sweep_processors();
	cli_cols_init(&o.cols, "km,dm,kfm,dfm", 10, false);
	o.cols.binary_ok = true;
	if ((rc = cli_options(argc, argv, &cmd, robot, take, &o, &o.cols)) != CLI_GO_ON)
		return rc;
	if (o.have_step && o.have_points) {
		ft_error("--step and --points exclude each other");
		return EXIT_USAGE;
	}
	if ((rc = cli_load_robot(robot, &chain)) || (rc = cli_cols_check(cols, &chain)) ||
	    (rc = make_axes(&o, &chain)))
		return rc;
	/* shard K of N: rows [ceil((K-1) R / N), ceil(K R / N)); the header with the first */
	long R = o.g.ax[0].count, K = o.shard, N = o.nshards;
	long first = ((K - 1) * R + N - 1) / N, last = (K * R + N - 1) / N;
	if (!(f = cli_cols_open(&out, &o.cols)))
		return EXIT_DATA;
	if (K == 1 && (cols->header || cols->format == CLI_BINARY)) {
		ft_eval *e = cli_cols_eval(cols, &chain);
		if (!e)
			rc = EXIT_DATA;
		else if (cols->format == CLI_BINARY)
			rc = binary_header(f, cols, &chain, &o.g, e, o.cols.output, 2 + cli_cols_count(cols, e))
			     ? EXIT_DATA : 0;
		else
			header(f, cols, &chain, &o.g, e, o.cols.output, 0);
		ft_measure_eval_free(e);
	}
	if (rc == 0)
		rc = sweep(f, cols, &chain, &o.g, (int)o.threads, first, last);
	return cli_out_close(&out, rc);
}
