/* Maxima and regions against independent facts: a fine scan, first-order
 * conditions, the derived isotropic optimum, mirror symmetry, constructed
 * grids with known components, the region count of the unit arm derived
 * from its singular lines; on random arms of 4 to 8 links, random samples
 * polished by the test's own compass search, small steps from every
 * reported maximum, and the mirror pairs; the false maximum of a ridge
 * once reported on a 4-link arm. */
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_randist.h>
#include "testutil.h"
#include "ftanalyze/optimum.h"
#include "ftanalyze/regions.h"

/* The measure at theta; each (may be NULL) receives the per-failure values. */
static double eval1(const ft_chain *c, ft_measure_id m, const double *theta, double *each)
{
	ft_eval *e = test_eval(c, 1, 1u << m);
	ft_result r;
	assert_int_equal(ft_measure_eval_run(e, theta, &r), FT_OK);
	double v = r.value[m];
	if (each && r.each[m])
		memcpy(each, r.each[m], sizeof(double) * (size_t)ft_measure_eval_nsubsets(e));
	ft_measure_eval_free(e);
	return v;
}

/* The random arms' cases to run: every one, or every third under a
 * reduced FT_TEST_SCALE (the sanitized run: the searches dominate it). */
static size_t cases_step(void)
{
	return test_scale() < 1 ? 3 : 1;
}

static const ft_measure_id four[4] = {FT_KM, FT_DM, FT_KFM, FT_DFM};

/* The global optimum is at least as high as every point of a 0.25-degree scan,
 * for all four measures on the paper's arm with a heavy first link (the
 * paper's own arm: tests/cli/optimum.sh, against a 0.5-degree sweep). */
static void test_beats_fine_scan(void **state)
{
	(void)state;
	{
		ft_chain c = paper_arm(1.0 / 3);
		c.mass[0] = 0.8;
		c.mass[1] = c.mass[2] = 0.1;
		ft_chain_default_rods(&c);
		for (int q = 0; q < 4; q++) {
			ft_peaks pk;
			double bad[FT_MAX_LINKS], best = 0;
			assert_int_equal(ft_optimum_find(&c, four[q], 1, 0, false, &pk, bad), FT_OK);
			assert_true(pk.count >= 2);
			ft_eval *e = test_eval(&c, 1, 1u << four[q]);
			/* the scan by rows (the row kernel: bit for bit the point
			 * evaluator's values, several at a time) */
			static double t[1440], v[1440 * FT_NMEASURES];
			for (int j = 0; j < 1440; j++)
				t[j] = -PI + j * PI / 720;
			for (int i = 0; i < 1440; i++) {
				double th[3] = {0, -PI + i * PI / 720, 0};
				long done;
				ft_result r;
				assert_int_equal(ft_measure_eval_row(e, th, 2, t, 1440, v, &done, &r), FT_OK);
				for (int j = 0; j < 1440; j++)
					best = fmax(best, v[j * FT_NMEASURES + four[q]]);
			}
			ft_measure_eval_free(e);
			if (!(pk.peak[0].value >= best - 1e-13)) {
				print_error("%s: optimum %.17g below the scan's %.17g\n", ft_measure_name(four[q]),
				            pk.peak[0].value, best);
				fail();
			}
			ft_optimum_peaks_free(&pk);
		}
	}
}

/* Every local maximum: no step of 1e-5 rad along an axis improves it, ties
 * agree, and its mirror image is a maximum of the same value. */
static void test_first_order_and_mirror(void **state)
{
	ft_chain c = paper_arm(1.0 / 3);
	(void)state;
	for (int q = 0; q < 4; q++) {
		ft_peaks pk;
		double bad[FT_MAX_LINKS];
		assert_int_equal(ft_optimum_find(&c, four[q], 1, 0, false, &pk, bad), FT_OK);
		for (int p = 0; p < pk.count; p++) {
			const ft_peak *k = &pk.peak[p];
			double each[FT_MAX_LINKS];
			double f = eval1(&c, four[q], k->theta, each);
			assert_close(f, k->value, 1e-15);
			for (int i = 1; i < 3; i++)
				for (int s = -1; s <= 1; s += 2) {
					double th[3] = {0, k->theta[1], k->theta[2]};
					th[i] += s * 1e-5;
					assert_true(eval1(&c, four[q], th, NULL) <= f + 1e-13);
				}
			for (int t = 0; t < k->nties; t++)
				assert_rel(fabs(each[k->ties[t]]), f, 1e-7, 1e-12);
			assert_true(k->mirror >= 0);
			assert_int_equal(pk.peak[k->mirror].mirror, p);
			assert_rel(pk.peak[k->mirror].value, k->value, 1e-12, 1e-12);
			double mth[3] = {0, -k->theta[1], -k->theta[2]};
			assert_rel(eval1(&c, four[q], mth, NULL), f, 1e-14, 1e-14);
		}
		ft_optimum_peaks_free(&pk);
	}
}

