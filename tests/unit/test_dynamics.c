/* The planar chain's dynamics (dynamics.h) and the free-swinging tracking
 * (swing.h), against derivations of the test's own: J and M built from the
 * link angles (M = sum m_i Jc_i^T Jc_i + I_i w_i^T w_i, as test_swing.c);
 *  - Newton-Euler's M (unit accelerations, zero rates) equal to that M;
 *  - its Coriolis and centrifugal torques h equal to the Christoffel form
 *    h_i = sum_jk (dM_ij/dq_k - 1/2 dM_jk/dq_i) q'_j q'_k, the derivatives
 *    central differences of the test's M;
 *  - J' q' equal to the second difference of the end effector along
 *    theta + theta' t;
 *  - all joints free (tau = 0), integrated for 3 s by GSL's rk8pd: the
 *    kinetic energy 1/2 q'^T M q' and the angular momentum about the base
 *    sum m_i (c_i x v_i) + I_i w_i (the test's link velocities) conserved;
 *  - at rest, the free-swinging Jacobian against M theta'' = tau solved by
 *    LU with tau_f = 0 (unknowns theta''_f and tau_a): J theta'' = SJ_F a;
 *    in motion, x'' = SJ_F a + bias against the second difference of the
 *    end effector along the solution of the full equations;
 *  - the tracking: at rest nothing moves; a free joint's torque zero, and
 *    the change of kinetic energy the work of the torques along the run;
 *    a point mass on a massless free last link singular at once; the
 *    verdicts off-path and limit; survival's free mode: the method's
 *    rates at the events (a corner's the outgoing J+ v) and its events
 *    those of the tracking.
 * n from 2 to 8 and K from 1 to 3 (K < n) throughout. */
#include <string.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_odeiv2.h>
#include "testutil.h"
#include "ftanalyze/dynamics.h"
#include "ftanalyze/linalg.h"
#include "ftanalyze/survival.h"
#include "ftanalyze/swing.h"

#define MAXN 8

static void tip(const ft_chain *c, const double *theta, double x[2])
{
	double p[2 * MAXN + 2] = {0};  /* (GCC 12 cannot see test_arm fill it) */
	test_arm(c, theta, NULL, NULL, p, NULL);
	x[0] = p[2 * c->n];
	x[1] = p[2 * c->n + 1];
}

/* h by the Christoffel symbols of central differences of M. */
static void christoffel_h(const ft_chain *c, const double *theta, const double *qd, double *h)
{
	int n = c->n;
	double dM[MAXN][MAXN * MAXN], Mp[MAXN * MAXN], Mm[MAXN * MAXN], th[MAXN], e = 1e-5;

	for (int k = 0; k < n; k++) {
		memcpy(th, theta, sizeof(double) * (size_t)n);
		th[k] = theta[k] + e;
		test_arm(c, th, NULL, Mp, NULL, NULL);
		th[k] = theta[k] - e;
		test_arm(c, th, NULL, Mm, NULL, NULL);
		for (int i = 0; i < n * n; i++)
			dM[k][i] = (Mp[i] - Mm[i]) / (2 * e);
	}
	for (int i = 0; i < n; i++) {
		h[i] = 0;
		for (int j = 0; j < n; j++)
			for (int k = 0; k < n; k++)
				h[i] += (dM[k][i + n * j] - 0.5 * dM[i][j + n * k]) * qd[j] * qd[k];
	}
}

static double mnorm(int n, const double *M)
{
	double s = 0;
	for (int i = 0; i < n * n; i++)
		s = fmax(s, fabs(M[i]));
	return s;
}

