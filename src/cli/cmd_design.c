/* ftanalyze design: a figure of merit over the link lengths of a fixed total
 * reach (design.h), in shards that merge into the single run's bytes. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"
#include "columns.h"
#include "ftanalyze/design.h"
#include "ftanalyze/diag.h"
#include "ftanalyze/wsgrid.h"

void cmd_design_usage(FILE *f)
{
	fputs("usage: ftanalyze [ROBOT OPTIONS] design [OPTIONS]\n"
	      "       ftanalyze design --merge FILE...\n\n"
	      "A figure of merit for every choice of link lengths reach * p_i / N, p_1 + .. +\n"
	      "p_n = N, the robot's number of links and total reach kept: one row per\n"
	      "candidate and the best.  Candidates are independent: --shard K/N evaluates the\n"
	      "K-th of N contiguous parts, and --merge joins the parts' outputs into exactly\n"
	      "what one run writes.\n\n"
	      "      --figure F        area (default: the failure-tolerant area with optimal\n"
	      "                        artificial limits, as workspace --optimize), kfm or dfm\n"
	      "                        (the global optimum), or mean-kfm (the mean over the\n"
	      "                        joint angles)\n"
	      "      --divisions N     N, n to 1000 (default 12)\n"
	      "  -k, --failures K      K joints locked at once (default 1)\n"
	      "      --starts N        the area's optimizer starts, 1 to 100000 (default 16)\n"
	      "      --depth D         where joint 1 (or a joint 2..K+1) is limited the area is\n"
	      "                        the certified lower bound of the failure-tolerant cells\n"
	      "                        at quadtree depth D, 3 to 14 (default 7; the limits\n"
	      "                        searched at D - 2 and D - 1, seconds a candidate)\n"
	      "      --fixed-masses    keep the robot's masses (default: proportional to the\n"
	      "                        lengths, the robot's total mass, thin rods)\n"
	      "      --shard K/N       only the K-th of N contiguous parts of the candidates\n"
	      "      --merge FILE...   join shard outputs (all the parts of one design)\n"
	      "  -P, --precision N     significant digits, 1 to 17 (default 10)\n"
	      "  -o, --output FILE     write the table to FILE, whole or not at all\n"
	      "  -h, --help            this help\n", f);
}

enum { OPT_FIGURE = OPT_CMD_FIRST, OPT_DIVISIONS, OPT_STARTS, OPT_FIXED, OPT_SHARD, OPT_MERGE, OPT_DEPTH };

struct opts {
	cli_cols cols;
	ft_design_figure figure;
	long divisions, starts, shard, nshards, depth;
	bool fixed, merge;
};

static int take(void *ctx, int opt, const char *arg)
{
	struct opts *o = ctx;
	long v;

	switch (opt) {
	case OPT_FIGURE:
		for (int f = 0; f < FT_DESIGN_NFIGURES; f++)
			if (strcmp(arg, ft_design_figure_name(f)) == 0) {
				o->figure = f;
				return 0;
			}
		ft_error("--figure: '%s' is not area, kfm, dfm or mean-kfm", arg);
		return EXIT_USAGE;
	case OPT_DIVISIONS: return cli_parse_int("--divisions", arg, 1, 1000, &o->divisions) ? EXIT_USAGE : 0;
	case OPT_STARTS: return cli_parse_int("--starts", arg, 1, 100000, &o->starts) ? EXIT_USAGE : 0;
	case OPT_FIXED: o->fixed = true; return 0;
	case OPT_DEPTH: return cli_parse_int("--depth", arg, 3, FT_WSG_DEPTH_MAX, &o->depth) ? EXIT_USAGE : 0;
	case OPT_MERGE: o->merge = true; return 0;
	case OPT_SHARD: {
		char k[32];
		const char *slash = strchr(arg, '/');
		if (!slash || (size_t)(slash - arg) >= sizeof k) {
			ft_error("--shard: '%s' is not K/N", arg);
			return EXIT_USAGE;
		}
		memcpy(k, arg, (size_t)(slash - arg));
		k[slash - arg] = 0;
		if (cli_parse_int("--shard", slash + 1, 1, 100000, &o->nshards) ||
		    cli_parse_int("--shard", k, 1, o->nshards, &o->shard))
			return EXIT_USAGE;
		return 0;
	}
	case 'k':
		if (cli_parse_int("--failures", arg, 1, FT_MAX_LINKS - 1, &v))
			return EXIT_USAGE;
		o->cols.k = (int)v;
		return 0;
	default: return cli_measure_option(&o->cols, opt, arg);
	}
}

/* One candidate's row, as text. */
struct row {
	long index;
	char *text;
};

