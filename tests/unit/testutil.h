/* Shared by the unit tests: cmocka, a seeded generator, tolerance checks that
 * treat NaN as a failure, random chains, and the closed-form singular values
 * of a 2 x 2 matrix (the independent reference for LAPACK). */
#ifndef FTANALYZE_TESTUTIL_H
#define FTANALYZE_TESTUTIL_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_rng.h>
#include "ftanalyze/chain.h"
#include "ftanalyze/measure.h"
#include "ftanalyze/path.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180)

/* |a - b| <= tol; NaN never passes. */
#define assert_close(a, b, tol) do { \
	double a_ = (a), b_ = (b), t_ = (tol); \
	if (!(fabs(a_ - b_) <= t_)) { \
		print_error("%s = %.17g\n%s = %.17g\n|diff| = %.3g > %.3g\n", #a, a_, #b, b_, \
		            fabs(a_ - b_), t_); \
		fail(); \
	} \
} while (0)

/* |a - b| <= rel * max(|a|, |b|, floor). */
#define assert_rel(a, b, rel, floor) do { \
	double ar_ = (a), br_ = (b); \
	double sc_ = fmax(fmax(fabs(ar_), fabs(br_)), (floor)); \
	assert_close(ar_, br_, (rel) * sc_); \
} while (0)

/* FT_TEST_SCALE (default 1): the factor on a test's random counts. */
static inline double test_scale(void)
{
	const char *s = getenv("FT_TEST_SCALE");
	double v = s ? atof(s) : 1;
	return v > 0 ? v : 1;
}

/* The tests' own kinematics and inertia of chain c at theta, from the link
 * angles, without the project's code: J (2 x n) and M (n x n), column-major,
 * the joint positions p (n + 1 points) and the centres of mass cm (n); any
 * of them may be NULL. */
static inline void test_arm(const ft_chain *c, const double *theta, double *J, double *M, double *p, double *cm)
{
	int n = c->n;
	double px[FT_MAX_LINKS + 1], py[FT_MAX_LINKS + 1], cx[FT_MAX_LINKS], cy[FT_MAX_LINKS], phi = 0;

	px[0] = py[0] = 0;
	for (int i = 0; i < n; i++) {
		phi += theta[i];
		px[i + 1] = px[i] + c->length[i] * cos(phi);
		py[i + 1] = py[i] + c->length[i] * sin(phi);
		cx[i] = px[i] + c->com[i] * cos(phi);
		cy[i] = py[i] + c->com[i] * sin(phi);
	}
	for (int q = 0; J && q < n; q++) {
		J[2 * q] = -(py[n] - py[q]);
		J[2 * q + 1] = px[n] - px[q];
	}
	if (M) {
		memset(M, 0, sizeof(double) * (size_t)(n * n));
		for (int i = 0; i < n; i++)
			for (int q = 0; q <= i; q++)
				for (int r = 0; r <= i; r++)
					M[q + n * r] += c->mass[i] * ((cy[i] - py[q]) * (cy[i] - py[r]) +
					                              (cx[i] - px[q]) * (cx[i] - px[r])) + c->inertia[i];
	}
	for (int i = 0; p && i <= n; i++) {
		p[2 * i] = px[i];
		p[2 * i + 1] = py[i];
	}
	for (int i = 0; cm && i < n; i++) {
		cm[2 * i] = cx[i];
		cm[2 * i + 1] = cy[i];
	}
}

/* B := P^-1 B for the q x q matrix P (column-major) and B q x nb, by LU
 * (GSL): the tests' own solver, independent of the code under test. */
static inline void test_lu_solve(int q, const double *P, int nb, double *B)
{
	gsl_matrix *G = gsl_matrix_alloc((size_t)q, (size_t)q);
	gsl_permutation *perm = gsl_permutation_alloc((size_t)q);
	gsl_vector *x = gsl_vector_alloc((size_t)q);
	int sign;

	for (int a = 0; a < q; a++)
		for (int b = 0; b < q; b++)
			gsl_matrix_set(G, (size_t)a, (size_t)b, P[a + q * b]);
	gsl_linalg_LU_decomp(G, perm, &sign);
	for (int c = 0; c < nb; c++) {
		gsl_vector_view v = gsl_vector_view_array(B + q * c, (size_t)q);
		gsl_linalg_LU_solve(G, perm, &v.vector, x);
		gsl_vector_memcpy(&v.vector, x);
	}
	gsl_vector_free(x);
	gsl_permutation_free(perm);
	gsl_matrix_free(G);
}

static inline gsl_rng *test_rng(unsigned long seed)
{
	gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
	gsl_rng_set(r, seed);
	return r;
}

static inline double uniform(gsl_rng *r, double lo, double hi)
{
	return lo + (hi - lo) * gsl_rng_uniform(r);
}

/* The paper's arm: unit lengths, thin rods of mass m each. */
static inline ft_chain paper_arm(double m)
{
	ft_chain c = {.n = 3};
	for (int i = 0; i < 3; i++) {
		c.length[i] = 1;
		c.mass[i] = m;
	}
	ft_chain_default_rods(&c);
	return c;
}

/* A random chain of n links: lengths in [0.2, 2], masses in [0.1, 3], and,
 * unless rods, centre-of-mass offsets anywhere in [-0.5 l, 1.5 l] and
 * inertias in [0, m l^2 / 4]. */
static inline ft_chain random_chain(gsl_rng *r, int n, int rods)
{
	ft_chain c = {.n = n};
	for (int i = 0; i < n; i++) {
		c.length[i] = uniform(r, 0.2, 2);
		c.mass[i] = uniform(r, 0.1, 3);
		if (!rods) {
			c.com[i] = uniform(r, -0.5, 1.5) * c.length[i];
			c.inertia[i] = uniform(r, 0, 0.25) * c.mass[i] * c.length[i] * c.length[i];
		}
	}
	c.com_given = c.inertia_given = !rods;
	ft_chain_default_rods(&c);
	return c;
}

/* Singular values of [a b; c d] (row-major) in closed form:
 * s1,2 = (sqrt((a+d)^2 + (c-b)^2) +- sqrt((a-d)^2 + (b+c)^2)) / 2. */
static inline void svd2_closed(double a, double b, double c, double d, double s[2])
{
	double p = hypot(a + d, c - b), q = hypot(a - d, b + c);
	s[0] = (p + q) / 2;
	s[1] = fabs(p - q) / 2;
}

/* An evaluator the test needs: made, or the test fails. */
static inline ft_eval *test_eval(const ft_chain *c, int k, unsigned want)
{
	ft_eval *e = NULL;

	assert_int_equal(ft_measure_eval_create(c, k, want, &e), FT_OK);
	return e;
}


/* A path of n waypoints at constant speed, times from t0 (as ft_path_read
 * makes them); free with ft_path_free. */
static inline ft_path *waypoints_path(int n, const double *xy, double speed, double t0)
{
	ft_path *p = calloc(1, sizeof *p);
	assert_non_null(p);
	p->t = malloc(sizeof(double) * (size_t)n);
	p->x = malloc(sizeof(double) * (size_t)n);
	p->y = malloc(sizeof(double) * (size_t)n);
	assert_true(p->t && p->x && p->y);
	p->n = n;
	p->speed = speed;
	for (int i = 0; i < n; i++) {
		p->x[i] = xy[2 * i];
		p->y[i] = xy[2 * i + 1];
		p->t[i] = i ? p->t[i - 1] + hypot(p->x[i] - p->x[i - 1], p->y[i] - p->y[i - 1]) / speed : t0;
	}
	return p;
}

#endif
