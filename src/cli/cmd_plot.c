/* ftanalyze plot: the text output of any command drawn by gnuplot, in the
 * shared style (style.gp), as PNG, PDF or SVG.
 *
 * The input's header says what it is: "# ftanalyze VERSION COMMAND", the
 * robot line (links and lengths, for drawing the arm) and the column names
 * (the last '#' line before the data with as many words as a data row has
 * fields).  The data rows are checked and copied into a private mkdtemp
 * directory; gnuplot runs as a child in that directory, its script on a
 * pipe, and draws into it; the image is then copied to the output through
 * cli_out_open, so that -o follows the safe-output rules of every command.
 * The directory is removed on every exit path, also on a fatal signal. */
#define _GNU_SOURCE             /* posix_spawn_file_actions_addchdir_np */
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <spawn.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include "cli.h"
#include "datadir.h"
#include "ftanalyze/diag.h"
#include "ftanalyze/measure.h"

extern char **environ;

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

enum fmt { FMT_PNG, FMT_PDF, FMT_SVG };
static const char *const fmt_names[] = {"png", "pdf", "svg"};

struct opts {
	const char *output, *measure, *levels, *title, *arm;
	int format;             /* -1: from -o's suffix */
	double w, h;            /* pixels, or cm for pdf; 0: default */
};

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

/* The private directory and its files, for the signal handler too. */
static char tmpdir[PATH_MAX];
static const char *const tmpnames[] = {"data", "cont", "arm", "image", "kdet"};
#define NTMP (int)(sizeof tmpnames / sizeof tmpnames[0])
static char tmppaths[NTMP][PATH_MAX + 8];
static volatile pid_t gnuplot_pid;
static struct sigaction old_actions[NSIG];
static const int cleanup_signals[] = {SIGHUP, SIGINT, SIGQUIT, SIGPIPE, SIGALRM, SIGTERM, SIGUSR1, SIGUSR2};
#define NCLEANUP (int)(sizeof cleanup_signals / sizeof cleanup_signals[0])

static void remove_tmpdir(void)
{
	if (!tmpdir[0])
		return;
	for (int i = 0; i < NTMP; i++)
		unlink(tmppaths[i]);
	rmdir(tmpdir);
}

/* Remove the directory (async-signal-safe calls only), then hand the
 * signal to the handler before ours: output.c's, which removes the
 * output's temporary and ends the process. */
static void on_signal(int sig)
{
	int saved = errno;

	if (gnuplot_pid > 0)
		kill(gnuplot_pid, SIGTERM);
	remove_tmpdir();
	errno = saved;
	if (old_actions[sig].sa_handler != SIG_DFL && old_actions[sig].sa_handler != SIG_IGN) {
		old_actions[sig].sa_handler(sig);
	}
	signal(sig, SIG_DFL);
	raise(sig);
	_exit(128 + sig);
}

static int make_tmpdir(void)
{
	const char *base = getenv("TMPDIR");
	struct sigaction sa;

	if (!base || !*base)
		base = "/tmp";
	if (snprintf(tmpdir, sizeof tmpdir, "%s/ftanalyze-plot.XXXXXX", base) >= (int)sizeof tmpdir) {
		tmpdir[0] = 0;
		return ft_error("plot: TMPDIR is too long"), EXIT_DATA;
	}
	memset(&sa, 0, sizeof sa);
	sa.sa_handler = on_signal;
	sa.sa_flags = SA_RESETHAND | SA_NODEFER;
	sigemptyset(&sa.sa_mask);
	for (int i = 0; i < NCLEANUP; i++) {
		int s = cleanup_signals[i];
		if (sigaction(s, NULL, &old_actions[s]) == 0 && old_actions[s].sa_handler != SIG_IGN)
			sigaction(s, &sa, NULL);
	}
	if (!mkdtemp(tmpdir)) {
		int e = errno;
		ft_error_at(tmpdir, 0, "cannot create a temporary directory: %s", strerror(e));
		tmpdir[0] = 0;
		return EXIT_DATA;
	}
	for (int i = 0; i < NTMP; i++)
		snprintf(tmppaths[i], sizeof tmppaths[i], "%s/%s", tmpdir, tmpnames[i]);
	return 0;
}

static void end_tmpdir(void)
{
	remove_tmpdir();
	tmpdir[0] = 0;
	for (int i = 0; i < NCLEANUP; i++) {
		int s = cleanup_signals[i];
		if (old_actions[s].sa_handler != SIG_IGN)
			sigaction(s, &old_actions[s], NULL);
	}
}

/* What the input is and how to draw it. */
enum kind { K_MAP, K_CURVES, K_PATH, K_ANNULI, K_POINTS, K_XY };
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
	int x2, y2;             /* K_PATH: the desired path; K_ANNULI: r_in, r_out */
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
	char kept[MAX_ROWS_KEPT][64];
};

static int find_col(const struct input *in, const char *name)
{
	for (int i = 0; i < in->ncols; i++)
		if (!strcmp(in->cols[i], name))
			return i;
	return -1;
}

static int split(char *line, char **w, int max)
{
	int n = 0;
	for (char *t = strtok(line, " \t\r\n"); t; t = strtok(NULL, " \t\r\n"))
		if (n < max)
			w[n++] = t;
		else
			return max + 1;
	return n;
}

