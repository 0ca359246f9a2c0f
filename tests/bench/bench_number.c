/* Nanoseconds per number for cli_number_g, cli_number_g_room,
 * cli_number_g_pair (two numbers a call) and strfromd, side by side, each writing numbers one after another along a
 * line as a text sweep does, at %.10g and %.17g, on magnitudes 10^-17..10^3 (log-uniform, either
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

/* ns per number of one pass of f over v, the numbers written one after
 * another, a blank between them, into a 4 kB line begun again when full;
 * *sink defeats dead-code elimination. */
static double pass(format_fn *f, const double *v, int precision, size_t *sink)
{
	static char line[4096 + CLI_NUMBER_ROOM];
	size_t at = 0;
	double t0 = now();

	for (int i = 0; i < N; i++) {
		at += f(line + at, v[i], precision);
		line[at++] = ' ';
		if (at > 4096 - 32)
			at = 0;
	}
	*sink += at + (unsigned char)line[0];
	return (now() - t0) * 1e9 / N;
}

/* The same with cli_number_g_pair, two numbers a call (f NULL). */
static double pass_pairs(format_fn *f, const double *v, int precision, size_t *sink)
{
	static char line[4096 + 2 * CLI_NUMBER_ROOM];
	size_t at = 0;
	double t0 = now();

	(void)f;
	for (int i = 0; i < N; i += 2) {
		at += cli_number_g_pair(line + at, ' ', v[i], v[i + 1], precision);
		if (at > 4096 - 64)
			at = 0;
	}
	*sink += at + (unsigned char)line[0];
	return (now() - t0) * 1e9 / N;
}

/* Medians over RUNS passes of each of the NF functions, taking turns so
 * that a busy spell of the machine weighs on all alike. */
#define NF 4
static void compare(const double *v, int precision, double med[NF], size_t *sink)
{
	format_fn *const fn[NF] = {cli_number_g, cli_number_g_room, NULL, via_strfromd};
	double t[NF][RUNS];

	for (int run = 0; run < RUNS; run++)
		for (int k = 0; k < NF; k++)
			t[k][run] = (fn[k] ? pass : pass_pairs)(fn[k], v, precision, sink);
	for (int k = 0; k < NF; k++) {
		qsort(t[k], RUNS, sizeof t[k][0], cmp);
		med[k] = t[k][RUNS / 2];
	}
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
	printf("  %-28s %12s %17s %17s %9s %s\n", "values", "cli_number_g", "cli_number_g_room",
	       "cli_number_g_pair", "strfromd", "speed-up: g, room, pair");
	for (int set = 0; set < 2; set++) {
		for (int p = 10; p <= 17; p += 7) {
			double t[NF];
			compare(v + set * N, p, t, &sink);
			printf("  %%.%dg, %-22s %12.1f %17.1f %17.1f %9.1f %.1fx, %.1fx, %.1fx\n", p,
			       set ? "random bit patterns" : "|v| in 1e-17..1e3", t[0], t[1], t[2], t[3],
			       t[3] / t[0], t[3] / t[1], t[3] / t[2]);
		}
	}
	fprintf(stderr, "(checksum %zu)\n", sink);
	free(v);
	return 0;
}
