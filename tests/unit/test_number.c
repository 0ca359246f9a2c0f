/* cli_number_g, cli_number_g_room and cli_number_g_pair (each number
 * with the one checked before it) against glibc's snprintf "%.*g",
 * byte for byte, at every precision 1..17: special values, powers of ten
 * and the rounding boundaries next to them, exact ties, decimals next to
 * ties, and random bit patterns, subnormals, integers and table-like
 * magnitudes; at %.17g the text must also read back as the same double.  About 10 million
 * numbers; FT_TEST_SCALE (default 1) scales the random counts. */
#include <float.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "testutil.h"
#include "number.h"

static double scale = 1;
static long failures;

static long count(long n)
{
	long c = (long)(n * scale);

	return c > 100 ? c : 100;
}

static uint64_t rnd_state = 0x2545f4914f6cdd1d;

/* xorshift64*: fast, and the same numbers on every run */
static uint64_t rnd(void)
{
	rnd_state ^= rnd_state >> 12;
	rnd_state ^= rnd_state << 25;
	rnd_state ^= rnd_state >> 27;
	return rnd_state * 0x2545f4914f6cdd1d;
}

/* Uniform in [0, n). */
static uint64_t rnd_below(uint64_t n)
{
	return rnd() % n;
}

static double from_bits(uint64_t b)
{
	double v;

	memcpy(&v, &b, sizeof v);
	return v;
}

/* cli_number_g_pair(u, v): the bytes of snprintf " %.*g %.*g" (us and vs,
 * snprintf's "%.*g" of each, already made), nothing written before the
 * buffer nor from CLI_NUMBER_ROOM bytes past the second number's start on. */
static void check_pair(double u, const char *us, double v, const char *vs, int p)
{
	char want[128], room[1 + 2 * CLI_NUMBER_ROOM + 16];
	int n = snprintf(want, sizeof want, " %s %s", us, vs);
	size_t n0 = 1 + strlen(us);

	memset(room, 0x55, sizeof room);
	size_t len = cli_number_g_pair(room + 1, ' ', u, v, p);
	int bad = len != (size_t)n || memcmp(room + 1, want, (size_t)n) != 0 || room[0] != 0x55;
	for (size_t i = 1 + n0 + 1 + CLI_NUMBER_ROOM; i < sizeof room && !bad; i++)
		bad = room[i] != 0x55;
	if (bad && failures++ < 20)
		print_error("%a, %a at %%.%dg, cli_number_g_pair: \"%.*s\" (%zu), want \"%s\"\n", u, v, p,
		            (int)len, room + 1, len, want);
}

/* One number at one precision: the bytes and length of snprintf, nothing
 * written after the NUL, and at %.17g the same double read back; then
 * cli_number_g_room: the same bytes, nothing written before the buffer nor
 * from CLI_NUMBER_ROOM bytes on; then cli_number_g_pair, after the number
 * checked before at the same precision (any kind of number after any
 * other), whose snprintf text is kept. */
static void check(double v, int p)
{
	static double prev[18];
	static char prev_want[18][64];
	char want[64], got[40], room[1 + CLI_NUMBER_ROOM + 16];
	assert_true(p >= 1 && p <= 17);
	int n = snprintf(want, sizeof want, "%.*g", p, v);

	memset(got, 0x55, sizeof got);
	size_t len = cli_number_g(got, v, p);
	int bad = len != (size_t)n || memcmp(got, want, (size_t)n + 1) != 0;
	for (size_t i = len + 1; i < sizeof got && !bad; i++)
		bad = got[i] != 0x55;
	if (!bad && p == 17 && !isnan(v))
		bad = strtod(got, NULL) != v;
	if (bad && failures++ < 20)
		print_error("%a at %%.%dg: \"%.32s\" (%zu), want \"%s\"\n", v, p, got, len, want);
	memset(room, 0x55, sizeof room);
	len = cli_number_g_room(room + 1, v, p);
	bad = len != (size_t)n || memcmp(room + 1, want, (size_t)n + 1) != 0 || room[0] != 0x55;
	for (size_t i = 1 + CLI_NUMBER_ROOM; i < sizeof room && !bad; i++)
		bad = room[i] != 0x55;
	if (bad && failures++ < 20)
		print_error("%a at %%.%dg, cli_number_g_room: \"%.32s\" (%zu), want \"%s\"\n", v, p,
		            room + 1, len, want);
	if (!prev_want[p][0]) {         /* the first at this precision: after itself */
		prev[p] = v;
		memcpy(prev_want[p], want, sizeof want);
	}
	check_pair(prev[p], prev_want[p], v, want, p);
	prev[p] = v;
	memcpy(prev_want[p], want, sizeof want);
}

