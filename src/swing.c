#include <math.h>
#include <stdbool.h>
#include <string.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include "ftanalyze/dynamics.h"
#include "ftanalyze/jacobian.h"
#include "ftanalyze/linalg.h"
#include "ftanalyze/simulate.h"
#include "ftanalyze/swing.h"

/* A run: the rest of the path (from 0 in its segments), the integrator and
 * its state y = (theta, theta') at t, and how the run ended. */
struct swing {
	const ft_chain *c;
	const ft_path *p;
	int seg;
	unsigned long failed;
	int healthy;            /* m, the healthy joints */
	const ft_swing_opts *o;
	double min_sigma;       /* FT_SWING_MIN_SIGMA times the reach */
	gsl_odeiv2_driver *d;
	double t, y[2 * FT_MAX_LINKS];
	ft_status why;          /* a failed evaluation's status (FT_ESINGULAR: SJ_F rank deficient) */
	ft_status status;       /* the run's, when a row stops it */
	bool limited;
	ft_swing_out out;
	void *ctx;
	ft_track *res;
};

/* The control law at (t, y) on the current segment: theta'' (n), the
 * torques (or NULL), sigma_min(SJ_F) and the end effector x. */
static ft_status accel(const struct swing *s, double t, const double *y, double *qdd, double *tau, double *sigma,
                       double x[2])
{
	const ft_chain *c = s->c;
	int n = c->n, m = s->healthy;
	double SJ[2 * FT_MAX_LINKS], bias[2], J[2 * FT_MAX_LINKS], xd[2], vd[2], v[2] = {0, 0}, sv[2];
	double b[FT_MAX_LINKS] = {0}, qa[FT_MAX_LINKS];     /* ft_linalg_min_norm writes all n of b */
	const double *qd = y + n;
	ft_status st = ft_dyn_swing(c, y, qd, s->failed, SJ, bias, NULL, NULL, NULL);

	if (st)
		return st;
	ft_linalg_sv2(m, SJ, SJ + 1, 2, sv);
	*sigma = sv[1];
	ft_chain_end(c, y, x);
	ft_jacobian(c, y, J);
	for (int j = 0; j < n; j++) {
		v[0] += J[2 * j] * qd[j];
		v[1] += J[2 * j + 1] * qd[j];
	}
	ft_path_on(s->p, s->seg, t, xd, vd);
	for (int r = 0; r < 2; r++)
		b[r] = s->o->kd * (vd[r] - v[r]) + s->o->kp * (xd[r] - x[r]) - bias[r];
	if (m == 1) {
		/* one column: the least-squares acceleration, as the locked arm's rate */
		double ss = SJ[0] * SJ[0] + SJ[1] * SJ[1];
		if (!(ss > 0))
			return FT_ESINGULAR;
		qa[0] = (SJ[0] * b[0] + SJ[1] * b[1]) / ss;
	} else {
		/* SJ_F theta''_a = b, underdetermined: the minimum norm (dgels's LQ) */
		int info = ft_linalg_min_norm(m, SJ, b);
		if (info != 0)
			return FT_ESINGULAR;
		memcpy(qa, b, sizeof(double) * (size_t)m);
	}
	return ft_dyn_swing(c, y, qd, s->failed, NULL, NULL, qa, qdd, tau);
}

static int rhs(double t, const double y[], double dydt[], void *params)
{
	struct swing *s = params;
	int n = s->c->n;
	double sigma, x[2];

	memcpy(dydt, y + n, sizeof(double) * (size_t)n);
	if ((s->why = accel(s, t, y, dydt + n, NULL, &sigma, x)) != FT_OK)
		return GSL_EBADFUNC;
	return GSL_SUCCESS;
}

/* End the run at t with verdict e: 1. */
static int lost(struct swing *s, ft_track_end e, double t)
{
	s->res->end = e;
	s->res->t = t;
	s->status = FT_OK;
	return 1;
}

/* Integrate to t1, each step checked against the limits and SJ_F's
 * singular values; the loop of gsl_odeiv2_driver_apply, as simulate.c's. */