/* The derived optimum (test_measure.c): km = sqrt(3/2) and kfm = sqrt(1/2),
 * with all three failures tied, at theta2, theta3 = +-(60, 120). */
static void test_isotropic_optimum(void **state)
{
	ft_chain c = paper_arm(1.0 / 3);
	ft_peaks pk;
	double bad[FT_MAX_LINKS];
	(void)state;
	assert_int_equal(ft_optimum_find(&c, FT_KM, 1, 0, false, &pk, bad), FT_OK);
	assert_close(pk.peak[0].value, sqrt(1.5), 1e-14);
	assert_close(pk.peak[0].theta[1], 60 * DEG, 1e-10);
	assert_close(pk.peak[0].theta[2], 120 * DEG, 1e-10);
	assert_close(pk.peak[1].theta[1], -60 * DEG, 1e-10);
	ft_optimum_peaks_free(&pk);
	assert_int_equal(ft_optimum_find(&c, FT_KFM, 1, 0, false, &pk, bad), FT_OK);
	assert_close(pk.peak[0].value, sqrt(0.5), 1e-15);
	/* the maximum is flat to second order there: the angles are determined
	 * only to about the square root of machine precision */
	assert_close(pk.peak[0].theta[1], 60 * DEG, 1e-7);
	assert_close(pk.peak[0].theta[2], 120 * DEG, 1e-7);
	assert_int_equal(pk.peak[0].nties, 3);
	/* one local maximum of kfm in each of the 12 regions */
	assert_int_equal(pk.count, 12);
	ft_optimum_peaks_free(&pk);
}

/* Constructed grids: blocked lines on the torus and joins that may not
 * cross them, so that diagonal joins cannot leak through. */
struct lines { long P; int kind; };

static bool on_line(const struct lines *l, long i, long j)
{
	long P = l->P;
	switch (l->kind) {
	case 0: return i == P / 4 || i == 3 * P / 4 || j == P / 4 || j == 3 * P / 4;   /* 4 squares */
	case 1: return i == P / 3;                                       /* one band, wrapping */
	default: return (i - j + P) % P == 0 || (i - j + P) % P == P / 2; /* two diagonals */
	}
}

static bool node(void *ctx, long p)
{
	const struct lines *l = ctx;
	return !on_line(l, p / l->P, p % l->P);
}

/* Crossing a diagonal line i - j = c: the sign of (i - j - c) changes. */
static bool join(void *ctx, long p, long q, int di, int dj)
{
	const struct lines *l = ctx;
	long P = l->P, i = p / P, j = p % P;
	(void)q;
	if (l->kind != 2)
		return true;
	for (long c = 0; c < P; c += P / 2) {
		/* unwrapped coordinates along the step */
		long a = ((i - j - c) % P + P) % P, b = a + di - dj;
		if (a > P / 2)
			a -= P, b -= P;
		if ((a < 0 && b > 0) || (a > 0 && b < 0))
			return false;
	}
	return true;
}

static void test_torus_components(void **state)
{
	long P = 40;
	int *id = malloc(sizeof(int) * P * P);
	(void)state;
	struct lines sq = {P, 0}, band = {P, 1}, diag = {P, 2};
	assert_int_equal(ft_regions_components(P, node, join, &sq, id), 4);
	/* the square around (0, 0) wraps across both edges */
	assert_true(id[0] > 0);
	assert_int_equal(id[(P - 1) * P + (P - 1)], id[0]);
	assert_int_equal(id[1 * P + (P - 1)], id[0]);
	assert_true(id[(P / 2) * P] != id[0] && id[(P / 2) * P] > 0);
	assert_int_equal(id[(P / 4) * P + 3], 0);
	/* one line around the torus leaves one component: an annulus */
	assert_int_equal(ft_regions_components(P, node, join, &band, id), 1);
	assert_int_equal(id[0], 1);
	assert_int_equal(id[(P - 1) * P], 1);
	/* two diagonal lines: two components, though diagonal neighbours
	 * straddle the lines everywhere */
	assert_int_equal(ft_regions_components(P, node, join, &diag, id), 2);
	assert_true(id[1 * P + 0] != id[0 * P + 1]);
	free(id);
}

