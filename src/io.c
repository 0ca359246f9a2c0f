#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "ftanalyze/io.h"
#include "ftanalyze/diag.h"

/* One decimal number filling [s, end): strtod checked through its end
 * pointer and errno.  Returns 0; FT_NUMBER_TINY for a number below the
 * normal doubles, subnormal (0x1p-1074, 1e-310) or 0 by underflow
 * (1e-400); FT_NUMBER_LONG beyond 127 characters; -1 for anything else
 * that is not a finite double: "nan", "inf", overflow, junk, blanks. */
static int parse_plain(const char *s, const char *end, double *out)
{
	char buf[128], *e;
	size_t len = (size_t)(end - s);

	if (len >= sizeof buf)
		return FT_NUMBER_LONG;
	if (len == 0)
		return -1;
	memcpy(buf, s, len);
	buf[len] = '\0';
	if (isspace((unsigned char)buf[0]))
		return -1;      /* strtod would skip leading blanks */
	errno = 0;
	*out = strtod(buf, &e);
	if (e != buf + len || !isfinite(*out))
		return -1;      /* an overflow is HUGE_VAL */
	if (*out != 0 ? fabs(*out) < DBL_MIN : errno == ERANGE)
		return FT_NUMBER_TINY;
	return 0;
}

int ft_parse_number(const char *tok, double *out)
{
	const char *slash = strchr(tok, '/'), *end = tok + strlen(tok);
	double a, b;
	int rc;

	if (!slash)
		return parse_plain(tok, end, out);
	if ((rc = parse_plain(tok, slash, &a)) || (rc = parse_plain(slash + 1, end, &b)))
		return rc;
	if (b == 0)
		return -1;
	*out = a / b;   /* IEEE division: the correctly rounded fraction */
	if (!isfinite(*out))
		return -1;
	return a != 0 && fabs(*out) < DBL_MIN ? FT_NUMBER_TINY : 0;
}

const char *ft_number_problem(const char *tok)
{
	double v;

	switch (ft_parse_number(tok, &v)) {
	case FT_NUMBER_TINY: return "is too small (subnormal: below 2.2e-308)";
	case FT_NUMBER_LONG: return "is longer than 127 characters";
	}
	return "is not a finite number";
}

static int is_blank(char ch)
{
	return ch == ' ' || ch == '\t' || ch == '\r' || ch == '\n';
}

int ft_split_fields(char *s, char **tok, int max)
{
	int n = 0;
	char *p = s;

	while (is_blank(*p))
		p++;
	if (*p == ',')
		return -1;
	while (*p) {
		int commas = 0;
		if (n == max)
			return -2;
		tok[n++] = p;
		while (*p && *p != ',' && !is_blank(*p))
			p++;
		while (*p == ',' || is_blank(*p)) {
			commas += *p == ',';
			*p++ = '\0';
		}
		if (commas > 1 || (commas == 1 && !*p))
			return -1;      /* a doubled or trailing comma: an empty field */
	}
	return n;
}

void ft_lines_init(ft_lines *r, FILE *f, const char *name, const char *what)
{
	*r = (ft_lines){.f = f, .name = name, .what = what};
	errno = 0;
}

int ft_lines_next(ft_lines *r, char **tok, int max)
{
	ssize_t len;

	while ((len = getline(&r->line, &r->cap, r->f)) != -1) {
		char *hash;
		int nt;
		r->lineno++;
		if (strlen(r->line) != (size_t)len)
			return ft_error_at(r->name, r->lineno, "NUL byte in line: not %s", r->what);
		if ((hash = strchr(r->line, '#'))) {
			*hash = '\0';
			if (r->comment)
				r->comment(r->ctx, hash + 1);
		}
		if ((nt = ft_split_fields(r->line, tok, max)) == -1)
			return ft_error_at(r->name, r->lineno, "empty value between commas");
		if (nt != 0)
			return nt == -2 ? FT_LINES_TOO_MANY : nt;
	}
	if (ferror(r->f))
		return ft_error_at(r->name, 0, "read error: %s", strerror(errno ? errno : EIO));
	return 0;
}

