/* libFuzzer harness: the inverse table reader and its interpolation. */
#define _POSIX_C_SOURCE 200809L
#include <stdint.h>
#include <stdio.h>
#include "ftanalyze/inverse.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	FILE *f = size ? fmemopen((void *)data, size, "r") : NULL;
	ft_inverse *inv;

	if (!f)
		return 0;
	if ((inv = ft_inverse_read(f, "fuzz"))) {
		double lo, hi, a, b;
		ft_inverse_range(inv, &lo, &hi);
		for (int i = 0; i <= 8; i++)
			ft_inverse_eval(inv, lo + (hi - lo) * i / 8, &a, &b);
		ft_inverse_free(inv);
	}
	fclose(f);
	return 0;
}