static void test_newton_euler(void **state)
{
	gsl_rng *r = test_rng(16);
	int cases = (int)(40 * test_scale());

	(void)state;
	for (int n = 2; n <= MAXN; n++) {
		for (int t = 0; t < cases; t++) {
			ft_chain c = random_chain(r, n, t % 3 == 0);
			double theta[MAXN], qd[MAXN], M[MAXN * MAXN], tau[MAXN], h[MAXN], hc[MAXN], e[MAXN] = {0};
			for (int i = 0; i < n; i++) {
				theta[i] = uniform(r, -PI, PI);
				qd[i] = uniform(r, -2, 2);
			}
			test_arm(&c, theta, NULL, M, NULL, NULL);
			double Mn = mnorm(n, M);
			/* M's columns: unit accelerations at rest */
			for (int j = 0; j < n; j++) {
				e[j] = 1;
				ft_dyn_inverse(&c, theta, NULL, e, tau);
				e[j] = 0;
				for (int i = 0; i < n; i++)
					assert_close(tau[i], M[i + n * j], 1e-13 * Mn);
			}
			/* h against the Christoffel symbols */
			ft_dyn_inverse(&c, theta, qd, NULL, h);
			christoffel_h(&c, theta, qd, hc);
			for (int i = 0; i < n; i++)
				assert_close(h[i], hc[i], 1e-7 * Mn * 4 * n);
			/* the whole: M theta'' + h, and the forward dynamics back */
			double qdd[MAXN], back[MAXN];
			for (int i = 0; i < n; i++)
				qdd[i] = uniform(r, -3, 3);
			ft_dyn_inverse(&c, theta, qd, qdd, tau);
			for (int i = 0; i < n; i++) {
				double s = hc[i];
				for (int j = 0; j < n; j++)
					s += M[i + n * j] * qdd[j];
				assert_close(tau[i], s, 1e-7 * Mn * 4 * n);
			}
			assert_int_equal(ft_dyn_forward(&c, theta, qd, tau, back), FT_OK);
			double Mc[MAXN * MAXN], x[MAXN];
			memcpy(Mc, M, sizeof Mc);
			for (int i = 0; i < n; i++)
				x[i] = tau[i] - h[i];
			test_lu_solve(n, Mc, 1, x);
			for (int i = 0; i < n; i++)
				assert_rel(back[i], x[i], 1e-8, 1);
			/* J' theta': the second difference along theta + theta' s */
			double a[2], xp[2], x0[2], xm[2], th[MAXN], s = 1e-4;
			ft_dyn_tip_bias(&c, theta, qd, a);
			for (int i = 0; i < n; i++)
				th[i] = theta[i] + s * qd[i];
			tip(&c, th, xp);
			for (int i = 0; i < n; i++)
				th[i] = theta[i] - s * qd[i];
			tip(&c, th, xm);
			tip(&c, theta, x0);
			double scale = ft_chain_reach(&c) * 4 * n;
			for (int d = 0; d < 2; d++)
				assert_close(a[d], (xp[d] - 2 * x0[d] + xm[d]) / (s * s), 1e-5 * scale);
			/* the kinetic energy */
			double en = 0;
			for (int i = 0; i < n; i++)
				for (int j = 0; j < n; j++)
					en += qd[i] * M[i + n * j] * qd[j] / 2;
			assert_rel(ft_dyn_energy(&c, theta, qd), en, 1e-13, 0);
		}
	}
	gsl_rng_free(r);
}

/* The test's angular momentum about the base: each link's centre of mass
 * moves at sum_(j <= i) q'_j perp(c_i - p_j), and turns at sum q'_j. */
static double momentum(const ft_chain *c, const double *theta, const double *qd)
{
	double p[2 * MAXN + 2], cm[2 * MAXN], L = 0, w = 0;

	test_arm(c, theta, NULL, NULL, p, cm);
	for (int i = 0; i < c->n; i++) {
		double vx = 0, vy = 0;
		w += qd[i];
		for (int j = 0; j <= i; j++) {
			vx += -qd[j] * (cm[2 * i + 1] - p[2 * j + 1]);
			vy += qd[j] * (cm[2 * i] - p[2 * j]);
		}
		L += c->mass[i] * (cm[2 * i] * vy - cm[2 * i + 1] * vx) + c->inertia[i] * w;
	}
	return L;
}

static int free_rhs(double t, const double y[], double dydt[], void *params)
{
	const ft_chain *c = params;
	int n = c->n;

	(void)t;
	memcpy(dydt, y + n, sizeof(double) * (size_t)n);
	return ft_dyn_forward(c, y, y + n, NULL, dydt + n) == FT_OK ? GSL_SUCCESS : GSL_EBADFUNC;
}

