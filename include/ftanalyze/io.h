/* io: number parsing with exact error reports, and the robot file format
 * (ftanalyze-robot(5)).  Errors are printed by diag as
 * "ftanalyze: FILE:LINE: what" and returned as -1. */
#ifndef FTANALYZE_IO_H
#define FTANALYZE_IO_H

#include <stdio.h>
#include "ftanalyze/chain.h"

/* Parse a whole token as a finite double: a C decimal number, or a fraction
 * "a/b" of two such numbers (b != 0), which is correctly rounded; at most
 * 127 characters each.  One rule for tiny numbers: 0 or a normal double
 * (at least DBL_MIN, 2.2e-308, in magnitude), else refused, whether the
 * number, a term of the fraction or its value is subnormal or underflows
 * to 0.  Returns 0; FT_NUMBER_TINY for such a number; FT_NUMBER_LONG for
 * a number (or term) of more than 127 characters; -1 for anything else that
 * is not a finite double (NaN, infinite, overflowing, malformed).  Nothing
 * is printed: ft_number_problem says what was wrong. */
enum { FT_NUMBER_TINY = -2, FT_NUMBER_LONG = -3 };
int ft_parse_number(const char *tok, double *out);

/* What is wrong with a token ft_parse_number refuses, for a message
 * "'TOK' WHAT": "is not a finite number", "is too small (subnormal: below
 * 2.2e-308)" or "is longer than 127 characters". */
const char *ft_number_problem(const char *tok);

/* Split s (modified in place) at runs of blanks and commas into at most max
 * tokens.  Returns the count, -1 for an empty field between commas, -2 if
 * there are more than max. */
int ft_split_fields(char *s, char **tok, int max);

/* The lines of a text input (robot files, path files, inverse tables,
 * configurations): numbered from 1, a '#' and what follows it cut off, the
 * rest split by ft_split_fields.  ft_lines_next returns the next line that
 * has fields, their count in tok (at most max); 0 at the end of the input;
 * FT_LINES_TOO_MANY for more than max fields (no message: the caller says
 * it in its own terms); FT_LINES_ERROR after a message naming the file and
 * line (a NUL byte, "not WHAT"; an empty value between commas; a read
 * error).  When comment is set it gets the text after every '#' first. */
typedef struct {
	FILE *f;
	const char *name;       /* for messages */
	const char *what;       /* "a path file" */
	long lineno;
	char *line;
	size_t cap;
	void (*comment)(void *ctx, const char *text);
	void *ctx;
} ft_lines;
#define FT_LINES_ERROR (-1)
#define FT_LINES_TOO_MANY (-2)
void ft_lines_init(ft_lines *r, FILE *f, const char *name, const char *what);
int ft_lines_next(ft_lines *r, char **tok, int max);
void ft_lines_free(ft_lines *r);

/* Parse a list "a,b,c" of numbers into out (at most max; the list at most
 * FT_LIST_MAX characters).  Returns the count, or -1 (message printed,
 * prefixed by what) on any malformed entry. */
#define FT_LIST_MAX 4095
int ft_parse_list(const char *s, double *out, int max, const char *what);

/* Read a robot description from f (named name in messages) into c: thin-rod
 * defaults filled in and every field checked.  FT_OK, or FT_EINVAL after a
 * message naming the file and line. */
ft_status ft_robot_read(FILE *f, const char *name, ft_chain *c);

/* One joint's limits as the robot file and --limits give them: "LO:HI" in
 * degrees (-360 <= LO < HI <= 360, HI - LO < 360) into radians, or "-" for
 * none.  FT_OK, or FT_EINVAL with *why the words that follow the value in
 * a message. */
ft_status ft_parse_limit(const char *s, bool *limited, double *lo, double *hi, const char **why);

/* The joints' limits as ft_parse_limit reads them, each after a blank:
 * " LO:HI" in degrees (17 digits) or " -". */
void ft_limits_write(FILE *f, const ft_chain *c);

/* Print c in the robot file format, every number exact (%.17g).  FT_OK or
 * FT_EIO. */
ft_status ft_robot_write(FILE *f, const ft_chain *c);

/* Check c and print what is wrong, prefixed by where ("FILE" or "--lengths").
 * FT_OK, or FT_EINVAL after the message. */
ft_status ft_robot_check(const ft_chain *c, const char *where);

/* The robots shipped in data/robots/, compiled in: name and file text. */
typedef struct {
	const char *name;
	const char *text;
} ft_preset;
extern const ft_preset ft_presets[];
extern const int ft_npresets;

/* Load a preset by name.  FT_OK, or FT_EINVAL with a message if unknown. */
ft_status ft_robot_preset(const char *name, ft_chain *c);

#endif
