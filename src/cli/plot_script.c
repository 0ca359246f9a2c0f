/* ftanalyze plot: the gnuplot script for each kind of input, in the
 * shared style (style.gp), with the level labels spread by labels.awk. */
#define _GNU_SOURCE             /* PATH_MAX (plot.h) */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"
#include "plot.h"
#include "ftanalyze/diag.h"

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
	if (plot_is_theta(name, &j))
		snprintf(buf, size, "θ_%d (%s)", j, in->radians ? "radians" : "degrees");
	else if (!strcmp(name, "x") || !strcmp(name, "y") || !strcmp(name, "r") || !strcmp(name, "centre_x") ||
	         !strcmp(name, "centre_y"))
		snprintf(buf, size, "%c (m)", name[strlen(name) - 1]);
	else if (!strcmp(name, "t"))
		snprintf(buf, size, "t (s)");
	else
		enhanced(buf, size, name);
}

/* gnuplot's cntrparam levels from --levels. */
int plot_levels(const char *arg, char *buf, size_t size)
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

/* More failure sets than this: one key entry for all their lines. */
#define KEY_SETS 24

/* The gnuplot script. */
void plot_script(FILE *g, const struct input *in, const struct opts *o, const char *style, const char *labels,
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
		else if (in->z >= 0 && in->kind != K_SURVIVAL)
			snprintf(drawn, sizeof drawn, "%s", zl);
		snprintf(title, sizeof title, "%s%s%s%s", in->command, in->kind == K_SURVIVAL ? " map" : "",
		         drawn[0] ? ": " : "", drawn);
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
		/* the key below the map, at most three columns (the map's width):
		 * beyond three sets the entries are the joints alone, the key's
		 * title saying what they are; beyond KEY_SETS one entry for all */
		bool terse = in->nsing > 3, one = in->nsing > KEY_SETS;
		int cols = in->nsing < 3 ? in->nsing : 3, rows = one ? 1 : (in->nsing + 2) / 3, everywhere = 0;
		if (in->nsing)
			fprintf(g, "set key maxcols %d maxrows %d\nset bmargin %d\n%s", cols, rows,
			        7 + (terse ? (rows * 3 + 3) / 4 : rows),
			        terse ? "set key title 'singular if these joints lock:'\nset key font small samplen 2\n" : "");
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
			char line[256], title[80];
			const char *t = in->singlabel[i];
			if (terse && strchr(t, ' '))
				t = strchr(t, ' ') + 1;         /* "joints 1+2" -> "1+2" */
			if (in->singmax[i] > 1e-9 * top) {
				/* a set without a zero on the grid: the key still names it */
				snprintf(title, sizeof title, one ? "notitle" : "title '%s'", t);
				snprintf(line, sizeof line, ", $Z%d using 1:2 with lines lc rgb '#c0392b' lw 1.6 dt %d %s",
				         i, i % 5 + 1, title);
				fprintf(g, "if (n%d > 0) { p = p . ", i);
				gq(g, line);
				snprintf(line, sizeof line, ", keyentry with lines lc rgb '#c0392b' lw 1.6 dt %d title '%s: none'",
				         i % 5 + 1, t);
				fputs(" }", g);
				if (!one) {
					fputs(" else { p = p . ", g);
					gq(g, line);
					fputs(" }", g);
				}
				fputc('\n', g);
			} else if (one) {
				everywhere++;
			} else {
				snprintf(line, sizeof line, ", keyentry with lines lc rgb '#c0392b' lw 5 title '%s: everywhere'", t);
				fputs("p = p . ", g);
				gq(g, line);
				fputc('\n', g);
			}
		}
		if (one) {
			char line[256];
			snprintf(line, sizeof line, ", keyentry with lines lc rgb '#c0392b' lw 1.6 title "
			         "'the zeros of det FJ of %d sets (%d singular everywhere)'", in->nsing, everywhere);
			fputs("p = p . ", g);
			gq(g, line);
			fputc('\n', g);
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
		/* the end effector's trace coloured by the measure, if any */
		if (in->z >= 0)
			fprintf(g, "set palette positive defined (0 '#440154', 1 '#3b528b', 2 '#21918c', 3 '#5ec962', "
			        "4 '#fde725')\nset cblabel '%s'\nset colorbox\n", zl);
		else
			fputs("unset colorbox\n", g);
		fputs("set key default outside center bottom horizontal\nset bmargin 6\n", g);
		fprintf(g, "plot 'data' using %d:%d with lines lw 3 lc rgb '#b0b0b0' title 'desired', ", in->x2 + 1,
		        in->y2 + 1);
		if (in->z >= 0)
			fprintf(g, "'data' using %d:%d:%d with lines lw 1.6 lc palette title 'end effector'", in->x + 1,
			        in->y + 1, in->z + 1);
		else
			fprintf(g, "'data' using %d:%d with lines lw 1.2 lc rgb '#1a5276' title 'end effector'", in->x + 1,
			        in->y + 1);
	} else if (in->kind == K_ANNULI) {
		fputs("unset colorbox\nset key default outside right top\nset style fill transparent solid 0.12 noborder\n", g);
		fputs("plot ", g);
		for (int i = 0; i < in->nkept; i++) {
			/* the key's sample a line: the transparent fill's is too faint */
			fprintf(g, "%s'data' every ::%d::%d using %d:%d:%d with circles lc %d notitle, "
			        "keyentry with lines lw 4 lc %d title ", i ? ", " : "", i, i, in->x + 1, in->y + 1,
			        in->y2 + 1, i + 1, i + 1);
			char t[160];
			enhanced(t, sizeof t, in->kept[i]);
			gq(g, t);
			fprintf(g, ", 'data' every ::%d::%d using %d:%d:%d with circles fs empty lc %d notitle"
			        ", 'data' every ::%d::%d using %d:%d:%d with circles fs empty lc %d dt 2 notitle",
			        i, i, in->x + 1, in->y + 1, in->y2 + 1, i + 1, i, i, in->x + 1, in->y + 1, in->x2 + 1, i + 1);
		}
	} else if (in->kind == K_SURVIVAL) {
		/* as scripts/figures/survival.gp: a failure time across, the
		 * locked set down, green if the locked arm completes the path */
		fprintf(g, "set size noratio\nset xrange [0:%.17g]\nset yrange [%.17g:0.5]\nset xtics autofreq\n"
		        "set ytics out nomirror\nunset mxtics\nunset mytics\nset xlabel 'failure time t (s)'\n"
		        "set ylabel 'locked joint(s)'\n"
		        "set palette positive defined (0 '#fdebd0', 0.5 '#e67e22', 1 '#922b21')\nset cbrange [0:1]\n"
		        "set cblabel 'part of the path left unfinished'\n"
		        "set key default outside center bottom horizontal\nset bmargin 6\n",
		        in->hi[0] + in->lo[0], in->hi[1] + 0.5);
		fprintf(g, "plot 'data' using %d:($%d > 0.5 ? $%d : NaN):%d:(0.5) with boxxyerror fs solid 1.0 noborder "
		        "lc rgb '#27ae60' title 'survived', "
		        "'data' using %d:($%d > 0.5 ? NaN : $%d):%d:(0.5):%d with boxxyerror fs solid 1.0 noborder "
		        "lc palette title 'lost the path', "
		        "'data' every ::0::0 using %d:%d:ytic(%d) with dots lc rgb '#ff000000' notitle\n",
		        in->x + 1, in->x2 + 1, in->y + 1, in->y2 + 1, in->x + 1, in->x2 + 1, in->y + 1, in->y2 + 1,
		        in->z + 1, in->x + 1, in->y + 1, in->label + 1);
	} else if (in->group >= 0) {
		/* a line for each value of the group column, named in the key */
		fputs("unset colorbox\nset key default outside right top\nplot ", g);
		for (int i = 0; i < in->nkept; i++) {
			char t[160];
			fprintf(g, "%s'data' index %d using %d:%d with linespoints pt 7 ps 0.6 lw 1.4 lc %d title ",
			        i ? ", " : "", i, in->x + 1, in->y + 1, i + 1);
			enhanced(t, sizeof t, in->kept[i]);
			gq(g, t);
		}
	} else {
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
