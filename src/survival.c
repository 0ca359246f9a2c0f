#include <math.h>
#include <pthread.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>
#include "ftanalyze/survival.h"

/* The grid times as ft_simulate_schedule makes them: next = t0 + k every,
 * each inner corner within 1e-9 every taking its place, up to the last one
 * more than 1e-9 every before the end. */
double ft_survival_times(const ft_path *p, double every, double *times, long max)
{
	double t0 = p->t[0], t1 = p->t[p->n - 1], count = 0;

	if (!(every > 0))
		return 0;
	if (!times)
		return fmax(ceil((t1 - t0) / every - 1e-9) - 1, 0);
	for (long k = 1; count < (double)max; k++) {
		double t = t0 + (double)k * every;
		if (!(t < t1 - 1e-9 * every))
			break;
		for (int i = 1; i < p->n - 1; i++)
			if (fabs(t - p->t[i]) <= 1e-9 * every)
				t = p->t[i];
		times[(long)count++] = t;
	}
	return count;
}

int ft_survival_record(void *ctx, const ft_sim_row *row)
{
	ft_survival_recorder *r = ctx;

	if (r->next < r->count && row->t == r->times[r->next]) {
		memcpy(r->theta + r->next * r->n, row->theta, sizeof(double) * (size_t)r->n);
		r->next++;
	}
	return 0;
}

/* Every row at a recorded time overwrites its rates: the last one stays. */
int ft_survival_record_rates(void *ctx, const ft_sim_row *row)
{
	ft_survival_rate_recorder *u = ctx;
	ft_survival_recorder *r = &u->rec;

	(void)ft_survival_record(r, row);
	if (r->next > 0 && row->t == r->times[r->next - 1])
		memcpy(u->thetadot + (r->next - 1) * r->n, row->thetadot, sizeof(double) * (size_t)r->n);
	return 0;
}

/* What the threads share: the inputs, the next event to claim, and each
 * event's status (the results go straight to ev, one slot per event). */
struct job {
	const ft_chain *c;
	const ft_path *p;
	const double *times, *theta;
	const int *sets;
	int k;
	long nsets, count, next;
	const ft_survival_opts *o;
	ft_survival_event *ev;
	ft_status *st;
	pthread_mutex_t lock;
	const double *thetadot;         /* free-swinging failures: the rates, and */
	const ft_swing_opts *swing;     /* the tracking (NULL: locked joints) */
};

/* Event e: lock set q at times[i] at the method's configuration there, and
 * follow the rest of the path with the locked arm; or let it swing free
 * from the method's state there. */
static ft_status one_event(const struct job *j, long e)
{
	long i = e / j->nsets, q = e % j->nsets;
	const ft_path *p = j->p;
	double t = j->times[i], t0 = p->t[0], t1 = p->t[p->n - 1];
	ft_survival_event *v = &j->ev[e];
	ft_locked lk;
	ft_track tr;
	ft_status st;

	*v = (ft_survival_event){i, q, t, FT_TRACK_COMPLETES, t1, 0, (t1 - t) / (t1 - t0), 0};
	if (j->swing) {
		ft_swing_opts so = *j->swing;
		unsigned long failed = 0;
		so.dt = j->o->dt;
		so.tol = j->o->tol;
		for (int a = 0; a < j->k; a++)
			failed |= 1UL << j->sets[q * j->k + a];
		st = ft_swing_track(j->c, p, t, j->theta + i * j->c->n, j->thetadot + i * j->c->n, failed, &so, NULL,
		                    NULL, &tr);
	} else if ((st = ft_failure_lock_set(j->c, j->theta + i * j->c->n, j->sets + q * j->k, j->k, &lk)) == FT_OK) {
		st = ft_failure_track(&lk, p, t, j->o->dt, j->o->tol, &tr);
	}
	if (st)
		return st;
	v->end = tr.end;
	v->err = tr.err;
	if (tr.end != FT_TRACK_COMPLETES) {
		v->lost_at = tr.t;
		v->lost = t1 - tr.t;
	}
	return FT_OK;
}

static void *worker(void *arg)
{
	struct job *j = arg;

	for (;;) {
		pthread_mutex_lock(&j->lock);
		long e = j->next++;
		pthread_mutex_unlock(&j->lock);
		if (e >= j->count)
			return NULL;
		j->st[e] = one_event(j, e);
	}
}

