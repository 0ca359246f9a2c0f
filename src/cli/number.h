/* One double as printf's "%.<precision>g" writes it, several times faster. */
#ifndef FTANALYZE_NUMBER_H
#define FTANALYZE_NUMBER_H

#include <stddef.h>

/* Write v to buf as strfromd(buf, 32, "%.<precision>g", v) does (glibc, in
 * the default rounding mode), byte for byte, NUL-terminated, and return the
 * length without the NUL; nothing past the NUL is written.  buf holds at
 * least 32 bytes.  Precision 1 to 17 takes the fast path; any other goes
 * to strfromd itself (up to 31 characters).  Needs no set-up and is safe
 * from any number of threads. */
size_t cli_number_g(char *buf, double v, int precision);

/* The bytes a buffer holds for cli_number_g_room. */
#define CLI_NUMBER_ROOM 48

/* As cli_number_g, the same text and length, into buf holding at least
 * CLI_NUMBER_ROOM bytes, any of which past the NUL may be overwritten:
 * for numbers written one after another along a line, 5 to 10 % faster
 * (tests/bench/bench_number.c). */
size_t cli_number_g_room(char *buf, double v, int precision);

/* sep, v0, sep, v1 into buf: the same bytes and length as
 *   buf[0] = sep; n = 1 + cli_number_g_room(buf + 1, v0, precision);
 *   buf[n] = sep; n += 1 + cli_number_g_room(buf + n + 1, v1, precision);
 * with the same room (CLI_NUMBER_ROOM bytes from where each number
 * starts), about 10 % faster: the two numbers' digits are worked out
 * together. */
size_t cli_number_g_pair(char *buf, char sep, double v0, double v1, int precision);

#endif
