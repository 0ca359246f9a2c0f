/* ftanalyze measure: the measures at configurations given as arguments or
 * one per line on standard input. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include "cli.h"
#include "columns.h"
#include "ftanalyze/diag.h"
#include "ftanalyze/io.h"

void cmd_measure_usage(FILE *f)
{
	fputs("usage: ftanalyze [ROBOT OPTIONS] measure [OPTIONS] [THETA1 THETA2 ... | T1,T2,.. ...]\n\n"
	      "Print the measures at each configuration: the arguments (n angles, or one\n"
	      "comma-separated configuration per argument), else one configuration per line\n"
	      "of the input (blanks or commas between angles, '#' comments).\n\n", f);
	cli_measure_options_usage(f);
	fputs("  -i, --input FILE      read configurations from FILE (default standard input)\n"
	      "  -o, --output FILE     write to FILE, whole or not at all (default standard output)\n"
	      "  -f, --format FMT      text (default, gnuplot-ready columns) or csv\n"
	      CLI_PROVENANCE_USAGE
	      "  -h, --help            this help\n", f);
}

struct run {
	const cli_cols *cols;
	ft_eval *e;
	FILE *out;
	int n;
	char *buf;
};

/* Evaluate one configuration (angles in the user's unit) and print it.
 * Returns 0 or EXIT_DATA. */
static int evaluate(struct run *u, const double *angles, const char *where, long line)
{
	double theta[FT_MAX_LINKS], x[2];
	char sep = cli_cols_sep(u->cols);
	ft_result r;
	ft_status st;

	for (int i = 0; i < u->n; i++)
		theta[i] = ft_angle_to_rad(angles[i], u->cols->radians);
	const ft_chain *chain = ft_measure_eval_chain(u->e);
	if (ft_chain_outside(chain, theta) >= 0)
		ft_measure_mark_outside(u->e, &r);      /* not a configuration of this arm */
	else if ((st = ft_measure_eval_run(u->e, theta, &r)) != FT_OK)
		return cli_eval_failed(where, line, "", st, &r, u->n);
	ft_chain_end(chain, theta, x);
	char *p = u->buf;
	for (int i = 0; i < u->n; i++) {
		if (i)
			*p++ = sep;
		p += cli_cols_number(p, u->cols, angles[i]);
	}
	p += cli_cols_text(p, u->cols, u->e, x, &r);
	*p++ = '\n';
	fwrite(u->buf, 1, (size_t)(p - u->buf), u->out);
	return ferror(u->out) ? EXIT_DATA : 0;
}

/* Parse the fields of one configuration.  Returns 0 or -1 after a message. */
static int parse_config(char **tok, int nt, int n, double *angles, const char *where, long line)
{
	if (nt == -1)
		return ft_error_at(where, line, "empty value between commas");
	if (nt == -2 || nt != n)
		return ft_error_at(where, line, "expected %d angles, found %s%d", n,
		                   nt == -2 ? "more than " : "", nt == -2 ? n : nt);
	for (int i = 0; i < n; i++)
		if (ft_parse_number(tok[i], &angles[i]))
			return ft_error_at(where, line, "angle %d: '%s' %s", i + 1, tok[i],
			                   ft_number_problem(tok[i]));
	return 0;
}

/* The configurations of f, named where in messages, one per line. */
static int run_stream(struct run *u, FILE *f, const char *where)
{
	ft_lines in;
	char *tok[FT_MAX_LINKS];
	int rc = 0, nt;

	ft_lines_init(&in, f, where, "a text file");
	while (rc == 0 && (nt = ft_lines_next(&in, tok, u->n)) != 0) {
		double angles[FT_MAX_LINKS];
		if (nt == FT_LINES_ERROR || parse_config(tok, nt, u->n, angles, where, in.lineno))
			rc = EXIT_DATA;
		else
			rc = evaluate(u, angles, where, in.lineno);
	}
	ft_lines_free(&in);
	return rc;
}

/* Every argument is checked before anything is evaluated. */
static int parse_operands(int n, int argc, char **argv, double **angles, int *nconf)
{
	bool commas = false;

	for (int i = 0; i < argc; i++)
		commas |= strchr(argv[i], ',') != NULL;
	*nconf = commas ? argc : 1;
	if (!(*angles = malloc(sizeof(double) * n * *nconf))) {
		ft_error("out of memory");
		return EXIT_DATA;
	}
	for (int c = 0; c < *nconf; c++) {
		char *tok[FT_MAX_LINKS], buf[FT_LIST_MAX + 1], where[32];
		int nt;
		if (commas) {
			snprintf(where, sizeof where, "argument %d", c + 1);
			if (strlen(argv[c]) >= sizeof buf) {
				ft_error_at(where, 0, "longer than %zu characters", sizeof buf - 1);
				return EXIT_USAGE;
			}
			strcpy(buf, argv[c]);
			nt = ft_split_fields(buf, tok, n);
		} else {
			nt = argc > n ? -2 : argc;
			for (int i = 0; i < argc && i < n; i++)
				tok[i] = argv[i];
			snprintf(where, sizeof where, "arguments");
		}
		if (parse_config(tok, nt, n, *angles + c * n, where, 0))
			return EXIT_USAGE;
	}
	return 0;
}