/* The best row: the greatest last field, the first of equals (read back
 * from the text, so that a merge chooses as the single run did). */
static void best_line(FILE *f, const struct row *rows, long count, const char *figure)
{
	long best = -1;
	double bv = -INFINITY;

	for (long i = 0; i < count; i++) {
		const char *last = strrchr(rows[i].text, ' ');
		double v = last ? strtod(last + 1, NULL) : NAN;
		if (v > bv) {
			bv = v;
			best = i;
		}
	}
	if (best < 0) {
		fprintf(f, "# best: none (no candidate has a finite %s)\n", figure);
		return;
	}
	const char *t = strchr(rows[best].text, ' '), *last = strrchr(rows[best].text, ' ');
	fprintf(f, "# best: candidate %ld, lengths%.*s, %s %s\n", rows[best].index, (int)(last - t), t, figure,
	        last + 1);
}

/* The table to -o or standard output: the header lines, the rows and,
 * unless best_of is NULL (a shard), the best line of figure best_of. */
static int write_table(const struct opts *o, const char *header, size_t hsize, const struct row *rows, long count,
                       const char *best_of)
{
	cli_out out;
	FILE *f = cli_out_open(&out, o->cols.output);

	if (!f)
		return EXIT_DATA;
	fwrite(header, 1, hsize, f);
	for (long i = 0; i < count; i++)
		fprintf(f, "%s\n", rows[i].text);
	if (best_of)
		best_line(f, rows, count, best_of);
	return cli_out_close(&out, 0);
}

