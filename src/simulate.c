#include <math.h>
#include <string.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include "ftanalyze/jacobian.h"
#include "ftanalyze/linalg.h"
#include "ftanalyze/simulate.h"

ft_status ft_simulate_pinv_rates(const ft_chain *c, const double *theta, const double w[2], double *rates)
{
	double J[2 * FT_MAX_LINKS], b[FT_MAX_LINKS] = {w[0], w[1]};
	int n = c->n;

	ft_jacobian(c, theta, J);
	/* J theta-dot = w, underdetermined: dgels gives the minimum-norm
	 * solution through an LQ factorization, which is J+ w */
	int info = ft_linalg_min_norm(n, J, b);
	if (info == FT_LINALG_NO_LAPACK)
		return FT_ELAPACK;
	if (info != 0)
		return FT_ESINGULAR;    /* J is rank deficient: dgels's info > 0 */
	memcpy(rates, b, sizeof(double) * (size_t)n);
	return FT_OK;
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
	return ft_simulate_pinv_rates(s->c, y, w, dydt) ? GSL_EBADFUNC : GSL_SUCCESS;
}

int ft_simulate_schedule(const ft_path *p, double dt, int (*row)(void *ctx, double t, int segment), void *ctx)
{
	double t0 = p->t[0];
	long k = 1;
	int rc = row(ctx, t0, 0);

	for (int seg = 0; rc == 0 && seg < p->n - 1; seg++) {
		double end = p->t[seg + 1];
		if (seg > 0 && (rc = row(ctx, p->t[seg], seg)))     /* the corner, outgoing */
			break;
		for (;;) {
			double next = t0 + (double)k * dt;
			double t = next < end - 1e-9 * dt ? next : end;
			if (t == next || fabs(next - end) <= 1e-9 * dt)
				k++;    /* this grid time is taken, by itself or by the corner */
			if ((rc = row(ctx, t, seg)) || t == end)
				break;
		}
	}
	return rc;
}

/* Grid times t0 + k dt, k >= 1, more than 1e-9 dt before the end, less
 * those taken by an inner corner; the start, the end, and each inner corner
 * twice. */
double ft_simulate_rows(const ft_path *p, double dt)
{
	double rows = fmax(ceil((p->t[p->n - 1] - p->t[0]) / dt - 1e-9) - 1, 0) + 2 + 2.0 * (p->n - 2);

	for (int i = 1; i < p->n - 1; i++) {
		double r = (p->t[i] - p->t[0]) / dt, k = nearbyint(r);
		if (k >= 1 && fabs(r - k) <= 1e-9)
			rows--;
	}
	return rows;
}

struct pinv_run {
	struct sys s;
	gsl_odeiv2_driver *d;
	const ft_sim_opts *o;
	double t, y[FT_MAX_LINKS];
	ft_sim_out out;
	void *ctx;
	ft_sim_fail *fail;
	ft_status status;       /* FT_ESTOPPED, or the integration's failure */
};

/* A row callback's return: non-zero stops the run with FT_ESTOPPED. */
static int stopped(ft_sim_fail *fail, double t, int code)
{
	if (code)
		*fail = (ft_sim_fail){t, t, t, code, FT_OK};
	return code;
}

/* Integrate from u->t to t1: gsl_odeiv2_driver_apply's loop (with its
 * defaults, no hmin and no hmax, the same steps) taken here so as to count
 * the steps against o->max_steps and report each one. */
static int advance(struct pinv_run *u, double t1)
{
	gsl_odeiv2_driver *d = u->d;
	double from = u->t;

	for (long n = 0; u->t < t1; n++) {
		int st = n < u->o->max_steps ? gsl_odeiv2_evolve_apply(d->e, d->c, d->s, d->sys, &u->t, t1, &d->h, u->y)
		                             : GSL_EMAXITER;
		if (st != GSL_SUCCESS) {
			*u->fail = (ft_sim_fail){u->t, from, t1, 0, FT_OK};
			u->status = st == GSL_EMAXITER ? FT_EMAXITER : FT_ESINGULAR;
			return -1;
		}
		if (u->o->progress)
			u->o->progress(u->ctx, u->t);
	}
	return 0;
}

/* A row of the schedule: integrate to t on its segment (the driver starts
 * afresh on each segment: no step straddles a corner), then emit. */