static void test_conservation(void **state)
{
	gsl_rng *r = test_rng(1998);

	(void)state;
	for (int n = 2; n <= MAXN; n++) {
		for (int t = 0; t < 2; t++) {
			ft_chain c = random_chain(r, n, t == 0);
			double y[2 * MAXN], M[MAXN * MAXN], T = 0;
			for (int i = 0; i < n; i++) {
				y[i] = uniform(r, -PI, PI);
				y[n + i] = uniform(r, -1.5, 1.5);
			}
			gsl_odeiv2_system sys = {free_rhs, NULL, (size_t)(2 * n), &c};
			gsl_odeiv2_driver *d = gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-3, 1e-13, 1e-13);
			test_arm(&c, y, NULL, M, NULL, NULL);
			double e0 = 0, L0 = momentum(&c, y, y + n), Ls = 0;
			for (int i = 0; i < n; i++)
				for (int j = 0; j < n; j++)
					e0 += y[n + i] * M[i + n * j] * y[n + j] / 2;
			/* the momentum's scale: each link's |m c x v| + |I w| */
			for (int i = 0; i < n; i++)
				Ls += fabs(M[i + n * i] * y[n + i]);
			for (int step = 1; step <= 6; step++) {
				assert_int_equal(gsl_odeiv2_driver_apply(d, &T, 0.5 * step, y), GSL_SUCCESS);
				double e = 0;
				test_arm(&c, y, NULL, M, NULL, NULL);
				for (int i = 0; i < n; i++)
					for (int j = 0; j < n; j++)
						e += y[n + i] * M[i + n * j] * y[n + j] / 2;
				assert_rel(e, e0, 1e-9, 0);
				assert_close(momentum(&c, y, y + n), L0, 1e-9 * fmax(Ls, fabs(L0)));
			}
			gsl_odeiv2_driver_free(d);
		}
	}
	gsl_rng_free(r);
}

/* Failed set q of K joints: the test's M theta'' = tau with tau_f = 0 and
 * theta''_a = a, the rows f solved for theta''_f by LU: theta''_f =
 * -M_ff^-1 (M_fa a + h_f), h the Christoffel one (0 at rest). */
static void full_solve(int n, const double *M, const double *h, unsigned long failed, const double *a,
                       double *qdd, double *tau)
{
	int F[MAXN], A[MAXN], k = 0, m = 0;
	double Mff[MAXN * MAXN], rhs[MAXN];

	for (int j = 0; j < n; j++) {
		if (failed >> j & 1)
			F[k++] = j;
		else
			A[m++] = j;
	}
	for (int b = 0; b < m; b++)
		qdd[A[b]] = a[b];
	for (int i = 0; i < k; i++) {
		rhs[i] = -h[F[i]];
		for (int b = 0; b < m; b++)
			rhs[i] -= M[F[i] + n * A[b]] * a[b];
		for (int j = 0; j < k; j++)
			Mff[i + k * j] = M[F[i] + n * F[j]];
	}
	test_lu_solve(k, Mff, 1, rhs);
	for (int i = 0; i < k; i++)
		qdd[F[i]] = rhs[i];
	for (int i = 0; i < n; i++) {
		tau[i] = h[i];
		for (int j = 0; j < n; j++)
			tau[i] += M[i + n * j] * qdd[j];
	}
}

static unsigned long random_set(gsl_rng *r, int n, int k)
{
	unsigned long s = 0;
	while (__builtin_popcountl(s) < k)
		s |= 1UL << gsl_rng_uniform_int(r, (unsigned long)n);
	return s;
}