/* The header lines: the command, the robot, the units. */
static int read_header_line(struct input *in, const char *line, long lineno)
{
	char version[64];

	if (lineno == 1) {
		if (line[0] != '#' && strchr(line, ',') && !strpbrk(line, " \t"))
			return ft_error_at(in->name, 1, "csv: plot reads the text format (--format text)"), EXIT_DATA;
		if (sscanf(line, "# ftanalyze %63s %31s", version, in->command) != 2)
			return ft_error_at(in->name, 1, "not the text output of an ftanalyze command "
			                   "(it starts with '# ftanalyze VERSION COMMAND')"), EXIT_DATA;
		return 0;
	}
	if (!strncmp(line, "# robot ", 8) && !in->links) {
		const char *p = strstr(line, " links; length ");
		int n;
		snprintf(in->robot, sizeof in->robot, "%.*s", (int)strcspn(line + 8, ":\n"), line + 8);
		if (!p || sscanf(strchr(line + 8, ':') ? strchr(line + 8, ':') + 1 : "", "%d", &n) != 1 ||
		    n < FT_MIN_LINKS || n > FT_MAX_LINKS)
			return ft_error_at(in->name, lineno, "malformed robot line"), EXIT_DATA;
		p += strlen(" links; length ");
		for (int i = 0; i < n; i++) {
			char *end;
			in->length[i] = strtod(p, &end);
			if (end == p || !isfinite(in->length[i]) || in->length[i] <= 0)
				return ft_error_at(in->name, lineno, "malformed robot line: link %d's length", i + 1), EXIT_DATA;
			p = end;
		}
		in->links = n;
	}
	const char *lk = strstr(line, " locked at once");
	if (lk && !in->k) {
		const char *b = lk;
		while (b > line && b[-1] != ';')
			b--;
		if (sscanf(b, " %d joint", &in->k) != 1)
			in->k = 0;
	}
	const char *fx = !strncmp(line, "# grid:", 7) ? strstr(line, "fixed: ") : NULL;
	for (fx = fx ? fx + 7 : NULL; fx && *fx;) {
		int j, used;
		double v;
		if (sscanf(fx, "theta%d = %lf%n", &j, &v, &used) != 2 || j < 1 || j > FT_MAX_LINKS)
			break;
		in->fixed[j - 1] = v;
		fx += used;
		fx += strspn(fx, ", \n");
	}
	if (!strncmp(line, "# layout: binary", 16))
		return ft_error_at(in->name, lineno, "binary data: plot reads the text format (--format text)"), EXIT_DATA;
	if (strstr(line, "angles in radians"))
		in->radians = true;
	return 0;
}

static bool is_theta(const char *name, int *joint)
{
	char *end;
	if (strncmp(name, "theta", 5) || !name[5])
		return false;
	long j = strtol(name + 5, &end, 10);
	if (*end || j < 1 || j > FT_MAX_LINKS)
		return false;
	if (joint)
		*joint = (int)j;
	return true;
}

/* The first column that names a measure (ft_measure_lookup), from from. */
static int first_measure(const struct input *in, int from)
{
	for (int i = from; i < in->ncols; i++)
		if (ft_measure_lookup(in->cols[i]) >= 0)
			return i;
	return -1;
}

static int kdet_start(struct input *in);

/* Choose the kind and the columns, once the columns are known. */
static int choose(struct input *in, const struct opts *o)
{
	const char *c = in->command;
	int cx = find_col(in, "centre_x"), cy = find_col(in, "centre_y");
	int rin = find_col(in, "r_in") >= 0 ? find_col(in, "r_in") : find_col(in, "r_min");
	int rout = find_col(in, "r_out") >= 0 ? find_col(in, "r_out") : find_col(in, "r_max");
	int t2 = find_col(in, "theta2"), t3 = find_col(in, "theta3");

	in->z = -1;
	in->x2 = in->y2 = -1;
	if (!strcmp(c, "sweep") && in->ncols >= 3) {
		in->kind = K_MAP;
		in->x = 0;
		in->y = 1;
		for (int i = 2; i < in->ncols; i++)
			if (!strncmp(in->cols[i], "kdet_", 5) && strcmp(in->cols[i], "kdet_worst")) {
				const char *set = in->cols[i] + 5;
				char *t = in->singlabel[in->nsing];
				snprintf(t, sizeof in->singlabel[0], "%s %s", strchr(set, '_') ? "joints" : "joint", set);
				for (; *t; t++)
					if (*t == '_')
						*t = '+';
				in->sing[in->nsing++] = i;
			}
		for (int i = 2; i < in->ncols && in->z < 0; i++)
			if (strcmp(in->cols[i], "x") && strcmp(in->cols[i], "y") && strcmp(in->cols[i], "r") &&
			    strncmp(in->cols[i], "kdet_", 5))
				in->z = i;
	} else if (!strcmp(c, "selfmotion") && in->links >= 3) {
		char a[16], b[16];
		snprintf(a, sizeof a, "theta%d", in->links - 1);
		snprintf(b, sizeof b, "theta%d", in->links);
		in->kind = K_CURVES;
		in->x = find_col(in, a);
		in->y = find_col(in, b);
		in->z = first_measure(in, 0);
	} else if (find_col(in, "xd") >= 0 && find_col(in, "x") >= 0) {
		in->kind = K_PATH;
		in->x = find_col(in, "x");
		in->y = find_col(in, "y");
		in->x2 = find_col(in, "xd");
		in->y2 = find_col(in, "yd");
		in->z = first_measure(in, 0);
	} else if (cx >= 0 && cy >= 0 && rin >= 0 && rout >= 0) {
		in->kind = K_ANNULI;
		in->x = cx;
		in->y = cy;
		in->x2 = rin;
		in->y2 = rout;
	} else if (t2 >= 0 && t3 >= 0 && strcmp(c, "inverse")) {
		in->kind = K_POINTS;
		in->x = t2;
		in->y = t3;
		in->z = find_col(in, "max") >= 0 ? find_col(in, "max") : first_measure(in, 0);
	} else {
		in->kind = K_XY;
		in->x = 0;
		in->y = first_measure(in, 1);
		if (in->y < 0)
			in->y = find_col(in, "lost");
		if (in->y < 0)
			in->y = in->ncols - 1;
	}
	if (in->x < 0 || in->y < 0)
		return ft_error_at(in->name, 0, "no columns to draw"), EXIT_DATA;
	if (o->measure) {
		int m = find_col(in, o->measure);
		if (m < 0 || m == in->x || (in->kind == K_MAP && m == in->y)) {
			char list[512] = "";
			for (int i = 0; i < in->ncols && strlen(list) < sizeof list - 40; i++)
				snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", i ? " " : "", in->cols[i]);
			ft_error("--measure: no column '%s' to draw in %s (its columns: %s)", o->measure, in->name, list);
			return EXIT_USAGE;
		}
		if (in->kind == K_XY)
			in->y = m;
		else if (in->kind == K_ANNULI)
			;       /* the annuli have no measure */
		else
			in->z = m;
	}
	if (in->kind == K_MAP && in->z < 0)
		return ft_error_at(in->name, 0, "a sweep without a measure column"), EXIT_DATA;
	if (in->kind == K_MAP && !in->nsing)
		return kdet_start(in);
	return 0;
}