static void check_all_precisions(double v)
{
	for (int p = 1; p <= 17; p++)
		check(v, p);
}

/* v and its k neighbours either side, at every precision. */
static void check_around(double v, int k)
{
	double up = v, down = v;

	check_all_precisions(v);
	for (int i = 0; i < k; i++) {
		up = nextafter(up, INFINITY);
		down = nextafter(down, -INFINITY);
		check_all_precisions(up);
		check_all_precisions(down);
	}
}

static void test_special(void **state)
{
	const double vals[] = {
		0.0, -0.0, INFINITY, -INFINITY, NAN, -NAN, DBL_MAX, -DBL_MAX, DBL_MIN,
		-DBL_MIN, DBL_TRUE_MIN, -DBL_TRUE_MIN, nextafter(DBL_MIN, 0), 1, -1,
		0.1, 0.5, 2.5, 0.125, -0.125, 9.5, 999999.5, 9.9999999995, 1e23,
		0.0001, 0.00001, 1e15, 1e16, 1e17, 123456789012345678.0, 180, -180,
		1.0 / 3, 2.0 / 3, 0.30000000000000004, 5e-324, 1.7976931348623157e308,
		4.35, 0.15, 1e-300, 1e300, 8.5, 0.049999999999999996,
	};
	(void)state;
	failures = 0;
	for (size_t i = 0; i < sizeof vals / sizeof vals[0]; i++)
		check_around(vals[i], 3);
	/* precisions outside 1..17 go to strfromd, truncated to 31 bytes */
	const int others[] = {0, 18, 19, 25, 40, 99};
	for (size_t i = 0; i < sizeof vals / sizeof vals[0]; i++) {
		for (size_t j = 0; j < sizeof others / sizeof others[0]; j++) {
			char want[32], got[32];
			snprintf(want, sizeof want, "%.*g", others[j], vals[i]);
			size_t len = cli_number_g(got, vals[i], others[j]);
			if ((strcmp(got, want) || len != strlen(want)) && failures++ < 20)
				print_error("%a at %%.%dg: \"%s\", want \"%s\"\n", vals[i], others[j],
				            got, want);
			/* and as a pair's second number after the one before */
			char pw[2 * CLI_NUMBER_ROOM], pg[2 * CLI_NUMBER_ROOM];
			double u = vals[i ? i - 1 : 0];
			snprintf(pg, 32, "%.*g", others[j], u);
			snprintf(pw, sizeof pw, " %.31s %.31s", pg, want);
			len = cli_number_g_pair(pg, ' ', u, vals[i], others[j]);
			if ((len != strlen(pw) || memcmp(pg, pw, len)) && failures++ < 20)
				print_error("%a, %a at %%.%dg, cli_number_g_pair: \"%.*s\", want \"%s\"\n", u,
				            vals[i], others[j], (int)len, pg, pw);
		}
	}
	assert_int_equal(failures, 0);
}

/* Every power of ten a double can approach, and for every precision p the
 * boundary 99..95 (p nines) where the digits roll over to the next power:
 * the decision of the decimal exponent. */
static void test_powers_of_ten(void **state)
{
	char s[64];
	(void)state;
	failures = 0;
	for (int e = -324; e <= 308; e++) {
		snprintf(s, sizeof s, "1e%d", e);
		check_around(strtod(s, NULL), 2);
		for (int p = 1; p <= 17; p++) {
			int len = 0;
			for (int i = 0; i < p; i++)
				s[len++] = '9';
			snprintf(s + len, sizeof s - (size_t)len, "5e%d", e - p);
			double v = strtod(s, NULL), up = v, down = v;
			for (int i = 0; i < 3; i++) {
				for (int q = p - 1; q <= p + 1; q++) {
					if (q >= 1 && q <= 17) {
						check(up, q);
						check(down, q);
					}
				}
				up = nextafter(up, INFINITY);
				down = nextafter(down, -INFINITY);
			}
		}
	}
	assert_int_equal(failures, 0);
}

/* Doubles exactly half way between two p-digit decimals, which printf
 * rounds to even: w 10^t with w odd, of p + 1 digits ending in 5.  For
 * t >= 0 that is the integer (w 5^t) 2^t, when w 5^t < 2^53; for t < 0 it
 * is c / 2^-t with c = w / 5^-t odd and below 2^53, as 0.125 = 125e-3. */