/* The unit arm's singular lines on the torus (x = theta2, y = theta3 in
 * turns): y = 0, y = 1/2, x = 1/2, y = -2x, x = -2y, of homology classes
 * (1,0), (1,0), (0,1), (1,-2), (-2,1).  They meet in 10 points (two of them
 * triple: (0,0) and (1/2,0)); the points divide the lines into 2 + 4 + 4 +
 * 6 + 6 = 22 edges, and Euler's formula on the torus, V - E + F = 0, gives
 * F = 12 regions.  Mirror images pair them, so areas come in equal pairs. */
static void test_unit_arm_regions(void **state)
{
	ft_chain c = paper_arm(1.0 / 3);
	double th[3] = {0, 0, 0};
	(void)state;
	for (long P = 90; P <= 720; P *= 2) {
		ft_regions *g = ft_regions_label(&c, 1, 2, th, P);
		assert_non_null(g);
		assert_int_equal(ft_regions_count(g), 12);
		double total = 0;
		for (int r = 1; r <= 12; r++)
			total += ft_regions_get(g, r)->fraction;
		assert_true(total < 1 && total > 1 - 6.0 / P);    /* 5 lines of grid points at most */
		for (int r = 1; r <= 12; r += 2)
			assert_int_equal(ft_regions_get(g, r)->points, ft_regions_get(g, r + 1)->points);
		/* the isotropic optimum and its mirror lie in the two largest */
		int a = ft_regions_locate(g, 60 * DEG, 120 * DEG), b = ft_regions_locate(g, -60 * DEG, -120 * DEG);
		assert_true((a == 1 && b == 2) || (a == 2 && b == 1));
		/* kfm is positive inside every region: at its farthest point */
		for (int r = 1; r <= 12; r++) {
			long p = ft_regions_get(g, r)->deepest;
			double t[3] = {0, ft_regions_angle(g, p / P), ft_regions_angle(g, p % P)};
			assert_true(eval1(&c, FT_KFM, t, NULL) > 1e-3);
		}
		ft_regions_free(g);
	}
}

/* Each region's maximum: inside its region, at least as high as every
 * point of a scan five times finer than the labelling grid that lies in the
 * region, and no higher than a first-order-free neighbourhood allows (a
 * small step in any of 8 directions does not improve it by more than the
 * simplex's tolerance); region 2's is the isotropic optimum of section IV,
 * kfm = sqrt(1/2) at (60, 120). */
static void test_region_maxima(void **state)
{
	ft_chain c = paper_arm(1.0 / 3);
	double th[3] = {0, 0, 0}, bad[2];
	const long P = 72;

	(void)state;
	ft_regions *g = ft_regions_label(&c, 1, 2, th, P);
	ft_eval *e = test_eval(&c, 1, 1u << FT_KFM);
	int count = ft_regions_count(g);
	ft_region_max mx[16];
	ft_result r;

	assert_int_equal(ft_regions_maxima(g, e, FT_KFM, mx, NULL, NULL, bad), FT_OK);
	for (int id = 1; id <= count; id++) {
		double t[3] = {0, mx[id].theta[0], mx[id].theta[1]};
		assert_int_equal(ft_regions_locate(g, t[1], t[2]), id);
		assert_int_equal(ft_measure_eval_run(e, t, &r), FT_OK);
		assert_rel(r.value[FT_KFM], mx[id].value, 1e-15, 0);
		for (int dir = 0; dir < 8; dir++) {
			double u[3] = {0, t[1] + 1e-5 * cos(dir * PI / 4), t[2] + 1e-5 * sin(dir * PI / 4)};
			assert_int_equal(ft_measure_eval_run(e, u, &r), FT_OK);
			assert_true(r.value[FT_KFM] <= mx[id].value + 1e-12);
		}
	}
	const long F = 5 * P;
	for (long i = 0; i < F; i++)
		for (long j = 0; j < F; j++) {
			double t[3] = {0, -PI + 2 * PI * (double)i / F, -PI + 2 * PI * (double)j / F};
			int id = ft_regions_locate(g, t[1], t[2]);
			if (!id)
				continue;
			assert_int_equal(ft_measure_eval_run(e, t, &r), FT_OK);
			/* a fine point near a boundary may be located in the neighbour on
			 * the coarse grid; it is far below either maximum there */
			if (r.value[FT_KFM] > 0.05)
				assert_true(r.value[FT_KFM] <= mx[id].value + 1e-12);
		}
	int a = ft_regions_locate(g, 60 * DEG, 120 * DEG);
	assert_close(mx[a].value, sqrt(0.5), 1e-12);
	assert_close(mx[a].theta[0], 60 * DEG, 1e-5);
	assert_close(mx[a].theta[1], 120 * DEG, 1e-5);
	ft_measure_eval_free(e);
	ft_regions_free(g);
}