/* A sweep without kdet columns whose failure Jacobians are square (n - k =
 * 2, from the header): the evaluator of kdet per locked set, the rows
 * written to the file kdet by kdet_row.  Otherwise (and for axes other
 * than joint angles) no singular lines.  0 or EXIT_DATA. */
static int kdet_start(struct input *in)
{
	ft_chain c;
	ft_eval_problem why;
	int jx, jy;

	if (!in->links || in->k < 1 || in->links - in->k != 2 || !is_theta(in->cols[in->x], &jx) ||
	    !is_theta(in->cols[in->y], &jy) || jx > in->links || jy > in->links)
		return 0;
	memset(&c, 0, sizeof c);
	c.n = in->links;
	memcpy(c.length, in->length, sizeof c.length);
	if (ft_measure_eval_check(&c, in->k, 1u << FT_KDET, &why) != FT_OK ||
	    ft_measure_eval_create(&c, in->k, 1u << FT_KDET, &in->eval) != FT_OK)
		return 0;       /* too many sets: drawn without the lines */
	if (!(in->kdet = fopen(tmppaths[4], "w")))
		return ft_error_at(tmppaths[4], 0, "cannot create: %s", strerror(errno)), EXIT_DATA;
	in->nsing = ft_measure_eval_nsubsets(in->eval);
	if (in->nsing > MAX_COLS)
		in->nsing = MAX_COLS;
	for (int s = 0; s < in->nsing; s++) {
		const int *set = ft_measure_eval_subset(in->eval, s);
		char *t = in->singlabel[s];
		size_t size = sizeof in->singlabel[0];
		int len = snprintf(t, size, "%s ", in->k > 1 ? "joints" : "joint");
		for (int i = 0; i < in->k && len < (int)size; i++)
			len += snprintf(t + len, size - (size_t)len, "%s%d", i ? "+" : "", set[i] + 1);
		in->sing[s] = -1;
	}
	return 0;
}

/* One row's kdet per set (x, y: the swept joints' angles). */
static int kdet_row(struct input *in, long lineno, double x, double y)
{
	double th[FT_MAX_LINKS];
	int jx, jy;
	ft_result r;

	is_theta(in->cols[in->x], &jx);
	is_theta(in->cols[in->y], &jy);
	for (int i = 0; i < in->links; i++)
		th[i] = in->fixed[i];
	th[jx - 1] = x;
	th[jy - 1] = y;
	for (int i = 0; i < in->links; i++)
		th[i] *= in->radians ? 1 : M_PI / 180;
	if (ft_measure_eval_run(in->eval, th, &r) != FT_OK)
		return ft_error_at(in->name, lineno, "kdet: %s", "cannot evaluate"), EXIT_DATA;
	fprintf(in->kdet, "%.17g %.17g", x, y);
	for (int s = 0; s < in->nsing; s++) {
		fprintf(in->kdet, " %.17g", r.each[FT_KDET][s]);
		if (isfinite(r.each[FT_KDET][s]))
			in->singmax[s] = fmax(in->singmax[s], fabs(r.each[FT_KDET][s]));
	}
	fputc('\n', in->kdet);
	return 0;
}

/* A field of a column drawn: a number, nan, or '-' (none). */
static int check_number(const struct input *in, long lineno, int col, const char *s, double *v)
{
	char *end;

	if (!strcmp(s, "-")) {
		*v = NAN;
		return 0;
	}
	errno = 0;
	*v = strtod(s, &end);
	if (end == s || *end || (errno == ERANGE && fabs(*v) > 1)) {
		ft_error_at(in->name, lineno, "column %d (%s): '%s' is not a number", col + 1, in->cols[col], s);
		return EXIT_DATA;
	}
	return 0;
}

static void extend(struct input *in, double x, double y)
{
	in->box[0] = fmin(in->box[0], x);
	in->box[1] = fmax(in->box[1], x);
	in->box[2] = fmin(in->box[2], y);
	in->box[3] = fmax(in->box[3], y);
}

