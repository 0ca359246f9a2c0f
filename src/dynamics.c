#include <math.h>
#include <string.h>
#include "ftanalyze/dynamics.h"
#include "ftanalyze/inertia.h"
#include "ftanalyze/jacobian.h"
#include "ftanalyze/linalg.h"

static double cross(double ax, double ay, double bx, double by)
{
	return ax * by - ay * bx;
}

/* The planar Newton-Euler pass.  Outward: link i's angular velocity w and
 * acceleration al (sums of the rates and accelerations up to joint i), the
 * acceleration of joint i (a) and of its centre of mass, a point at offset
 * d along the link having a + al perp(d) - w^2 d.  Inward: the force f
 * link i-1 exerts on link i at joint i is m_i a_c + f_(i+1), its moment
 * about joint i (the joint's torque) I_i al + s_i x m_i a_c + r_i x f_(i+1)
 * + tau_(i+1), s_i and r_i the offsets of the centre of mass and of joint
 * i+1.  tip (or NULL) receives the end effector's acceleration. */
static void newton_euler(const ft_chain *c, const double *theta, const double *qd, const double *qdd, double *tau,
                         double tip[2])
{
	int n = c->n;
	double ux[FT_MAX_LINKS], uy[FT_MAX_LINKS], acx[FT_MAX_LINKS], acy[FT_MAX_LINKS], al[FT_MAX_LINKS];
	double phi = 0, w = 0, alpha = 0, ax = 0, ay = 0;

	for (int i = 0; i < n; i++) {
		phi += theta[i];
		w += qd ? qd[i] : 0;
		alpha += qdd ? qdd[i] : 0;
		ux[i] = cos(phi);
		uy[i] = sin(phi);
		al[i] = alpha;
		double d = c->com[i], l = c->length[i];
		acx[i] = ax + alpha * -d * uy[i] - w * w * d * ux[i];
		acy[i] = ay + alpha * d * ux[i] - w * w * d * uy[i];
		ax += alpha * -l * uy[i] - w * w * l * ux[i];
		ay += alpha * l * ux[i] - w * w * l * uy[i];
	}
	if (tip) {
		tip[0] = ax;
		tip[1] = ay;
	}
	if (!tau)
		return;
	double fx = 0, fy = 0, t = 0;
	for (int i = n - 1; i >= 0; i--) {
		double m = c->mass[i], d = c->com[i], l = c->length[i];
		double mx = m * acx[i], my = m * acy[i];
		t += c->inertia[i] * al[i] + cross(d * ux[i], d * uy[i], mx, my) + cross(l * ux[i], l * uy[i], fx, fy);
		fx += mx;
		fy += my;
		tau[i] = t;
	}
}

void ft_dyn_inverse(const ft_chain *c, const double *theta, const double *thetadot, const double *thetaddot,
                    double *tau)
{
	newton_euler(c, theta, thetadot, thetaddot, tau, NULL);
}

void ft_dyn_tip_bias(const ft_chain *c, const double *theta, const double *thetadot, double a[2])
{
	newton_euler(c, theta, thetadot, NULL, NULL, a);
}

ft_status ft_dyn_forward(const ft_chain *c, const double *theta, const double *thetadot, const double *tau,
                         double *thetaddot)
{
	int n = c->n;
	double M[FT_MAX_LINKS * FT_MAX_LINKS], h[FT_MAX_LINKS];

	ft_inertia(c, theta, M);
	newton_euler(c, theta, thetadot, NULL, h, NULL);
	for (int i = 0; i < n; i++)
		thetaddot[i] = (tau ? tau[i] : 0) - h[i];
	if (ft_linalg_chol_factor(n, M))
		return FT_EINERTIA;
	ft_linalg_chol_subst(n, M, 1, thetaddot);
	return FT_OK;
}

double ft_dyn_energy(const ft_chain *c, const double *theta, const double *thetadot)
{
	int n = c->n;
	double M[FT_MAX_LINKS * FT_MAX_LINKS], e = 0;

	ft_inertia(c, theta, M);
	for (int i = 0; i < n; i++)
		for (int j = 0; j < n; j++)
			e += thetadot[i] * M[i + n * j] * thetadot[j];
	return e / 2;
}

/* One solve with M_ff's Cholesky factor for the m + 1 right-hand sides
 * [M_fa h_f]: Z = M_ff^-1 M_fa (k x m) and z = M_ff^-1 h_f. */
ft_status ft_dyn_swing(const ft_chain *c, const double *theta, const double *thetadot, unsigned long failed,
                       double *SJ, double bias[2], const double *thetadd_a, double *thetaddot, double *tau)
{
	int n = c->n, F[FT_MAX_LINKS], A[FT_MAX_LINKS], k = 0, m = 0;
	double M[FT_MAX_LINKS * FT_MAX_LINKS], Mff[FT_MAX_LINKS * FT_MAX_LINKS], h[FT_MAX_LINKS];
	double J[2 * FT_MAX_LINKS], Z[FT_MAX_LINKS * (FT_MAX_LINKS + 1)], tip[2];

	for (int j = 0; j < n; j++) {
		if (failed >> j & 1)
			F[k++] = j;
		else
			A[m++] = j;
	}
	if (k == 0 || m == 0 || (n < (int)(8 * sizeof failed) && failed >> n))
		return FT_EINVAL;
	ft_inertia(c, theta, M);
	ft_jacobian(c, theta, J);
	newton_euler(c, theta, thetadot, NULL, h, tip);
	for (int a = 0; a < k; a++) {
		for (int b = 0; b < k; b++)
			Mff[a + k * b] = M[F[a] + n * F[b]];
		for (int b = 0; b < m; b++)
			Z[a + k * b] = M[F[a] + n * A[b]];
		Z[a + k * m] = h[F[a]];
	}
	if (ft_linalg_chol_factor(k, Mff))
		return FT_EINERTIA;
	ft_linalg_chol_subst(k, Mff, m + 1, Z);
	for (int r = 0; r < 2; r++) {
		for (int b = 0; SJ && b < m; b++) {
			double s = J[2 * A[b] + r];
			for (int a = 0; a < k; a++)
				s -= J[2 * F[a] + r] * Z[a + k * b];
			SJ[r + 2 * b] = s;
		}
		if (bias) {
			double s = tip[r];
			for (int a = 0; a < k; a++)
				s -= J[2 * F[a] + r] * Z[a + k * m];
			bias[r] = s;
		}
	}
	if (!thetadd_a || !thetaddot)
		return FT_OK;
	for (int b = 0; b < m; b++)
		thetaddot[A[b]] = thetadd_a[b];
	for (int a = 0; a < k; a++) {
		double s = -Z[a + k * m];
		for (int b = 0; b < m; b++)
			s -= Z[a + k * b] * thetadd_a[b];
		thetaddot[F[a]] = s;
	}
	if (tau)
		newton_euler(c, theta, thetadot, thetaddot, tau, NULL);
	return FT_OK;
}