/* The measure at the d = n - 1 angles x (theta1 = 0), by a fresh point
 * evaluation: independent of the search's code. */
static double at(ft_eval *e, ft_measure_id m, int n, const double *x)
{
	double th[FT_MAX_LINKS] = {0};
	ft_result r;
	for (int i = 1; i < n; i++)
		th[i] = x[i - 1];
	if (ft_measure_eval_run(e, th, &r) != FT_OK)
		return -INFINITY;
	return r.value[m];
}

/* The test's own polish: compass search, steps 0.1 rad halving to 1e-9
 * along the axes and the diagonals of axis pairs. */
static double compass(ft_eval *e, ft_measure_id m, int n, double *x)
{
	int d = n - 1;
	double f = at(e, m, n, x);
	for (double s = 0.1; s > 1e-9; ) {
		bool up = false;
		for (int i = 0; i < d; i++)
			for (int j = i; j < d; j++)
				for (int si = -1; si <= 1; si += 2)
					for (int sj = -1; sj <= (i == j ? -1 : 1); sj += 2) {
						double y[FT_MAX_LINKS];
						memcpy(y, x, sizeof(double) * (size_t)d);
						y[i] += si * s;
						if (j != i)
							y[j] += sj * s;
						double fy = at(e, m, n, y);
						if (fy > f) {
							f = fy;
							memcpy(x, y, sizeof(double) * (size_t)d);
							up = true;
						}
					}
		if (!up)
			s /= 2;
	}
	return f;
}

/* Random arms of 4 to 8 links: the global optimum is at least as high as
 * every point of 20000 configurations from rand(), and as the best five of
 * them polished by the test's compass search. */
static void test_random_arms_global(void **state)
{
	static const struct { int n; ft_measure_id m; int k; } cases[] = {
		{4, FT_KFM, 1}, {4, FT_KM, 1}, {5, FT_DFM, 1}, {5, FT_KM, 1}, {6, FT_KFM, 1},
		{6, FT_DM, 1}, {7, FT_KFM, 2}, {8, FT_KFM, 1}, {8, FT_KM, 1},
	};
	gsl_rng *g = test_rng(41);
	(void)state;
	srand(43);
	for (size_t t = 0; t < sizeof cases / sizeof cases[0]; t += cases_step()) {
		int n = cases[t].n, d = n - 1;
		ft_measure_id m = cases[t].m;
		ft_chain c = random_chain(g, n, 1);
		ft_optimum_opts opt = {0, 0, false, false, 2};
		ft_peaks pk;
		double bad[FT_MAX_LINKS];
		assert_int_equal(ft_optimum_search(&c, m, cases[t].k, &opt, &pk, bad), FT_OK);
		assert_true(pk.count >= 1);
		ft_eval *e = test_eval(&c, cases[t].k, 1u << m);
		double best[5][FT_MAX_LINKS], bv[5] = {-INFINITY, -INFINITY, -INFINITY, -INFINITY, -INFINITY};
		for (int i = 0; i < 20000; i++) {
			double x[FT_MAX_LINKS];
			for (int j = 0; j < d; j++)
				x[j] = -PI + 2 * PI * rand() / ((double)RAND_MAX + 1);
			double f = at(e, m, n, x);
			int low = 0;
			for (int q = 1; q < 5; q++)
				if (bv[q] < bv[low])
					low = q;
			if (f > bv[low]) {
				bv[low] = f;
				memcpy(best[low], x, sizeof(double) * (size_t)d);
			}
		}
		double top = pk.peak[0].value;
		assert_close(at(e, m, n, pk.peak[0].theta + 1), top, 1e-15 * top);
		for (int q = 0; q < 5; q++) {
			double f = compass(e, m, n, best[q]);
			if (!(top >= f - 1e-12 * (1 + f))) {
				print_error("%d links, %s: the optimum %.17g is below a polished sample %.17g\n", n,
				            ft_measure_name(m), top, f);
				fail();
			}
		}
		ft_measure_eval_free(e);
		ft_optimum_peaks_free(&pk);
	}
	gsl_rng_free(g);
}