/* Read the input, check it and copy its rows to the data file. */
static int read_input(FILE *f, struct input *in, const struct opts *o)
{
	char *line = NULL, *copy = NULL, *w[MAX_COLS + 1];
	char *header = NULL;    /* the latest '#' line, as candidates for the columns */
	size_t cap = 0;
	ssize_t len;
	long lineno = 0;
	int rc = 0;
	FILE *out = fopen(tmppaths[0], "w");

	if (!out)
		return ft_error_at(tmppaths[0], 0, "cannot create: %s", strerror(errno)), EXIT_DATA;
	in->box[0] = in->box[2] = INFINITY;
	in->box[1] = in->box[3] = -INFINITY;
	in->lo[0] = in->lo[1] = in->lo[2] = INFINITY;
	in->hi[0] = in->hi[1] = in->hi[2] = -INFINITY;
	char **hdrs = NULL;
	long nhdrs = 0;
	while ((len = getline(&line, &cap, f)) > 0) {
		lineno++;
		if (memchr(line, '\0', (size_t)len)) {
			rc = (ft_error_at(in->name, lineno, "binary data: plot reads the text format"), EXIT_DATA);
			break;
		}
		if (lineno == 1 || line[0] == '#') {
			if ((rc = read_header_line(in, line, lineno)))
				break;
			if (!in->ncols && lineno > 1) {
				char **h = realloc(hdrs, (size_t)(nhdrs + 1) * sizeof *h);
				if (!h || !(h[nhdrs] = strdup(line + 1))) {
					rc = (ft_error("out of memory"), EXIT_DATA);
					hdrs = h ? h : hdrs;
					break;
				}
				hdrs = h;
				nhdrs++;
			}
			continue;
		}
		free(copy);
		if (!(copy = strdup(line))) {
			rc = (ft_error("out of memory"), EXIT_DATA);
			break;
		}
		int n = split(copy, w, MAX_COLS);
		if (n == 0) {
			fputc('\n', out);
			if (in->kdet)
				fputc('\n', in->kdet);
			continue;
		}
		if (!in->ncols && n == 1 && strchr(w[0], ',')) {
			rc = (ft_error_at(in->name, lineno, "csv: plot reads the text format (--format text)"), EXIT_DATA);
			break;
		}
		if (!in->ncols) {
			/* the columns: the latest '#' line with n words */
			for (long i = nhdrs - 1; i >= 0 && !in->ncols; i--) {
				char *hc = strdup(hdrs[i]), *hw[MAX_COLS + 1];
				if (!hc)
					break;
				if (split(hc, hw, MAX_COLS) == n) {
					for (int j = 0; j < n; j++)
						in->cols[j] = strdup(hw[j]);
					in->ncols = n;
					header = hc;
				} else {
					free(hc);
				}
			}
			free(header);
			if (!in->ncols) {
				rc = (ft_error_at(in->name, lineno, "no header line names its %d columns", n), EXIT_DATA);
				break;
			}
			if ((rc = choose(in, o)))
				break;
		} else if (n != in->ncols) {
			rc = (ft_error_at(in->name, lineno, "%d columns, the header names %d", n > MAX_COLS ? MAX_COLS : n,
			                 in->ncols), EXIT_DATA);
			break;
		}
		int used[] = {in->x, in->y, in->z, in->x2, in->y2};
		double v[5];
		for (int i = 0; i < 5; i++)
			if (used[i] >= 0 && (rc = check_number(in, lineno, used[i], w[used[i]], &v[i])))
				break;
		for (int i = 0; i < in->nsing && !rc && !in->kdet; i++) {
			double d;
			if (!(rc = check_number(in, lineno, in->sing[i], w[in->sing[i]], &d)) && isfinite(d))
				in->singmax[i] = fmax(in->singmax[i], fabs(d));
		}
		if (!rc && in->kdet && isfinite(v[0]) && isfinite(v[1]))
			rc = kdet_row(in, lineno, v[0], v[1]);
		if (rc)
			break;
		for (int a = 0; a < 3; a++)
			if (used[a] >= 0 && isfinite(v[a])) {
				in->lo[a] = fmin(in->lo[a], v[a]);
				in->hi[a] = fmax(in->hi[a], v[a]);
			}
		/* the plane's extent: gnuplot's autoscale takes a circle's centre only */
		if (in->kind == K_ANNULI && isfinite(v[0]) && isfinite(v[1]) && isfinite(v[4]))
			extend(in, v[0] - v[4], v[1] - v[4]), extend(in, v[0] + v[4], v[1] + v[4]);
		if (in->kind == K_PATH && isfinite(v[3]) && isfinite(v[4]))
			extend(in, v[3], v[4]);
		if (in->kind == K_PATH && isfinite(v[0]) && isfinite(v[1]))
			extend(in, v[0], v[1]);
		if (in->kind == K_ANNULI && in->nkept < MAX_ROWS_KEPT)
			snprintf(in->kept[in->nkept++], sizeof in->kept[0], "%s%s%s", w[0],
			         in->ncols > 4 && in->x != 1 ? " " : "", in->ncols > 4 && in->x != 1 ? w[1] : "");
		in->rows++;
		fwrite(line, 1, (size_t)len, out);
	}
	if (!rc && ferror(f))
		rc = (ft_error_at(in->name, 0, "read error: %s", strerror(errno)), EXIT_DATA);
	if (!rc && lineno == 0)
		rc = (ft_error_at(in->name, 0, "empty input"), EXIT_DATA);
	if (!rc && !in->rows)
		rc = (ft_error_at(in->name, lineno, "no data rows to draw"), EXIT_DATA);
	if (!rc && !(in->lo[0] <= in->hi[0] && in->lo[1] <= in->hi[1]))
		rc = (ft_error_at(in->name, 0, "no finite point to draw"), EXIT_DATA);
	if (in->kdet && fclose(in->kdet) != 0 && !rc)
		rc = (ft_error_at(tmppaths[4], 0, "write error: %s", strerror(errno)), EXIT_DATA);
	in->kdet = NULL;
	ft_measure_eval_free(in->eval);
	in->eval = NULL;
	if (fclose(out) != 0 && !rc)
		rc = (ft_error_at(tmppaths[0], 0, "write error: %s", strerror(errno)), EXIT_DATA);
	for (long i = 0; i < nhdrs; i++)
		free(hdrs[i]);
	free(hdrs);
	free(copy);
	free(line);
	return rc;
}