static void test_swing_at_rest(void **state)
{
	gsl_rng *r = test_rng(1994);
	int cases = (int)(30 * test_scale());

	(void)state;
	for (int n = 2; n <= MAXN; n++) {
		for (int k = 1; k <= 3 && k < n; k++) {
			for (int t = 0; t < cases; t++) {
				ft_chain c = random_chain(r, n, t % 2);
				unsigned long F = random_set(r, n, k);
				int m = n - k;
				double theta[MAXN], zero[MAXN] = {0}, a[MAXN], J[2 * MAXN], M[MAXN * MAXN];
				double qdd[MAXN], tau[MAXN], SJ[2 * MAXN], bias[2], cq[MAXN], ctau[MAXN];
				for (int i = 0; i < n; i++)
					theta[i] = uniform(r, -PI, PI);
				for (int i = 0; i < m; i++)
					a[i] = uniform(r, -2, 2);
				test_arm(&c, theta, J, M, NULL, NULL);
				full_solve(n, M, zero, F, a, qdd, tau);
				assert_int_equal(ft_dyn_swing(&c, theta, zero, F, SJ, bias, a, cq, ctau), FT_OK);
				double scale = ft_chain_reach(&c) * (1 + mnorm(n, M)) * 1e-9;
				for (int d = 0; d < 2; d++) {
					double want = 0, got = 0;
					for (int j = 0; j < n; j++)
						want += J[2 * j + d] * qdd[j];
					for (int b = 0; b < m; b++)
						got += SJ[2 * b + d] * a[b];
					assert_close(got, want, scale);
					assert_close(bias[d], 0, 1e-14);
				}
				for (int j = 0; j < n; j++) {
					assert_rel(cq[j], qdd[j], 1e-8, 1);
					assert_close(ctau[j], tau[j], 1e-9 * (1 + mnorm(n, M)));
					if (F >> j & 1)
						assert_close(ctau[j], 0, 1e-9 * (1 + mnorm(n, M)));
				}
			}
		}
	}
	gsl_rng_free(r);
}

/* In motion: x'' = SJ_F a + bias against the end effector along the
 * test's solution theta'' of the full equations, by second differences of
 * theta(s) = theta + theta' s + theta'' s^2 / 2. */
static void test_swing_in_motion(void **state)
{
	gsl_rng *r = test_rng(14);
	int cases = (int)(20 * test_scale());

	(void)state;
	for (int n = 2; n <= MAXN; n++) {
		for (int k = 1; k <= 3 && k < n; k++) {
			for (int t = 0; t < cases; t++) {
				ft_chain c = random_chain(r, n, t % 2);
				unsigned long F = random_set(r, n, k);
				int m = n - k;
				double theta[MAXN], qd[MAXN], a[MAXN], M[MAXN * MAXN], h[MAXN], qdd[MAXN], tau[MAXN];
				double SJ[2 * MAXN], bias[2];
				for (int i = 0; i < n; i++) {
					theta[i] = uniform(r, -PI, PI);
					qd[i] = uniform(r, -1, 1);
				}
				for (int i = 0; i < m; i++)
					a[i] = uniform(r, -2, 2);
				test_arm(&c, theta, NULL, M, NULL, NULL);
				christoffel_h(&c, theta, qd, h);
				full_solve(n, M, h, F, a, qdd, tau);
				assert_int_equal(ft_dyn_swing(&c, theta, qd, F, SJ, bias, NULL, NULL, NULL), FT_OK);
				double s = 1e-4, th[MAXN], xp[2], x0[2], xm[2];
				for (int i = 0; i < n; i++)
					th[i] = theta[i] + s * qd[i] + s * s * qdd[i] / 2;
				tip(&c, th, xp);
				for (int i = 0; i < n; i++)
					th[i] = theta[i] - s * qd[i] + s * s * qdd[i] / 2;
				tip(&c, th, xm);
				tip(&c, theta, x0);
				double qn = 0;
				for (int i = 0; i < n; i++)
					qn = fmax(qn, fabs(qdd[i]));
				for (int d = 0; d < 2; d++) {
					double got = bias[d];
					for (int b = 0; b < m; b++)
						got += SJ[2 * b + d] * a[b];
					assert_close(got, (xp[d] - 2 * x0[d] + xm[d]) / (s * s),
					             1e-5 * ft_chain_reach(&c) * 4 * n * (1 + qn));
				}
			}
		}
	}
	gsl_rng_free(r);
}

/* The rows of a tracking run, kept. */
struct rows {
	int count, max;
	ft_swing_row *row;
};

