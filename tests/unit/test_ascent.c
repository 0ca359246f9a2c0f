/* ascent against closed forms: least-norm points of hulls (segments,
 * triangles, duplicates, collinear and 1-d sets; random sets in 7-d against
 * the optimality certificate and an independent accelerated projected
 * gradient), and climbs on max-min problems whose maxima are known: planes
 * and paraboloids and cones tied at a vertex, a steep ridge oblique to every
 * axis, a smooth concave quadratic, many pieces tied at once, and the
 * isotropic kink of a smallest singular value as a family (a cone, and a
 * ridge to follow). */
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_linalg.h>
#include "testutil.h"
#include "../../src/ascent_impl.h"

static double norm(const double *p, int d)
{
	double s = 0;

	for (int i = 0; i < d; i++)
		s += p[i] * p[i];
	return sqrt(s);
}

/* min_norm on g (m points in d dimensions); checks that lambda is a
 * probability vector reproducing p. */
static void min_norm(const double *g, int m, int d, double *lambda, double *p)
{
	double sum = 0, q[32] = {0};

	assert_true(ft_ascent_min_norm(g, m, d, lambda, p));
	for (int j = 0; j < m; j++) {
		assert_true(lambda[j] >= 0);
		sum += lambda[j];
		for (int i = 0; i < d; i++)
			q[i] += lambda[j] * g[j * d + i];
	}
	assert_close(sum, 1, 1e-14);
	for (int i = 0; i < d; i++)
		assert_close(p[i], q[i], 1e-14 * (1 + norm(p, d)));
}

static void expect_point(const double *g, int m, int d, const double *want, double tol)
{
	double lambda[64], p[32];

	min_norm(g, m, d, lambda, p);
	for (int i = 0; i < d; i++)
		assert_close(p[i], want[i], tol);
}

/* Segments: the projection of the origin, clamped to the ends. */
static void test_segment(void **state)
{
	(void)state;
	/* (1,2)-(3,-1): t = 4/13 along (2,-3) */
	const double s1[] = {1, 2, 3, -1}, p1[] = {21.0 / 13, 14.0 / 13};
	expect_point(s1, 2, 2, p1, 1e-15);
	/* the nearer end */
	const double s2[] = {2, 1, 1, 0}, p2[] = {1, 0};
	expect_point(s2, 2, 2, p2, 1e-15);
	/* through the origin */
	const double s3[] = {-1, -2, 3, 6}, p3[] = {0, 0};
	expect_point(s3, 2, 2, p3, 1e-15);
}

/* Triangles: containing the origin (weights by hand), nearest at a
 * vertex, on an edge, and inside a triangle of R^3. */
static void test_triangle(void **state)
{
	double lambda[3], p[3];
	(void)state;
	const double t1[] = {1, 0, -1, 1, -1, -1};
	min_norm(t1, 3, 2, lambda, p);
	assert_true(norm(p, 2) <= 1e-15);
	assert_close(lambda[0], 0.5, 1e-14);
	assert_close(lambda[1], 0.25, 1e-14);
	assert_close(lambda[2], 0.25, 1e-14);
	const double t2[] = {2, 1, 1, 1, 1, 2}, p2[] = {1, 1};
	expect_point(t2, 3, 2, p2, 1e-15);
	const double t3[] = {3, 0, 2, -1, 2, 1};
	min_norm(t3, 3, 2, lambda, p);
	assert_close(p[0], 2, 1e-15);
	assert_close(p[1], 0, 1e-15);
	assert_close(lambda[0], 0, 1e-15);
	assert_close(lambda[1], 0.5, 1e-14);
	const double t4[] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, p4[] = {1.0 / 3, 1.0 / 3, 1.0 / 3};
	expect_point(t4, 3, 3, p4, 1e-15);
	/* (2, 1, 0), (0, 1, 2), (1, 1, 1) shifted off the plane: nearest (1, 1, 1) */
	const double t5[] = {2, 1, 0, 0, 1, 2, 1, 1, 1}, p5[] = {1, 1, 1};
	expect_point(t5, 3, 3, p5, 1e-15);
}

