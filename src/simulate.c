#include <math.h>
#include <string.h>
#include <lapacke.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include "ftanalyze/jacobian.h"
#include "ftanalyze/simulate.h"

int ft_pinv_rates(const ft_chain *c, const double *theta, const double w[2], double *rates)
{
	double J[2 * FT_MAX_LINKS], b[FT_MAX_LINKS] = {w[0], w[1]};
	int n = c->n;

	ft_jacobian(c, theta, J);
	/* J theta-dot = w, underdetermined: dgels gives the minimum-norm
	 * solution through an LQ factorization, which is J+ w */
	if (LAPACKE_dgels(LAPACK_COL_MAJOR, 'N', 2, n, 1, J, 2, b, n) != 0)
		return -1;
	memcpy(rates, b, sizeof(double) * (size_t)n);
	return 0;
}

struct sys {
	const ft_chain *c;
	const ft_path *p;
	int seg;
	double gain;
};

static int rhs(double t, const double y[], double dydt[], void *params)
{
	struct sys *s = params;
	double xd[2], vd[2], x[2], w[2];

	ft_path_on(s->p, s->seg, t, xd, vd);
	ft_chain_end(s->c, y, x);
	w[0] = vd[0] + s->gain * (xd[0] - x[0]);
	w[1] = vd[1] + s->gain * (xd[1] - x[1]);
	return ft_pinv_rates(s->c, y, w, dydt) ? GSL_EBADFUNC : GSL_SUCCESS;
}

static int emit(struct sys *s, double t, const double *y, ft_sim_out out, void *ctx)
{
	ft_sim_row row;

	memset(&row, 0, sizeof row);
	row.t = t;
	row.segment = s->seg;
	ft_path_on(s->p, s->seg, t, row.xd, row.vd);
	memcpy(row.theta, y, sizeof(double) * (size_t)s->c->n);
	if (rhs(t, y, row.thetadot, s) != GSL_SUCCESS)
		return -1;
	return out(ctx, &row);
}

int ft_simulate_pinv(const ft_chain *c, const ft_path *p, const double *theta0, double gain,
                     double dt, double tol, ft_sim_out out, void *ctx, double *when)
{
	struct sys s = {c, p, 0, gain};
	gsl_odeiv2_system sys = {rhs, NULL, (size_t)c->n, &s};
	gsl_odeiv2_driver *d = gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, dt / 10, tol, tol);
	double y[FT_MAX_LINKS], t = p->t[0], t0 = p->t[0];
	long k = 0;
	int rc = 0;

	if (!d)
		return -1;
	memcpy(y, theta0, sizeof(double) * (size_t)c->n);
	if ((rc = emit(&s, t, y, out, ctx)))
		goto out;
	k = 1;
	for (s.seg = 0; s.seg < p->n - 1; s.seg++) {
		double end = p->t[s.seg + 1];
		gsl_odeiv2_driver_reset(d);
		if (s.seg > 0 && (rc = emit(&s, t, y, out, ctx)))   /* the corner, outgoing */
			goto out;
		for (;;) {
			double next = t0 + (double)k * dt;
			double stop = next < end - 1e-9 * dt ? next : end;
			if (gsl_odeiv2_driver_apply(d, &t, stop, y) != GSL_SUCCESS) {
				*when = t;
				rc = -1;
				goto out;
			}
			if ((rc = emit(&s, stop, y, out, ctx)))
				goto out;
			if (stop == end) {
				if (fabs(next - end) <= 1e-9 * dt)
					k++;    /* a grid time on the corner: one row for it */
				break;
			}
			k++;
		}
	}
out:
	gsl_odeiv2_driver_free(d);
	return rc;
}