void ft_lines_free(ft_lines *r)
{
	free(r->line);
	r->line = NULL;
}

int ft_parse_list(const char *s, double *out, int max, const char *what)
{
	char buf[FT_LIST_MAX + 1], *tok[FT_MAX_LINKS + 1];
	int n;

	if (strlen(s) >= sizeof buf)
		return ft_error("%s: longer than %zu characters", what, sizeof buf - 1);
	strcpy(buf, s);
	n = ft_split_fields(buf, tok, max < FT_MAX_LINKS + 1 ? max : FT_MAX_LINKS + 1);
	if (n == -1)
		return ft_error("%s: empty entry in '%s'", what, s);
	if (n == -2)
		return ft_error("%s: more than %d values in '%s'", what, max, s);
	if (n == 0)
		return ft_error("%s: no values given", what);
	for (int i = 0; i < n; i++)
		if (ft_parse_number(tok[i], &out[i]))
			return ft_error("%s: '%s' %s", what, tok[i], ft_number_problem(tok[i]));
	return n;
}

/* The robot file format: see ftanalyze-robot(5). */

enum { K_NAME, K_LENGTH, K_MASS, K_COM, K_INERTIA, K_LIMITS, K_PFAIL, NKEYS };
static const char *const keys[NKEYS] = {"name", "length", "mass", "com", "inertia", "limits",
                                        "failure-probability"};

ft_status ft_parse_limit(const char *s, bool *limited, double *lo, double *hi, const char **why)
{
	char buf[64];
	const char *colon = strchr(s, ':');
	double a, b;

	*why = NULL;
	if (strcmp(s, "-") == 0) {
		*limited = false;
		*lo = *hi = 0;
		return FT_OK;
	}
	if (!colon || strchr(colon + 1, ':') || (size_t)(colon - s) >= sizeof buf) {
		*why = "is not LO:HI (degrees) or - (no limit)";
		return FT_EINVAL;
	}
	memcpy(buf, s, (size_t)(colon - s));
	buf[colon - s] = 0;
	if (ft_parse_number(buf, &a) || ft_parse_number(colon + 1, &b)) {
		*why = "is not LO:HI with two finite numbers (degrees)";
		return FT_EINVAL;
	}
	if (!(a < b)) {
		*why = "has LO not below HI";
		return FT_EINVAL;
	}
	if (!(a >= -360 && b <= 360)) {
		*why = "reaches beyond -360 to 360 degrees";
		return FT_EINVAL;
	}
	if (!(b - a < 360)) {
		*why = "spans a whole turn or more: give - for a joint without limits";
		return FT_EINVAL;
	}
	*limited = true;
	*lo = a * (FT_PI / 180);
	*hi = b * (FT_PI / 180);
	return FT_OK;
}

static int check_values(const char *file, long line, int key, const double *v, int n)
{
	for (int i = 0; i < n; i++) {
		if (key == K_LENGTH && v[i] <= 0)
			return ft_error_at(file, line, "link %d: length %g is not positive", i + 1, v[i]);
		if ((key == K_MASS || key == K_INERTIA) && v[i] < 0)
			return ft_error_at(file, line, "link %d: %s %g is negative", i + 1, keys[key], v[i]);
		if (key == K_PFAIL && !(v[i] >= 0 && v[i] <= 1))
			return ft_error_at(file, line, "joint %d: failure probability %g is not in [0, 1]", i + 1, v[i]);
	}
	return 0;
}

/* What a robot file says, line by line. */
struct robot_reading {
	const char *file;
	ft_chain *c;
	long seen[NKEYS];       /* the line of each key, 0 if not yet */
	int count[NKEYS];
};

/* One line: its key, then the name or the values.  0 or -1 after a
 * message. */
