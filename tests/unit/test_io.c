/* Number parsing, field splitting and the robot file format. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <string.h>
#include "testutil.h"
#include "ftanalyze/io.h"

static void test_numbers_accepted(void **state)
{
	static const struct { const char *s; double v; } ok[] = {
		{"1", 1}, {"-2.5e-3", -2.5e-3}, {"+7", 7}, {".5", 0.5}, {"1/3", 1.0 / 3},
		{"-1/8", -0.125}, {"2/0.5", 4}, {"1e-300", 1e-300}, {"0", 0},
		{"0.1", 0.1}, {"180", 180},
		/* the smallest normal doubles, and zeros that do not underflow */
		{"0x1p-1022", 0x1p-1022}, {"-2.2250738585072014e-308", -0x1p-1022},
		{"1e-300/1e7", 1e-300 / 1e7}, {"0/1e300", 0}, {"0e-400", 0}, {"-0", 0},
	};
	(void)state;
	for (size_t i = 0; i < sizeof ok / sizeof ok[0]; i++) {
		double v = -99;
		assert_int_equal(ft_parse_number(ok[i].s, &v), 0);
		/* exact: a fraction is one correctly rounded division */
		assert_true(v == ok[i].v);
	}
}

static void test_numbers_refused(void **state)
{
	static const char *bad[] = {
		"", " 1", "1 ", "1.2.3", "1e", "abc", "1x", "nan", "NaN", "-nan", "inf",
		"-inf", "infinity", "1e400", "-1e400", "1/0", "1/", "/3", "1//2",
		"1/2/3", "0/0", "1,5", "--1", "1e+", "0x", "1/nan", "1e300/1e-300", "\v1",
	};
	(void)state;
	for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
		double v;
		if (ft_parse_number(bad[i], &v) != -1) {
			print_error("accepted '%s' as %g\n", bad[i], v);
			fail();
		}
	}
}

/* One rule for tiny numbers: a nonzero number below DBL_MIN, whether
 * decimal or hexadecimal, exact or rounded, a fraction's term or its value,
 * subnormal or underflowing to 0, is FT_NUMBER_TINY; and it is said so. */
static void test_numbers_tiny(void **state)
{
	static const char *tiny[] = {
		"1e-308", "-1e-308", "1e-310", "4.9e-324", "0x1p-1074", "-0x1p-1023",
		"0x0.0000000000001p-1022", "1e-400", "-1e-400", "2e-324", "1e-300/1e300",
		"1e-300/1e10", "-1e-200/1e200", "1e-310/1", "1/1e-310", "1/1e-400",
	};
	(void)state;
	for (size_t i = 0; i < sizeof tiny / sizeof tiny[0]; i++) {
		double v;
		if (ft_parse_number(tiny[i], &v) != FT_NUMBER_TINY) {
			print_error("'%s' not refused as too small\n", tiny[i]);
			fail();
		}
		assert_string_equal(ft_number_problem(tiny[i]), "is too small (subnormal: below 2.2e-308)");
	}
	assert_string_equal(ft_number_problem("nan"), "is not a finite number");
	/* 127 characters are a number, 128 too long, in a fraction too */
	char tok[300];
	double v;
	memset(tok, '0', 126);
	strcpy(tok + 126, "1");
	assert_int_equal(ft_parse_number(tok, &v), 0);
	assert_true(v == 1);
	memset(tok, '0', 127);
	strcpy(tok + 127, "1");
	assert_int_equal(ft_parse_number(tok, &v), FT_NUMBER_LONG);
	assert_string_equal(ft_number_problem(tok), "is longer than 127 characters");
	strcpy(tok, "1/");
	memset(tok + 2, '0', 127);
	strcpy(tok + 129, "3");
	assert_int_equal(ft_parse_number(tok, &v), FT_NUMBER_LONG);
	assert_string_equal(ft_number_problem("1e999"), "is not a finite number");
}

static void test_split(void **state)
{
	static const struct { const char *s; int n; } cases[] = {
		{"1 2 3", 3}, {"1,2,3", 3}, {"1, 2 ,3", 3}, {" 1\t2\r\n", 2}, {"", 0},
		{"  \n", 0}, {"1,,2", -1}, {",1", -1}, {"1,", -1}, {"1 , , 2", -1},
		{"1 2 3 4 5", -2}, {"1,2,3,4", -2},
	};
	(void)state;
	for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		char buf[64], *tok[3];
		strcpy(buf, cases[i].s);
		int n = ft_split_fields(buf, tok, 3);
		if (n != cases[i].n) {
			print_error("'%s': %d fields, expected %d\n", cases[i].s, n, cases[i].n);
			fail();
		}
	}
	char buf[] = "10, -20\t30.5";
	char *tok[3];
	assert_int_equal(ft_split_fields(buf, tok, 3), 3);
	assert_string_equal(tok[0], "10");
	assert_string_equal(tok[1], "-20");
	assert_string_equal(tok[2], "30.5");
}

static int read_text(const char *text, ft_chain *c)
{
	FILE *f = fmemopen((void *)text, strlen(text), "r");
	int rc = ft_robot_read(f, "test.robot", c);
	fclose(f);
	return rc;
}