/* Duplicates, collinear sets, one point, 1-d. */
static void test_degenerate(void **state)
{
	(void)state;
	const double dup[] = {1, 0, 1, 0, 0, 1, 0, 1, 1, 0}, pd[] = {0.5, 0.5};
	expect_point(dup, 5, 2, pd, 1e-15);
	const double col1[] = {1, 1, 2, 2, 3, 3}, pc1[] = {1, 1};
	expect_point(col1, 3, 2, pc1, 1e-15);
	const double col2[] = {2, 2, -1, -1, 1, 1}, pc2[] = {0, 0};
	expect_point(col2, 3, 2, pc2, 1e-15);
	const double col3[] = {1, 2, 1, -1, 1, 0.5}, pc3[] = {1, 0};
	expect_point(col3, 3, 2, pc3, 1e-15);
	const double one[] = {3, -4, 12}, po[] = {3, -4, 12};
	expect_point(one, 1, 3, po, 0);
	const double d1[] = {3, -2, 5}, p0[] = {0};
	expect_point(d1, 3, 1, p0, 1e-15);
	const double d2[] = {5, 2, 3, 2}, p1[] = {2};
	expect_point(d2, 4, 1, p1, 0);
	/* all the same point, many times */
	double same[64 * 2];
	for (int j = 0; j < 64; j++) {
		same[2 * j] = 0.3;
		same[2 * j + 1] = -0.7;
	}
	const double ps[] = {0.3, -0.7};
	expect_point(same, 64, 2, ps, 1e-15);
	double lambda[65], p[2];
	assert_false(ft_ascent_min_norm(same, 0, 2, lambda, p));
	double many[65 * 2] = {0};
	assert_false(ft_ascent_min_norm(many, 65, 2, lambda, p));
}

/* Euclidean projection onto the probability simplex (sort and threshold). */
static int descending(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return x < y ? 1 : x > y ? -1 : 0;
}

static void project_simplex(double *v, int m)
{
	double u[64], cum = 0, tau = 0;

	memcpy(u, v, sizeof(double) * (size_t)m);
	qsort(u, (size_t)m, sizeof *u, descending);
	for (int j = 0; j < m; j++) {
		cum += u[j];
		double t = (cum - 1) / (j + 1);
		if (u[j] - t > 0)
			tau = t;
	}
	for (int j = 0; j < m; j++)
		v[j] = fmax(v[j] - tau, 0);
}

/* min |G^T l|^2 / 2 over the simplex by FISTA with restarts: the reference. */
static double reference(const double *g, int m, int d, int iters, double *pref)
{
	double G[64 * 64], L = 0, l[64], y[64], prev[64], t = 1;

	for (int i = 0; i < m; i++)
		for (int j = 0; j < m; j++) {
			double s = 0;
			for (int q = 0; q < d; q++)
				s += g[i * d + q] * g[j * d + q];
			G[i * m + j] = s;
		}
	for (int i = 0; i < m; i++) {           /* L <= the largest row sum */
		double s = 0;
		for (int j = 0; j < m; j++)
			s += fabs(G[i * m + j]);
		L = fmax(L, s);
	}
	for (int j = 0; j < m; j++)
		l[j] = y[j] = 1.0 / m;
	double fprev = INFINITY;
	for (int it = 0; it < iters; it++) {
		memcpy(prev, l, sizeof l);
		for (int i = 0; i < m; i++) {
			double s = 0;
			for (int j = 0; j < m; j++)
				s += G[i * m + j] * y[j];
			l[i] = y[i] - s / L;
		}
		project_simplex(l, m);
		double f = 0;
		for (int i = 0; i < m; i++)
			for (int j = 0; j < m; j++)
				f += l[i] * G[i * m + j] * l[j];
		double tn = (1 + sqrt(1 + 4 * t * t)) / 2;
		if (f > fprev) {                /* restart the momentum */
			tn = 1;
			memcpy(l, prev, sizeof l);
		}
		for (int j = 0; j < m; j++)
			y[j] = l[j] + (t - 1) / tn * (l[j] - prev[j]);
		t = tn;
		fprev = fmin(f, fprev);
	}
	for (int q = 0; q < d; q++) {
		pref[q] = 0;
		for (int j = 0; j < m; j++)
			pref[q] += l[j] * g[j * d + q];
	}
	return norm(pref, d);
}

