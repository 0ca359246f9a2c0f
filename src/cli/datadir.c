/* The data directory: see datadir.h for the order of the lookup. */
#define _GNU_SOURCE
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include "datadir.h"
#include "ftanalyze/diag.h"

#ifndef FT_DATADIR
#define FT_DATADIR "/usr/local/share/ftanalyze"
#endif

/* Where each installed folder comes from in the source tree (meson.build's
 * install_data lines). */
static const struct {
	const char *sub, *source;
} folders[] = {
	{"plot", "scripts/figures"},
	{"robots", "data/robots"},
};

static int is_dir(const char *path)
{
	struct stat st;
	return stat(path, &st) == 0 && S_ISDIR(st.st_mode);
}

/* The real directory of the running executable, or "" if unknown. */
static const char *exe_dir(void)
{
	static char dir[PATH_MAX];
	char *slash;

	if (!realpath("/proc/self/exe", dir))
		return "";
	if ((slash = strrchr(dir, '/')))
		*(slash == dir ? slash + 1 : slash) = '\0';
	return dir;
}

const char *cli_datadir(int *source)
{
	static char buf[PATH_MAX + 32];
	static const char *dir;
	static int from_source;
	const char *env = getenv("FTANALYZE_DATADIR"), *exe;

	if (!dir) {
		exe = exe_dir();
		if (env && *env) {
			dir = env;
		} else if (*exe && snprintf(buf, sizeof buf, "%s/../share/ftanalyze", exe) < (int)sizeof buf &&
			   is_dir(buf)) {
			dir = buf;
		} else if (is_dir(FT_DATADIR)) {
			dir = FT_DATADIR;
		} else {
#if defined(FT_BUILD_DIR) && defined(FT_SOURCE_DIR)
			char build[PATH_MAX];
			if (*exe && realpath(FT_BUILD_DIR, build) && strcmp(build, exe) == 0) {
				dir = FT_SOURCE_DIR;
				from_source = 1;
			}
#endif
		}
	}
	if (source)
		*source = from_source;
	return dir;
}

char *cli_datafile(const char *sub, const char *name)
{
	int source;
	const char *dir = cli_datadir(&source), *folder = sub;
	char *path;
	size_t size;

	if (!dir) {
		ft_error("no data directory: install ftanalyze, or set FTANALYZE_DATADIR "
		         "(the directory of plot/style.gp)");
		return NULL;
	}
	if (source)
		for (size_t i = 0; i < sizeof folders / sizeof folders[0]; i++)
			if (strcmp(folders[i].sub, sub) == 0)
				folder = folders[i].source;
	size = strlen(dir) + strlen(folder) + strlen(name) + 3;
	if (!(path = malloc(size))) {
		ft_error("out of memory");
		return NULL;
	}
	snprintf(path, size, "%s/%s/%s", dir, folder, name);
	if (access(path, R_OK) != 0) {
		ft_error_at(path, 0, "cannot open: %s (the data directory is %s)", strerror(errno), dir);
		free(path);
		return NULL;
	}
	return path;
}
