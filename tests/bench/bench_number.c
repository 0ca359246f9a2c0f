/* Nanoseconds per number for cli_number_g and for strfromd, side by side,
 * at %.10g and %.17g, on magnitudes 10^-17..10^3 (log-uniform, either
 * sign) and on random finite bit patterns; the median of 9 passes over
 * 2^20 values.  Prints figures; asserts nothing (meson test --benchmark). */
#define _POSIX_C_SOURCE 200809L
#define __STDC_WANT_IEC_60559_BFP_EXT__ 1
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "number.h"

#define N (1 << 20)
#define RUNS 9

typedef size_t format_fn(char *buf, double v, int precision);

static size_t via_strfromd(char *buf, double v, int precision)
{
	char fmt[8] = {'%', '.', (char)('0' + precision / 10), (char)('0' + precision % 10), 'g'};

	return (size_t)strfromd(buf, 32, fmt, v);
}

static double now(void)
{
	struct timespec t;

	clock_gettime(CLOCK_MONOTONIC, &t);
	return t.tv_sec + 1e-9 * t.tv_nsec;
}

static uint64_t xorshift(uint64_t *s)
{
	*s ^= *s << 13;
	*s ^= *s >> 7;
	*s ^= *s << 17;
	return *s;
}

static int cmp(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return (x > y) - (x < y);
}

/* ns per number of one pass of f over v; *sink defeats dead-code
 * elimination. */
static double pass(format_fn *f, const double *v, int precision, size_t *sink)
{
	char buf[32];
	double t0 = now();

	for (int i = 0; i < N; i++)
		*sink += f(buf, v[i], precision) + (unsigned char)buf[0];
	return (now() - t0) * 1e9 / N;
}

/* Medians over RUNS passes of each, the two alternating so that a busy
 * spell of the machine weighs on both alike. */
static void compare(const double *v, int precision, double *a, double *b, size_t *sink)
{
	double ta[RUNS], tb[RUNS];

	for (int run = 0; run < RUNS; run++) {
		ta[run] = pass(cli_number_g, v, precision, sink);
		tb[run] = pass(via_strfromd, v, precision, sink);
	}
	qsort(ta, RUNS, sizeof ta[0], cmp);
	qsort(tb, RUNS, sizeof tb[0], cmp);
	*a = ta[RUNS / 2];
	*b = tb[RUNS / 2];
}

int main(void)
{
	double *v = malloc(2 * N * sizeof *v);
	uint64_t s = 0x9e3779b97f4a7c15;
	size_t sink = 0;

	if (!v)
		return 1;
	for (int i = 0; i < N; i++) {
		uint64_t u = xorshift(&s);
		v[i] = ldexp((double)(u >> 11), -53) * 20 - 17;
		v[i] = (u & 1 ? -1 : 1) * pow(10, v[i]);
	}
	for (int i = 0; i < N; i++) {
		double *w = v + N + i;
		do {
			uint64_t u = xorshift(&s);
			memcpy(w, &u, sizeof *w);
		} while (!isfinite(*w));
	}
	printf("ns per number, median of %d passes over %d values\n", RUNS, N);
	printf("  %-34s %12s %10s %8s\n", "values", "cli_number_g", "strfromd", "speed-up");
	for (int set = 0; set < 2; set++) {
		for (int p = 10; p <= 17; p += 7) {
			double a, b;
			compare(v + set * N, p, &a, &b, &sink);
			printf("  %%.%dg, %-28s %12.1f %10.1f %7.1fx\n", p,
			       set ? "random bit patterns" : "|v| in 1e-17..1e3", a, b, b / a);
		}
	}
	fprintf(stderr, "(checksum %zu)\n", sink);
	free(v);
	return 0;
}
