/* diag: messages on stderr with the "ftanalyze: " prefix.  Lowercase, no
 * full stop, the failure first.  ft_error returns -1 so that callers can
 * write "return ft_error(...)". */
#ifndef FTANALYZE_DIAG_H
#define FTANALYZE_DIAG_H

#if defined(__GNUC__)
#define FT_PRINTF(a, b) __attribute__((format(printf, a, b)))
#else
#define FT_PRINTF(a, b)
#endif

int ft_error(const char *fmt, ...) FT_PRINTF(1, 2);
/* "ftanalyze: FILE:LINE: ..." (line 0 omits the line). */
int ft_error_at(const char *file, long line, const char *fmt, ...) FT_PRINTF(3, 4);

#endif