/* Brute force: the least norm among the affine minimizers of every subset
 * of at most d + 1 points whose weights are all >= 0 (the KKT system
 * [G e; e^T 0] [v; mu] = [0; 1] by GSL's LU; singular subsets skipped).
 * The least-norm point of the hull is one of them. */
static double faces(const double *g, int m, int d, double *pbest)
{
	double best = INFINITY;
	int S[8];

	for (unsigned long mask = 1; mask < 1ul << m; mask++) {
		int k = 0;
		for (int j = 0; j < m; j++)
			if (mask >> j & 1 && k < 9)
				S[k < 8 ? k : 7] = j, k++;
		if (k > d + 1 || k > 8)
			continue;
		gsl_matrix *A = gsl_matrix_alloc((size_t)k + 1, (size_t)k + 1);
		gsl_vector *b = gsl_vector_calloc((size_t)k + 1), *v = gsl_vector_alloc((size_t)k + 1);
		gsl_permutation *perm = gsl_permutation_alloc((size_t)k + 1);
		int sign;
		for (int i = 0; i < k; i++) {
			for (int j = 0; j < k; j++) {
				double s = 0;
				for (int q = 0; q < d; q++)
					s += g[S[i] * d + q] * g[S[j] * d + q];
				gsl_matrix_set(A, (size_t)i, (size_t)j, s);
			}
			gsl_matrix_set(A, (size_t)i, (size_t)k, 1);
			gsl_matrix_set(A, (size_t)k, (size_t)i, 1);
		}
		gsl_matrix_set(A, (size_t)k, (size_t)k, 0);
		gsl_vector_set(b, (size_t)k, 1);
		gsl_linalg_LU_decomp(A, perm, &sign);
		double det = gsl_linalg_LU_det(A, sign);
		if (fabs(det) > 1e-10 && gsl_linalg_LU_solve(A, perm, b, v) == GSL_SUCCESS) {
			bool feasible = true;
			double p[8] = {0};
			for (int i = 0; i < k; i++) {
				feasible &= gsl_vector_get(v, (size_t)i) >= -1e-12;
				for (int q = 0; q < d; q++)
					p[q] += gsl_vector_get(v, (size_t)i) * g[S[i] * d + q];
			}
			if (feasible && norm(p, d) < best) {
				best = norm(p, d);
				memcpy(pbest, p, sizeof(double) * (size_t)d);
			}
		}
		gsl_matrix_free(A);
		gsl_vector_free(b);
		gsl_vector_free(v);
		gsl_permutation_free(perm);
	}
	return best;
}

/* Random sets of up to 64 points in 7-d, the origin inside or outside, the
 * axes scaled alike or 1 to 61: the optimality certificate p . P_j >=
 * |p|^2 for every j (sufficient for the convex QP); for up to 13 points the
 * brute force over faces, for 64 the accelerated projected gradient
 * (an upper bound always; the point itself where the axes are alike). */
static void test_random_hulls(void **state)
{
	gsl_rng *r = test_rng(7);
	const int d = 7;
	(void)state;
	for (int trial = 0; trial < 42; trial++) {
		int m = trial < 30 ? 1 + (int)gsl_rng_uniform_int(r, 13) : 64;
		double g[64 * 7], lambda[64], p[7], pref[7], shift[7];
		double off = trial % 3 == 0 ? 0 : trial % 3 == 1 ? 0.5 : 3;
		bool alike = trial % 2;
		for (int q = 0; q < d; q++)
			shift[q] = off * uniform(r, -1, 1);
		for (int j = 0; j < m; j++)
			for (int q = 0; q < d; q++)
				g[j * d + q] = shift[q] + uniform(r, -1, 1) * (alike ? 1 : 1 + 10 * q);
		min_norm(g, m, d, lambda, p);
		double pp = norm(p, d) * norm(p, d), scale = 0;
		for (int j = 0; j < m; j++)
			scale = fmax(scale, norm(g + j * d, d));
		for (int j = 0; j < m; j++) {
			double s = 0;
			for (int q = 0; q < d; q++)
				s += p[q] * g[j * d + q];
			if (!(s >= pp - 1e-12 * scale * scale)) {
				print_error("trial %d: p . P_%d = %.17g < |p|^2 = %.17g\n", trial, j, s, pp);
				fail();
			}
		}
		double nref, dist = 0, tol;
		if (m <= 13) {
			nref = faces(g, m, d, pref);
			tol = 1e-10 * scale;
		} else {
			nref = reference(g, m, d, 20000, pref);
			tol = alike ? 1e-6 * scale : INFINITY;
		}
		for (int q = 0; q < d; q++)
			dist = fmax(dist, fabs(p[q] - pref[q]));
		assert_true(norm(p, d) <= nref + 1e-12 * scale);
		if (!(dist <= tol)) {
			print_error("trial %d (m %d): |p - reference| = %.3g, |p| %.17g, |ref| %.17g\n",
			            trial, m, dist, norm(p, d), nref);
			fail();
		}
	}
	gsl_rng_free(r);
}

