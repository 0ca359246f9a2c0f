/* ftanalyze measure: the measures at configurations given as arguments or
 * one per line on standard input. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"
#include "ftanalyze/diag.h"
#include "ftanalyze/io.h"
#include "ftanalyze/measure.h"

void cmd_measure_usage(FILE *f)
{
	fputs("usage: ftanalyze [ROBOT OPTIONS] measure [OPTIONS] [THETA1 THETA2 ... | T1,T2,.. ...]\n\n"
	      "Print the measures at each configuration: the arguments (n angles, or one\n"
	      "comma-separated configuration per argument), else one configuration per line\n"
	      "of the input (blanks or commas between angles, '#' comments).\n\n"
	      "  -m, --measures LIST   measures to print (default km,dm,kfm,dfm; 'all' for every one):\n", f);
	for (int i = 0; i < FT_NMEASURES; i++)
		fprintf(f, "                          %-7s %s\n", ft_measure_name(i), ft_measure_title(i));
	fputs("  -k, --failures K      K joints locked at once for kfm and dfm (default 1)\n"
	      "  -p, --per-failure     also each locked subset's value and the worst subset\n"
	      "  -e, --end-effector    also the end-effector position x, y and radius r (m)\n"
	      "  -r, --radians         angles in radians (default degrees)\n"
	      "      --lapack          LAPACK (dgesvd, dpotrf) for every matrix instead of the fast path\n"
	      "  -i, --input FILE      read configurations from FILE (default standard input)\n"
	      "  -f, --format FMT      text (default, gnuplot-ready columns) or csv\n"
	      "  -P, --precision N     significant digits, 1 to 17 (default 10)\n"
	      "      --no-header       omit the '#' header lines (and the csv column names)\n"
	      "  -h, --help            this help\n", f);
}

struct opts {
	int measure[FT_NMEASURES], nmeasures;
	unsigned want;
	int k, precision;
	bool per_failure, radians, csv, header, end, lapack;
	const char *input;
};

static int parse_measures(const char *list, struct opts *o)
{
	char buf[256], *tok[FT_NMEASURES + 1];
	int n;

	snprintf(buf, sizeof buf, "%s", list);
	n = ft_split_fields(buf, tok, FT_NMEASURES + 1);
	if (n <= 0 || n > FT_NMEASURES)
		return ft_error("--measures: '%s' is not a list of measures", list);
	o->nmeasures = 0;
	o->want = 0;
	for (int i = 0; i < n; i++) {
		if (strcmp(tok[i], "all") == 0 && n == 1) {
			for (int m = 0; m < FT_NMEASURES; m++)
				o->measure[o->nmeasures++] = m;
			o->want = (1u << FT_NMEASURES) - 1;
			return 0;
		}
		int m = ft_measure_lookup(tok[i]);
		if (m < 0)
			return ft_error("--measures: unknown measure '%s' (km, dm, kfm, dfm, manip, "
			                "dmanip, cond, dcond or all)", tok[i]);
		if (o->want & 1u << m)
			return ft_error("--measures: '%s' given twice", tok[i]);
		o->want |= 1u << m;
		o->measure[o->nmeasures++] = m;
	}
	return 0;
}

/* Column name of subset s of a fault measure: kfm_2, or kfm_1_3 for k = 2. */
static void subset_name(FILE *out, const char *measure, const ft_eval *e, int s, int k)
{
	const int *j = ft_eval_subset(e, s);

	fputs(measure, out);
	for (int i = 0; i < k; i++)
		fprintf(out, "_%d", j[i] + 1);
}