/* A gnuplot string in double quotes (\\ and \" escaped). */
static void gq(FILE *f, const char *s)
{
	fputc('"', f);
	for (; *s; s++) {
		if (*s == '"' || *s == '\\')
			fputc('\\', f);
		if (*s != '\n')
			fputc(*s, f);
	}
	fputc('"', f);
}

/* A string in gnuplot's enhanced text: _ ^ { } @ & ~ escaped. */
static void enhanced(char *buf, size_t size, const char *s)
{
	size_t n = 0;
	for (; *s && n + 3 < size; s++) {
		if (strchr("_^{}@&~\\", *s))
			buf[n++] = '\\';
		buf[n++] = *s;
	}
	buf[n] = 0;
}

/* A column's name as an axis label: theta2 -> θ_2 (degrees). */
static void axis_label(char *buf, size_t size, const struct input *in, int col)
{
	int j;
	const char *name = in->cols[col];
	if (is_theta(name, &j))
		snprintf(buf, size, "θ_%d (%s)", j, in->radians ? "radians" : "degrees");
	else if (!strcmp(name, "x") || !strcmp(name, "y") || !strcmp(name, "r") || !strcmp(name, "centre_x") ||
	         !strcmp(name, "centre_y"))
		snprintf(buf, size, "%c (m)", name[strlen(name) - 1]);
	else if (!strcmp(name, "t"))
		snprintf(buf, size, "t (s)");
	else
		enhanced(buf, size, name);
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
	FILE *f = fopen(tmppaths[2], "w");
	ft_chain c;
	int jx = 0, jy = 0;

	if (!f)
		return ft_error_at(tmppaths[2], 0, "cannot create: %s", strerror(errno)), EXIT_DATA;
	memset(&c, 0, sizeof c);
	c.n = in->links;
	memcpy(c.length, in->length, sizeof c.length);
	if (!plane && !(is_theta(in->cols[in->x], &jx) && is_theta(in->cols[in->y], &jy))) {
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
				extend(in, pos[2 * i], pos[2 * i + 1]);
			}
			fputs("\n\n", f);
		} else {
			fprintf(f, "%.17g %.17g %d\n", q[k * c.n + jx - 1], q[k * c.n + jy - 1], k + 1);
		}
	}
	if (fclose(f) != 0)
		return ft_error_at(tmppaths[2], 0, "write error: %s", strerror(errno)), EXIT_DATA;
	return 0;
}

/* gnuplot's cntrparam levels from --levels. */
static int levels(const char *arg, char *buf, size_t size)
{
	char *end;
	double a, b, s;
	long n;

	if (!arg)
		arg = "8";
	n = strtol(arg, &end, 10);
	if (!*end && end != arg && n >= 1 && n <= 100) {
		snprintf(buf, size, "auto %ld", n);
		return 0;
	}
	if (sscanf(arg, "%lf:%lf:%lf", &a, &b, &s) == 3 && strspn(arg, "0123456789.eE+-:") == strlen(arg) &&
	    isfinite(a) && isfinite(b) && isfinite(s) && s > 0 && b >= a && (b - a) / s <= 1000) {
		snprintf(buf, size, "incremental %.17g, %.17g, %.17g", a, s, b);
		return 0;
	}
	int len = snprintf(buf, size, "discrete ");
	for (const char *p = arg; *p;) {
		errno = 0;
		double v = strtod(p, &end);
		if (end == p || errno || !isfinite(v) || (*end && *end != ',') || (size_t)len + 30 > size)
			goto bad;
		len += snprintf(buf + len, size - (size_t)len, "%s%.17g", p == arg ? "" : ",", v);
		p = end + (*end == ',');
		if (!*p && *end == ',')
			goto bad;
	}
	return 0;
bad:
	ft_error("--levels: '%s' is not a count, a list a,b,c or LO:HI:STEP", arg);
	return EXIT_USAGE;
}

