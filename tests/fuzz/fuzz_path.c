/* libFuzzer harness: the path file reader, then every segment evaluated. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include "ftanalyze/path.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	FILE *f = size ? fmemopen((void *)data, size, "r") : NULL;
	ft_path *p;

	if (!f)
		return 0;
	if ((p = ft_path_read(f, "fuzz"))) {
		for (int i = 0; i + 1 < p->n; i++) {
			double x[2], v[2];
			if (!(p->t[i + 1] > p->t[i]))
				__builtin_trap();       /* knot times must increase */
			ft_path_on(p, ft_path_segment(p, (p->t[i] + p->t[i + 1]) / 2), p->t[i], x, v);
		}
		ft_path_free(p);
	}
	fclose(f);
	return 0;
}