/* Max-min problems: pieces of one point x in the rotated frame u = Q (x - c). */
typedef struct {
	int kind, d;
	double Q[8 * 8], c[8], p[8][8], a[8][8];
	int np;
	long calls;
} problem;

static void frame(const problem *pb, const double *x, double *u)
{
	for (int i = 0; i < pb->d; i++) {
		u[i] = 0;
		for (int j = 0; j < pb->d; j++)
			u[i] += pb->Q[i * pb->d + j] * (x[j] - pb->c[j]);
	}
}

enum { PLANES, PARABOLOIDS, CONES, RIDGE, QUADRATIC, FAN, DISC };

static int pieces(void *ctx, const double *x, double *out, double *f)
{
	problem *pb = ctx;
	double u[8];
	int d = pb->d;

	pb->calls++;
	frame(pb, x, u);
	switch (pb->kind) {
	case PLANES:            /* 1 + a_i . u: all tie at u = 0 */
		for (int i = 0; i < pb->np; i++) {
			out[i] = 1;
			for (int q = 0; q < d; q++)
				out[i] += pb->a[i][q] * u[q];
		}
		break;
	case PARABOLOIDS:       /* -|u - p_i|^2 */
	case CONES:             /* -|u - p_i| */
		for (int i = 0; i < pb->np; i++) {
			double s = 0;
			for (int q = 0; q < d; q++)
				s += (u[q] - pb->p[i][q]) * (u[q] - pb->p[i][q]);
			out[i] = pb->kind == CONES ? -sqrt(s) : -s;
		}
		break;
	case RIDGE: {           /* u0 + 10 u1, u0 - 10 u1, 1 - u0, minus the rest squared */
		double w = 0;
		for (int q = 2; q < d; q++)
			w += u[q] * u[q];
		out[0] = u[0] + 10 * u[1] - w;
		out[1] = u[0] - 10 * u[1] - w;
		out[2] = 1 - u[0] - w;
		break;
	}
	case QUADRATIC:         /* 2 - sum (q + 1)^2 u_q^2 */
		out[0] = 2;
		for (int q = 0; q < d; q++)
			out[0] -= (q + 1) * (q + 1) * u[q] * u[q];
		break;
	case FAN:               /* 1 + cos(2 pi i / np) u0 + sin(..) u1: all tie at 0 */
		for (int i = 0; i < pb->np; i++)
			out[i] = 1 + cos(2 * PI * i / pb->np) * u[0] + sin(2 * PI * i / pb->np) * u[1];
		break;
	case DISC:              /* the plane 1 + u0 on |u| < 1 only */
		if (u[0] * u[0] + u[1] * u[1] >= 1)
			return 1;
		out[0] = 1 + u[0];
		break;
	}
	*f = out[0];
	for (int i = 1; i < pb->np; i++)
		*f = fmin(*f, out[i]);
	return 0;
}

/* A random rotation (Gram-Schmidt of a random matrix) and centre. */
static void setup(problem *pb, gsl_rng *r, int kind, int d, int np)
{
	memset(pb, 0, sizeof *pb);
	pb->kind = kind;
	pb->d = d;
	pb->np = np;
	for (int i = 0; i < d; i++) {
		double *row = pb->Q + i * d;
		for (int j = 0; j < d; j++)
			row[j] = uniform(r, -1, 1);
		for (int k = 0; k < i; k++) {
			double s = 0;
			for (int j = 0; j < d; j++)
				s += row[j] * pb->Q[k * d + j];
			for (int j = 0; j < d; j++)
				row[j] -= s * pb->Q[k * d + j];
		}
		double nn = norm(row, d);
		for (int j = 0; j < d; j++)
			row[j] /= nn;
		pb->c[i] = uniform(r, -0.5, 0.5);
	}
}