static void print_header(FILE *out, const struct opts *o, const ft_chain *c, const ft_eval *e)
{
	char sep = o->csv ? ',' : ' ';

	if (!o->header)
		return;
	fprintf(out, "# ftanalyze %s measure\n", FTANALYZE_VERSION);
	cli_print_robot_header(out, c);
	fprintf(out, "# angles in %s; %d joint%s locked at once for fault-tolerance measures; %s\n",
	        o->radians ? "radians" : "degrees", o->k, o->k == 1 ? "" : "s",
	        o->lapack ? "LAPACK path" : "fast path");
	if (!o->csv)
		fputs("# ", out);
	for (int i = 0; i < c->n; i++)
		fprintf(out, "%stheta%d", i ? (o->csv ? "," : " ") : "", i + 1);
	if (o->end)
		fprintf(out, "%cx%cy%cr", sep, sep, sep);
	for (int i = 0; i < o->nmeasures; i++) {
		int m = o->measure[i];
		fprintf(out, "%c%s", sep, ft_measure_name(m));
		if (o->per_failure && ft_measure_fault(m)) {
			for (int s = 0; s < ft_eval_nsubsets(e); s++) {
				fputc(sep, out);
				subset_name(out, ft_measure_name(m), e, s, o->k);
			}
			fprintf(out, "%c%s_worst", sep, ft_measure_name(m));
		}
	}
	fputc('\n', out);
}

static void print_row(FILE *out, const struct opts *o, const ft_eval *e, int n,
                      const double *angles, const double *x, const ft_result *r)
{
	char sep = o->csv ? ',' : ' ';
	int p = o->precision;

	for (int i = 0; i < n; i++) {
		if (i)
			fputc(sep, out);
		fprintf(out, "%.*g", p, angles[i]);
	}
	if (o->end)
		fprintf(out, "%c%.*g%c%.*g%c%.*g", sep, p, x[0], sep, p, x[1], sep, p, hypot(x[0], x[1]));
	for (int i = 0; i < o->nmeasures; i++) {
		int m = o->measure[i];
		fprintf(out, "%c%.*g", sep, p, r->value[m]);
		if (o->per_failure && ft_measure_fault(m)) {
			const double *each = m == FT_KFM ? r->kfm_each : r->dfm_each;
			int worst = m == FT_KFM ? r->kfm_worst : r->dfm_worst;
			const int *j = ft_eval_subset(e, worst);
			for (int s = 0; s < ft_eval_nsubsets(e); s++)
				fprintf(out, "%c%.*g", sep, p, each[s]);
			fputc(sep, out);
			for (int q = 0; q < o->k; q++)
				fprintf(out, q ? "+%d" : "%d", j[q] + 1);
		}
	}
	fputc('\n', out);
}

/* Evaluate one configuration (angles in the user's unit) and print it.
 * where/line locate it in messages.  Returns 0 or EXIT_DATA. */
static int evaluate(ft_eval *e, const struct opts *o, int n, const double *angles,
                    const char *where, long line)
{
	double theta[FT_MAX_LINKS], x[2];
	ft_result r;
	ft_status st;

	for (int i = 0; i < n; i++)
		theta[i] = o->radians ? angles[i] : angles[i] * (FT_PI / 180);
	st = ft_eval_run(e, theta, &r);
	if (st == FT_EINERTIA) {
		char links[32];
		snprintf(links, sizeof links, r.bad_joint < n ? "links %d to %d" : "link %d",
		         r.bad_joint, n);
		ft_error_at(where, line, "inertia matrix not positive definite at this configuration "
		            "(leading minor of joint %d): check the masses and inertias of %s",
		            r.bad_joint, links);
		return EXIT_DATA;
	}
	if (st != FT_OK) {
		ft_error_at(where, line, "singular value decomposition failed to converge");
		return EXIT_DATA;
	}
	ft_chain_end(ft_eval_chain(e), theta, x);
	print_row(stdout, o, e, n, angles, x, &r);
	if (ferror(stdout))
		return cli_finish_stdout();
	return 0;
}

/* Parse the fields of one configuration.  Returns 0 or -1 after a message. */
static int parse_config(char **tok, int nt, int n, double *angles, const char *where, long line)
{
	if (nt == -1)
		return ft_error_at(where, line, "empty field between commas");
	if (nt == -2 || nt != n)
		return ft_error_at(where, line, "expected %d angles, found %s%d", n,
		                   nt == -2 ? "more than " : "", nt == -2 ? n : nt);
	for (int i = 0; i < n; i++)
		if (ft_parse_number(tok[i], &angles[i]))
			return ft_error_at(where, line, "angle %d: '%s' is not a finite number", i + 1, tok[i]);
	return 0;
}