/* Times strictly inside the path, sets of k distinct joints of c. */
static bool args_ok(const ft_chain *c, const ft_path *p, const double *times, long ntimes, const int *sets, int k,
                    long nsets, const ft_survival_opts *o)
{
	if (ntimes < 0 || nsets < 0 || k < 1 || k >= c->n || !(o->dt > 0) || !(o->tol > 0))
		return false;
	for (long i = 0; i < ntimes; i++)
		if (!(times[i] > p->t[0] && times[i] < p->t[p->n - 1]))
			return false;
	for (long q = 0; q < nsets; q++) {
		unsigned long seen = 0;
		for (int a = 0; a < k; a++) {
			int jnt = sets[q * k + a];
			if (jnt < 0 || jnt >= c->n || (seen >> jnt & 1))
				return false;
			seen |= 1UL << jnt;
		}
	}
	return true;
}

static ft_status run(const ft_chain *c, const ft_path *p, const double *times, const double *theta,
                     const double *thetadot, long ntimes, const int *sets, int k, long nsets, const ft_survival_opts *o,
                     const ft_swing_opts *swing, ft_survival_event *ev)
{
	if (!args_ok(c, p, times, ntimes, sets, k, nsets, o))
		return FT_EINVAL;
	long count = ntimes * nsets;
	struct job j = {.c = c, .p = p, .times = times, .theta = theta, .sets = sets, .k = k, .nsets = nsets,
	                .count = count, .next = 0, .o = o, .ev = ev, .st = NULL, .lock = PTHREAD_MUTEX_INITIALIZER,
	                .thetadot = thetadot, .swing = swing};
	pthread_t tid[FT_SURVIVAL_MAX_THREADS];
	int threads = o->threads < 1 ? 1 : o->threads > FT_SURVIVAL_MAX_THREADS ? FT_SURVIVAL_MAX_THREADS : o->threads;
	int started = 0;

	if (count == 0)
		return FT_OK;
	if (!(j.st = malloc(sizeof *j.st * (size_t)count)))
		return FT_ENOMEM;
	for (int t = 1; t < threads && t < count; t++)
		if (pthread_create(&tid[started], NULL, worker, &j) == 0)
			started++;
	worker(&j);
	for (int t = 0; t < started; t++)
		pthread_join(tid[t], NULL);
	ft_status st = FT_OK;
	for (long e = 0; e < count && st == FT_OK; e++)
		st = j.st[e];
	free(j.st);
	return st;
}

ft_status ft_survival_run(const ft_chain *c, const ft_path *p, const double *times, const double *theta, long ntimes,
                          const int *sets, int k, long nsets, const ft_survival_opts *o, ft_survival_event *ev)
{
	return run(c, p, times, theta, NULL, ntimes, sets, k, nsets, o, NULL, ev);
}

ft_status ft_survival_run_free(const ft_chain *c, const ft_path *p, const double *times, const double *theta,
                               const double *thetadot, long ntimes, const int *sets, int k, long nsets,
                               const ft_survival_opts *o, const ft_swing_opts *swing, ft_survival_event *ev)
{
	if (!thetadot || !swing)
		return FT_EINVAL;
	return run(c, p, times, theta, thetadot, ntimes, sets, k, nsets, o, swing, ev);
}

/* Count event e into tally s: the worst the one that lost the most time,
 * the first of equals (events come in order). */
static void tally(ft_survival_tally *s, const ft_survival_event *ev, long e)
{
	s->events++;
	if (ev[e].end == FT_TRACK_COMPLETES)
		s->survived++;
	else if (s->worst < 0 || ev[e].lost > ev[s->worst].lost)
		s->worst = e;
}

void ft_survival_summarize(const ft_survival_event *ev, long ntimes, long nsets, ft_survival_tally *all,
                           ft_survival_tally *per_set, ft_survival_stretch *stretch)
{
	ft_survival_stretch best = {-1, -1, 0};
	long run = -1;          /* the first time of the current stretch */

	*all = (ft_survival_tally){0, 0, 0, -1};
	for (long q = 0; per_set && q < nsets; q++)
		per_set[q] = (ft_survival_tally){0, 0, 0, -1};
	for (long i = 0; i < ntimes; i++) {
		bool every = true;
		for (long q = 0; q < nsets; q++) {
			long e = i * nsets + q;
			tally(all, ev, e);
			if (per_set)
				tally(&per_set[q], ev, e);
			every = every && ev[e].end == FT_TRACK_COMPLETES;
		}
		if (!every || nsets == 0) {
			run = -1;
			continue;
		}
		if (run < 0)
			run = i;
		double len = ev[i * nsets].t - ev[run * nsets].t;
		if (best.first < 0 || len > best.length)
			best = (ft_survival_stretch){run, i, len};
	}
	all->fraction = all->events ? (double)all->survived / (double)all->events : 0;
	for (long q = 0; per_set && q < nsets; q++)
		per_set[q].fraction = per_set[q].events ? (double)per_set[q].survived / (double)per_set[q].events : 0;
	if (stretch)
		*stretch = best;
}
