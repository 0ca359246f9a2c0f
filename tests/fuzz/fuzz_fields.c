/* libFuzzer harness: configuration lines and option values: field
 * splitting, numbers and lists, as measure and the option parsers use them. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "ftanalyze/io.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	char *s = malloc(size + 1), *copy = malloc(size + 1), *tok[FT_MAX_LINKS];
	double v[FT_MAX_LINKS + 1];

	if (!s || !copy)
		goto out;
	memcpy(s, data, size);
	s[size] = '\0';
	memcpy(copy, s, size + 1);
	int n = ft_split_fields(copy, tok, FT_MAX_LINKS);
	for (int i = 0; i < n; i++) {
		double x;
		if (ft_parse_number(tok[i], &x) == 0 && !isfinite(x))
			__builtin_trap();       /* only finite numbers are accepted */
	}
	if (size < 4000 && ft_parse_list(s, v, FT_MAX_LINKS + 1, "fuzz") > FT_MAX_LINKS + 1)
		__builtin_trap();
out:
	free(s);
	free(copy);
	return 0;
}