static int run_stream(ft_eval *e, const struct opts *o, int n)
{
	bool is_stdin = !o->input || strcmp(o->input, "-") == 0;
	const char *where = is_stdin ? "<stdin>" : o->input;
	FILE *f = is_stdin ? stdin : fopen(o->input, "r");
	char *line = NULL, *tok[FT_MAX_LINKS];
	size_t cap = 0;
	ssize_t len;
	long lineno = 0;
	int rc = 0;

	if (!f) {
		ft_error_at(where, 0, "cannot open: %s", strerror(errno));
		return EXIT_DATA;
	}
	errno = 0;
	while (rc == 0 && (len = getline(&line, &cap, f)) != -1) {
		double angles[FT_MAX_LINKS];
		char *hash;
		int nt;

		lineno++;
		if (strlen(line) != (size_t)len) {
			ft_error_at(where, lineno, "NUL byte in line: not a text file");
			rc = EXIT_DATA;
			break;
		}
		if ((hash = strchr(line, '#')))
			*hash = '\0';
		nt = ft_split_fields(line, tok, n);
		if (nt == 0)
			continue;
		if (parse_config(tok, nt, n, angles, where, lineno))
			rc = EXIT_DATA;
		else
			rc = evaluate(e, o, n, angles, where, lineno);
	}
	if (rc == 0 && ferror(f)) {
		ft_error_at(where, 0, "read error: %s", strerror(errno));
		rc = EXIT_DATA;
	}
	free(line);
	if (!is_stdin)
		fclose(f);
	return rc;
}

static int run_operands(ft_eval *e, const struct opts *o, int n, int argc, char **argv)
{
	bool commas = false;
	int nconf, rc = 0;
	double *angles;

	for (int i = 0; i < argc; i++)
		commas |= strchr(argv[i], ',') != NULL;
	nconf = commas ? argc : 1;
	angles = malloc(sizeof(double) * n * nconf);
	if (!angles) {
		ft_error("out of memory");
		return EXIT_DATA;
	}
	/* Every argument is checked before anything is printed. */
	for (int c = 0; c < nconf && rc == 0; c++) {
		char *tok[FT_MAX_LINKS], buf[4096], where[32];
		int nt;
		if (commas) {
			snprintf(buf, sizeof buf, "%s", argv[c]);
			nt = ft_split_fields(buf, tok, n);
			snprintf(where, sizeof where, "argument %d", c + 1);
		} else {
			nt = argc > n ? -2 : argc;
			for (int i = 0; i < argc && i < n; i++)
				tok[i] = argv[i];
			snprintf(where, sizeof where, "arguments");
		}
		if (parse_config(tok, nt, n, angles + c * n, where, 0))
			rc = EXIT_USAGE;
	}
	for (int c = 0; c < nconf && rc == 0; c++)
		rc = evaluate(e, o, n, angles + c * n, commas ? "argument" : "arguments", 0);
	free(angles);
	return rc;
}