/* x = c + Q^T u. */
static void unframe(const problem *pb, const double *u, double *x)
{
	for (int j = 0; j < pb->d; j++) {
		x[j] = pb->c[j];
		for (int i = 0; i < pb->d; i++)
			x[j] += pb->Q[i * pb->d + j] * u[i];
	}
}

/* Climb from random starts: expect the point x* (= c + Q^T ustar) and f*. */
static void climb_to(problem *pb, gsl_rng *r, const double *ustar, double fstar, double xtol, double ftol)
{
	ft_ascent a;
	double xstar[8];

	ft_ascent_defaults(&a, pb->d, pb->np, pieces, pb);
	unframe(pb, ustar, xstar);
	for (int start = 0; start < 5; start++) {
		double x[8], f;
		for (int q = 0; q < pb->d; q++)
			x[q] = xstar[q] + uniform(r, -1, 1);
		assert_true(ft_ascent_climb(&a, x, &f));
		double err = 0;
		for (int q = 0; q < pb->d; q++)
			err = fmax(err, fabs(x[q] - xstar[q]));
		if (!(err <= xtol && fabs(f - fstar) <= ftol)) {
			print_error("kind %d, d %d, start %d: |x - x*| = %.3g, f - f* = %.3g\n", pb->kind, pb->d,
			            start, err, f - fstar);
			fail();
		}
		assert_true(ft_ascent_stationary(&a, x, f, 1e-6, NULL));
	}
}

/* Planes whose normals surround the origin: the maximum is the vertex where
 * all tie, value 1; in 2-d (three planes) and 3-d (four). */
static void test_planes(void **state)
{
	gsl_rng *r = test_rng(11);
	problem pb;
	const double u0[8] = {0};
	(void)state;
	setup(&pb, r, PLANES, 2, 3);
	const double a2[3][2] = {{1, 0.2}, {-1, 1}, {-0.5, -2}};
	for (int i = 0; i < 3; i++)
		memcpy(pb.a[i], a2[i], sizeof a2[i]);
	climb_to(&pb, r, u0, 1, 1e-9, 1e-9);
	setup(&pb, r, PLANES, 3, 4);
	const double a3[4][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-1, -1, -1}};
	for (int i = 0; i < 4; i++)
		memcpy(pb.a[i], a3[i], sizeof a3[i]);
	climb_to(&pb, r, u0, 1, 1e-9, 1e-9);
	gsl_rng_free(r);
}

/* -|u - p_i|^2 and -|u - p_i| for the vertices of an acute triangle and of a
 * regular tetrahedron: the maximum of the minimum is the circumcentre, where
 * all tie, -R^2 and -R. */
static void test_paraboloids_and_cones(void **state)
{
	gsl_rng *r = test_rng(13);
	problem pb;
	(void)state;
	for (int kind = PARABOLOIDS; kind <= CONES; kind++) {
		/* (0,0), (4,0), (1,3): circumcentre (2, 1), R^2 = 5 */
		setup(&pb, r, kind, 2, 3);
		const double tri[3][2] = {{0, 0}, {4, 0}, {1, 3}};
		for (int i = 0; i < 3; i++)
			memcpy(pb.p[i], tri[i], sizeof tri[i]);
		const double cc[8] = {2, 1};
		climb_to(&pb, r, cc, kind == CONES ? -sqrt(5) : -5, 1e-8, 1e-9);
		/* the tetrahedron (1,1,1), (1,-1,-1), (-1,1,-1), (-1,-1,1): centre 0, R^2 = 3 */
		setup(&pb, r, kind, 3, 4);
		const double tet[4][3] = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
		for (int i = 0; i < 4; i++)
			memcpy(pb.p[i], tet[i], sizeof tet[i]);
		const double c0[8] = {0};
		climb_to(&pb, r, c0, kind == CONES ? -sqrt(3) : -3, 1e-8, 1e-9);
	}
	gsl_rng_free(r);
}

/* min(u0 + 10 u1, u0 - 10 u1, 1 - u0) - |u_rest|^2, rotated: a steep ridge
 * along u0, oblique to every axis, rising to the vertex u = (1/2, 0, ..),
 * value 1/2; in 2, 3 and 6 dimensions. */
