/* Input files named by options: inverse tables and paths, opened with a
 * message that names the file. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include "cli.h"
#include "ftanalyze/diag.h"
#include "ftanalyze/inverse.h"
#include "ftanalyze/path.h"

ft_inverse *cli_read_inverse(const char *path)
{
	FILE *f = fopen(path, "r");
	struct ft_inverse *inv;

	if (!f) {
		ft_error_at(path, 0, "cannot open: %s", strerror(errno));
		return NULL;
	}
	inv = ft_inverse_read(f, path);
	fclose(f);
	return inv;
}

ft_path *cli_read_path(const char *path)
{
	FILE *f = fopen(path, "r");
	ft_path *p;

	if (!f) {
		ft_error_at(path, 0, "cannot open: %s", strerror(errno));
		return NULL;
	}
	p = ft_path_read(f, path);
	fclose(f);
	return p;
}