/* Every local maximum reported on random arms of 4 to 6 links (the grid
 * for 4, the multistart from 8192 starts beyond): no step of 1e-6 rad in 200 random
 * directions, nor towards any other reported maximum, raises it by more
 * than round-off; mirror images pair: the measure is even in theta, the
 * mirror's mirror is the maximum itself, at (-theta2, ..) and the same
 * value. */
static void test_local_maxima_first_order(void **state)
{
	static const struct { int n; ft_measure_id m; } cases[] = {
		{4, FT_KFM}, {4, FT_KM}, {4, FT_DFM}, {5, FT_KFM}, {5, FT_KM}, {6, FT_DFM}, {6, FT_DM},
	};
	gsl_rng *g = test_rng(47);
	(void)state;
	for (size_t t = 0; t < sizeof cases / sizeof cases[0]; t += cases_step()) {
		int n = cases[t].n, d = n - 1;
		ft_measure_id m = cases[t].m;
		ft_chain c = random_chain(g, n, t % 2);
		ft_optimum_opts opt = {0, n > 4 ? 8192 : 0, true, false, 2};
		ft_peaks pk;
		double bad[FT_MAX_LINKS];
		assert_int_equal(ft_optimum_search(&c, m, 1, &opt, &pk, bad), FT_OK);
		assert_true(pk.count >= 2);
		ft_eval *e = test_eval(&c, 1, 1u << m);
		for (int p = 0; p < pk.count; p++) {
			const ft_peak *k = &pk.peak[p];
			const double *x = k->theta + 1;
			double f = at(e, m, n, x), tol = 1e-12 * (1 + fabs(f));
			assert_close(f, k->value, 1e-15 * (1 + f));
			for (int q = 0; q < 200 + pk.count; q++) {
				double u[FT_MAX_LINKS], nn = 0, y[FT_MAX_LINKS];
				if (q < 200) {
					for (int i = 0; i < d; i++)
						u[i] = gsl_ran_gaussian(g, 1);
				} else if (q - 200 != p) {
					for (int i = 0; i < d; i++)
						u[i] = remainder(pk.peak[q - 200].theta[i + 1] - x[i], 2 * PI);
				} else {
					continue;
				}
				for (int i = 0; i < d; i++)
					nn += u[i] * u[i];
				for (int i = 0; i < d; i++)
					y[i] = x[i] + 1e-6 * u[i] / sqrt(nn);
				double fy = at(e, m, n, y);
				if (!(fy <= f + tol)) {
					print_error("%d links, %s: maximum %d (%.17g) rises by %.3g %s\n", n, ft_measure_name(m), p,
					            f, fy - f, q < 200 ? "in a random direction" : "towards another maximum");
					fail();
				}
			}
			assert_true(k->mirror >= 0);
			const ft_peak *mk = &pk.peak[k->mirror];
			if (mk->mirror != p) {
				print_error("%d links, %s: maximum %d's mirror is %d, whose mirror is %d\n", n,
				            ft_measure_name(m), p, k->mirror, mk->mirror);
				fail();
			}
			assert_rel(mk->value, k->value, 1e-12, 0);
			/* at (-theta2, ..): to 1e-4 rad, or on a ridge of equal values
			 * (maxima that are not isolated) to the 0.05 rad of a merge */
			double neg[FT_MAX_LINKS], dist = 0;
			for (int i = 0; i < d; i++) {
				neg[i] = -x[i];
				dist = fmax(dist, fabs(remainder(mk->theta[i + 1] + x[i], 2 * PI)));
			}
			if (k->mirror != p && !(dist < 1e-4 || (dist < 0.05 && fabs(mk->value - f) <= 1e-6 * f))) {
				print_error("%d links, %s: maximum %d (%.17g) and its mirror %d (%.17g) %.3g rad apart\n",
				            n, ft_measure_name(m), p, f, k->mirror, mk->value, dist);
				fail();
			}
			assert_rel(at(e, m, n, neg), f, 1e-14, 1e-300);
		}
		ft_measure_eval_free(e);
		ft_optimum_peaks_free(&pk);
	}
	gsl_rng_free(g);
}

