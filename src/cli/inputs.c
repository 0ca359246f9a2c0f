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

/* Open path, read it with the reader (links for inverse tables), close it:
 * NULL after a message. */
static void *read_file(const char *path, void *(*reader)(FILE *f, const char *name, int links), int links)
{
	FILE *f = fopen(path, "r");
	void *out;

	if (!f) {
		ft_error_at(path, 0, "cannot open: %s", strerror(errno));
		return NULL;
	}
	out = reader(f, path, links);
	fclose(f);
	return out;
}

static void *inverse_reader(FILE *f, const char *name, int links) { return ft_inverse_read_n(f, name, links); }
static void *path_reader(FILE *f, const char *name, int links) { (void)links; return ft_path_read(f, name); }

ft_inverse *cli_read_inverse(const char *path) { return read_file(path, inverse_reader, 3); }
ft_inverse *cli_read_inverse_n(const char *path, int links) { return read_file(path, inverse_reader, links); }
ft_path *cli_read_path(const char *path) { return read_file(path, path_reader, 0); }