static void test_oblique_ridge(void **state)
{
	gsl_rng *r = test_rng(17);
	problem pb;
	const double u[8] = {0.5};
	(void)state;
	for (int d = 2; d <= 6; d += d == 3 ? 3 : 1) {
		setup(&pb, r, RIDGE, d, 3);
		climb_to(&pb, r, u, 0.5, 1e-7, 1e-9);
	}
	gsl_rng_free(r);
}

/* A smooth concave quadratic, curvatures 1 to 25, in 5-d: the maximum 2 at c. */
static void test_quadratic(void **state)
{
	gsl_rng *r = test_rng(19);
	problem pb;
	const double u[8] = {0};
	(void)state;
	setup(&pb, r, QUADRATIC, 5, 1);
	climb_to(&pb, r, u, 2, 1e-6, 1e-11);
	gsl_rng_free(r);
}

/* 100 planes tied at the maximum 0 (more than FT_ASCENT_MAX_PIECES). */
static void test_many_pieces(void **state)
{
	gsl_rng *r = test_rng(23);
	problem pb;
	const double u[8] = {0};
	(void)state;
	setup(&pb, r, FAN, 2, 100);
	ft_ascent a;
	ft_ascent_defaults(&a, 2, 100, pieces, &pb);
	double x[2] = {pb.c[0] + 0.7, pb.c[1] - 0.4}, f, xs[2];
	ft_ascent_climb(&a, x, &f);
	unframe(&pb, u, xs);
	assert_close(f, 1, 1e-8);
	assert_close(x[0], xs[0], 1e-8);
	assert_close(x[1], xs[1], 1e-8);
	gsl_rng_free(r);
}

/* Stationary at true maxima; at a point of the ridge below its top not,
 * with a direction along the ridge that raises f; outside the domain
 * neither, and a climb from there fails with -inf. */
static void test_stationary(void **state)
{
	gsl_rng *r = test_rng(29);
	problem pb;
	ft_ascent a;
	double x[8], dir[8], f;
	(void)state;
	setup(&pb, r, RIDGE, 3, 3);
	ft_ascent_defaults(&a, 3, 3, pieces, &pb);
	const double top[8] = {0.5}, low[8] = {0.2};
	unframe(&pb, top, x);
	pieces(&pb, x, (double[3]){0}, &f);
	assert_true(ft_ascent_stationary(&a, x, f, 1e-6, dir));
	assert_true(norm(dir, 3) == 0);
	unframe(&pb, low, x);
	pieces(&pb, x, (double[3]){0}, &f);
	assert_close(f, 0.2, 1e-15);
	assert_false(ft_ascent_stationary(&a, x, f, 1e-6, dir));
	double along[3] = {pb.Q[0], pb.Q[1], pb.Q[2]}, nd = norm(dir, 3), cosine = 0;
	for (int q = 0; q < 3; q++)
		cosine += dir[q] * along[q] / nd;
	assert_close(cosine, 1, 1e-6);  /* the ridge's own direction, +u0 */
	for (double t = 1e-6; t <= 0.1; t *= 10) {
		double y[3], g;
		for (int q = 0; q < 3; q++)
			y[q] = x[q] + t * dir[q] / nd;
		pieces(&pb, y, (double[3]){0}, &g);
		assert_true(g > f + 0.5 * t);
	}
	/* a single smooth piece: stationary at its maximum, not beside it */
	setup(&pb, r, QUADRATIC, 4, 1);
	ft_ascent_defaults(&a, 4, 1, pieces, &pb);
	memcpy(x, pb.c, sizeof pb.c);
	assert_true(ft_ascent_stationary(&a, x, 2, 1e-6, dir));
	x[0] += 1e-3;
	pieces(&pb, x, (double[1]){0}, &f);
	assert_false(ft_ascent_stationary(&a, x, f, 1e-6, dir));
	/* the disc's domain */
	setup(&pb, r, DISC, 2, 1);
	ft_ascent_defaults(&a, 2, 1, pieces, &pb);
	x[0] = pb.c[0] + 3;
	x[1] = pb.c[1];
	assert_false(ft_ascent_climb(&a, x, &f));
	assert_true(f == -INFINITY);
	/* from inside it climbs to the rim, stopping short of its edge */
	x[0] = pb.c[0];
	x[1] = pb.c[1];
	ft_ascent_climb(&a, x, &f);
	if (!(f > 1.99 && f <= 2)) {
		print_error("disc: f = %.17g\n", f);
		fail();
	}
	gsl_rng_free(r);
}