static int advance(struct swing *s, double t1)
{
	gsl_odeiv2_driver *d = s->d;
	double SJ[2 * FT_MAX_LINKS], sv[2];

	for (long k = 0; s->t < t1; k++) {
		int st = k < s->o->max_steps ? gsl_odeiv2_evolve_apply(d->e, d->c, d->s, d->sys, &s->t, t1, &d->h, s->y)
		                             : GSL_EMAXITER;
		if (st != GSL_SUCCESS) {
			if (st == GSL_EBADFUNC && s->why != FT_ESINGULAR) {
				s->status = s->why;     /* no LAPACK, or a singular M_ff */
				return -1;
			}
			return lost(s, FT_TRACK_SINGULAR, s->t);
		}
		if (s->limited && ft_chain_outside(s->c, s->y) >= 0)
			return lost(s, FT_TRACK_LIMIT, s->t);
		if ((s->why = ft_dyn_swing(s->c, s->y, s->y + s->c->n, s->failed, SJ, NULL, NULL, NULL, NULL))) {
			s->status = s->why;
			return -1;
		}
		ft_linalg_sv2(s->healthy, SJ, SJ + 1, 2, sv);
		if (sv[1] < s->min_sigma)
			return lost(s, FT_TRACK_SINGULAR, s->t);
	}
	return 0;
}

/* A row of the schedule: integrate to it on its segment (afresh on each
 * one), pass it on, check it. */
static int row(void *ctx, double t, int seg)
{
	struct swing *s = ctx;
	const ft_chain *c = s->c;
	int n = c->n, rc;
	ft_swing_row r;

	if (seg != s->seg) {
		s->seg = seg;
		gsl_odeiv2_driver_reset(s->d);
	}
	if ((rc = advance(s, t)))
		return rc;
	memset(&r, 0, sizeof r);
	r.t = t;
	r.segment = seg;
	ft_path_on(s->p, seg, t, r.xd, r.vd);
	memcpy(r.theta, s->y, sizeof(double) * (size_t)n);
	memcpy(r.thetadot, s->y + n, sizeof(double) * (size_t)n);
	ft_status st = accel(s, t, s->y, r.thetaddot, r.tau, &r.sigma, r.x);
	if (st == FT_ESINGULAR)
		return lost(s, FT_TRACK_SINGULAR, t);
	if (st) {
		s->status = st;
		return -1;
	}
	r.err = hypot(r.x[0] - r.xd[0], r.x[1] - r.xd[1]);
	r.energy = ft_dyn_energy(c, r.theta, r.thetadot);
	s->res->err = fmax(s->res->err, r.err);
	if (s->out && s->out(s->ctx, &r)) {
		s->status = FT_ESTOPPED;
		return -1;
	}
	if (r.sigma < s->min_sigma)
		return lost(s, FT_TRACK_SINGULAR, t);
	if (!(r.err <= s->o->max_error))
		return lost(s, FT_TRACK_OFF_PATH, t);
	return 0;
}

ft_status ft_swing_track(const ft_chain *c, const ft_path *p, double at, const double *theta,
                         const double *thetadot, unsigned long failed, const ft_swing_opts *o, ft_swing_out out,
                         void *ctx, ft_track *res)
{
	int n = c->n, m = 0;
	unsigned long all = n >= (int)(8 * sizeof all) ? ~0UL : (1UL << n) - 1;

	for (int j = 0; j < n; j++)
		m += !(failed >> j & 1);
	if (!(at >= p->t[0] && at < p->t[p->n - 1]) || !failed || (failed & ~all) || m == 0 || !(o->dt > 0) ||
	    !(o->tol > 0) || !(o->kp >= 0) || !(o->kd >= 0) || !(o->max_error > 0) || o->max_steps < 1)
		return FT_EINVAL;
	ft_path *rest;
	ft_status st = ft_path_sub(p, at, p->t[p->n - 1], 0, 0, &rest);
	if (st)
		return st;
	struct swing s = {.c = c, .p = rest, .seg = 0, .failed = failed, .healthy = m, .o = o,
	                  .min_sigma = FT_SWING_MIN_SIGMA * ft_chain_reach(c), .t = at, .status = FT_OK,
	                  .limited = ft_chain_limited(c), .out = out, .ctx = ctx, .res = res};
	gsl_odeiv2_system sys = {rhs, NULL, (size_t)(2 * n), &s};

	*res = (ft_track){FT_TRACK_COMPLETES, at, 0};
	memcpy(s.y, theta, sizeof(double) * (size_t)n);
	memcpy(s.y + n, thetadot, sizeof(double) * (size_t)n);
	if (!(s.d = gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, o->dt / 10, o->tol, o->tol))) {
		ft_path_free(rest);
		return FT_ENOMEM;
	}
	int rc = ft_simulate_schedule(rest, o->dt, row, &s);
	gsl_odeiv2_driver_free(s.d);
	ft_path_free(rest);
	if (rc == 0)
		res->t = at;
	return rc < 0 ? s.status : FT_OK;
}
