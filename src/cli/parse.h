/* Option values shared by several commands. */
#ifndef FTANALYZE_CLI_PARSE_H
#define FTANALYZE_CLI_PARSE_H

#include <stdbool.h>
#include "ftanalyze/chain.h"

/* A list of radii: "a,b,c" or "LO:HI:STEP".  *out is allocated.  Returns
 * 0, or -1 after a message. */
int cli_parse_radii(const char *opt, const char *s, double **out, int *n);

/* --axes I,J (1-based, distinct; range checked against the robot later)
 * and --at J=V,.. (given[] marks the joints).  Return 0 or -1 after a
 * message. */
int cli_parse_axes(const char *s, int axis[2]);
int cli_parse_at(const char *s, double *at, bool *given);

/* The swept joints of a grid and the fixed ones (--at) against the robot:
 * in range, and none both.  Returns 0 or -1 after a message. */
int cli_check_grid_joints(const ft_chain *c, const int axis[2], const bool given[FT_MAX_LINKS]);

/* A count for a message: exact up to 1e15, then 3 significant digits
 * ("3.6e+302"); infinite as "more than 1.8e+308".  Returns buf. */
#define CLI_COUNT_MAX 32
const char *cli_count(char buf[CLI_COUNT_MAX], double n);

/* v in the fewest significant digits that read back as v (10, not 1e+01).
 * Returns buf. */
const char *cli_shortest(char buf[CLI_COUNT_MAX], double v);

#endif