/* The gnuplot script. */
static void script(FILE *g, const struct input *in, const struct opts *o, const char *style, const char *labels,
                   const char *lv, bool arm)
{
	char xl[128], yl[128], zl[128] = "", title[512];
	double w = o->w, h = o->h;
	int fmt = o->format, font;

	axis_label(xl, sizeof xl, in, in->x);   /* the annuli: centre_x, centre_y -> x (m), y (m) */
	axis_label(yl, sizeof yl, in, in->y);
	if (in->z >= 0)
		enhanced(zl, sizeof zl, in->cols[in->z]);
	if (o->title) {
		snprintf(title, sizeof title, "%s", o->title);
	} else {
		char drawn[128] = "";
		if (in->kind == K_XY)
			enhanced(drawn, sizeof drawn, in->cols[in->y]);
		else if (in->z >= 0)
			snprintf(drawn, sizeof drawn, "%s", zl);
		snprintf(title, sizeof title, "%s%s%s", in->command, drawn[0] ? ": " : "", drawn);
	}
	if (!o->title && in->robot[0]) {
		char r[300];
		enhanced(r, sizeof r, in->robot);
		snprintf(title + strlen(title), sizeof title - strlen(title), ", robot %s (%d links)", r, in->links);
	}
	/* o->w, o->h: cm (> 0), a number without a unit (< 0: pixels, or
	 * inches for pdf), or 0 for the default */
	if (fmt == FMT_PDF) {
		w = w > 0 ? w : w < 0 ? -w * 2.54 : 16;
		h = h > 0 ? h : h < 0 ? -h * 2.54 : 12;
		font = (int)fmax(5, fmin(14, h / 1.4));
	} else {
		w = w < 0 ? -w : 900;
		h = h < 0 ? -h : 700;
		font = (int)fmax(6, fmin(24, h / 48));
	}
	fputs("term = ", g);
	gq(g, fmt == FMT_PDF ? "pdf" : "png");
	fputs("\nload ", g);
	gq(g, style);
	if (fmt == FMT_PNG)
		fprintf(g, "\nset terminal pngcairo size %.0f,%.0f font 'Sans,%d' linewidth 1.2 enhanced\n", w, h, font);
	else if (fmt == FMT_SVG)
		fprintf(g, "\nset terminal svg size %.0f,%.0f font 'Sans,%d' linewidth 1.2 enhanced\n", w, h, font);
	else
		fprintf(g, "\nset terminal pdfcairo size %.6gcm,%.6gcm font 'Sans,%d' linewidth 1 enhanced\n", w, h, font);
	fprintf(g, "small = ',%d'\nset output 'image'\nset datafile missing '-'\n", font * 3 / 4 > 4 ? font * 3 / 4 : 4);
	fputs("set lmargin 10\nset rmargin 12\nset tmargin 3\nset bmargin 4\nset title ", g);
	gq(g, title);
	fputs("\nset xlabel ", g);
	gq(g, xl);
	fputs("\nset ylabel ", g);
	gq(g, yl);
	fputc('\n', g);
	/* c-space: the style's torus where the data fill it, else their range */
	bool cspace = in->kind == K_MAP || in->kind == K_CURVES || in->kind == K_POINTS;
	double full = in->radians ? 2 * M_PI : 360;
	for (int a = 0; a < 2; a++) {
		const char *ax = a ? "y" : "x";
		double span = in->hi[a] - in->lo[a];
		/* curves and points wrap: the whole torus */
		bool torus = cspace && ((fabs(span - full) < 1e-9 * full && fabs(in->lo[a] + full / 2) < 1e-9 * full) ||
		                        (in->kind != K_MAP && in->lo[a] >= -full / 2 && in->hi[a] <= full / 2));
		if (!cspace)
			fprintf(g, "set %srange [*:*]\nset %stics autofreq\nunset m%stics\n", ax, ax, ax);
		else if (!torus || in->radians)
			fprintf(g, "set %srange [%.17g:%.17g]\nset %stics autofreq\nunset m%stics\n", ax,
			        in->lo[a] - (span > 0 ? 0 : 1), in->hi[a] + (span > 0 ? 0 : 1), ax, ax);
	}
	/* a range of one value: gnuplot would warn and widen it */
	for (int a = 0; a < 3; a++)
		if (in->lo[a] == in->hi[a] && (a < 2 ? !cspace : in->z >= 0)) {
			double d = in->lo[a] ? fabs(in->lo[a]) / 10 : 1;
			fprintf(g, "set %srange [%.17g:%.17g]\n", a == 0 ? "x" : a == 1 ? "y" : "cb", in->lo[a] - d,
			        in->lo[a] + d);
		}
	if (!cspace)
		fputs("set size noratio\n", g);
	if ((in->kind == K_ANNULI || in->kind == K_PATH) && isfinite(in->box[0]) && isfinite(in->box[2])) {
		double m = 0.05 * fmax(fmax(in->box[1] - in->box[0], in->box[3] - in->box[2]), 1e-3);
		fprintf(g, "set size ratio -1\nset xrange [%.17g:%.17g]\nset yrange [%.17g:%.17g]\n", in->box[0] - m,
		        in->box[1] + m, in->box[2] - m, in->box[3] + m);
	}
	if (in->kind == K_MAP) {
		/* contour tables in datablocks; one with no line is left out of the
		 * plot (gnuplot would warn of data without points) */
		fprintf(g, "set cblabel '%s'\nset contour base\nunset surface\nset view map\n"
		        "set cntrparam levels %s\nset table $C\nsplot 'data' using %d:%d:%d\nunset table\n",
		        zl, lv, in->x + 1, in->y + 1, in->z + 1);
		fputs("set print 'cont'\nprint $C\nunset print\n", g);
		fputs("nC = 0\ndo for [i=1:|$C|] { l = $C[i]; if (words(l) > 0 && l[1:1] ne '#') { nC = nC + 1 } }\n", g);
		fputs("set cntrparam levels discrete 0\n", g);
		/* a set singular on the whole grid (|det| at round-off, as for two
		 * aligned links) has no line: its zero contour would trace noise */
		double top = 0;
		for (int i = 0; i < in->nsing; i++)
			top = fmax(top, in->singmax[i]);
		for (int i = 0; i < in->nsing; i++)
			if (in->singmax[i] > 1e-9 * top)
				fprintf(g, "set table $Z%d\nsplot '%s' using %d:%d:%d\nunset table\nn%d = 0\n"
				        "do for [i=1:|$Z%d|] { l = $Z%d[i]; if (words(l) > 0 && l[1:1] ne '#') { n%d = n%d + 1 } }\n",
				        i, in->sing[i] < 0 ? "kdet" : "data", in->sing[i] < 0 ? 1 : in->x + 1,
				        in->sing[i] < 0 ? 2 : in->y + 1, in->sing[i] < 0 ? i + 3 : in->sing[i] + 1, i, i, i, i, i);
		fputs("unset contour\nset surface\n", g);
		double span = fmax(in->hi[0] - in->lo[0], in->hi[1] - in->lo[1]);
		char cmd[PATH_MAX + 200], frag[512];
		/* labels.awk spreads the level labels out (in plot units) */
		snprintf(cmd, sizeof cmd, "< awk -v same=%g -v any=%g -v margin=%g -v lo=%.17g -v hi=%.17g -f '%s' cont",
		         span * 0.21, span * 0.055, span * 0.02, fmin(in->lo[0], in->lo[1]), fmax(in->hi[0], in->hi[1]),
		         labels);
		if (in->nsing)
			fprintf(g, "set key maxrows %d\nset bmargin %d\n", (in->nsing + 2) / 3, 7 + (in->nsing + 2) / 3);
		else
			fputs("unset key\n", g);
		fputs("labels = ", g);
		gq(g, cmd);
		snprintf(frag, sizeof frag, "'data' using %d:%d:%d with image notitle", in->x + 1, in->y + 1, in->z + 1);
		fputs("\np = ", g);
		gq(g, frag);
		fputs("\nif (nC > 0) { p = p . ", g);
		gq(g, ", $C using 1:2 with lines ls 20 notitle, "
		      "labels using 1:2:(sprintf('%.2g', $3)) with labels boxed font small notitle");
		fputs(" }\n", g);
		for (int i = 0; i < in->nsing; i++) {
			char line[256];
			const char *t = in->singlabel[i];
			if (in->singmax[i] > 1e-9 * top) {
				/* a set without a zero on the grid: the key still names it */
				snprintf(line, sizeof line, ", $Z%d using 1:2 with lines lc rgb '#c0392b' lw 1.6 dt %d title '%s'",
				         i, i % 5 + 1, t);
				fprintf(g, "if (n%d > 0) { p = p . ", i);
				gq(g, line);
				snprintf(line, sizeof line, ", keyentry with lines lc rgb '#c0392b' lw 1.6 dt %d title '%s: none'",
				         i % 5 + 1, t);
				fputs(" } else { p = p . ", g);
				gq(g, line);
				fputs(" }\n", g);
			} else {
				snprintf(line, sizeof line, ", keyentry with lines lc rgb '#c0392b' lw 5 title '%s: everywhere'", t);
				fputs("p = p . ", g);
				gq(g, line);
				fputc('\n', g);
			}
		}
		if (arm) {
			fputs("p = p . ", g);
			gq(g, ", 'arm' using 1:2:3 with labels point pt 7 ps 1.2 lc rgb '#1a5276' offset 0.8,0.8 "
			      "tc rgb '#1a5276' notitle");
			fputc('\n', g);
		}
		fputs("eval 'plot ' . p\n", g);
	} else if (in->kind == K_CURVES || in->kind == K_POINTS) {
		/* on white, a palette that starts dark (viridis) */
		fputs("set palette positive defined (0 '#440154', 1 '#3b528b', 2 '#21918c', 3 '#5ec962', 4 '#fde725')\n", g);
		fputs(in->z >= 0 ? "" : "unset colorbox\n", g);
		fputs("unset key\n", g);
		if (in->z >= 0)
			fprintf(g, "set cblabel '%s'\n", zl);
		char zc[32] = "";
		if (in->z >= 0)
			snprintf(zc, sizeof zc, ":%d", in->z + 1);
		if (in->kind == K_CURVES)
			fprintf(g, "plot 'data' using %d:%d%s with lines lw 2 %s notitle", in->x + 1, in->y + 1, zc,
			        in->z >= 0 ? "lc palette" : "lc rgb 'black'");
		else
			fprintf(g, "plot 'data' using %d:%d%s with points pt 7 ps 1.5 %s notitle, "
			        "'data' using %d:%d:%s with labels offset 0.9,0.9 font small notitle", in->x + 1, in->y + 1,
			        zc, in->z >= 0 ? "lc palette" : "lc rgb 'black'", in->x + 1, in->y + 1,
			        /* optima and regions by their rank or id, configurations by row */
			        strcmp(in->command, "measure") ? "1" : "(sprintf('%d', $0 + 1))");
		if (arm)
			fputs(", 'arm' using 1:2:3 with labels point pt 6 ps 2 lc rgb '#c0392b' offset 1,-1 "
			      "tc rgb '#c0392b' notitle", g);
		fputc('\n', g);
	} else if (in->kind == K_PATH) {
		fputs("unset colorbox\nset key default outside right top\n", g);
		fprintf(g, "plot 'data' using %d:%d with lines lw 3 lc rgb '#b0b0b0' title 'desired', "
		        "'data' using %d:%d with lines lw 1.2 lc rgb '#1a5276' title 'end effector'",
		        in->x2 + 1, in->y2 + 1, in->x + 1, in->y + 1);
	} else if (in->kind == K_ANNULI) {
		fputs("unset colorbox\nset key default outside right top\nset style fill transparent solid 0.12 noborder\n", g);
		fputs("plot ", g);
		for (int i = 0; i < in->nkept; i++) {
			fprintf(g, "%s'data' every ::%d::%d using %d:%d:%d with circles lc %d title ", i ? ", " : "", i, i,
			        in->x + 1, in->y + 1, in->y2 + 1, i + 1);
			char t[160];
			enhanced(t, sizeof t, in->kept[i]);
			gq(g, t);
			fprintf(g, ", 'data' every ::%d::%d using %d:%d:%d with circles fs empty lc %d notitle"
			        ", 'data' every ::%d::%d using %d:%d:%d with circles fs empty lc %d dt 2 notitle",
			        i, i, in->x + 1, in->y + 1, in->y2 + 1, i + 1, i, i, in->x + 1, in->y + 1, in->x2 + 1, i + 1);
		}
	} else {
		char yname[128];
		axis_label(yname, sizeof yname, in, in->y);
		fputs("unset colorbox\nunset key\n", g);
		fprintf(g, "plot 'data' using %d:%d with linespoints pt 7 ps 0.6 lw 1.4 lc rgb '#1a5276' notitle",
		        in->x + 1, in->y + 1);
	}
	if (arm && (in->kind == K_PATH || in->kind == K_ANNULI))
		fprintf(g, ", 'arm' using 1:2 with linespoints lw 2.5 pt 7 ps 0.8 lc rgb '#000000' title 'arm', "
		        "'arm' every ::%d::%d using 1:2:3 with labels offset 1,1 font small notitle", in->links, in->links);
	if (in->kind == K_PATH || in->kind == K_ANNULI || in->kind == K_XY)
		fputc('\n', g);
	fputs("unset output\n", g);
}