/* Defect 1: on the 4-link arm 0.4, 0.3, 0.2, 0.1 m, 4, 3, 2, 1 kg, the
 * search once listed kfm = 0.231084349 at (-37.14, -100.77, -53.65) deg as
 * a third local maximum, though kfm rises all along the straight segment
 * from it to the maximum (-37.166, -100.693, -53.761) beside it.  That
 * rise is checked here from first principles, then that no maximum is
 * reported within 0.5 deg of the point except one as high as the true
 * one, and that every maximum has its mirror. */
static void test_defect_false_ridge_maximum(void **state)
{
	ft_chain c = {.n = 4};
	const double L[4] = {0.4, 0.3, 0.2, 0.1}, M[4] = {4, 3, 2, 1};
	(void)state;
	for (int i = 0; i < 4; i++) {
		c.length[i] = L[i];
		c.mass[i] = M[i];
	}
	ft_chain_default_rods(&c);
	ft_eval *e = test_eval(&c, 1, 1u << FT_KFM);
	const double old[3] = {-37.14 * DEG, -100.77 * DEG, -53.65 * DEG};
	const double top[3] = {-37.1659576 * DEG, -100.6934867 * DEG, -53.7611453 * DEG};
	double prev = at(e, FT_KFM, 4, old);
	for (int s = 1; s <= 20; s++) {
		double y[3];
		for (int i = 0; i < 3; i++)
			y[i] = old[i] + (top[i] - old[i]) * s / 20;
		double f = at(e, FT_KFM, 4, y);
		assert_true(f > prev);
		prev = f;
	}
	ft_peaks pk;
	double bad[FT_MAX_LINKS];
	assert_int_equal(ft_optimum_find(&c, FT_KFM, 1, 0, false, &pk, bad), FT_OK);
	double best = pk.peak[0].value;
	assert_true(best >= prev - 1e-15);
	for (int p = 0; p < pk.count; p++) {
		double dist = 0;
		for (int i = 0; i < 3; i++)
			dist = fmax(dist, fabs(remainder(pk.peak[p].theta[i + 1] - old[i], 2 * PI)));
		if (dist < 0.5 * DEG)
			assert_true(pk.peak[p].value >= best - 1e-12);
		assert_true(pk.peak[p].mirror >= 0);
	}
	ft_measure_eval_free(e);
	ft_optimum_peaks_free(&pk);
}

/* The same result on 1 and 2 threads, and the multistart's counts. */
static void test_threads_alike(void **state)
{
	gsl_rng *g = test_rng(53);
	ft_chain c = random_chain(g, 6, 1);
	ft_peaks a, b;
	double bad[FT_MAX_LINKS];
	(void)state;
	ft_optimum_opts o1 = {0, 4096, true, false, 1}, o2 = {0, 4096, true, false, 2};
	assert_int_equal(ft_optimum_search(&c, FT_KFM, 1, &o1, &a, bad), FT_OK);
	assert_int_equal(ft_optimum_search(&c, FT_KFM, 1, &o2, &b, bad), FT_OK);
	assert_int_equal(a.count, b.count);
	assert_int_equal(a.starts, 4096);
	assert_int_equal(a.scan, 0);
	assert_true(a.reached >= 1 && a.reached <= a.candidates);
	for (int p = 0; p < a.count; p++) {
		assert_true(a.peak[p].value == b.peak[p].value);
		assert_memory_equal(a.peak[p].theta, b.peak[p].theta, sizeof a.peak[p].theta);
	}
	ft_optimum_peaks_free(&a);
	ft_optimum_peaks_free(&b);
	gsl_rng_free(g);
}

/* n unit links, thin rods of 1/3 kg. */
static ft_chain unit_arm(int n)
{
	ft_chain c = {.n = n};
	for (int i = 0; i < n; i++) {
		c.length[i] = 1;
		c.mass[i] = 1.0 / 3;
	}
	ft_chain_default_rods(&c);
	return c;
}

/* Limits on the joints (degrees; lo > hi: none). */
static void set_limits(ft_chain *c, const double (*lim)[2])
{
	for (int i = 0; i < c->n; i++) {
		c->limited[i] = lim[i][0] < lim[i][1];
		c->lo[i] = lim[i][0] * DEG;
		c->hi[i] = lim[i][1] * DEG;
	}
}

/* A reported maximum is a constrained maximum by the test's own steps: inside
 * the limits, and no step of 1e-5 rad along a joint (only inward on a joint
 * at a bound) nor a diagonal of two raises it by more than 1e-10; bounds
 * claimed are exact. */
