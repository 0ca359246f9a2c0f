/* Forward kinematics against complex-number products, and the Jacobian of
 * eq. (1) against central finite differences of forward kinematics. */
#include <complex.h>
#include "testutil.h"
#include "ftanalyze/jacobian.h"

/* Joint positions as complex sums: z_{i+1} = z_i + l_i exp(i (theta_0 + .. + theta_i)),
 * the rotations composed by multiplication rather than by summed angles. */
static void positions_complex(const ft_chain *c, const double *theta, double complex *z)
{
	double complex rot = 1;
	z[0] = 0;
	for (int i = 0; i < c->n; i++) {
		rot *= cexp(I * theta[i]);
		z[i + 1] = z[i] + c->length[i] * rot;
	}
}

static void test_positions(void **state)
{
	gsl_rng *r = test_rng(10);
	(void)state;
	for (int t = 0; t < 2000; t++) {
		int n = 2 + t % 31;
		ft_chain c = random_chain(r, n, 1);
		double theta[FT_MAX_LINKS], pos[2 * FT_MAX_LINKS + 2], dir[2 * FT_MAX_LINKS], x[2];
		double complex z[FT_MAX_LINKS + 1];
		for (int i = 0; i < n; i++)
			theta[i] = uniform(r, -PI, PI);
		ft_chain_positions(&c, theta, pos, dir);
		positions_complex(&c, theta, z);
		for (int i = 0; i <= n; i++) {
			assert_close(pos[2 * i], creal(z[i]), 1e-12 * n);
			assert_close(pos[2 * i + 1], cimag(z[i]), 1e-12 * n);
		}
		for (int i = 0; i < n; i++)   /* link directions are unit vectors along the links */
			assert_close(dir[2 * i] * c.length[i], pos[2 * i + 2] - pos[2 * i], 1e-12 * n);
		for (int i = 0; i < n; i++)   /* each link keeps its length */
			assert_close(hypot(pos[2 * i + 2] - pos[2 * i], pos[2 * i + 3] - pos[2 * i + 1]),
			             c.length[i], 1e-12 * n);
		ft_chain_end(&c, theta, x);
		assert_true(x[0] == pos[2 * n] && x[1] == pos[2 * n + 1]);
	}
	gsl_rng_free(r);
}

/* The paper's arm in closed form: x = cos t1 + cos(t1+t2) + cos(t1+t2+t3). */
static void test_paper_arm_end(void **state)
{
	ft_chain c = paper_arm(1.0 / 3);
	double th[3] = {0.3, -1.1, 2.5}, x[2];
	(void)state;
	ft_chain_end(&c, th, x);
	assert_close(x[0], cos(0.3) + cos(0.3 - 1.1) + cos(0.3 - 1.1 + 2.5), 1e-15);
	assert_close(x[1], sin(0.3) + sin(0.3 - 1.1) + sin(0.3 - 1.1 + 2.5), 1e-15);
	double zero[3] = {0, 0, 0};
	ft_chain_end(&c, zero, x);      /* stretched out: the reach of 3 m */
	assert_true(x[0] == 3 && x[1] == 0);
}

static void test_jacobian_finite_differences(void **state)
{
	gsl_rng *r = test_rng(11);
	const double h = 1e-6;
	(void)state;
	for (int t = 0; t < 3000; t++) {
		int n = 2 + t % 15;
		ft_chain c = random_chain(r, n, t % 2);
		double theta[FT_MAX_LINKS], J[2 * FT_MAX_LINKS], reach = 0;
		for (int i = 0; i < n; i++) {
			theta[i] = uniform(r, -PI, PI);
			reach += c.length[i];
		}
		ft_jacobian(&c, theta, J);
		for (int j = 0; j < n; j++) {
			double tp[FT_MAX_LINKS], tm[FT_MAX_LINKS], xp[2], xm[2];
			for (int i = 0; i < n; i++)
				tp[i] = tm[i] = theta[i];
			tp[j] += h;
			tm[j] -= h;
			ft_chain_end(&c, tp, xp);
			ft_chain_end(&c, tm, xm);
			/* central difference: error h^2 reach / 6 plus round-off */
			assert_close(J[2 * j], (xp[0] - xm[0]) / (2 * h), 1e-8 * reach);
			assert_close(J[2 * j + 1], (xp[1] - xm[1]) / (2 * h), 1e-8 * reach);
		}
	}
	gsl_rng_free(r);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_positions),
		cmocka_unit_test(test_paper_arm_end),
		cmocka_unit_test(test_jacobian_finite_differences),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