/* Run gnuplot in the directory with the script on its standard input and
 * its standard output on our standard error.  0, or the exit status after
 * a message. */
static int run_gnuplot(const struct input *in, const struct opts *o, const char *style, const char *labels,
                       const char *lv, bool arm)
{
	posix_spawn_file_actions_t fa;
	int p[2], status, err;
	pid_t pid;
	char *args[] = {"gnuplot", NULL};
	FILE *g;
	struct sigaction ign, oldpipe;

	if (pipe2(p, O_CLOEXEC) != 0)
		return ft_error("plot: cannot create a pipe: %s", strerror(errno)), EXIT_DATA;
	posix_spawn_file_actions_init(&fa);
	posix_spawn_file_actions_adddup2(&fa, p[0], STDIN_FILENO);
	posix_spawn_file_actions_adddup2(&fa, STDERR_FILENO, STDOUT_FILENO);
	posix_spawn_file_actions_addchdir_np(&fa, tmpdir);
	err = posix_spawnp(&pid, "gnuplot", &fa, NULL, args, environ);
	posix_spawn_file_actions_destroy(&fa);
	close(p[0]);
	if (err) {
		close(p[1]);
		if (err == ENOENT)
			ft_error("plot: gnuplot not found: install it (Debian: apt-get install gnuplot-nox) "
			         "or put it on PATH");
		else
			ft_error("plot: cannot run gnuplot: %s", strerror(err));
		return EXIT_DATA;
	}
	gnuplot_pid = pid;
	/* a gnuplot that ends early closes the pipe: its status says why */
	memset(&ign, 0, sizeof ign);
	ign.sa_handler = SIG_IGN;
	sigaction(SIGPIPE, &ign, &oldpipe);
	if ((g = fdopen(p[1], "w"))) {
		script(g, in, o, style, labels, lv, arm);
		fclose(g);
	} else {
		close(p[1]);
	}
	sigaction(SIGPIPE, &oldpipe, NULL);
	while (waitpid(pid, &status, 0) < 0)
		if (errno != EINTR) {
			status = -1;
			break;
		}
	gnuplot_pid = 0;
	if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
		if (status != -1 && WIFSIGNALED(status))
			ft_error("plot: gnuplot ended by signal %d", WTERMSIG(status));
		else
			ft_error("plot: gnuplot failed (exit status %d)", status == -1 ? -1 : WEXITSTATUS(status));
		return EXIT_DATA;
	}
	return 0;
}