static void check_constrained(const ft_chain *c, ft_measure_id m, const ft_peak *pk)
{
	int n = c->n;
	ft_eval *e = test_eval(c, 1, 1u << m);
	double f = at(e, m, n, pk->theta + 1);

	assert_int_equal(ft_chain_outside(c, pk->theta), -1);
	assert_close(f, pk->value, 1e-15 * (1 + f));
	for (int i = 1; i < n; i++) {
		if (pk->at_lo >> i & 1)
			assert_close(fmod(pk->theta[i] - c->lo[i] + 4 * PI, 2 * PI), 0, 1e-15);
		if (pk->at_hi >> i & 1)
			assert_close(fmod(pk->theta[i] - c->hi[i] + 4 * PI, 2 * PI), 0, 1e-15);
	}
	for (int i = 1; i < n; i++)
		for (int j = i; j < n; j++)
			for (int si = -1; si <= 1; si += 2)
				for (int sj = -1; sj <= 1; sj += 2) {
					double y[FT_MAX_LINKS];
					memcpy(y, pk->theta, sizeof y);
					y[i] += si * 1e-5;
					if (j != i)
						y[j] += sj * 1e-5;
					if (ft_chain_outside(c, y) >= 0)
						continue;
					if (!(at(e, m, n, y + 1) <= f + 1e-10)) {
						print_error("a step from the maximum %.17g (joints %d, %d) raises it to %.17g\n", f,
						            i + 1, j + 1, at(e, m, n, y + 1));
						fail();
					}
				}
	ft_measure_eval_free(e);
}

/* The constrained optimum of kfm on the paper's arm with theta2 in [0, 60],
 * theta3 in [-90, 90] degrees: the best of a 0.2-degree grid over the box,
 * never below it; the closed form (sqrt 5 - 1) / 2 of locking joint 1 with
 * theta3 = 90 (the links 2, 3 at a right angle: the 2 x 2 matrix [1 0; 1 1]);
 * every local maximum reported is a constrained maximum. */
static void test_limits_box(void **state)
{
	static const double lim[3][2] = {{1, 0}, {0, 60}, {-90, 90}};
	ft_chain c = paper_arm(1.0 / 3);
	ft_optimum_opts opt = {60, 0, true, false, 2};
	ft_peaks pk;
	double bad[FT_MAX_LINKS], best = -INFINITY;
	(void)state;

	set_limits(&c, lim);
	assert_int_equal(ft_optimum_search(&c, FT_KFM, 1, &opt, &pk, bad), FT_OK);
	assert_true(pk.count >= 1);
	ft_eval *e = test_eval(&c, 1, 1u << FT_KFM);
	for (int i = 0; i <= 300; i++)
		for (int j = 0; j <= 900; j++) {
			double x[2] = {i * 0.2 * DEG, (-90 + j * 0.2) * DEG};
			best = fmax(best, at(e, FT_KFM, 3, x));
		}
	ft_measure_eval_free(e);
	assert_true(pk.peak[0].value >= best - 1e-13);
	assert_close(pk.peak[0].value, best, 1e-6);
	assert_close(pk.peak[0].value, (sqrt(5) - 1) / 2, 1e-12);
	assert_true(pk.peak[0].at_hi == 1u << 2 && pk.peak[0].at_lo == 0);
	assert_close(pk.peak[0].theta[2], 90 * DEG, 0);
	for (int q = 0; q < pk.count; q++)
		check_constrained(&c, FT_KFM, &pk.peak[q]);
	ft_optimum_peaks_free(&pk);
}

/* Limits wide enough for the unconstrained optimum (60, 120 degrees): the
 * same global maximum, bit for bit; grid and multistart. */
static void test_limits_wide(void **state)
{
	(void)state;
	for (int n = 3; n <= 5; n += 2) {
		ft_chain c = n == 3 ? paper_arm(1.0 / 3) : unit_arm(n);
		ft_optimum_opts opt = {n == 3 ? 120 : 0, n == 3 ? 0 : 2048, false, false, 2};
		ft_peaks free_pk, pk;
		double bad[FT_MAX_LINKS];
		assert_int_equal(ft_optimum_search(&c, FT_KFM, 1, &opt, &free_pk, bad), FT_OK);
		assert_true(free_pk.count >= 1);
		for (int i = 1; i < n; i++) {
			c.limited[i] = true;
			c.lo[i] = free_pk.peak[0].theta[i] - 0.5;
			c.hi[i] = free_pk.peak[0].theta[i] + 0.25;
		}
		c.limited[0] = true;            /* theta1 = 0 inside: unchanged */
		c.lo[0] = -1;
		c.hi[0] = 1;
		assert_int_equal(ft_optimum_search(&c, FT_KFM, 1, &opt, &pk, bad), FT_OK);
		assert_true(pk.count >= 1);
		assert_memory_equal(pk.peak[0].theta, free_pk.peak[0].theta, sizeof pk.peak[0].theta);
		assert_memory_equal(&pk.peak[0].value, &free_pk.peak[0].value, sizeof(double));
		assert_false(pk.boxed);
		ft_optimum_peaks_free(&free_pk);
		ft_optimum_peaks_free(&pk);
	}
}