static void test_halfway(void **state)
{
	const uint64_t two53 = UINT64_C(1) << 53;
	long n = count(20000);
	uint64_t p10[19] = {1};
	(void)state;
	failures = 0;
	for (int i = 1; i < 19; i++)
		p10[i] = p10[i - 1] * 10;
	for (int p = 1; p <= 17; p++) {
		for (long i = 0; i < n; i++) {
			int t = (int)rnd_below(48) - 25;             /* -25..22 */
			uint64_t f = 1, lo, hi;
			for (int j = 0; j < (t < 0 ? -t : t); j++)
				f *= 5;
			if (t >= 0) {
				/* w = 10 a + 5 in [10^p, 10^(p+1)), w f <= 2^53 */
				uint64_t wmax = two53 / f;
				lo = p10[p] / 10;
				hi = p10[p + 1] / 10;
				if (wmax < 5)
					continue;
				if (hi > (wmax - 5) / 10 + 1)
					hi = (wmax - 5) / 10 + 1;
				if (lo >= hi)
					continue;
				uint64_t w = 10 * (lo + rnd_below(hi - lo)) + 5;
				double v = ldexp((double)(w * f), t);
				check(v, p);
				check(-v, p);
			} else {
				/* c odd, c f in [10^p, 10^(p+1)), c < 2^53 */
				lo = (p10[p] + f - 1) / f;
				hi = (p10[p + 1] - 1) / f + 1;
				if (hi > two53)
					hi = two53;
				if (lo >= hi)
					continue;
				uint64_t c = (lo + rnd_below(hi - lo)) | 1;
				if (c >= hi)
					c -= 2;
				if (c < lo)
					continue;
				double v = ldexp((double)c, t);
				check(v, p);
				check(-v, p);
			}
		}
	}
	assert_int_equal(failures, 0);
}

/* The doubles nearest to decimals of p + 1 digits ending in 5 (a hair off
 * the tie), with their neighbours, over the whole exponent range. */
static void test_near_halfway(void **state)
{
	long n = count(300000);
	char s[64];
	(void)state;
	failures = 0;
	for (long i = 0; i < n; i++) {
		int p = 1 + (int)(i % 17);
		int len = 0;
		s[len++] = (char)('1' + rnd_below(9));
		for (int j = 1; j < p; j++)
			s[len++] = (char)('0' + rnd_below(10));
		snprintf(s + len, sizeof s - (size_t)len, "5e%d", (int)rnd_below(630) - 323 - p);
		double v = strtod(s, NULL);
		check(v, p);
		check(nextafter(v, INFINITY), p);
		check(nextafter(v, -INFINITY), p);
	}
	assert_int_equal(failures, 0);
}

/* Random 64-bit patterns: every exponent, NaNs and infinities included;
 * then subnormals and the smallest normals. */
static void test_random_bits(void **state)
{
	long n = count(4000000);
	(void)state;
	failures = 0;
	for (long i = 0; i < n; i++)
		check(from_bits(rnd()), 1 + (int)(i % 17));
	n = count(300000);
	for (long i = 0; i < n; i++) {
		uint64_t b = rnd() & (UINT64_C(0x8003ffffffffffff));
		check(from_bits(b >> rnd_below(53)), 1 + (int)(i % 17));
	}
	assert_int_equal(failures, 0);
}

/* Integers of every size, exact below 2^53 and rounded above. */
static void test_random_integers(void **state)
{
	long n = count(1500000);
	(void)state;
	failures = 0;
	for (long i = 0; i < n; i++) {
		uint64_t u = rnd() >> rnd_below(64);
		double v = (double)u;
		check(rnd() & 1 ? -v : v, 1 + (int)(i % 17));
	}
	assert_int_equal(failures, 0);
}

/* What the tool's tables hold: magnitudes 1e-17..1e3 of either sign, and
 * short decimals as read from input (0.35, 12.5, ...). */
static void test_random_table_values(void **state)
{
	long n = count(1500000);
	char s[32];
	(void)state;
	failures = 0;
	for (long i = 0; i < n; i++) {
		double v = pow(10, ldexp((double)(rnd() >> 11), -53) * 20 - 17);
		check(rnd() & 1 ? -v : v, 1 + (int)(i % 17));
		snprintf(s, sizeof s, "%d.%0*de%d", (int)rnd_below(1000), 1 + (int)(i % 5),
		         (int)rnd_below(100000), (int)rnd_below(8) - 4);
		check(strtod(s, NULL), 1 + (int)(rnd() % 17));
	}
	assert_int_equal(failures, 0);
}

int main(void)
{
	const char *s = getenv("FT_TEST_SCALE");
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_special),
		cmocka_unit_test(test_powers_of_ten),
		cmocka_unit_test(test_halfway),
		cmocka_unit_test(test_near_halfway),
		cmocka_unit_test(test_random_bits),
		cmocka_unit_test(test_random_integers),
		cmocka_unit_test(test_random_table_values),
	};

	if (s && *s) {
		char *end;
		double x = strtod(s, &end);
		if (*end == '\0' && x > 0)
			scale = x;
	}
	return cmocka_run_group_tests(tests, NULL, NULL);
}