int cmd_measure(int argc, char **argv, cli_robot *robot)
{
	static const char so[] = ":m:k:peri:f:P:h";
	static const struct option lo[] = {
		CLI_ROBOT_OPTIONS,
		{"measures", required_argument, NULL, 'm'},
		{"failures", required_argument, NULL, 'k'},
		{"per-failure", no_argument, NULL, 'p'},
		{"end-effector", no_argument, NULL, 'e'},
		{"radians", no_argument, NULL, 'r'},
		{"input", required_argument, NULL, 'i'},
		{"format", required_argument, NULL, 'f'},
		{"precision", required_argument, NULL, 'P'},
		{"no-header", no_argument, NULL, 'H'},
		{"lapack", no_argument, NULL, 'L'},
		{"help", no_argument, NULL, 'h'},
		{NULL, 0, NULL, 0},
	};
	struct opts o = {.k = 1, .precision = 10, .header = true};
	char **av;
	int ac, opt, rc;
	long v;
	ft_chain chain;
	ft_eval *e;

	parse_measures("km,dm,kfm,dfm", &o);
	if ((ac = cli_protect_numbers(argc, argv, lo, so, &av)) < 0) {
		ft_error("out of memory");
		return EXIT_DATA;
	}
	rc = 0;
	while (rc == 0 && (opt = getopt_long(ac, av, so, lo, NULL)) != -1) {
		if (cli_robot_option(robot, opt, optarg))
			continue;
		switch (opt) {
		case 'm':
			rc = parse_measures(optarg, &o) ? EXIT_USAGE : 0;
			break;
		case 'k':
			rc = cli_parse_int("--failures", optarg, 1, FT_MAX_LINKS - 2, &v) ? EXIT_USAGE : 0;
			o.k = (int)v;
			break;
		case 'p': o.per_failure = true; break;
		case 'e': o.end = true; break;
		case 'r': o.radians = true; break;
		case 'i': o.input = optarg; break;
		case 'H': o.header = false; break;
		case 'L': o.lapack = true; break;
		case 'f':
			if (strcmp(optarg, "csv") == 0 || strcmp(optarg, "text") == 0) {
				o.csv = optarg[0] == 'c';
			} else {
				ft_error("--format: unknown format '%s' (text or csv)", optarg);
				rc = EXIT_USAGE;
			}
			break;
		case 'P':
			rc = cli_parse_int("--precision", optarg, 1, 17, &v) ? EXIT_USAGE : 0;
			o.precision = (int)v;
			break;
		case 'h':
			cmd_measure_usage(stdout);
			free(av);
			return cli_finish_stdout();
		default:
			rc = cli_bad_option("measure", opt, av);
		}
	}
	if (rc || (rc = cli_load_robot(robot, &chain))) {
		free(av);
		return rc;
	}
	if ((o.want & (1u << FT_KFM | 1u << FT_DFM)) && o.k > chain.n - 2) {
		if (chain.n == 2)
			ft_error("kfm and dfm need a redundant arm of 3 or more joints; this robot has 2 "
			         "(--measures km,dm,manip,dmanip,cond,dcond work)");
		else
			ft_error("--failures: %d locked joints leave fewer than 2 of the %d joints "
			         "(at most %d for this robot)", o.k, chain.n, chain.n - 2);
		free(av);
		return EXIT_USAGE;
	}
	if ((o.want & (1u << FT_KFM | 1u << FT_DFM)) && ft_subset_count(chain.n, o.k) < 0) {
		ft_error("--failures: C(%d, %d) locked-joint subsets exceed the limit of %ld",
		         chain.n, o.k, FT_MAX_SUBSETS);
		free(av);
		return EXIT_USAGE;
	}
	for (int i = 0; i < o.nmeasures; i++) {
		int last = ft_chain_last_massive(&chain);
		if (ft_measure_dynamic(o.measure[i]) && last < chain.n - 1) {
			ft_error_at(chain.name, 0, "link %d has neither mass nor inertia, so the inertia "
			            "matrix is singular and %s is undefined", chain.n, ft_measure_name(o.measure[i]));
			free(av);
			return EXIT_DATA;
		}
	}
	if (!(e = ft_eval_alloc(&chain, o.k, o.want))) {
		ft_error("out of memory");
		free(av);
		return EXIT_DATA;
	}
	ft_eval_set_lapack(e, o.lapack);
	print_header(stdout, &o, &chain, e);
	if (optind < ac)
		rc = run_operands(e, &o, chain.n, ac - optind, av + optind);
	else
		rc = run_stream(e, &o, chain.n);
	ft_eval_free(e);
	free(av);
	if (rc == 0)
		rc = cli_finish_stdout();
	return rc;
}
