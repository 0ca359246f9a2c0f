#include <stdio.h>
#include <math.h>
#include <string.h>
#include "ftanalyze/failure.h"
#include "ftanalyze/simulate.h"

void ft_failure_lock(const ft_chain *c, const double *theta, int j, ft_locked *out)
{
	double pos[2 * FT_MAX_LINKS + 2], abs_[FT_MAX_LINKS];
	int n = c->n, m = 0;

	ft_chain_positions(c, theta, pos, NULL);
	memset(out, 0, sizeof *out);
	/* the reduced chain's links as (from-joint, to-joint) position pairs */
	int from[FT_MAX_LINKS], to[FT_MAX_LINKS];
	if (j == 0) {
		for (int i = 1; i < n; i++, m++) {
			from[m] = i;
			to[m] = i + 1;
		}
		out->cx = pos[2];
		out->cy = pos[3];
	} else {
		for (int i = 0; i < n; i++) {
			if (i == j - 1) {               /* links j-1 and j (0-based) merge */
				from[m] = i;
				to[m] = i + 2;
				out->reduced.mass[m] = c->mass[i] + c->mass[i + 1];
				m++;
				i++;
				continue;
			}
			from[m] = i;
			to[m] = i + 1;
			out->reduced.mass[m] = c->mass[i];
			m++;
		}
	}
	out->reduced.n = m;
	snprintf(out->reduced.name, sizeof out->reduced.name, "%.40s-locked%d", c->name, j + 1);
	double sum = 0, longest = 0;
	for (int i = 0; i < m; i++) {
		double dx = pos[2 * to[i]] - pos[2 * from[i]], dy = pos[2 * to[i] + 1] - pos[2 * from[i] + 1];
		out->reduced.length[i] = hypot(dx, dy);
		if (j == 0)
			out->reduced.mass[i] = c->mass[i + 1];
		abs_[i] = atan2(dy, dx);
		out->theta[i] = i ? remainder(abs_[i] - abs_[i - 1], 2 * FT_PI) : abs_[i];
		sum += out->reduced.length[i];
		longest = fmax(longest, out->reduced.length[i]);
	}
	ft_chain_default_rods(&out->reduced);
	out->rmax = sum;
	out->rmin = fmax(0, 2 * longest - sum);
}

int ft_failure_reaches(const ft_locked *l, double x, double y)
{
	double r = hypot(x - l->cx, y - l->cy);

	return r >= l->rmin - 1e-12 && r <= l->rmax + 1e-12;
}

int ft_failure_guaranteed(const ft_locked *lk, int n, double x, double y)
{
	for (int j = 0; j < n; j++)
		if (!ft_failure_reaches(&lk[j], x, y))
			return 0;
	return 1;
}

ft_status ft_failure_guaranteed_area(const ft_locked *lk, int n, double half, int grid, double *area)
{
	if (grid < 2 || n < 1 || !(half > 0 && isfinite(half)))
		return FT_EINVAL;
	long inside = 0;
	double h = 2 * half / (grid - 1);

	for (int a = 0; a < grid; a++)
		for (int b = 0; b < grid; b++)
			inside += ft_failure_guaranteed(lk, n, -half + a * h, -half + b * h);
	*area = (double)inside * h * h;
	return FT_OK;
}

struct last {
	int n;
	double *theta;
};

/* ft_simulate_pinv's rows: keep the last configuration. */
static int keep_theta(void *ctx, const ft_sim_row *row)
{
	struct last *k = ctx;

	memcpy(k->theta, row->theta, sizeof(double) * (size_t)k->n);
	return 0;
}

/* The head of the path, p->t[0] to at, simulated: its last row is at at. */
ft_status ft_failure_pinv_config(const ft_chain *c, const ft_path *p, const double *theta0, double at, double dt,
                                 double tol, double *theta, double *when)
{
	ft_path *head;
	ft_status st = at > p->t[0] ? ft_path_sub(p, p->t[0], at, 0, 0, &head) : FT_EINVAL;
	struct last k = {c->n, theta};

	if (st)
		return st;
	ft_sim_opts o = {0, dt, tol, FT_SIM_MAX_STEPS, NULL};
	ft_sim_fail fail;
	st = ft_simulate_pinv(c, head, theta0, &o, keep_theta, &k, &fail);
	ft_path_free(head);
	*when = fail.t;
	return st;
}

/* The samples are at + (end - at) s / steps (so the last is the end), the
 * chord from each sample to the next counted by the later one. */
ft_status ft_failure_outside(const ft_locked *k, const ft_path *p, double at, int steps, ft_outside *out)
{
	double t1 = p->t[p->n - 1], len_out = 0, len = 0, prev[2], v[2];

	if (!(at >= p->t[0] && at < t1) || steps < 1)
		return FT_EINVAL;
	*out = (ft_outside){0, 0, 0};
	ft_path_on(p, ft_path_segment(p, at), at, prev, v);
	for (int s = 1; s <= steps; s++) {
		double t = at + (t1 - at) * s / steps, x[2];
		ft_path_on(p, ft_path_segment(p, t), t, x, v);
		double dl = hypot(x[0] - prev[0], x[1] - prev[1]);
		len += dl;
		if (!ft_failure_reaches(k, x[0], x[1])) {
			len_out += dl;
			if (!out->leaves) {
				out->leaves = 1;
				out->first = t;
			}
		}
		prev[0] = x[0];
		prev[1] = x[1];
	}
	out->fraction = len_out / len;
	return FT_OK;
}

struct track {
	const ft_locked *k;
	ft_track *v;
};

/* A row of the locked arm's run: the path is in the reduced chain's base
 * frame, so the annulus is about 0. */
static int track_row(void *ctx, const ft_sim_row *row)
{
	struct track *u = ctx;
	double x[2];

	ft_chain_end(&u->k->reduced, row->theta, x);
	double e = hypot(x[0] - row->xd[0], x[1] - row->xd[1]), r = hypot(row->xd[0], row->xd[1]);
	u->v->err = fmax(u->v->err, e);
	if (r < u->k->rmin - 1e-12 || r > u->k->rmax + 1e-12)
		u->v->end = FT_TRACK_UNREACHABLE;
	else if (e > FT_TRACK_MAX_ERROR)
		u->v->end = FT_TRACK_OFF_PATH;
	else
		return 0;
	u->v->t = row->t;
	return 1;
}

ft_status ft_failure_track(const ft_locked *k, const ft_path *p, double at, double dt, double tol, ft_track *out)
{
	ft_path *rest;
	ft_status st = at >= p->t[0] ? ft_path_sub(p, at, p->t[p->n - 1], k->cx, k->cy, &rest) : FT_EINVAL;
	struct track u = {k, out};
	ft_sim_opts o = {0, dt, tol, FT_SIM_MAX_STEPS, NULL};
	ft_sim_fail fail;

	if (st)
		return st;
	*out = (ft_track){FT_TRACK_COMPLETES, at, 0};
	st = ft_simulate_pinv(&k->reduced, rest, k->theta, &o, track_row, &u, &fail);
	ft_path_free(rest);
	if (st == FT_ESINGULAR || st == FT_EMAXITER) {  /* the locked arm cannot follow on */
		out->end = FT_TRACK_SINGULAR;
		out->t = fail.t;
	}
	return st == FT_ENOMEM ? st : FT_OK;
}