static int keep(void *ctx, const ft_swing_row *row)
{
	struct rows *k = ctx;
	if (k->count < k->max)
		k->row[k->count++] = *row;
	return 0;
}

/* The test's minimum-norm joint rates for tip velocity v: J^T (J J^T)^-1 v. */
static void min_norm_rates(int n, const double *J, const double v[2], double *qd)
{
	double a = 0, b = 0, d = 0;
	for (int j = 0; j < n; j++) {
		a += J[2 * j] * J[2 * j];
		b += J[2 * j] * J[2 * j + 1];
		d += J[2 * j + 1] * J[2 * j + 1];
	}
	double det = a * d - b * b, w0 = (d * v[0] - b * v[1]) / det, w1 = (a * v[1] - b * v[0]) / det;
	for (int j = 0; j < n; j++)
		qd[j] = J[2 * j] * w0 + J[2 * j + 1] * w1;
}

static ft_swing_opts opts(double dt)
{
	return (ft_swing_opts){FT_SWING_KP, FT_SWING_KD, FT_SWING_MAX_ERROR, dt, 1e-10, 100000};
}

static void test_track(void **state)
{
	gsl_rng *r = test_rng(7);
	static ft_swing_row buf[2000];
	struct rows k = {0, 2000, buf};

	(void)state;
	if (!ft_linalg_lapack(NULL))
		skip();
	/* at rest: a stationary path, no rates: nothing moves, exactly */
	for (int n = 3; n <= MAXN; n++) {
		ft_chain c = random_chain(r, n, 0);
		double theta[MAXN], zero[MAXN] = {0}, x[2];
		for (int i = 0; i < n; i++)
			theta[i] = uniform(r, -2, 2);
		ft_chain_end(&c, theta, x);     /* the core's: x_d - x exactly 0 */
		double xy[4] = {x[0], x[1], x[0], x[1]};
		ft_path *p = waypoints_path(2, xy, 1, 0);
		p->t[1] = 2;
		ft_swing_opts o = opts(0.1);
		ft_track res;
		k.count = 0;
		assert_int_equal(ft_swing_track(&c, p, 0.5, theta, zero, random_set(r, n, 1 + n % 3), &o, keep,
		                                &k, &res), FT_OK);
		assert_int_equal(res.end, FT_TRACK_COMPLETES);
		assert_true(k.count == 16);
		for (int i = 0; i < k.count; i++)
			for (int j = 0; j < n; j++) {
				assert_close(buf[i].theta[j], theta[j], 1e-15);
				assert_true(buf[i].thetadot[j] == 0);
			}
		ft_path_free(p);
	}
	/* in motion: a 4- and a 6-link arm along a chord, one or two joints free */
	for (int n = 4; n <= 6; n += 2) {
		ft_chain c = random_chain(r, n, 0);
		double theta[MAXN], qd[MAXN], J[2 * MAXN], x[2];
		for (int i = 0; i < n; i++)
			theta[i] = 0.4 + 0.3 * i * (i % 2 ? -1 : 1);
		tip(&c, theta, x);
		double rr = hypot(x[0], x[1]), xy[4] = {x[0], x[1], x[0] - 0.2 * x[1] / rr, x[1] + 0.2 * x[0] / rr};
		ft_path *p = waypoints_path(2, xy, 0.2, 0);
		double v[2] = {(xy[2] - xy[0]) / p->t[1], (xy[3] - xy[1]) / p->t[1]};
		test_arm(&c, theta, J, NULL, NULL, NULL);
		min_norm_rates(n, J, v, qd);
		unsigned long F = n == 4 ? 2 : 1UL << 1 | 1UL << 4;
		ft_swing_opts o = opts(0.001);
		ft_track res;
		k.count = 0;
		assert_int_equal(ft_swing_track(&c, p, 0, theta, qd, F, &o, keep, &k, &res), FT_OK);
		assert_int_equal(res.end, FT_TRACK_COMPLETES);
		assert_true(res.err < 1e-6);
		assert_true(k.count > 100);
		/* the free joints carry no torque; the energy changes by the
		 * healthy torques' work (Simpson on the rows' power tau . q') */
		double work = 0, Mn = 1;
		for (int i = 0; i < k.count; i++)
			for (int j = 0; j < n; j++)
				if (F >> j & 1)
					assert_close(buf[i].tau[j], 0, 1e-9 * Mn);
		int last = (k.count - 1) / 2 * 2;
		for (int i = 0; i <= last; i++) {
			double pw = 0;
			for (int j = 0; j < n; j++)
				pw += buf[i].tau[j] * buf[i].thetadot[j];
			work += pw * (i == 0 || i == last ? 1 : i % 2 ? 4 : 2) * 0.001 / 3;
		}
		/* the test's own energy at the two ends */
		double M0[MAXN * MAXN], M1[MAXN * MAXN], e0 = 0, e1 = 0;
		test_arm(&c, buf[0].theta, NULL, M0, NULL, NULL);
		test_arm(&c, buf[last].theta, NULL, M1, NULL, NULL);
		for (int i = 0; i < n; i++)
			for (int j = 0; j < n; j++) {
				e0 += buf[0].thetadot[i] * M0[i + n * j] * buf[0].thetadot[j] / 2;
				e1 += buf[last].thetadot[i] * M1[i + n * j] * buf[last].thetadot[j] / 2;
			}
		assert_close(e1 - e0, work, 1e-8 * fmax(e0, 1e-3));
		/* and the rates are the derivatives of the angles (central differences) */
		for (int i = 1; i + 1 <= last; i++)
			for (int j = 0; j < n; j++)
				assert_close((buf[i + 1].theta[j] - buf[i - 1].theta[j]) / 0.002, buf[i].thetadot[j], 1e-5);
		ft_path_free(p);
	}
	gsl_rng_free(r);
}