static int design_run(const struct opts *o, cli_robot *robot)
{
	ft_chain base, c;
	int rc, n;

	if ((rc = cli_load_robot(robot, &base)))
		return rc;
	n = base.n;
	long N = o->divisions, count = ft_design_count(n, (int)N);
	if (N < n || count < 0) {
		ft_error("--divisions: %ld parts cannot give each of %d links one (at least %d)", N, n, n);
		return EXIT_USAGE;
	}
	if (o->cols.k > n - 1 || (o->figure == FT_DESIGN_AREA && o->cols.k > n - 2)) {
		ft_error("--failures: %d locked joints of %d (at most %d for --figure %s)", o->cols.k, n,
		         o->figure == FT_DESIGN_AREA ? n - 2 : n - 1, ft_design_figure_name(o->figure));
		return EXIT_USAGE;
	}
	long nsh = o->nshards ? o->nshards : 1, sh = o->nshards ? o->shard : 1;
	if (nsh > count) {
		ft_error("--shard: %ld shards for %ld candidates", nsh, count);
		return EXIT_USAGE;
	}
	long first = count * (sh - 1) / nsh, last = count * sh / nsh;
	double reach = ft_chain_reach(&base), mass = 0;
	for (int i = 0; i < n; i++)
		mass += base.mass[i];

	struct row *rows = calloc((size_t)(last - first), sizeof *rows);
	if (!rows) {
		ft_error("design: out of memory");
		return EXIT_DATA;
	}
	rc = 0;
	for (long i = first; i < last && rc == 0; i++) {
		int p[FT_MAX_LINKS];
		double v;
		char buf[64 * FT_MAX_LINKS], num[40];
		size_t len = 0;
		ft_design_candidate(n, (int)N, i, p);
		c = base;
		for (int j = 0; j < n; j++) {
			c.length[j] = reach * p[j] / (double)N;
			if (!o->fixed)
				c.mass[j] = mass * p[j] / (double)N;
		}
		c.com_given = c.inertia_given = false;
		ft_chain_default_rods(&c);
		ft_status st = ft_design_eval(&c, o->figure, o->cols.k, (int)o->starts, (int)o->depth, &v, NULL);
		if (st) {
			ft_error("design: candidate %ld: %s", i, ft_strerror(st));
			rc = EXIT_DATA;
			break;
		}
		len += (size_t)snprintf(buf + len, sizeof buf - len, "%ld", i);
		for (int j = 0; j < n; j++) {
			cli_cols_number(num, &o->cols, c.length[j]);
			len += (size_t)snprintf(buf + len, sizeof buf - len, " %s", num);
		}
		cli_cols_number(num, &o->cols, v);
		snprintf(buf + len, sizeof buf - len, " %s", num);
		rows[i - first] = (struct row){i, strdup(buf)};
		if (!rows[i - first].text)
			rc = EXIT_DATA;
	}
	if (rc == 0) {
		const char *fig = ft_design_figure_name(o->figure);
		char *header = NULL, starts[48] = "";
		size_t hsize = 0;
		FILE *f = open_memstream(&header, &hsize);
		if (!f) {
			ft_error("design: out of memory");
			rc = EXIT_DATA;
		} else {
			fprintf(f, "# ftanalyze %s design\n", FTANALYZE_VERSION);
			cli_print_robot_header(f, &base);
			bool cells = o->figure == FT_DESIGN_AREA && ft_design_area_cells(&base, o->cols.k);
			if (o->figure == FT_DESIGN_AREA)
				snprintf(starts, sizeof starts, " (%ld optimizer starts)", o->starts);
			fprintf(f, "# design: %d links of total reach %.17g m, %s; figure %s%s, %d joint%s locked at once; "
			        "%ld candidates (%ld divisions)\n", n, reach,
			        o->fixed ? "the robot's masses" : "masses proportional to the lengths (thin rods)", fig, starts,
			        o->cols.k, o->cols.k == 1 ? "" : "s", count, N);
			if (cells)
				fprintf(f, "# area: a physical limit on joint 1 or on joint%s %d%s, so the certified lower bound "
				        "area(IN) of the failure-tolerant cells at depth %ld, for every joint's limits optimized on the "
				        "cells at depths %ld and %ld (as workspace --optimize --depth %ld; optimal as far as the search "
				        "found, not certified)\n", o->cols.k > 1 ? "s 2 to" : "", o->cols.k + 1,
				        o->cols.k > 1 ? "" : " (the base after joint 1 locks)", o->depth, o->depth - 2, o->depth - 1,
				        o->depth);
			fputs("# candidate", f);
			for (int j = 0; j < n; j++)
				fprintf(f, " l%d", j + 1);
			fprintf(f, " %s\n", fig);
			if (o->nshards)
				fprintf(f, "# shard %ld/%ld: candidates %ld to %ld\n", sh, nsh, first, last - 1);
			fclose(f);
			rc = write_table(o, header, hsize, rows, last - first, o->nshards ? NULL : fig);
		}
		free(header);
	}
	for (long i = 0; i < last - first; i++)
		free(rows[i].text);
	free(rows);
	return rc;
}

/* --merge: the shards' headers (their shard lines aside) must agree and
 * their candidates cover 0 .. count - 1 once each. */
