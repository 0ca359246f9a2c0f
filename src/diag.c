#include <stdarg.h>
#include <stdio.h>
#include "ftanalyze/diag.h"

static void vreport(const char *file, long line, const char *fmt, va_list ap)
{
	fflush(stdout);         /* what was written before the failure comes first */
	fputs("ftanalyze: ", stderr);
	if (file && line > 0)
		fprintf(stderr, "%s:%ld: ", file, line);
	else if (file)
		fprintf(stderr, "%s: ", file);
	vfprintf(stderr, fmt, ap);
	fputc('\n', stderr);
}

int ft_error(const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	vreport(NULL, 0, fmt, ap);
	va_end(ap);
	return -1;
}

int ft_error_at(const char *file, long line, const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	vreport(file, line, fmt, ap);
	va_end(ap);
	return -1;
}
