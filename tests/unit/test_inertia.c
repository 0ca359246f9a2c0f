/* The inertia matrix M(theta) of eq. (4) against the kinetic energy of the
 * links computed independently: centre-of-mass positions from complex
 * products, their velocities by central differences, and
 *   2T = sum_i m_i |v_ci|^2 + I_i w_i^2 = thetadot^T M thetadot. */
#include <complex.h>
#include <gsl/gsl_eigen.h>
#include "testutil.h"
#include "ftanalyze/inertia.h"

static void com_positions(const ft_chain *c, const double *theta, double complex *g)
{
	double complex rot = 1, z = 0;
	for (int i = 0; i < c->n; i++) {
		rot *= cexp(I * theta[i]);
		g[i] = z + c->com[i] * rot;
		z += c->length[i] * rot;
	}
}

/* Twice the kinetic energy at theta with joint rates v. */
static double twice_energy(const ft_chain *c, const double *theta, const double *v)
{
	const double h = 1e-5;
	double tp[FT_MAX_LINKS] = {0}, tm[FT_MAX_LINKS] = {0}, w = 0, e = 0;
	double complex gp[FT_MAX_LINKS], gm[FT_MAX_LINKS];
	for (int i = 0; i < c->n; i++) {
		tp[i] = theta[i] + h * v[i];
		tm[i] = theta[i] - h * v[i];
	}
	com_positions(c, tp, gp);
	com_positions(c, tm, gm);
	for (int i = 0; i < c->n; i++) {
		double complex vel = (gp[i] - gm[i]) / (2 * h);
		w += v[i];      /* link i turns at the sum of the rates up to joint i */
		e += c->mass[i] * creal(vel * conj(vel)) + c->inertia[i] * w * w;
	}
	return e;
}

static double quad(const double *M, int n, const double *v)
{
	double s = 0;
	for (int j = 0; j < n; j++)
		for (int k = 0; k < n; k++)
			s += v[j] * M[j + n * k] * v[k];
	return s;
}

static void test_energy(void **state)
{
	gsl_rng *r = test_rng(20);
	(void)state;
	for (int t = 0; t < 1500; t++) {
		int n = 2 + t % 9;
		ft_chain c = random_chain(r, n, t % 3 == 0);
		double theta[FT_MAX_LINKS], M[FT_MAX_LINKS * FT_MAX_LINKS], v[FT_MAX_LINKS];
		for (int i = 0; i < n; i++)
			theta[i] = uniform(r, -PI, PI);
		ft_inertia(&c, theta, M);
		/* random rates */
		for (int i = 0; i < n; i++)
			v[i] = uniform(r, -1, 1);
		double e = twice_energy(&c, theta, v), scale = 0;
		for (int i = 0; i < n; i++)
			scale = fmax(scale, M[i + n * i]);
		/* central differences err by about h^2 = 1e-10 relative to |M| */
		assert_rel(quad(M, n, v), e, 1e-8, scale);
		/* every entry by polarization: M_jk = (E(e_j + e_k) - E(e_j - e_k)) / 4 */
		for (int j = 0; j < n; j++) {
			for (int k = 0; k < n; k++) {
				double a[FT_MAX_LINKS] = {0}, b[FT_MAX_LINKS] = {0};
				a[j] += 1; a[k] += 1;
				b[j] += 1; b[k] -= 1;
				double ref = (twice_energy(&c, theta, a) - twice_energy(&c, theta, b)) / 4;
				assert_rel(M[j + n * k], ref, 1e-8, scale);
			}
		}
	}
	gsl_rng_free(r);
}

static void test_symmetric_positive_definite(void **state)
{
	gsl_rng *r = test_rng(21);
	(void)state;
	for (int t = 0; t < 1000; t++) {
		int n = 2 + t % 31;
		ft_chain c = random_chain(r, n, t % 2);
		double theta[FT_MAX_LINKS], M[FT_MAX_LINKS * FT_MAX_LINKS];
		for (int i = 0; i < n; i++)
			theta[i] = uniform(r, -PI, PI);
		ft_inertia(&c, theta, M);
		gsl_matrix *G = gsl_matrix_alloc(n, n);
		gsl_vector *ev = gsl_vector_alloc(n);
		gsl_eigen_symm_workspace *w = gsl_eigen_symm_alloc(n);
		for (int j = 0; j < n; j++)
			for (int k = 0; k < n; k++) {
				assert_true(M[j + n * k] == M[k + n * j]);
				gsl_matrix_set(G, j, k, M[j + n * k]);
			}
		gsl_eigen_symm(G, ev, w);
		assert_true(gsl_vector_min(ev) > 0);
		gsl_matrix_free(G);
		gsl_vector_free(ev);
		gsl_eigen_symm_free(w);
	}
	gsl_rng_free(r);
}

/* The textbook two-link arm (e.g. Spong, Hutchinson & Vidyasagar, 7.4):
 *   M11 = m1 c1^2 + m2 (l1^2 + c2^2 + 2 l1 c2 cos t2) + I1 + I2
 *   M12 = m2 (c2^2 + l1 c2 cos t2) + I2,   M22 = m2 c2^2 + I2. */
static void test_two_link_closed_form(void **state)
{
	ft_chain c = {.n = 2, .length = {1.3, 0.7}, .mass = {2, 0.5}, .com = {0.4, 0.2},
	              .inertia = {0.3, 0.05}, .com_given = true, .inertia_given = true};
	(void)state;
	for (double t2 = -3; t2 <= 3; t2 += 0.25) {
		double th[2] = {0.7, t2}, M[4];
		ft_inertia(&c, th, M);
		double m1 = 2, m2 = 0.5, l1 = 1.3, c1 = 0.4, c2 = 0.2, I1 = 0.3, I2 = 0.05;
		assert_close(M[0], m1 * c1 * c1 + m2 * (l1 * l1 + c2 * c2 + 2 * l1 * c2 * cos(t2)) + I1 + I2, 1e-14);
		assert_close(M[2], m2 * (c2 * c2 + l1 * c2 * cos(t2)) + I2, 1e-14);
		assert_close(M[3], m2 * c2 * c2 + I2, 1e-14);
	}
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_energy),
		cmocka_unit_test(test_symmetric_positive_definite),
		cmocka_unit_test(test_two_link_closed_form),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