static int design_merge(const struct opts *o, int nfiles, char **files)
{
	char *header = NULL, *line = NULL, figure[32] = "";
	size_t hsize = 0, cap = 0;
	long count = -1, seen = 0;
	struct row *rows = NULL;
	int rc = 0;

	if (nfiles < 1) {
		ft_error("--merge: give the shards' output files");
		return EXIT_USAGE;
	}
	for (int k = 0; k < nfiles && rc == 0; k++) {
		FILE *in = fopen(files[k], "r");
		char *mine = NULL;
		size_t msize = 0;
		long lineno = 0;
		bool shard = false;
		if (!in) {
			ft_error("%s: cannot open for reading", files[k]);
			rc = EXIT_DATA;
			break;
		}
		FILE *h = open_memstream(&mine, &msize);
		while (rc == 0 && getline(&line, &cap, in) > 0) {
			lineno++;
			if (line[0] == '#') {
				if (strncmp(line, "# shard ", 8) == 0) {
					shard = true;
					continue;
				}
				if (strncmp(line, "# best:", 7) == 0) {
					ft_error("%s:%ld: a whole run (it has its best line), not a shard", files[k], lineno);
					rc = EXIT_DATA;
					break;
				}
				const char *d = strstr(line, " candidates (");
				if (strncmp(line, "# design:", 9) == 0 && d) {
					const char *s = d;
					while (s > line && s[-1] != ' ')
						s--;
					long c2 = strtol(s, NULL, 10);
					if (count >= 0 && c2 != count) {
						ft_error("%s: its header differs from %s's: not a part of the same design", files[k],
						         files[0]);
						rc = EXIT_DATA;
						break;
					}
					count = c2;
					const char *fg = strstr(line, "; figure ");
					if (fg)
						sscanf(fg + 9, "%31[^, ]", figure);
				}
				fputs(line, h);
				continue;
			}
			char *end;
			long idx = strtol(line, &end, 10);
			if (end == line || *end != ' ' || idx < 0 || count < 0 || idx >= count) {
				ft_error("%s:%ld: not a candidate row of this design", files[k], lineno);
				rc = EXIT_DATA;
				break;
			}
			if (seen == 0)
				rows = calloc((size_t)count, sizeof *rows);
			if (!rows) {
				ft_error("design: out of memory");
				rc = EXIT_DATA;
				break;
			}
			if (rows[idx].text) {
				ft_error("%s:%ld: candidate %ld given twice", files[k], lineno, idx);
				rc = EXIT_DATA;
				break;
			}
			line[strcspn(line, "\n")] = 0;
			rows[idx] = (struct row){idx, strdup(line)};
			seen++;
		}
		fclose(in);
		fclose(h);
		if (rc == 0 && !shard) {
			ft_error("%s: not a shard of a design (no '# shard' line)", files[k]);
			rc = EXIT_DATA;
		}
		if (rc == 0) {
			if (!header) {
				header = mine;
				hsize = msize;
				mine = NULL;
			} else if (msize != hsize || memcmp(mine, header, hsize)) {
				ft_error("%s: its header differs from %s's: not a part of the same design", files[k], files[0]);
				rc = EXIT_DATA;
			}
		}
		free(mine);
	}
	if (rc == 0 && seen != count) {
		long missing = 0;
		while (rows && missing < count && rows[missing].text)
			missing++;
		ft_error("--merge: %ld of %ld candidates (candidate %ld is missing): give every shard", seen, count,
		         missing);
		rc = EXIT_DATA;
	}
	if (rc == 0)
		rc = write_table(o, header, hsize, rows, count, figure);
	for (long i = 0; rows && i < count; i++)
		free(rows[i].text);
	free(rows);
	free(header);
	free(line);
	return rc;
}

int cmd_design(int argc, char **argv, cli_robot *robot)
{
	static const struct option lo[] = {
		CLI_ROBOT_OPTIONS,
		{"figure", required_argument, NULL, OPT_FIGURE},
		{"divisions", required_argument, NULL, OPT_DIVISIONS},
		{"failures", required_argument, NULL, 'k'},
		{"starts", required_argument, NULL, OPT_STARTS},
		{"fixed-masses", no_argument, NULL, OPT_FIXED},
		{"depth", required_argument, NULL, OPT_DEPTH},
		{"shard", required_argument, NULL, OPT_SHARD},
		{"merge", no_argument, NULL, OPT_MERGE},
		CLI_OPT_PRECISION, CLI_OPT_OUTPUT, CLI_OPT_END,
	};
	static const cli_command cmd = {"design", ":k:P:o:h", lo, cmd_design_usage, true, NULL};
	struct opts o = {.divisions = 12, .starts = 16, .depth = 7};
	int rc;

	cli_cols_init(&o.cols, "km", 10, false);
	if ((rc = cli_options(argc, argv, &cmd, robot, take, &o, &o.cols)) != CLI_GO_ON)
		return rc;
	if (o.merge) {
		if (o.nshards) {
			ft_error("--merge joins shards: give it the files, without --shard");
			return EXIT_USAGE;
		}
		for (int i = optind; i < argc; i++)
			if (o.cols.output && cli_same_output(o.cols.output, argv[i])) {
				ft_error("-o: '%s' is also a shard to merge: write the merge elsewhere", o.cols.output);
				return EXIT_USAGE;
			}
		return design_merge(&o, argc - optind, argv + optind);
	}
	if (optind < argc) {
		ft_error("design: unexpected argument '%s' (files are for --merge)", argv[optind]);
		return EXIT_USAGE;
	}
	return design_run(&o, robot);
}
