/* libFuzzer harness: the robot file reader on arbitrary bytes. */
#define _POSIX_C_SOURCE 200809L
#include <stdint.h>
#include <stdio.h>
#include "ftanalyze/io.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	ft_chain c;
	FILE *f = fmemopen((void *)data, size, "r");

	if (!size || !f) {
		if (f)
			fclose(f);
		return 0;
	}
	if (ft_robot_read(f, "fuzz", &c) == 0 && (c.n < 2 || c.n > FT_MAX_LINKS))
		__builtin_trap();       /* a chain the checks should have refused */
	fclose(f);
	return 0;
}
