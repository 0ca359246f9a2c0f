/* Where ftanalyze finds the data files it ships (the gnuplot style and
 * scripts of plot), installed or not. */
#ifndef FTANALYZE_CLI_DATADIR_H
#define FTANALYZE_CLI_DATADIR_H

/* The data directory, looked up once, in order:
 *   1. $FTANALYZE_DATADIR, if set and not empty;
 *   2. <directory of /proc/self/exe>/../share/ftanalyze, if it exists (an
 *      installed, relocatable copy, also under a DESTDIR);
 *   3. FT_DATADIR, <prefix>/<datadir>/ftanalyze of the build, if it exists;
 *   4. the source tree (FT_SOURCE_DIR), when the executable's real
 *      directory is the build directory FT_BUILD_DIR: an uninstalled build.
 * Returns the directory, or NULL when none applies.  *source (may be NULL)
 * says whether it is the source tree, whose layout differs (see
 * cli_datafile). */
const char *cli_datadir(int *source);

/* The path of the data file SUB/NAME ("plot", "style.gp"):
 * <datadir>/SUB/NAME, or in the source tree the folder that install_data
 * copies to SUB (plot: scripts/figures).  Allocated (free it); NULL after a
 * message when no data directory is found or the file is missing. */
char *cli_datafile(const char *sub, const char *name);

#endif