/* Limits symmetric about 0 (theta2, theta3 in [-40, 40] degrees; theta1 in
 * [10, 30]): the maxima pair with their mirrors (-theta2, -theta3) of the
 * same value, at the mirrored bounds, all inside and constrained maxima;
 * theta1 is the middle of its limits, 20 degrees. */
static void test_limits_symmetric(void **state)
{
	static const double lim[3][2] = {{10, 30}, {-40, 40}, {-40, 40}};
	ft_chain c = paper_arm(1.0 / 3);
	ft_optimum_opts opt = {90, 0, true, false, 2};
	ft_peaks pk;
	double bad[FT_MAX_LINKS];
	(void)state;

	set_limits(&c, lim);
	assert_int_equal(ft_optimum_search(&c, FT_KFM, 1, &opt, &pk, bad), FT_OK);
	assert_true(pk.count >= 1);
	for (int q = 0; q < pk.count; q++) {
		const ft_peak *p = &pk.peak[q];
		assert_close(p->theta[0], 20 * DEG, 1e-15);
		assert_true(p->mirror >= 0);
		const ft_peak *r = &pk.peak[p->mirror];
		assert_close(r->value, p->value, 1e-12 * p->value);
		/* paired as the search pairs maxima: exact, or on a ridge of equal
		 * values within the 0.05 rad at which such maxima merge */
		assert_close(r->theta[1], -p->theta[1], 0.05);
		assert_close(r->theta[2], -p->theta[2], 0.05);
		assert_true(r->at_lo == p->at_hi && r->at_hi == p->at_lo);
		check_constrained(&c, FT_KFM, p);
	}
	ft_optimum_peaks_free(&pk);
}

/* A 5-link arm, limits on every joint but the first (the multistart): every
 * maximum reported is inside and a constrained maximum; the best is at
 * least the best of 20000 random points inside. */
static void test_limits_multistart(void **state)
{
	static const double lim[5][2] = {{1, 0}, {-30, 50}, {20, 80}, {-100, -10}, {-45, 45}};
	ft_chain c = unit_arm(5);
	ft_optimum_opts opt = {0, 2048, true, false, 2};
	ft_peaks pk;
	double bad[FT_MAX_LINKS], best = -INFINITY;
	(void)state;

	set_limits(&c, lim);
	assert_int_equal(ft_optimum_search(&c, FT_KFM, 1, &opt, &pk, bad), FT_OK);
	assert_true(pk.count >= 1);
	for (int q = 0; q < pk.count; q++)
		check_constrained(&c, FT_KFM, &pk.peak[q]);
	ft_eval *e = test_eval(&c, 1, 1u << FT_KFM);
	srand(7);
	for (int t = 0; t < 20000; t++) {
		double x[4];
		for (int j = 0; j < 4; j++)
			x[j] = (lim[j + 1][0] + (lim[j + 1][1] - lim[j + 1][0]) * rand() / (double)RAND_MAX) * DEG;
		best = fmax(best, at(e, FT_KFM, 5, x));
	}
	ft_measure_eval_free(e);
	assert_true(pk.peak[0].value >= best - 1e-13);
	ft_optimum_peaks_free(&pk);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_beats_fine_scan),
		cmocka_unit_test(test_first_order_and_mirror),
		cmocka_unit_test(test_isotropic_optimum),
		cmocka_unit_test(test_torus_components),
		cmocka_unit_test(test_unit_arm_regions),
		cmocka_unit_test(test_region_maxima),
		cmocka_unit_test(test_random_arms_global),
		cmocka_unit_test(test_local_maxima_first_order),
		cmocka_unit_test(test_defect_false_ridge_maximum),
		cmocka_unit_test(test_threads_alike),
		cmocka_unit_test(test_limits_box),
		cmocka_unit_test(test_limits_wide),
		cmocka_unit_test(test_limits_symmetric),
		cmocka_unit_test(test_limits_multistart),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