static int robot_line(struct robot_reading *r, char **tok, int nt, long lineno)
{
	double *dest[NKEYS] = {NULL, r->c->length, r->c->mass, r->c->com, r->c->inertia, NULL, r->c->pfail};
	const char *file = r->file;
	int key;

	for (key = 0; key < NKEYS; key++)
		if (strcmp(tok[0], keys[key]) == 0)
			break;
	if (key == NKEYS)
		return ft_error_at(file, lineno, "unknown key '%s'", tok[0]);
	if (r->seen[key])
		return ft_error_at(file, lineno, "'%s' given twice (first on line %ld)", keys[key], r->seen[key]);
	r->seen[key] = lineno;
	if (nt == 1)
		return ft_error_at(file, lineno, "'%s' needs a value", keys[key]);
	if (key == K_NAME) {
		if (nt != 2)
			return ft_error_at(file, lineno, "'name' takes one word");
		snprintf(r->c->name, sizeof r->c->name, "%s", tok[1]);
		return 0;
	}
	if (nt == FT_LINES_TOO_MANY || nt - 1 > FT_MAX_LINKS)
		return ft_error_at(file, lineno, "'%s' has more than %d values: a chain has at most %d links",
		                   keys[key], FT_MAX_LINKS, FT_MAX_LINKS);
	r->count[key] = nt - 1;
	if (key == K_LIMITS) {
		for (int i = 1; i < nt; i++) {
			const char *why;
			if (ft_parse_limit(tok[i], &r->c->limited[i - 1], &r->c->lo[i - 1], &r->c->hi[i - 1], &why))
				return ft_error_at(file, lineno, "'limits' value %d: '%s' %s", i, tok[i], why);
		}
		return 0;
	}
	for (int i = 1; i < nt; i++)
		if (ft_parse_number(tok[i], &dest[key][i - 1]))
			return ft_error_at(file, lineno, "'%s' value %d: '%s' %s", keys[key], i, tok[i],
			                   ft_number_problem(tok[i]));
	return check_values(file, lineno, key, dest[key], r->count[key]);
}

/* After the last line: the keys that must be there, and every count n. */
static int robot_finish(struct robot_reading *r)
{
	const char *file = r->file;
	ft_chain *c = r->c;

	for (int key = K_LENGTH; key <= K_MASS; key++)
		if (!r->seen[key])
			return ft_error_at(file, 0, "no '%s' line", keys[key]);
	c->n = r->count[K_LENGTH];
	if (c->n < FT_MIN_LINKS)
		return ft_error_at(file, r->seen[K_LENGTH], "%d link: a chain needs %d to %d", c->n,
		                   FT_MIN_LINKS, FT_MAX_LINKS);
	for (int key = K_MASS; key < NKEYS; key++)
		if (r->seen[key] && r->count[key] != c->n)
			return ft_error_at(file, r->seen[key], "'%s' has %d values but 'length' has %d",
			                   keys[key], r->count[key], c->n);
	c->com_given = r->seen[K_COM] != 0;
	c->inertia_given = r->seen[K_INERTIA] != 0;
	c->pfail_given = r->seen[K_PFAIL] != 0;
	ft_chain_default_rods(c);
	return 0;
}

ft_status ft_robot_read(FILE *f, const char *file, ft_chain *c)
{
	struct robot_reading r = {.file = file, .c = c};
	ft_lines in;
	char *tok[FT_MAX_LINKS + 2];
	int nt;

	memset(c, 0, sizeof *c);
	snprintf(c->name, sizeof c->name, "%s", file);
	ft_lines_init(&in, f, file, "a robot file");
	while ((nt = ft_lines_next(&in, tok, FT_MAX_LINKS + 2)) != 0)
		if (nt == FT_LINES_ERROR || robot_line(&r, tok, nt, in.lineno))
			break;
	ft_lines_free(&in);
	if (nt != 0 || robot_finish(&r))
		return FT_EINVAL;
	return ft_robot_check(c, file);
}