static void test_verdicts(void **state)
{
	(void)state;
	if (!ft_linalg_lapack(NULL))
		skip();
	/* the paper's arm with a point mass on a massless last link: free, it
	 * only pushes along itself, so sigma_min(SJ_3) = 0 (derived in
	 * test_swing.c): singular at T */
	ft_chain c = paper_arm(1.0 / 3);
	c.mass[2] = 0.5;
	c.com[2] = 1;
	c.inertia[2] = 0;
	double theta[3] = {0.3, 1, 2}, qd[3] = {0}, x[2];
	tip(&c, theta, x);
	double xy[4] = {x[0], x[1], x[0] + 0.2, x[1]};
	ft_path *p = waypoints_path(2, xy, 0.1, 0);
	ft_swing_opts o = opts(0.01);
	ft_track res;
	assert_int_equal(ft_swing_track(&c, p, 0, theta, qd, 4, &o, NULL, NULL, &res), FT_OK);
	assert_int_equal(res.end, FT_TRACK_SINGULAR);
	assert_true(res.t == 0);
	/* the paper's arm (thin rods) follows, from rest at the
	 * start (velocity error taken up by the feedback, within 1 cm) */
	c = paper_arm(1.0 / 3);
	assert_int_equal(ft_swing_track(&c, p, 0, theta, qd, 4, &o, NULL, NULL, &res), FT_OK);
	assert_int_equal(res.end, FT_TRACK_COMPLETES);
	assert_true(res.err > 1e-4 && res.err < o.max_error);
	/* without feedback the error of the start's velocity grows: off-path */
	o.kp = o.kd = 0;
	assert_int_equal(ft_swing_track(&c, p, 0, theta, qd, 4, &o, NULL, NULL, &res), FT_OK);
	assert_int_equal(res.end, FT_TRACK_OFF_PATH);
	assert_true(res.t > 0 && res.t < p->t[1]);
	/* one healthy joint: SJ_F is one column, singular at once */
	o = opts(0.01);
	assert_int_equal(ft_swing_track(&c, p, 0, theta, qd, 3, &o, NULL, NULL, &res), FT_OK);
	assert_int_equal(res.end, FT_TRACK_SINGULAR);
	/* a limit on the free joint that it swings past: limit */
	c.limited[2] = true;
	c.lo[2] = 1.99;
	c.hi[2] = 2.01;
	assert_int_equal(ft_swing_track(&c, p, 0, theta, qd, 4, &o, NULL, NULL, &res), FT_OK);
	assert_int_equal(res.end, FT_TRACK_LIMIT);
	assert_true(res.t > 0);
	/* bad arguments */
	assert_int_equal(ft_swing_track(&c, p, 0, theta, qd, 0, &o, NULL, NULL, &res), FT_EINVAL);
	assert_int_equal(ft_swing_track(&c, p, 0, theta, qd, 7, &o, NULL, NULL, &res), FT_EINVAL);
	assert_int_equal(ft_swing_track(&c, p, p->t[1], theta, qd, 4, &o, NULL, NULL, &res), FT_EINVAL);
	ft_path_free(p);
}

