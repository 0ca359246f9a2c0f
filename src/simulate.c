#include <math.h>
#include <string.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include "ftanalyze/failure.h"
#include "ftanalyze/jacobian.h"
#include "ftanalyze/linalg.h"
#include "ftanalyze/simulate.h"

ft_status ft_simulate_free_rates(const ft_chain *c, const double *theta, unsigned long locked, const double w[2],
                                 double *rates)
{
	double J[2 * FT_MAX_LINKS], F[2 * FT_MAX_LINKS], b[FT_MAX_LINKS] = {w[0], w[1]};
	int keep[FT_MAX_LINKS], m = 0, n = c->n;

	for (int j = 0; j < n; j++) {
		rates[j] = 0;
		if (!(locked >> j & 1))
			keep[m++] = j;
	}
	if (m == 0)
		return FT_OK;
	ft_jacobian(c, theta, J);
	ft_linalg_select_columns(2, J, 2, keep, m, F);
	if (m == 1) {
		/* one column f: J+ w = f.w / f.f, the least-squares rate */
		double ff = F[0] * F[0] + F[1] * F[1];
		if (!(ff > 0))
			return FT_ESINGULAR;
		b[0] = (F[0] * w[0] + F[1] * w[1]) / ff;
	} else {
		/* J theta-dot = w, underdetermined: the minimum-norm solution
		 * through an LQ factorization (dgels's), which is J+ w */
		int info = ft_linalg_min_norm(m, F, b);
		if (info != 0)
			return FT_ESINGULAR;    /* J is rank deficient: dgels's info > 0 */
	}
	for (int i = 0; i < m; i++)
		rates[keep[i]] = b[i];
	return FT_OK;
}

ft_status ft_simulate_pinv_rates(const ft_chain *c, const double *theta, const double w[2], double *rates)
{
	return ft_simulate_free_rates(c, theta, 0, w, rates);
}

struct sys {
	const ft_chain *c;
	const ft_path *p;
	int seg;
	double gain;
	unsigned long locked;   /* bit j: joint j's rate is 0 */
	ft_grad *null;          /* the gradient method's null-space term, until a lock */
	double null_gain;
};

/* The gradient method's term: K d on the null space of J, added to rates. */
static ft_status null_term(const struct sys *s, const double *y, double *rates)
{
	double J[2 * FT_MAX_LINKS], Q[2 * FT_MAX_LINKS], d[FT_MAX_LINKS], f;
	int r, n = s->c->n;

	ft_jacobian(s->c, y, J);
	ft_grad_row_basis(n, J, Q, &r);
	ft_status st = ft_grad_direction(s->null, y, Q, r, d, &f);
	if (st != FT_OK)
		return st;
	for (int i = 0; i < n; i++)
		rates[i] += s->null_gain * d[i];
	return FT_OK;
}