static int pinv_row(void *ctx, double t, int seg)
{
	struct pinv_run *u = ctx;
	ft_sim_row row;
	int rc;

	if (seg != u->s.seg) {
		u->s.seg = seg;
		gsl_odeiv2_driver_reset(u->d);
	}
	if ((rc = advance(u, t)))
		return rc;
	memset(&row, 0, sizeof row);
	row.t = t;
	row.segment = seg;
	ft_path_on(u->s.p, seg, t, row.xd, row.vd);
	memcpy(row.theta, u->y, sizeof(double) * (size_t)u->s.c->n);
	if (rhs(t, u->y, row.thetadot, &u->s) != GSL_SUCCESS) {
		*u->fail = (ft_sim_fail){t, t, t, 0, FT_OK};
		u->status = FT_ESINGULAR;
		return -1;
	}
	return stopped(u->fail, t, u->out(u->ctx, &row));
}

ft_status ft_simulate_pinv(const ft_chain *c, const ft_path *p, const double *theta0, const ft_sim_opts *o,
                           ft_sim_out out, void *ctx, ft_sim_fail *fail)
{
	struct pinv_run u = {{c, p, 0, o->gain}, NULL, o, p->t[0], {0}, out, ctx, fail, FT_ESTOPPED};
	gsl_odeiv2_system sys = {rhs, NULL, (size_t)c->n, &u.s};
	int rc;

	*fail = (ft_sim_fail){p->t[0], p->t[0], p->t[0], 0, FT_OK};
	if (!(u.d = gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, o->dt / 10, o->tol, o->tol)))
		return FT_ENOMEM;
	memcpy(u.y, theta0, sizeof(double) * (size_t)c->n);
	rc = ft_simulate_schedule(p, o->dt, pinv_row, &u);
	gsl_odeiv2_driver_free(u.d);
	return rc ? u.status : FT_OK;
}

#define INVERSE_PI FT_PI

struct inverse_run {
	const ft_chain *c;
	ft_eval *kfm;
	const ft_inverse *inv;
	const ft_path *p;
	ft_sim_out out;
	void *ctx;
	ft_sim_fail *fail;
};

/* A row of the schedule with the inverse function: its configuration at
 * x_d and the central differences along v_d. */
static int inverse_row(void *ctx, double t, int seg)
{
	const double h = 1e-6;
	struct inverse_run *v = ctx;
	double xp[2], xm[2], tp[FT_MAX_LINKS], tm[FT_MAX_LINKS];
	ft_sim_row row;
	ft_status st;

	memset(&row, 0, sizeof row);
	row.t = t;
	row.segment = seg;
	ft_path_on(v->p, seg, t, row.xd, row.vd);
	for (int i = 0; i < 2; i++) {
		xp[i] = row.xd[i] + h * row.vd[i];
		xm[i] = row.xd[i] - h * row.vd[i];
	}
	if ((st = ft_inverse_at(v->inv, v->c, v->kfm, FT_KFM, row.xd, row.theta)) != FT_OK ||
	    (st = ft_inverse_at(v->inv, v->c, v->kfm, FT_KFM, xp, tp)) != FT_OK ||
	    (st = ft_inverse_at(v->inv, v->c, v->kfm, FT_KFM, xm, tm)) != FT_OK) {
		*v->fail = (ft_sim_fail){t, t, t, 0, st};
		return -1;
	}
	for (int i = 0; i < 3; i++)
		row.thetadot[i] = remainder(tp[i] - tm[i], 2 * INVERSE_PI) / (2 * h);
	return stopped(v->fail, t, v->out(v->ctx, &row));
}

ft_status ft_simulate_inverse(const ft_chain *c, ft_eval *kfm, const ft_inverse *inv, const ft_path *p, double dt,
                              ft_sim_out out, void *ctx, ft_sim_fail *fail)
{
	struct inverse_run v = {c, kfm, inv, p, out, ctx, fail};
	int rc;

	*fail = (ft_sim_fail){p->t[0], p->t[0], p->t[0], 0, FT_OK};
	if (c->n != 3)
		return FT_EINVAL;
	rc = ft_simulate_schedule(p, dt, inverse_row, &v);
	return rc == 0 ? FT_OK : rc < 0 ? FT_EDOM : FT_ESTOPPED;
}