static void test_robot_defaults(void **state)
{
	ft_chain c;
	(void)state;
	assert_int_equal(read_text("# a comment\n\nname x\nlength 1 2, 3 # trailing\nmass 1/3 1/3 1/3\n", &c), 0);
	assert_int_equal(c.n, 3);
	assert_string_equal(c.name, "x");
	assert_true(c.mass[1] == 1.0 / 3);
	assert_true(c.length[2] == 3);
	/* thin uniform rods: com at l/2, I = m l^2 / 12 */
	assert_true(c.com[1] == 1);
	assert_close(c.inertia[1], (1.0 / 3) * 4 / 12, 1e-17);
}

static void test_robot_explicit(void **state)
{
	ft_chain c;
	(void)state;
	assert_int_equal(read_text("length 1 1\nmass 2 0\ncom 0.25 -0.5\ninertia 0.1 0.2\n", &c), 0);
	assert_true(c.com[0] == 0.25 && c.com[1] == -0.5);
	assert_true(c.inertia[0] == 0.1 && c.inertia[1] == 0.2);
	assert_int_equal(ft_chain_last_massive(&c), 1);
}

static void test_robot_roundtrip(void **state)
{
	ft_chain a, b;
	char buf[4096];
	(void)state;
	assert_int_equal(ft_robot_preset("paper-heavy", &a), 0);
	FILE *f = fmemopen(buf, sizeof buf, "w");
	ft_robot_write(f, &a);
	fclose(f);
	assert_int_equal(read_text(buf, &b), 0);
	for (int i = 0; i < a.n; i++) {
		assert_true(a.length[i] == b.length[i] && a.mass[i] == b.mass[i]);
		assert_true(a.com[i] == b.com[i] && a.inertia[i] == b.inertia[i]);
	}
}

/* Joint limits: parsed in degrees into radians, '-' for none, refused
 * when not lo < hi within +-360 and less than a turn apart; the within
 * test modulo a turn, against angles shifted by whole turns; written and
 * read back. */
static void test_robot_limits(void **state)
{
	ft_chain c, d;
	char buf[4096];
	(void)state;
	assert_int_equal(read_text("length 1 1 1\nmass 1 1 1\nlimits - -90:90 10:350\n", &c), 0);
	assert_false(c.limited[0]);
	assert_true(c.limited[1] && c.lo[1] == -90 * (PI / 180) && c.hi[1] == 90 * (PI / 180));
	assert_true(ft_chain_limited(&c));
	for (int turn = -3; turn <= 3; turn++) {
		double w = 2 * PI * turn;
		assert_true(ft_chain_joint_within(&c, 0, 1e6 + w));
		assert_true(ft_chain_joint_within(&c, 1, 0.5 + w));
		assert_true(ft_chain_joint_within(&c, 1, -89.9 * DEG + w));
		assert_false(ft_chain_joint_within(&c, 1, 90.1 * DEG + w));
		assert_false(ft_chain_joint_within(&c, 1, 180 * DEG + w));
		assert_false(ft_chain_joint_within(&c, 2, 5 * DEG + w));      /* the 20-degree gap about 0 */
		assert_true(ft_chain_joint_within(&c, 2, 180 * DEG + w));
	}
	assert_false(ft_chain_joint_within(&c, 1, NAN));
	double th[3] = {3, 0.2, 4}, out[3] = {3, 2, 4};
	assert_int_equal(ft_chain_outside(&c, th), -1);
	assert_int_equal(ft_chain_outside(&c, out), 1);
	FILE *f = fmemopen(buf, sizeof buf, "w");
	assert_int_equal(ft_robot_write(f, &c), FT_OK);
	fclose(f);
	assert_int_equal(read_text(buf, &d), 0);
	for (int i = 0; i < 3; i++) {
		assert_true(c.limited[i] == d.limited[i]);
		if (c.limited[i]) {
			assert_close(d.lo[i], c.lo[i], 1e-15);
			assert_close(d.hi[i], c.hi[i], 1e-15);
		}
	}
	const char *bad[] = {
		"length 1 1\nmass 1 1\nlimits 90:-90 -\n",          /* lo above hi */
		"length 1 1\nmass 1 1\nlimits -180:180 -\n",        /* a whole turn */
		"length 1 1\nmass 1 1\nlimits -400:0 -\n",          /* beyond -360 */
		"length 1 1\nmass 1 1\nlimits 0:x -\n",             /* not a number */
		"length 1 1\nmass 1 1\nlimits 0:10:20 -\n",         /* three parts */
		"length 1 1\nmass 1 1\nlimits 0 -\n",               /* no colon */
		"length 1 1\nmass 1 1\nlimits -\n",                 /* one value for two joints */
		"length 1 1\nmass 1 1\nlimits nan:1 -\n",           /* not finite */
	};
	for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++)
		assert_int_not_equal(read_text(bad[i], &d), 0);
}

static void test_presets(void **state)
{
	ft_chain c;
	(void)state;
	assert_int_equal(ft_robot_preset("paper", &c), 0);
	assert_int_equal(c.n, 3);
	for (int i = 0; i < 3; i++)
		assert_true(c.length[i] == 1 && c.mass[i] == 1.0 / 3);
	assert_int_equal(ft_robot_preset("paper-heavy", &c), 0);
	assert_true(c.mass[0] == 0.8 && c.mass[1] == 0.1 && c.mass[2] == 0.1);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_numbers_accepted),
		cmocka_unit_test(test_numbers_refused),
		cmocka_unit_test(test_numbers_tiny),
		cmocka_unit_test(test_split),
		cmocka_unit_test(test_robot_defaults),
		cmocka_unit_test(test_robot_explicit),
		cmocka_unit_test(test_robot_roundtrip),
		cmocka_unit_test(test_robot_limits),
		cmocka_unit_test(test_presets),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