struct opts {
	cli_cols cols;
	const char *input;
};

static int take(void *ctx, int opt, const char *arg)
{
	struct opts *o = ctx;

	switch (opt) {
	case 'i': o->input = arg; return 0;
	default: return cli_measure_option(&o->cols, opt, arg);
	}
}

/* The configurations' input: a file, or standard input for none or '-'.
 * 0, or EXIT_DATA after a message (a directory is refused at once). */
static int open_input(const char *input, FILE **in, const char **where)
{
	bool is_stdin = !input || strcmp(input, "-") == 0;
	struct stat st;

	if (!is_stdin)
		*where = input;
	if (!(*in = is_stdin ? stdin : fopen(input, "r")))
		return ft_error_at(*where, 0, "cannot open: %s", strerror(errno)), EXIT_DATA;
	if (fstat(fileno(*in), &st) == 0 && S_ISDIR(st.st_mode))
		return ft_error_at(*where, 0, "read error: %s", strerror(EISDIR)), EXIT_DATA;
	return 0;
}

/* The '#' lines. */
static void write_header(FILE *f, const cli_cols *cols, const ft_chain *chain, const ft_eval *e)
{
	cli_cols_provenance(f, "measure", cols, chain);
	if (cols->format == CLI_TEXT)
		fputs("# ", f);
	for (int i = 0; i < chain->n; i++)
		fprintf(f, "%stheta%d", i ? (cols->format == CLI_CSV ? "," : " ") : "", i + 1);
	cli_cols_names(f, cols, e);
	fputc('\n', f);
}

int cmd_measure(int argc, char **argv, cli_robot *robot)
{
	static const struct option lo[] = {
		CLI_ROBOT_OPTIONS,
		CLI_MEASURE_OPTIONS,
		{"input", required_argument, NULL, 'i'},
		CLI_OPT_OUTPUT, CLI_OPT_FORMAT, CLI_OPT_PROVENANCE, CLI_OPT_END,
	};
	static const cli_command cmd = {"measure", ":" CLI_MEASURE_SHORT "i:o:f:h", lo, cmd_measure_usage, true, NULL};
	struct opts o = {0};
	const char *where = "<stdin>";
	char **av = NULL;
	double *angles = NULL;
	int ac, rc = 0, nconf = 0;
	ft_chain chain;
	ft_eval *e = NULL;
	FILE *in = NULL;
	cli_out out;

	cli_cols_init(&o.cols, "km,dm,kfm,dfm", 10, false);
	if ((ac = cli_protect_numbers(argc, argv, lo, cmd.so, &av)) < 0) {
		ft_error("out of memory");
		return EXIT_DATA;
	}
	if ((rc = cli_options(ac, av, &cmd, robot, take, &o, &o.cols)) != CLI_GO_ON) {
		free(av);
		return rc;
	}
	rc = 0;
	cli_cols cols = o.cols;
	const char *input = o.input;
	if (rc || (rc = cli_load_robot(robot, &chain)) || (rc = cli_cols_check(&cols, &chain)))
		goto done;
	if (optind < ac && input) {
		ft_error("measure: --input and configurations as arguments exclude each other");
		rc = EXIT_USAGE;
		goto done;
	}
	if (optind < ac && (rc = parse_operands(chain.n, ac - optind, av + optind, &angles, &nconf)))
		goto done;
	if (!angles && (rc = open_input(input, &in, &where)))   /* before anything is written */
		goto done;
	if (!(e = cli_cols_eval(&cols, &chain))) {
		rc = EXIT_DATA;
		goto done;
	}
	struct run u = {&cols, e, NULL, chain.n, malloc(cli_cols_text_max(&cols, e) + 26 * FT_MAX_LINKS)};
	if (!u.buf || !(u.out = cli_cols_open(&out, &cols))) {
		free(u.buf);
		rc = EXIT_DATA;
		goto done;
	}
	if (cols.header)
		write_header(u.out, &cols, &chain, e);
	if (angles)
		for (int c = 0; c < nconf && rc == 0; c++)
			rc = evaluate(&u, angles + c * chain.n, nconf > 1 ? "argument" : "arguments", 0);
	else
		rc = run_stream(&u, in, where);
	rc = cli_out_close(&out, rc);
	free(u.buf);
done:
	if (in && in != stdin)
		fclose(in);
	ft_measure_eval_free(e);
	free(angles);
	free(av);
	return rc;
}
