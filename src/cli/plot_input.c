/* ftanalyze plot: the input read and checked.  Its header says what it is:
 * "# ftanalyze VERSION COMMAND", the robot line (links and lengths, for
 * drawing the arm) and the column names (the last '#' line before the data
 * with as many words as a data row has fields); from the command and the
 * columns, the kind of plot.  The data rows are checked and copied to the
 * private directory's data file. */
#define _GNU_SOURCE             /* PATH_MAX (plot.h), getline */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"
#include "plot.h"
#include "ftanalyze/diag.h"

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

bool plot_is_theta(const char *name, int *joint)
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

static bool is_number(const char *s)
{
	char *end;
	if (!strcmp(s, "-"))
		return true;
	strtod(s, &end);
	return end != s && !*end;
}

/* Choose the kind and the columns, once the columns are known (w: the
 * first data row's fields). */
static int choose(struct input *in, const struct opts *o, char **w)
{
	const char *c = in->command;
	int cx = find_col(in, "centre_x"), cy = find_col(in, "centre_y");
	int rin = find_col(in, "r_in") >= 0 ? find_col(in, "r_in") : find_col(in, "r_min");
	int rout = find_col(in, "r_out") >= 0 ? find_col(in, "r_out") : find_col(in, "r_max");
	int t2 = find_col(in, "theta2"), t3 = find_col(in, "theta3");

	in->z = -1;
	in->x2 = in->y2 = in->label = in->group = -1;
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
	} else if (!strcmp(c, "survival") && find_col(in, "survived") >= 0 && find_col(in, "half") >= 0 &&
	           find_col(in, "row") >= 0 && find_col(in, "joints") >= 0 && find_col(in, "unfinished") >= 0) {
		/* survival --map: a cell per (failure time, set) */
		in->kind = K_SURVIVAL;
		in->x = find_col(in, "t");
		in->y = find_col(in, "row");
		in->z = find_col(in, "unfinished");
		in->x2 = find_col(in, "survived");
		in->y2 = find_col(in, "half");
		in->label = find_col(in, "joints");
	} else {
		in->kind = K_XY;
		in->x = 0;
		/* a first column of words (failure's method): a line for each */
		if (!is_number(w[0]) && in->ncols > 2) {
			in->group = 0;
			for (in->x = 1; in->x < in->ncols - 1 && !is_number(w[in->x]); in->x++)
				;
		}
		in->y = first_measure(in, in->x + 1);
		if (in->y < 0)
			in->y = find_col(in, "lost");
		for (int i = in->ncols - 1; in->y < 0 && i > in->x; i--)
			if (is_number(w[i]) && strcmp(w[i], "-"))
				in->y = i;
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
		else if (in->kind == K_ANNULI || in->kind == K_SURVIVAL)
			;       /* the annuli and the survival map have no measure */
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

	if (!in->links || in->k < 1 || in->links - in->k != 2 || !plot_is_theta(in->cols[in->x], &jx) ||
	    !plot_is_theta(in->cols[in->y], &jy) || jx > in->links || jy > in->links)
		return 0;
	memset(&c, 0, sizeof c);
	c.n = in->links;
	memcpy(c.length, in->length, sizeof c.length);
	if (ft_measure_eval_check(&c, in->k, 1u << FT_KDET, &why) != FT_OK ||
	    ft_measure_eval_create(&c, in->k, 1u << FT_KDET, &in->eval) != FT_OK)
		return 0;       /* too many sets: drawn without the lines */
	if (!(in->kdet = fopen(plot_tmppaths[PLOT_KDET], "w")))
		return ft_error_at(plot_tmppaths[PLOT_KDET], 0, "cannot create: %s", strerror(errno)), EXIT_DATA;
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

	plot_is_theta(in->cols[in->x], &jx);
	plot_is_theta(in->cols[in->y], &jy);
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

void plot_extend(struct input *in, double x, double y)
{
	in->box[0] = fmin(in->box[0], x);
	in->box[1] = fmax(in->box[1], x);
	in->box[2] = fmin(in->box[2], y);
	in->box[3] = fmax(in->box[3], y);
}

/* Read the input, check it and copy its rows to the data file. */
int plot_read_input(FILE *f, struct input *in, const struct opts *o)
{
	char *line = NULL, *copy = NULL, *w[MAX_COLS + 1];
	char *header = NULL;    /* the latest '#' line, as candidates for the columns */
	size_t cap = 0;
	ssize_t len;
	long lineno = 0;
	int rc = 0;
	FILE *out = fopen(plot_tmppaths[PLOT_DATA], "w");

	if (!out)
		return ft_error_at(plot_tmppaths[PLOT_DATA], 0, "cannot create: %s", strerror(errno)), EXIT_DATA;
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
			if ((rc = choose(in, o, w)))
				break;
		} else if (n != in->ncols) {
			rc = (ft_error_at(in->name, lineno, "%d columns, the header names %d", n > MAX_COLS ? MAX_COLS : n,
			                 in->ncols), EXIT_DATA);
			break;
		}
		if (in->group >= 0) {
			/* a new value of the group column: a new data set (two
			 * blank lines, gnuplot's index) */
			if (!in->nkept || (strncmp(in->kept[in->nkept - 1], w[in->group], sizeof in->kept[0] - 1) &&
			                    in->nkept < MAX_ROWS_KEPT)) {
				if (in->nkept)
					fputs("\n\n", out);
				snprintf(in->kept[in->nkept++], sizeof in->kept[0], "%s", w[in->group]);
			}
		}
		/* survival --summary's rows over all sets: not points of the line */
		if (in->kind == K_XY && in->group < 0 && (!strcmp(w[in->x], "all") || !strcmp(w[in->x], "expected")))
			continue;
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
			plot_extend(in, v[0] - v[4], v[1] - v[4]), plot_extend(in, v[0] + v[4], v[1] + v[4]);
		if (in->kind == K_PATH && isfinite(v[3]) && isfinite(v[4]))
			plot_extend(in, v[3], v[4]);
		if (in->kind == K_PATH && isfinite(v[0]) && isfinite(v[1]))
			plot_extend(in, v[0], v[1]);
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
		rc = (ft_error_at(plot_tmppaths[PLOT_KDET], 0, "write error: %s", strerror(errno)), EXIT_DATA);
	in->kdet = NULL;
	ft_measure_eval_free(in->eval);
	in->eval = NULL;
	if (fclose(out) != 0 && !rc)
		rc = (ft_error_at(plot_tmppaths[PLOT_DATA], 0, "write error: %s", strerror(errno)), EXIT_DATA);
	for (long i = 0; i < nhdrs; i++)
		free(hdrs[i]);
	free(hdrs);
	free(copy);
	free(line);
	return rc;
}