/* survival's free mode: the rate recorder keeps at each time the rates of
 * the last row there (at a corner, the outgoing segment's: the test's own
 * minimum-norm J+ v), and each event of ft_survival_run_free is
 * ft_swing_track's from the recorded state. */
static void test_survival_free(void **state)
{
	(void)state;
	if (!ft_linalg_lapack(NULL))
		skip();
	ft_chain c = paper_arm(1.0 / 3);
	double theta0[3] = {0.2, 1.1, 1.6}, x0[2];
	ft_chain_end(&c, theta0, x0);
	double xy[6] = {x0[0], x0[1], x0[0] - 0.2, x0[1] + 0.1, x0[0] - 0.3, x0[1] - 0.1};
	ft_path *p = waypoints_path(3, xy, 0.1, 0);
	double times[4], th[4 * 3], rates[4 * 3], every = p->t[1] / 2;
	long nt = (long)ft_survival_times(p, every, times, 4);
	assert_true(nt >= 3 && times[1] == p->t[1]);    /* the corner is an event */
	ft_survival_rate_recorder rec = {{3, nt, 0, times, th}, rates};
	ft_sim_opts so = {.gain = 0, .dt = every, .tol = 1e-10, .max_steps = 100000};
	ft_sim_fail fail;
	assert_int_equal(ft_simulate_pinv(&c, p, theta0, &so, ft_survival_record_rates, &rec, &fail), FT_OK);
	assert_int_equal(rec.rec.next, nt);
	for (long i = 0; i < nt; i++) {
		double J[2 * MAXN], x[2], v[2], want[MAXN];
		ft_path_on(p, ft_path_segment(p, times[i]), times[i], x, v);
		test_arm(&c, th + 3 * i, J, NULL, NULL, NULL);
		min_norm_rates(3, J, v, want);
		for (int j = 0; j < 3; j++)
			assert_close(rates[3 * i + j], want[j], 1e-9);
	}
	int sets[3] = {0, 1, 2};
	ft_survival_opts o = {0.01, 1e-10, 2};
	ft_swing_opts sw = opts(0.01);
	ft_survival_event ev[4 * 3];
	assert_int_equal(ft_survival_run_free(&c, p, times, th, rates, nt, sets, 1, 3, &o, &sw, ev), FT_OK);
	for (long i = 0; i < nt; i++)
		for (int q = 0; q < 3; q++) {
			ft_track tr;
			assert_int_equal(ft_swing_track(&c, p, times[i], th + 3 * i, rates + 3 * i, 1UL << q, &sw, NULL, NULL,
			                                &tr), FT_OK);
			const ft_survival_event *e = &ev[i * 3 + q];
			assert_int_equal(e->end, tr.end);
			assert_true(e->t == times[i] && e->err == tr.err);
			assert_true(e->lost_at == (tr.end == FT_TRACK_COMPLETES ? p->t[2] : tr.t));
		}
	assert_int_equal(ft_survival_run_free(&c, p, times, th, NULL, nt, sets, 1, 3, &o, &sw, ev), FT_EINVAL);
	ft_path_free(p);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_newton_euler),
		cmocka_unit_test(test_conservation),
		cmocka_unit_test(test_swing_at_rest),
		cmocka_unit_test(test_swing_in_motion),
		cmocka_unit_test(test_track),
		cmocka_unit_test(test_verdicts),
		cmocka_unit_test(test_survival_free),
	};
	gsl_set_error_handler_off();
	return cmocka_run_group_tests(tests, NULL, NULL);
}