ft_status ft_robot_check(const ft_chain *c, const char *where)
{
	int i;
	ft_chain_field what;

	if (ft_chain_check(c, &i, &what) == FT_OK)
		return FT_OK;
	switch (what) {
	case FT_FIELD_N:
		ft_error_at(where, 0, "%d link%s: a chain needs %d to %d", c->n, c->n == 1 ? "" : "s",
		            FT_MIN_LINKS, FT_MAX_LINKS);
		break;
	case FT_FIELD_LENGTH:
		ft_error_at(where, 0, "link %d: length %g is not positive", i + 1, c->length[i]);
		break;
	case FT_FIELD_MASS:
		ft_error_at(where, 0, "link %d: mass %g is negative", i + 1, c->mass[i]);
		break;
	case FT_FIELD_COM:
		ft_error_at(where, 0, "link %d: centre-of-mass offset is not finite", i + 1);
		break;
	case FT_FIELD_INERTIA:
		if (isinf(c->inertia[i]))
			ft_error_at(where, 0, "link %d: inertia m l^2 / 12 overflows a double: give the "
			            "lengths and masses in other units", i + 1);
		else
			ft_error_at(where, 0, "link %d: inertia %g is negative", i + 1, c->inertia[i]);
		break;
	case FT_FIELD_LIMIT:
		ft_error_at(where, 0, "joint %d: limits %g:%g degrees are not LO < HI within -360 to 360 and less than a "
		            "turn apart", i + 1, c->lo[i] * (180 / FT_PI), c->hi[i] * (180 / FT_PI));
		break;
	case FT_FIELD_PFAIL:
		ft_error_at(where, 0, "joint %d: failure probability %g is not in [0, 1]", i + 1, c->pfail[i]);
		break;
	}
	return FT_EINVAL;
}

static int write_row(FILE *f, const char *key, const double *v, int n)
{
	fprintf(f, "%-8s", key);
	for (int i = 0; i < n; i++)
		fprintf(f, " %.17g", v[i]);
	return fputc('\n', f) == EOF ? -1 : 0;
}

ft_status ft_robot_write(FILE *f, const ft_chain *c)
{
	fprintf(f, "name     %s\n", c->name);
	write_row(f, "length", c->length, c->n);
	write_row(f, "mass", c->mass, c->n);
	write_row(f, "com", c->com, c->n);
	write_row(f, "inertia", c->inertia, c->n);
	if (ft_chain_limited(c)) {
		fprintf(f, "%-8s", "limits");
		ft_limits_write(f, c);
		fputc('\n', f);
	}
	if (c->pfail_given)
		write_row(f, "failure-probability", c->pfail, c->n);
	return ferror(f) ? FT_EIO : FT_OK;
}

void ft_limits_write(FILE *f, const ft_chain *c)
{
	for (int i = 0; i < c->n; i++)
		if (c->limited[i])
			fprintf(f, " %.17g:%.17g", c->lo[i] * (180 / FT_PI), c->hi[i] * (180 / FT_PI));
		else
			fputs(" -", f);
}

ft_status ft_robot_preset(const char *name, ft_chain *c)
{
	for (int i = 0; i < ft_npresets; i++) {
		if (strcmp(name, ft_presets[i].name) == 0) {
			const char *t = ft_presets[i].text;
			char where[FT_NAME_MAX + 16];
			FILE *f = fmemopen((void *)t, strlen(t), "r");
			ft_status rc;

			if (!f)
				return ft_error("preset '%s': %s", name, strerror(errno)), FT_ENOMEM;
			snprintf(where, sizeof where, "preset %s", name);
			rc = ft_robot_read(f, where, c);
			fclose(f);
			snprintf(c->name, sizeof c->name, "%s", name);
			return rc;
		}
	}
	ft_error("unknown preset '%s' (ftanalyze robot --list shows them)", name);
	return FT_EINVAL;
}