/* Copy the image to the output. */
static int publish(const char *output)
{
	cli_out o;
	FILE *img = fopen(tmppaths[3], "rb"), *out;
	char buf[1 << 16];
	size_t n, total = 0;

	if (!img)
		return ft_error("plot: gnuplot wrote no image"), EXIT_DATA;
	if (!(out = cli_out_open(&o, output))) {
		fclose(img);
		return EXIT_DATA;
	}
	while ((n = fread(buf, 1, sizeof buf, img)) > 0) {
		fwrite(buf, 1, n, out);
		total += n;
	}
	fclose(img);
	if (!total) {
		ft_error("plot: gnuplot wrote an empty image");
		return cli_out_close(&o, EXIT_DATA);
	}
	return cli_out_close(&o, 0);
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
	if ((rc = levels(o.levels, lv, sizeof lv))) {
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
	if ((rc = make_tmpdir()))
		goto out;
	rc = read_input(f, &in, &o);
	if (f != stdin)
		fclose(f);
	if (!rc && o.arm) {
		if (!in.links)
			rc = (ft_error("--arm: %s has no robot line", in.name), EXIT_DATA);
		else if (!(rc = parse_arm(o.arm, in.links, &q, &nq)))
			rc = write_arm(&in, q, nq, in.kind == K_PATH || in.kind == K_ANNULI);
	}
	if (!rc)
		rc = run_gnuplot(&in, &o, style, labels, lv, o.arm != NULL);
	if (!rc)
		rc = publish(o.output);
	end_tmpdir();
out:
	for (int i = 0; i < in.ncols; i++)
		free(in.cols[i]);
	free(q);
	free(style);
	free(labels);
	free(derived);
	return rc;
}
