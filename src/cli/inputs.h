/* Input files named by options, opened and read with a message naming the
 * file on failure (NULL then). */
#ifndef FTANALYZE_CLI_INPUTS_H
#define FTANALYZE_CLI_INPUTS_H

#include "ftanalyze/inverse.h"
#include "ftanalyze/path.h"

ft_inverse *cli_read_inverse(const char *path);
ft_inverse *cli_read_inverse_n(const char *path, int links);       /* a table for links links */
ft_path *cli_read_path(const char *path);

#endif
