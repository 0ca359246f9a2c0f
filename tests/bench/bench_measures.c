/* Configurations per second for km, dm, kfm and dfm together on the paper's
 * arm, over the 721 x 721 grid of 0.5 degrees, output discarded: the fast
 * path and the LAPACK path, on one thread and on every processor.  Prints
 * figures; asserts nothing (scripts/bench, meson test --benchmark). */
#include <stdio.h>
#include <time.h>
#ifdef _OPENMP
#include <omp.h>
#endif
#include "ftanalyze/io.h"
#include "ftanalyze/measure.h"

#define N 721

static double now(void)
{
	struct timespec t;

	clock_gettime(CLOCK_MONOTONIC, &t);
	return t.tv_sec + 1e-9 * t.tv_nsec;
}

/* Seconds for one pass over the grid on the given threads; *sink defeats
 * dead-code elimination.  path 0: one configuration at a time on the fast
 * path, 1: the same on the LAPACK path, 2: the row kernel. */
static double pass(const ft_chain *c, int path, int threads, double *sink)
{
	bool lapack = path == 1;
	const unsigned want = 1u << FT_KM | 1u << FT_DM | 1u << FT_KFM | 1u << FT_DFM;
	double t0 = now(), total = 0;

#pragma omp parallel num_threads(threads) reduction(+ : total)
	{
		ft_eval *e = NULL;
		ft_measure_eval_create(c, 1, want, &e);
		ft_result r;
		ft_measure_eval_set_lapack(e, lapack);
		double t[N], v[N * FT_NMEASURES];
		for (int j = 0; j < N; j++)
			t[j] = (-180 + 0.5 * j) * 0.017453292519943295;
#pragma omp for schedule(static, 8)
		for (int i = 0; i < N; i++) {
			if (path == 2) {
				double th[3] = {0, (-180 + 0.5 * i) * 0.017453292519943295, 0};
				long done;
				ft_measure_eval_row(e, th, 2, t, N, v, &done, &r);
				for (int j = 0; j < N; j++)
					total += v[j * FT_NMEASURES + FT_KM] + v[j * FT_NMEASURES + FT_DM] +
					         v[j * FT_NMEASURES + FT_KFM] + v[j * FT_NMEASURES + FT_DFM];
				continue;
			}
			for (int j = 0; j < N; j++) {
				double th[3] = {0, (-180 + 0.5 * i) * 0.017453292519943295,
				                (-180 + 0.5 * j) * 0.017453292519943295};
				ft_measure_eval_run(e, th, &r);
				total += r.value[FT_KM] + r.value[FT_DM] + r.value[FT_KFM] + r.value[FT_DFM];
			}
		}
		ft_measure_eval_free(e);
	}
	*sink += total;
	return now() - t0;
}

int main(void)
{
	ft_chain c;
	double sink = 0;
	int procs = 1;

#ifdef _OPENMP
	procs = omp_get_num_procs();
#endif
	if (ft_robot_preset("paper", &c))
		return 1;
	printf("measures: km, dm, kfm, dfm of the paper's arm on %d x %d configurations\n", N, N);
	static const char *name[] = {"fast path", "LAPACK path", "row kernel"};
	for (int path = 0; path <= 2; path++) {
		for (int threads = 1; threads <= procs; threads = threads == procs ? procs + 1 : procs) {
			double best = 1e30;
			for (int rep = 0; rep < 3; rep++) {
				double t = pass(&c, path, threads, &sink);
				best = t < best ? t : best;
			}
			printf("  %-12s %d thread%s  %10.0f configurations/s  (%.3f s, best of 3)\n",
			       name[path], threads, threads == 1 ? " " : "s",
			       (double)N * N / best, best);
		}
	}
	fprintf(stderr, "(checksum %.6g)\n", sink);
	return 0;
}