static int rhs(double t, const double y[], double dydt[], void *params)
{
	struct sys *s = params;
	double xd[2], vd[2], x[2], w[2];

	ft_path_on(s->p, s->seg, t, xd, vd);
	ft_chain_end(s->c, y, x);
	w[0] = vd[0] + s->gain * (xd[0] - x[0]);
	w[1] = vd[1] + s->gain * (xd[1] - x[1]);
	if (ft_simulate_free_rates(s->c, y, s->locked, w, dydt) != FT_OK)
		return GSL_EBADFUNC;
	if (s->null && !s->locked && null_term(s, y, dydt) != FT_OK)
		return GSL_EBADFUNC;
	return GSL_SUCCESS;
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

/* A run of either method, with its locks: what the rows share. */
struct run {
	struct sys s;           /* the pseudoinverse's system: its segment and locked joints */
	gsl_odeiv2_driver *d;   /* NULL for the inverse function without locks */
	const ft_sim_opts *o;
	double t, y[FT_MAX_LINKS];      /* the configuration at t (the inverse's: its last row's) */
	bool inverse;           /* the inverse function makes the rows (until the first lock) */
	ft_eval *kfm;
	const ft_inverse *inv;
	const ft_sim_lock *locks;
	int nlocks, next;       /* the next lock to come */
	ft_locked arm;          /* the arm as the last lock left it */
	bool any;               /* a row was made, the last at last_t */
	double last_t;
	ft_sim_out out;
	void *ctx;
	ft_sim_fail *fail;
	ft_status status;       /* why a row returned -1 */
	bool limited;           /* the chain has joint limits */
};

/* A row callback's return: non-zero stops the run with FT_ESTOPPED. */
static int stopped(ft_sim_fail *fail, double t, int code)
{
	if (code)
		*fail = (ft_sim_fail){t, t, t, code, FT_OK, FT_SIM_FOLLOWS, 0, -1, 0};
	return code;
}

/* Stop with status st at t, between the rows from and to: -1. */
static int fails(struct run *u, ft_status st, double t, double from, double to)
{
	*u->fail = (ft_sim_fail){t, from, to, 0, FT_OK, FT_SIM_FOLLOWS, 0, -1, 0};
	u->status = st;
	return -1;
}

/* Stop at t if theta leaves the joint limits (within them at from): -1
 * with FT_EDOM, else 0. */
static int check_limits(struct run *u, const double *theta, double from, double t)
{
	int j = ft_chain_outside(u->s.c, theta);

	if (j < 0)
		return 0;
	*u->fail = (ft_sim_fail){t, from, t, 0, FT_OK, FT_SIM_LIMIT, 0, j, theta[j]};
	u->status = FT_EDOM;
	return -1;
}

/* Integrate from u->t to t1: gsl_odeiv2_driver_apply's loop (with its
 * defaults, no hmin and no hmax, the same steps) taken here so as to count
 * the steps against o->max_steps and report each one. */
static int advance(struct run *u, double t1)
{
	gsl_odeiv2_driver *d = u->d;
	double from = u->t;

	for (long n = 0; u->t < t1; n++) {
		double before = u->t;
		int st = n < u->o->max_steps ? gsl_odeiv2_evolve_apply(d->e, d->c, d->s, d->sys, &u->t, t1, &d->h, u->y)
		                             : GSL_EMAXITER;
		if (st != GSL_SUCCESS)
			return fails(u, st == GSL_EMAXITER ? FT_EMAXITER : FT_ESINGULAR, u->t, from, t1);
		if (u->limited && check_limits(u, u->y, before, u->t))
			return -1;
		if (u->o->progress)
			u->o->progress(u->ctx, u->t);
	}
	return 0;
}

/* Is a row of the locked arm on the path?  0, or -1 with FT_EDOM. */
static int check_locked(struct run *u, const ft_sim_row *row)
{
	double x[2];

	ft_chain_end(u->s.c, row->theta, x);
	double e = hypot(x[0] - row->xd[0], x[1] - row->xd[1]);
	ft_sim_lost lost = !ft_failure_reaches(&u->arm, row->xd[0], row->xd[1]) ? FT_SIM_UNREACHABLE
	                   : e > FT_TRACK_MAX_ERROR ? FT_SIM_OFF_PATH : FT_SIM_FOLLOWS;
	if (lost == FT_SIM_FOLLOWS)
		return 0;
	*u->fail = (ft_sim_fail){row->t, row->t, row->t, 0, FT_OK, lost, e, -1, 0};
	u->status = FT_EDOM;
	return -1;
}

/* Pass a row on (checked first if joints are locked). */
static int emit(struct run *u, const ft_sim_row *row)
{
	int rc;

	if (row->locked && (rc = check_locked(u, row)))
		return rc;
	if (u->limited && (rc = check_limits(u, row->theta, u->any ? u->last_t : row->t, row->t)))
		return rc;
	u->any = true;
	u->last_t = row->t;
	return stopped(u->fail, row->t, u->out(u->ctx, row));
}

/* A row of the pseudoinverse: integrate to t on its segment (the driver
 * starts afresh on each segment: no step straddles a corner), then emit. */
static int pinv_row(struct run *u, double t, int seg)
{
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
	row.locked = u->s.locked;
	ft_path_on(u->s.p, seg, t, row.xd, row.vd);
	memcpy(row.theta, u->y, sizeof(double) * (size_t)u->s.c->n);
	if (rhs(t, u->y, row.thetadot, &u->s) != GSL_SUCCESS)
		return fails(u, FT_ESINGULAR, t, t, t);
	return emit(u, &row);
}

/* A row of the inverse function: its configuration at x_d and the central
 * differences along v_d. */
static int inverse_row(struct run *u, double t, int seg)
{
	const double h = 1e-6;
	const ft_chain *c = u->s.c;
	double xp[2], xm[2], tp[FT_MAX_LINKS], tm[FT_MAX_LINKS];
	ft_sim_row row;
	ft_status st;

	memset(&row, 0, sizeof row);
	row.t = t;
	row.segment = seg;
	ft_path_on(u->s.p, seg, t, row.xd, row.vd);
	for (int i = 0; i < 2; i++) {
		xp[i] = row.xd[i] + h * row.vd[i];
		xm[i] = row.xd[i] - h * row.vd[i];
	}
	ft_measure_id m = u->o->inverse_dfm ? FT_DFM : FT_KFM;
	if ((st = ft_inverse_at(u->inv, c, u->kfm, m, row.xd, row.theta)) != FT_OK ||
	    (st = ft_inverse_at(u->inv, c, u->kfm, m, xp, tp)) != FT_OK ||
	    (st = ft_inverse_at(u->inv, c, u->kfm, m, xm, tm)) != FT_OK) {
		fails(u, FT_EDOM, t, t, t);
		u->fail->why = st;
		return -1;
	}
	for (int i = 0; i < c->n; i++)
		row.thetadot[i] = remainder(tp[i] - tm[i], 2 * FT_PI) / (2 * h);
	memcpy(u->y, row.theta, sizeof(double) * (size_t)c->n);
	u->t = t;
	return emit(u, &row);
}

static int method_row(struct run *u, double t, int seg)
{
	return u->inverse ? inverse_row(u, t, seg) : pinv_row(u, t, seg);
}

/* Lock k at its time T: the row of T with the joints locked before (unless
 * the last row was there), then the pseudoinverse of the joints left from
 * the configuration at T, and its row. */
static int lock_row(struct run *u, const ft_sim_lock *k)
{
	int seg = ft_path_segment(u->s.p, k->t), rc, idx[FT_MAX_LINKS], m = 0;

	if (!(u->any && u->last_t == k->t) && (rc = method_row(u, k->t, seg)))
		return rc;
	u->inverse = false;
	u->t = k->t;            /* the pseudoinverse's already */
	u->s.locked |= k->joints;
	u->s.seg = seg;
	gsl_odeiv2_driver_reset(u->d);
	for (int j = 0; j < u->s.c->n; j++)
		if (u->s.locked >> j & 1)
			idx[m++] = j;
	ft_failure_lock_set(u->s.c, u->y, idx, m, &u->arm);
	return pinv_row(u, k->t, seg);
}

/* A row of the schedule, after the locks that come before it. */
static int run_row(void *ctx, double t, int seg)
{
	struct run *u = ctx;
	int rc;

	while (u->next < u->nlocks && u->locks[u->next].t < t)
		if ((rc = lock_row(u, &u->locks[u->next++])))
			return rc;
	return method_row(u, t, seg);
}

/* Locks in increasing time strictly inside p's, each a non-empty set of
 * c's joints, none locked twice. */
static bool locks_ok(const ft_chain *c, const ft_path *p, const ft_sim_lock *locks, int nlocks)
{
	unsigned long all = c->n >= (int)(8 * sizeof all) ? ~0UL : (1UL << c->n) - 1, seen = 0;

	if (nlocks < 0 || (nlocks > 0 && !locks))
		return false;
	for (int i = 0; i < nlocks; i++) {
		const ft_sim_lock *k = &locks[i];
		if (!(k->t > p->t[0] && k->t < p->t[p->n - 1]) || (i > 0 && !(k->t > locks[i - 1].t)) ||
		    !k->joints || (k->joints & ~all) || (k->joints & seen))
			return false;
		seen |= k->joints;
	}
	return true;
}

ft_status ft_simulate_locks(const ft_chain *c, bool inverse, ft_eval *kfm, const ft_inverse *inv, const ft_path *p,
                            const double *theta0, const ft_sim_opts *o, const ft_sim_lock *locks, int nlocks,
                            ft_sim_out out, void *ctx, ft_sim_fail *fail)
{
	struct run u = {.s = {c, p, 0, o->gain, 0, o->null, o->null_gain}, .o = o, .t = p->t[0], .inverse = inverse, .kfm = kfm, .inv = inv,
	                .locks = locks, .nlocks = nlocks, .out = out, .ctx = ctx, .fail = fail, .status = FT_ESTOPPED,
	                .limited = ft_chain_limited(c)};
	gsl_odeiv2_system sys = {rhs, NULL, (size_t)c->n, &u.s};
	int rc;

	*fail = (ft_sim_fail){p->t[0], p->t[0], p->t[0], 0, FT_OK, FT_SIM_FOLLOWS, 0, -1, 0};
	if (!locks_ok(c, p, locks, nlocks))
		return FT_EINVAL;
	if ((!inverse || nlocks > 0) &&
	    !(u.d = gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, o->dt / 10, o->tol, o->tol)))
		return FT_ENOMEM;
	if (!inverse)
		memcpy(u.y, theta0, sizeof(double) * (size_t)c->n);
	rc = ft_simulate_schedule(p, o->dt, run_row, &u);
	if (u.d)
		gsl_odeiv2_driver_free(u.d);
	return rc ? u.status : FT_OK;
}

ft_status ft_simulate_pinv(const ft_chain *c, const ft_path *p, const double *theta0, const ft_sim_opts *o,
                           ft_sim_out out, void *ctx, ft_sim_fail *fail)
{
	return ft_simulate_locks(c, false, NULL, NULL, p, theta0, o, NULL, 0, out, ctx, fail);
}

ft_status ft_simulate_inverse(const ft_chain *c, ft_eval *kfm, const ft_inverse *inv, const ft_path *p, double dt,
                              ft_sim_out out, void *ctx, ft_sim_fail *fail)
{
	ft_sim_opts o = {.gain = 0, .dt = dt, .tol = 1e-10, .max_steps = FT_SIM_MAX_STEPS, .progress = NULL};

	return ft_simulate_locks(c, true, kfm, inv, p, NULL, &o, NULL, 0, out, ctx, fail);
}