/* A family (ascent_impl.h): sigma_2 = sqrt(lambda_min(A)) of A = [m + h,
 * b; b, m - h], lambda_min = m - sqrt(h^2 + b^2), as the exact piece and
 * the members at 0, 45 and 90 degrees, sqrt(m + h), sqrt(m + b), sqrt(m -
 * h).  cone: m = 2 - |x|^2, h = x0 + 0.3 x2, b = x1 - 0.2 x2: an isotropic
 * kink at 0, the maximum sqrt(2).  ridge: m = 2 + 0.1 x2 - |x|^2, h = x0,
 * b = x1: isotropic along the x2 axis, where sigma_2 = sqrt(2 + 0.1 x2 -
 * x2^2) rises to sqrt(2.0025) at x2 = 0.05; off the axis it falls
 * linearly, so that a climb must follow the kink. */
typedef struct {
	int ridge;
} iso_t;

static int iso_pieces(void *ctx, const double *x, double *out, double *f)
{
	const iso_t *t = ctx;
	double m, h, b;

	if (t->ridge) {
		m = 2 + 0.1 * x[2] - x[0] * x[0] - x[1] * x[1] - x[2] * x[2];
		h = x[0];
		b = x[1];
	} else {
		m = 2 - x[0] * x[0] - x[1] * x[1] - x[2] * x[2];
		h = x[0] + 0.3 * x[2];
		b = x[1] - 0.2 * x[2];
	}
	out[0] = sqrt(m - hypot(h, b));
	out[1] = sqrt(m + h);
	out[2] = sqrt(m + b);
	out[3] = sqrt(m - h);
	*f = out[0];
	return 0;
}

static void test_family(void **state)
{
	gsl_rng *r = test_rng(31);
	(void)state;
	for (int ridge = 0; ridge <= 1; ridge++) {
		iso_t t = {ridge};
		ft_ascent a;
		ft_ascent_defaults(&a, 3, 4, iso_pieces, &t);
		a.families = 1;
		a.eps_min = 1e-12;
		const double want[3] = {0, 0, ridge ? 0.05 : 0}, fmax = ridge ? sqrt(2.0025) : sqrt(2);
		for (int start = 0; start < 5; start++) {
			double x[3], f;
			for (int i = 0; i < 3; i++)
				x[i] = want[i] + uniform(r, -0.3, 0.3);
			assert_true(ft_ascent_climb(&a, x, &f));
			if (!(fabs(f - fmax) <= 1e-11 && fabs(x[0]) <= 1e-8 && fabs(x[1]) <= 1e-8 &&
			      fabs(x[2] - want[2]) <= (ridge ? 1e-5 : 1e-8))) {
				print_error("%s, start %d: f - max = %.3g at (%.3g, %.3g, %.3g)\n", ridge ? "ridge" : "cone",
				            start, f - fmax, x[0], x[1], x[2]);
				fail();
			}
			assert_true(ft_ascent_stationary(&a, x, f, 1e-9, NULL));
		}
		/* on the ridge below its top: not stationary, and the direction
		 * runs along the ridge */
		if (ridge) {
			double x[3] = {0, 0, -0.2}, dir[3], f;
			iso_pieces(&t, x, (double[4]){0}, &f);
			assert_false(ft_ascent_stationary(&a, x, f, 1e-9, dir));
			assert_true(dir[2] > 0 && fabs(dir[0]) < 1e-6 * dir[2] && fabs(dir[1]) < 1e-6 * dir[2]);
		}
	}
	gsl_rng_free(r);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_segment),
		cmocka_unit_test(test_triangle),
		cmocka_unit_test(test_degenerate),
		cmocka_unit_test(test_random_hulls),
		cmocka_unit_test(test_planes),
		cmocka_unit_test(test_paraboloids_and_cones),
		cmocka_unit_test(test_oblique_ridge),
		cmocka_unit_test(test_quadratic),
		cmocka_unit_test(test_many_pieces),
		cmocka_unit_test(test_stationary),
		cmocka_unit_test(test_family),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
