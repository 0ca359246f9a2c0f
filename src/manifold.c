#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multimin.h>
#include <gsl/gsl_qrng.h>
#include <gsl/gsl_sf_gamma.h>
#include "ascent_impl.h"
#include "simplex_impl.h"
#include "ftanalyze/angle.h"
#include "ftanalyze/gradient.h"
#include "ftanalyze/inertia.h"
#include "ftanalyze/jacobian.h"
#include "ftanalyze/linalg.h"
#include "ftanalyze/manifold.h"
#include "ftanalyze/selfmotion.h"

#define PI FT_PI
#define MAXN FT_MAX_LINKS

/* A chart of the manifold at base: theta(u) = base + N u + J0^T w, w the
 * two numbers that put the end effector at x (Newton), N the n x d null
 * space of J0 = J(base), column j at N[j * n .. j * n + n - 1].  Unlike the
 * nearest point, w is a smooth function of u to round-off, so central
 * differences in u are clean. */
typedef struct {
	ft_eval *e;
	const ft_chain *c;
	ft_measure_id m;
	int n, d, npieces;
	double x[2], tol;
	double base[MAXN], J0[2 * MAXN], N[MAXN * MAXN];
	double *pieces;         /* npieces, the last evaluation's */
	bool origin;            /* x* = 0: theta1 turns the arm about it, reported as 0 */
	ft_status st;           /* the first failed evaluation */
	/* joint limits: configurations outside them are outside the domain;
	 * the joints in fixed (a bit each) are held where they are (at a
	 * bound), the chart spanning the others' null space, d = free - 2 */
	bool limited;
	unsigned fixed;
} chart;

static double tol_of(const ft_chain *c)
{
	return FT_MANIFOLD_TOL * fmax(ft_chain_reach(c), 1);
}

/* Newton on x(t + J0^T w) = x in w, from w = 0, at most 40 steps: true
 * once within tol. t is updated. */
static bool correct(const ft_chain *c, const double *J0, const double x[2], double tol, double *t)
{
	int n = c->n;
	double J[2 * MAXN];

	for (int it = 0; it < 40; it++) {
		double pos[2 * MAXN + 2];
		ft_chain_positions(c, t, pos, NULL);    /* the tip and J from one pass */
		double f0 = pos[2 * n] - x[0], f1 = pos[2 * n + 1] - x[1];
		if (hypot(f0, f1) <= tol)
			return true;
		/* A = J(t) J0^T, 2 x 2 */
		ft_jacobian_from(c, pos, J);
		double a = 0, b = 0, cc = 0, dd = 0;
		for (int j = 0; j < n; j++) {
			a += J[2 * j] * J0[2 * j];
			b += J[2 * j] * J0[2 * j + 1];
			cc += J[2 * j + 1] * J0[2 * j];
			dd += J[2 * j + 1] * J0[2 * j + 1];
		}
		double det = a * dd - b * cc;
		if (!(fabs(det) > 0) || !isfinite(det))
			return false;
		double w0 = (dd * f0 - b * f1) / det, w1 = (a * f1 - cc * f0) / det;
		double len = 0;
		for (int j = 0; j < n; j++)
			len = fmax(len, fabs(J0[2 * j] * w0 + J0[2 * j + 1] * w1));
		double cut = len > 0.25 ? 0.25 / len : 1;
		for (int j = 0; j < n; j++)
			t[j] -= cut * (J0[2 * j] * w0 + J0[2 * j + 1] * w1);
	}
	return false;
}

bool ft_manifold_project(const ft_chain *c, const double x[2], double *theta)
{
	double J[2 * MAXN], tol = tol_of(c);

	for (int round = 0; round < 8; round++) {
		double e[2];
		ft_chain_end(c, theta, e);
		if (hypot(e[0] - x[0], e[1] - x[1]) <= tol)
			return true;
		ft_jacobian(c, theta, J);
		if (correct(c, J, x, tol, theta))
			return true;
	}
	return false;
}

/* v less its projection on the have orthonormal vectors Q[p * n ..],
 * twice (modified Gram-Schmidt, repeated for accuracy): returns |v|^2. */
static double orthogonalize(int n, const double *Q, int have, double *v)
{
	double norm = 0;

	ft_grad_project(n, Q, have, v);
	for (int j = 0; j < n; j++)
		norm += v[j] * v[j];
	return norm;
}

/* The null space of J0 (2 x n, rank 2) into N: the rows orthonormalized,
 * then n - 2 unit vectors, each time the one farthest from the span so far,
 * orthogonalized twice (modified Gram-Schmidt).  False if J0 is rank
 * deficient. */
static bool null_space(int n, const double *J0, double *N)
{
	double Q[MAXN * (MAXN + 2)] = {0};      /* the basis so far, row space first (= {0}: GCC 12 saw a read before the first write) */
	int have = 0;
	bool used[MAXN] = {false};

	for (int r = 0; r < 2; r++, have++) {
		double *q = Q + have * n, norm0 = 0;
		for (int j = 0; j < n; j++) {
			q[j] = J0[2 * j + r];
			norm0 += q[j] * q[j];
		}
		double norm = orthogonalize(n, Q, have, q);
		if (!(norm > 1e-20 * norm0) || !(norm0 > 0))
			return false;
		for (int j = 0; j < n; j++)
			q[j] /= sqrt(norm);
	}
	for (int k = 0; k < n - 2; k++, have++) {
		int best = -1;
		double bestn = -1, *v = Q + have * n;
		for (int i = 0; i < n; i++) {
			if (used[i])
				continue;
			double norm = 1;        /* |e_i - projection|^2 = 1 - sum of q_p[i]^2 */
			for (int p = 0; p < have; p++)
				norm -= Q[p * n + i] * Q[p * n + i];
			if (norm > bestn) {
				bestn = norm;
				best = i;
			}
		}
		used[best] = true;
		for (int j = 0; j < n; j++)
			v[j] = j == best;
		double norm = orthogonalize(n, Q, have, v);
		for (int j = 0; j < n; j++)
			v[j] /= sqrt(norm);
	}
	memcpy(N, Q + 2 * n, sizeof(double) * (size_t)(n * (n - 2)));
	return true;
}

/* Make the chart at theta (on the manifold): with joints fixed, J0's
 * columns of those are 0 (the correction leaves them) and N spans the null
 * space of the others' columns. */
static bool chart_at(chart *ch, const double *theta)
{
	int n = ch->n;

	memcpy(ch->base, theta, sizeof(double) * (size_t)n);
	ft_jacobian(ch->c, theta, ch->J0);
	if (!ch->fixed)
		return null_space(n, ch->J0, ch->N);
	double Jr[2 * MAXN], Nr[MAXN * MAXN];
	int idx[MAXN], nf = 0;
	for (int j = 0; j < n; j++) {
		if (ch->fixed >> j & 1) {
			ch->J0[2 * j] = ch->J0[2 * j + 1] = 0;
			continue;
		}
		Jr[2 * nf] = ch->J0[2 * j];
		Jr[2 * nf + 1] = ch->J0[2 * j + 1];
		idx[nf++] = j;
	}
	if (nf < 2 || (nf > 2 && !null_space(nf, Jr, Nr)))
		return false;
	if (nf == 2)            /* the two free joints must be able to correct */
		return fabs(Jr[0] * Jr[3] - Jr[1] * Jr[2]) > 1e-12;
	memset(ch->N, 0, sizeof(double) * (size_t)(n * (nf - 2)));
	for (int q = 0; q < nf - 2; q++)
		for (int k = 0; k < nf; k++)
			ch->N[q * n + idx[k]] = Nr[q * nf + k];
	return true;
}

/* Hold the joints of mask fixed (chart_at): the chart's dimension. */
static void set_fixed(chart *ch, unsigned mask)
{
	int nf = 0;

	ch->fixed = mask;
	for (int j = 0; j < ch->n; j++)
		nf += !(mask >> j & 1);
	ch->d = nf - 2 > 0 ? nf - 2 : 0;
}

/* Is t within the joint limits (theta1 free where x* = 0)? */
static bool within(const chart *ch, const double *t)
{
	for (int j = ch->origin ? 1 : 0; j < ch->n; j++)
		if (!ft_chain_joint_within(ch->c, j, t[j]))
			return false;
	return true;
}

/* The configuration at chart point u: false off the chart. */
static bool chart_point(const chart *ch, const double *u, double *t)
{
	for (int j = 0; j < ch->n; j++) {
		double s = ch->base[j];
		for (int q = 0; q < ch->d; q++)
			s += ch->N[q * ch->n + j] * u[q];
		t[j] = s;
	}
	return correct(ch->c, ch->J0, ch->x, ch->tol, t);
}

/* km and dm are sigma_min of a 2 x n matrix W (J, J M^-1): the square
 * root of lambda_min(W W^T), which has a kink where sigma1 = sigma2 (the
 * isotropic configurations, where these measures peak).  lambda_min is the
 * minimum over unit v of v^T W W^T v, so the pieces sqrt(v_k^T W W^T v_k)
 * for KINKS fixed directions v_k, each smooth, have a minimum above km by
 * at most (sigma1^2 - sigma2^2) sin^2(pi / 2 KINKS) / (2 km): exact at the
 * kink, where ascent needs them; the measure itself is one more piece,
 * smooth away from the kink.  False if M is singular. */
#define KINKS 32

static bool kink_pieces(const chart *ch, const double *t, double *pieces)
{
	int n = ch->n;
	double J[2 * MAXN], M[MAXN * MAXN], X[2 * MAXN];

	ft_jacobian(ch->c, t, J);
	if (ch->m == FT_DM) {           /* W = J M^-1: M X = J^T, W = X^T */
		ft_inertia(ch->c, t, M);
		for (int j = 0; j < n; j++) {
			X[j] = J[2 * j];
			X[n + j] = J[2 * j + 1];
		}
		if (ft_linalg_chol_solve2(n, M, X))
			return false;
		for (int j = 0; j < n; j++) {
			J[2 * j] = X[j];
			J[2 * j + 1] = X[n + j];
		}
	}
	double a = 0, b = 0, c = 0;
	for (int j = 0; j < n; j++) {
		a += J[2 * j] * J[2 * j];
		b += J[2 * j] * J[2 * j + 1];
		c += J[2 * j + 1] * J[2 * j + 1];
	}
	for (int k = 0; k < KINKS; k++) {
		double ph = PI * k / KINKS, u = cos(ph), v = sin(ph);
		pieces[k] = sqrt(fmax(0, a * u * u + 2 * b * u * v + c * v * v));
	}
	return true;
}

/* The measure at t, and its pieces (each failure set's value, or km's and
 * dm's kink pieces) into ch->pieces. */
static int eval_at(chart *ch, const double *t, double *f)
{
	ft_result r;

	if (ch->limited && !within(ch, t))
		return 1;
	ft_status st = ft_measure_eval_run(ch->e, t, &r);

	if (st != FT_OK) {
		if (ch->st == FT_OK)
			ch->st = st;
		return 1;
	}
	*f = r.value[ch->m];
	if (ch->npieces == KINKS + 1 && !r.each[ch->m]) {
		if (!kink_pieces(ch, t, ch->pieces))
			return 1;
		for (int k = 0; k < KINKS; k++)         /* round-off: f is the minimum */
			ch->pieces[k] = fmax(ch->pieces[k], *f);
		ch->pieces[KINKS] = *f;         /* itself: smooth away from the kink */
	} else if (ch->npieces == 1 || !r.each[ch->m])
		ch->pieces[0] = *f;
	else
		for (int s = 0; s < ch->npieces; s++)
			ch->pieces[s] = fabs(r.each[ch->m][s]);
	return isfinite(*f) ? 0 : 1;
}

static int pieces_fn(void *ctx, const double *u, double *pieces, double *f)
{
	chart *ch = ctx;
	double t[MAXN];

	if (!chart_point(ch, u, t) || eval_at(ch, t, f))
		return 1;
	if (pieces != ch->pieces)
		memcpy(pieces, ch->pieces, sizeof(double) * (size_t)ch->npieces);
	return 0;
}

static double neg(const gsl_vector *v, void *p)
{
	chart *ch = p;
	double t[MAXN], f;

	if (!chart_point(ch, v->data, t) || eval_at(ch, t, &f))
		return 1e300;
	return -f;
}

/* Nelder-Mead in the chart at theta, steps h, restarted at h/100: theta
 * and *f receive the best point found.  False on allocation failure. */
static bool simplex(chart *ch, double *theta, double *f, double h)
{
	int d = ch->d;
	gsl_multimin_function fn = {neg, (size_t)d, ch};
	gsl_multimin_fminimizer *s = gsl_multimin_fminimizer_alloc(gsl_multimin_fminimizer_nmsimplex2, (size_t)d);
	gsl_vector *v = gsl_vector_alloc((size_t)d), *step = gsl_vector_alloc((size_t)d);
	bool ok = s && v && step;

	for (int round = 0; ok && round < 2; round++, h /= 100) {
		if (!chart_at(ch, theta))
			break;
		gsl_vector_set_zero(v);
		gsl_vector_set_all(step, h);
		if (gsl_multimin_fminimizer_set(s, &fn, v, step) != GSL_SUCCESS)
			break;
		ft_simplex_round(s, 400 * d + 400, 1e-10);     /* (ends a stalled round too) */
		double t[MAXN];
		if (-s->fval > *f && chart_point(ch, s->x->data, t)) {
			*f = -s->fval;
			memcpy(theta, t, sizeof(double) * (size_t)ch->n);
		}
	}
	gsl_multimin_fminimizer_free(s);
	gsl_vector_free(v);
	gsl_vector_free(step);
	return ok;
}

/* The vertex polish: where d + 1 or more pieces tie at the maximum (the
 * paper's optimum, where all three failures tie), the maximum is the
 * point where d + 1 of them are equal, and Newton's method on the d
 * differences f_a(i) - f_a(0) in the chart (Jacobian by central
 * differences, Gaussian elimination with partial pivoting) finds it to
 * round-off, where ascent stops some 1e-9 short.  Kept only if it moved
 * less than 1e-4 rad and the measure did not fall. */
static void polish_vertex(chart *ch, double *theta, double *f)
{
	int d = ch->d, act[MAXN + 1], na = 0;
	double g;

	if (eval_at(ch, theta, &g) || ch->npieces < d + 1 || !ft_measure_fault(ch->m))
		return;
	for (int s = 0; s < ch->npieces && na < d + 1; s++)
		if (ch->pieces[s] <= g + 1e-7 * fmax(fabs(g), 1e-300))
			act[na++] = s;
	if (na < d + 1 || !chart_at(ch, theta))
		return;
	double u[MAXN] = {0}, t[MAXN];
	for (int it = 0; it < 30; it++) {
		double F[MAXN], A[MAXN * MAXN], fv, h = 1e-7;
		if (!chart_point(ch, u, t) || eval_at(ch, t, &fv))
			return;
		for (int i = 0; i < d; i++)
			F[i] = ch->pieces[act[i + 1]] - ch->pieces[act[0]];
		double norm = 0;
		for (int i = 0; i < d; i++)
			norm = fmax(norm, fabs(F[i]));
		if (norm <= 4 * DBL_EPSILON * (1 + fabs(fv)))
			break;
		for (int j = 0; j < d; j++) {
			double up[MAXN], um[MAXN], fp[MAXN + 1], fm[MAXN + 1];
			memcpy(up, u, sizeof up);
			memcpy(um, u, sizeof um);
			up[j] += h;
			um[j] -= h;
			if (!chart_point(ch, up, t) || eval_at(ch, t, &fv))
				return;
			for (int i = 0; i <= d; i++)
				fp[i] = ch->pieces[act[i]];
			if (!chart_point(ch, um, t) || eval_at(ch, t, &fv))
				return;
			for (int i = 0; i <= d; i++)
				fm[i] = ch->pieces[act[i]];
			for (int i = 0; i < d; i++)
				A[i * d + j] = ((fp[i + 1] - fp[0]) - (fm[i + 1] - fm[0])) / (2 * h);
		}
		/* solve A du = -F */
		for (int c = 0; c < d; c++) {
			int piv = c;
			for (int r = c + 1; r < d; r++)
				if (fabs(A[r * d + c]) > fabs(A[piv * d + c]))
					piv = r;
			if (!(fabs(A[piv * d + c]) > 0))
				return;
			for (int k = 0; k < d; k++) {
				double tmp = A[c * d + k];
				A[c * d + k] = A[piv * d + k];
				A[piv * d + k] = tmp;
			}
			double tmp = F[c];
			F[c] = F[piv];
			F[piv] = tmp;
			for (int r = c + 1; r < d; r++) {
				double l = A[r * d + c] / A[c * d + c];
				for (int k = c; k < d; k++)
					A[r * d + k] -= l * A[c * d + k];
				F[r] -= l * F[c];
			}
		}
		for (int c = d - 1; c >= 0; c--) {
			double sum = F[c];
			for (int k = c + 1; k < d; k++)
				sum -= A[c * d + k] * F[k];
			F[c] = sum / A[c * d + c];
		}
		double step = 0;
		for (int i = 0; i < d; i++) {
			u[i] -= F[i];
			step = fmax(step, fabs(u[i]));
		}
		if (step > 1e-4)
			return;
	}
	double fy;
	if (!chart_point(ch, u, t) || eval_at(ch, t, &fy))
		return;
	if (fy >= *f - 1e-15 * (1 + fabs(*f))) {
		memcpy(theta, t, sizeof(double) * (size_t)ch->n);
		*f = fy;
	}
}

/* Climb from theta (on the manifold, value *f): the simplex, then ascent
 * in fresh charts until a chart's climb stops improving.  Returns 1 if it
 * ends stationary, 0 if not, -1 on allocation failure. */
static int climb(chart *ch, double *theta, double *f, double h)
{
	double u[MAXN];
	ft_ascent a;

	if (ch->d == 0)
		return 1;
	if (!simplex(ch, theta, f, h))
		return -1;
	ft_ascent_defaults(&a, ch->d, ch->npieces, pieces_fn, ch);
	a.h = 1e-6;
	a.gtol = 1e-7;
	a.step_max = 0.05;
	a.max_iter = 300;
	for (int round = 0; round < 20; round++) {
		double g, t[MAXN];
		if (!chart_at(ch, theta))
			return 0;
		memset(u, 0, sizeof u);
		bool converged = ft_ascent_climb(&a, u, &g);
		if (!chart_point(ch, u, t))
			return 0;
		bool better = g > *f + 1e-13 * (1 + fabs(*f));
		if (g >= *f) {
			memcpy(theta, t, sizeof(double) * (size_t)ch->n);
			*f = g;
		}
		if (!better) {
			polish_vertex(ch, theta, f);
			memset(u, 0, sizeof u);
			bool stationary = chart_at(ch, theta) && ft_ascent_stationary(&a, u, *f, 1e-6, NULL);
			return stationary || converged;
		}
	}
	return 0;
}

#define ACTIVE 1e-6             /* rad: a limited joint this near a bound is put on it */

/* Bound side (-1 lower, +1 upper) of joint j as an angle within its
 * limits to the last bit: wrapped into (-pi, pi] where that is within,
 * else the bound itself, nudged inward by ulps if its rounding is not. */
static double bound_value(const ft_chain *c, int j, int side)
{
	double b = side < 0 ? c->lo[j] : c->hi[j], w = ft_angle_wrap(b);

	if (ft_chain_joint_within(c, j, w))
		return w;
	for (int k = 0; k < 8 && !ft_chain_joint_within(c, j, b); k++)
		b = nextafter(b, side < 0 ? INFINITY : -INFINITY);
	return b;
}

/* The bound of limited joint j within ACTIVE of tj: -1, +1, or 0. */
static int near_bound(const chart *ch, int j, double tj)
{
	const ft_chain *c = ch->c;

	if (!c->limited[j] || (ch->origin && j == 0))
		return 0;
	if (fabs(ft_angle_wrap(tj - c->lo[j])) <= ACTIVE)
		return -1;
	if (fabs(ft_angle_wrap(tj - c->hi[j])) <= ACTIVE)
		return 1;
	return 0;
}

/* Put joint j of t on its bound side and t back on the manifold by the
 * joints not fixed (ch->fixed, j among them): false if it cannot. */
static bool put_on_bound(chart *ch, double *t, int j, int side)
{
	t[j] = bound_value(ch->c, j, side);
	return chart_at(ch, t) && correct(ch->c, ch->J0, ch->x, ch->tol, t);
}

/* The sign test of KKT for joint j held at bound side (ch->fixed holding
 * it and maybe others): with j released, no step of 1e-6 or 1e-8 along
 * the chart's direction that moves j inward most raises f by more than
 * 1e-12 (1 + |f|).  ch->fixed is restored. */
static bool outward(chart *ch, const double *t, double f, int j, int side)
{
	unsigned keep = ch->fixed;
	double u[MAXN], norm = 0, tt[MAXN], g;
	bool ok = true;

	set_fixed(ch, keep & ~(1u << j));
	if (ch->d > 0 && chart_at(ch, t)) {
		for (int q = 0; q < ch->d; q++) {
			u[q] = -side * ch->N[q * ch->n + j];
			norm += u[q] * u[q];
		}
		for (double delta = 1e-6; delta >= 1e-8 && norm > 1e-20; delta /= 100) {
			double v[MAXN];
			for (int q = 0; q < ch->d; q++)
				v[q] = u[q] * delta / sqrt(norm);
			if (chart_point(ch, v, tt) && !eval_at(ch, tt, &g) && g > f + 1e-12 * (1 + fabs(f)))
				ok = false;
		}
	}
	set_fixed(ch, keep);
	return ok;
}

/* climb() within the joint limits, by active sets: a climb, then every
 * limited joint within ACTIVE of a bound put on it and held (the chart of
 * the others), climbed again; once none is added, each joint held that
 * fails the sign test (outward) is released for good and the climb goes
 * on.  Returns as climb(): 1 once a climb ends stationary with every held
 * joint passing, its bounds in *at_lo, *at_hi (a bit per joint). */
static int climb_limited(chart *ch, double *theta, double *f, double h, unsigned *at_lo, unsigned *at_hi)
{
	unsigned lo = 0, hi = 0, released = 0;
	int ok = 0;

	*at_lo = *at_hi = 0;
	if (!ch->limited)
		return climb(ch, theta, f, h);
	for (int round = 0; round < 2 * ch->n + 2; round++) {
		set_fixed(ch, lo | hi);
		if ((ok = climb(ch, theta, f, h)) <= 0)
			break;
		bool added = false;
		for (int j = 0; j < ch->n; j++) {
			int side = (lo | hi | released) >> j & 1 ? 0 : near_bound(ch, j, theta[j]);
			double t[MAXN], g;
			if (!side)
				continue;
			memcpy(t, theta, sizeof t);
			set_fixed(ch, lo | hi | 1u << j);
			if (put_on_bound(ch, t, j, side) && !eval_at(ch, t, &g)) {
				memcpy(theta, t, sizeof t);
				*f = g;
				*(side < 0 ? &lo : &hi) |= 1u << j;
				added = true;
			}
			set_fixed(ch, lo | hi);
		}
		if (added)
			continue;
		bool freed = false;
		for (int j = 0; j < ch->n; j++)
			if ((lo | hi) >> j & 1 && !outward(ch, theta, *f, j, lo >> j & 1 ? -1 : 1)) {
				lo &= ~(1u << j);
				hi &= ~(1u << j);
				released |= 1u << j;
				freed = true;
			}
		if (!freed) {
			*at_lo = lo;
			*at_hi = hi;
			set_fixed(ch, 0);
			return ok;
		}
		ok = 0;
	}
	set_fixed(ch, 0);
	return ok < 0 ? ok : 0;
}

static double torus_distance(int d, const double *a, const double *b)
{
	double m = 0;

	for (int i = 0; i < d; i++)
		m = fmax(m, fabs(remainder(a[i] - b[i], 2 * PI)));
	return m;
}

static bool same_peak(int n, const double *t, double f, const ft_peak *q)
{
	double dist = torus_distance(n, t, q->theta);

	return dist < 1e-5 || (dist < 0.05 && fabs(f - q->value) <= 1e-7 * fabs(f));
}

static int by_value(const void *pa, const void *pb)
{
	const ft_peak *a = pa, *b = pb;
	double tol = 1e-12 * fmax(fabs(a->value), fabs(b->value));

	if (fabs(a->value - b->value) > tol)
		return a->value > b->value ? -1 : 1;
	for (int i = 1; i < MAXN; i++)
		if (a->theta[i] != b->theta[i])
			return a->theta[i] > b->theta[i] ? -1 : 1;
	return 0;
}

static ft_status make_chart(chart *ch, ft_eval *e, ft_measure_id m, const double x[2])
{
	memset(ch, 0, sizeof *ch);
	ch->e = e;
	ch->c = ft_measure_eval_chain(e);
	ch->m = m;
	ch->n = ch->c->n;
	ch->d = ch->n - 2;
	ch->x[0] = x[0];
	ch->x[1] = x[1];
	ch->tol = tol_of(ch->c);
	ch->origin = x[0] == 0 && x[1] == 0;
	ch->limited = ft_chain_limited(ch->c);
	ch->npieces = ft_measure_fault(m) ? ft_measure_eval_nsubsets(e) : m == FT_KM || m == FT_DM ? KINKS + 1 : 1;
	if (ch->n < 3)
		return FT_EINVAL;
	return (ch->pieces = malloc(sizeof(double) * (size_t)ch->npieces)) ? FT_OK : FT_ENOMEM;
}

/* The peak's value, ties and wrapped angles at theta. */
static void fill_peak(chart *ch, const double *theta, ft_peak *pk)
{
	double f = 0;

	memset(pk, 0, sizeof *pk);
	for (int i = 0; i < ch->n; i++) {
		pk->theta[i] = ft_angle_wrap(theta[i]);
		if (ch->limited && !ft_chain_joint_within(ch->c, i, pk->theta[i]))
			pk->theta[i] = theta[i];        /* at a bound: as it was put there */
	}
	if (ch->origin)
		pk->theta[0] = ch->c->limited[0] && !ft_chain_joint_within(ch->c, 0, 0)
		               ? bound_value(ch->c, 0, -1) + (ch->c->hi[0] - ch->c->lo[0]) / 2 : 0;
	pk->mirror = -1;
	if (eval_at(ch, pk->theta, &f)) {
		pk->value = -INFINITY;
		return;
	}
	pk->value = f;
	if (ch->npieces > 1 && ft_measure_fault(ch->m))
		for (int s = 0; s < ch->npieces && pk->nties < MAXN; s++)
			if (ch->pieces[s] <= f + 1e-7 * fmax(f, 1e-300))
				pk->ties[pk->nties++] = s;
}

ft_status ft_manifold_climb(ft_eval *e, ft_measure_id m, const double x[2], const double *theta, ft_peak *pk)
{
	chart ch;
	double t[MAXN], f;
	ft_status st;

	if ((st = make_chart(&ch, e, m, x)) != FT_OK)
		return st;
	memcpy(t, theta, sizeof(double) * (size_t)ch.n);
	st = FT_EDOM;
	if (!ft_manifold_project(ch.c, x, t))
		goto out;
	if (ch.limited && !within(&ch, t)) {
		/* the joints outside put on their nearer bound and held, the
		 * others bringing the end effector back to x */
		unsigned mask = 0;
		for (int j = 0; j < ch.n; j++)
			if (!(ch.origin && j == 0) && !ft_chain_joint_within(ch.c, j, t[j])) {
				bool low = fabs(ft_angle_wrap(t[j] - ch.c->lo[j])) < fabs(ft_angle_wrap(t[j] - ch.c->hi[j]));
				t[j] = bound_value(ch.c, j, low ? -1 : 1);
				mask |= 1u << j;
			}
		set_fixed(&ch, mask);
		bool back = chart_at(&ch, t) && correct(ch.c, ch.J0, ch.x, ch.tol, t);
		set_fixed(&ch, 0);
		if (!back)
			goto out;
	}
	if (eval_at(&ch, t, &f)) {
		st = ch.st != FT_OK ? ch.st : FT_EDOM;
		goto out;
	}
	unsigned lo, hi;
	int ok = climb_limited(&ch, t, &f, 0.05, &lo, &hi);
	st = ok < 0 ? FT_ENOMEM : ch.st != FT_OK ? ch.st : ok ? FT_OK : FT_EMAXITER;
	fill_peak(&ch, t, pk);
	pk->at_lo = lo;
	pk->at_hi = hi;
out:
	free(ch.pieces);
	return st;
}

long ft_manifold_starts_default(int n)
{
	long s = 4096L * (n - 2);
	return s > 32768 ? 32768 : s;
}

typedef struct {
	double f;
	int sigma;
	double u[MAXN];         /* parameters, radians */
	double theta[MAXN];
} start;

static int by_start(const void *pa, const void *pb)
{
	const start *a = pa, *b = pb;

	return a->f > b->f ? -1 : a->f < b->f ? 1 : 0;
}

/* Append pk to out->peak (room entries, doubled when full): false if out
 * of memory. */
static bool append(ft_manifold_peaks *out, int *room, const ft_peak *pk)
{
	if (out->count == *room) {
		ft_peak *np = realloc(out->peak, sizeof *np * (size_t)(*room * 2));
		if (!np)
			return false;
		out->peak = np;
		*room *= 2;
	}
	out->peak[out->count++] = *pk;
	return true;
}

/* The search of ft_manifold_maxima, within the joint limits if limits
 * (and the chain has some). */
static ft_status search(ft_eval *e, ft_measure_id m, const double x[2], const ft_manifold_opts *o, bool limits,
                        ft_manifold_peaks *out)
{
	chart ch;
	ft_status st;
	start *s = NULL;
	gsl_qrng *q = NULL;
	long ns = 0;
	double *found = NULL;
	int nfound = 0;

	memset(out, 0, sizeof *out);
	if ((st = make_chart(&ch, e, m, x)) != FT_OK)
		return st;
	ch.limited &= limits;
	int n = ch.n, d = n - 2;
	double r = hypot(x[0], x[1]), phi = atan2(x[1], x[0]), rmin, rmax;
	long N = o && o->starts > 0 ? o->starts : ft_manifold_starts_default(n);
	bool local = o && o->local;

	out->starts = d ? N : 1;
	ft_selfmotion_workspace(ch.c, &rmin, &rmax);
	if (!(r >= rmin && r <= rmax))
		goto done;
	st = FT_ENOMEM;
	if (!(s = malloc(sizeof *s * (size_t)(2 * out->starts))) || (d && !(q = gsl_qrng_alloc(gsl_qrng_sobol, (unsigned)d))))
		goto fail;
	/* the starts: Sobol points (skipping the first, the corner) on both elbows */
	for (long p = 0; p <= (d ? N : 0); p++) {
		double v[MAXN];
		if (d)
			gsl_qrng_get(q, v);
		if (d && p == 0)
			continue;
		for (int sg = 1; sg >= -1; sg -= 2) {
			start *sp = &s[ns];
			for (int i = 0; i < d; i++) {
				sp->u[i] = -PI + 2 * PI * v[i];
				/* within joint limits, over the limited joints' ranges */
				if (ch.limited && ch.c->limited[i] && !(i == 0 && ch.origin))
					sp->u[i] = ch.c->lo[i] - (i == 0 ? phi : 0) + (ch.c->hi[i] - ch.c->lo[i]) * v[i];
			}
			if (!ft_selfmotion_config_n(ch.c, r, sp->u, sg, sp->theta))
				continue;
			sp->theta[0] += phi;
			sp->sigma = sg;
			if (eval_at(&ch, sp->theta, &sp->f)) {
				if (ch.st != FT_OK && ch.st != FT_ERANGE) {
					st = ch.st;
					goto fail;
				}
				ch.st = FT_OK;
				continue;
			}
			ns++;
		}
	}
	out->feasible = ns;
	qsort(s, (size_t)ns, sizeof *s, by_start);
	/* multi-level single linkage over the best share of the starts */
	long use = local ? ns : 16L * (d > 1 ? d : 1) + 16;
	if (use > ns)
		use = ns;
	double vol = pow(2 * PI, d), rho = 0;
	if (d && use > 1)
		rho = pow(gsl_sf_gamma(1 + d / 2.0) * vol * 4 * log((double)use) / (double)use, 1.0 / d) / sqrt(PI);
	/* the critical distance holds asymptotically; with a few hundred starts
	 * in 4 or more dimensions it would span the torus: at most 0.5 rad */
	rho = fmin(rho, 0.5);
	int room = 64;
	if (!(out->peak = malloc(sizeof *out->peak * (size_t)room)) || !(found = malloc(sizeof *found * (size_t)(use + 1))))
		goto fail;
	double hstep = d ? fmin(0.2, 2 * PI / pow((double)N, 1.0 / d)) : 0;
	for (long i = 0; i < use; i++) {
		bool near = false;
		if (!(s[i].f > 0) && i > 0)
			break;          /* the measure is 0 (singular) from here on */
		for (long j = 0; j < i && !near; j++)
			near = s[j].sigma == s[i].sigma && s[j].f > s[i].f && ft_torus_near(d, s[i].u, s[j].u, rho);     /* (a range is at most 2 pi wide) */
		if (near)
			continue;
		double t[MAXN], f = s[i].f;
		unsigned lo, hi;
		memcpy(t, s[i].theta, sizeof t);
		int ok = climb_limited(&ch, t, &f, hstep, &lo, &hi);
		if (ok < 0)
			goto fail;
		if (ch.st != FT_OK && ch.st != FT_ERANGE) {
			st = ch.st;
			goto fail;
		}
		ch.st = FT_OK;
		out->searches++;
		if (!ok) {
			out->dropped++;
			continue;
		}
		ft_peak pk;
		fill_peak(&ch, t, &pk);
		if (!isfinite(pk.value))
			continue;
		pk.at_lo = lo;
		pk.at_hi = hi;
		found[nfound++] = pk.value;
		int dup = -1;
		for (int k = 0; k < out->count && dup < 0; k++)
			if (same_peak(n, pk.theta, pk.value, &out->peak[k]))
				dup = k;
		if (dup >= 0) {
			if (pk.value > out->peak[dup].value)
				out->peak[dup] = pk;
			continue;
		}
		if (!append(out, &room, &pk))
			goto fail;
	}
	/* the mirror image (2 phi - theta1, -theta2, ..) of a maximum is one,
	 * of the same value (every measure is symmetric): added where no search
	 * found it */
	for (int k = 0, have = out->count; k < have; k++) {
		double t[MAXN];
		ft_peak pk;
		t[0] = 2 * phi - out->peak[k].theta[0];
		for (int i = 1; i < n; i++)
			t[i] = -out->peak[k].theta[i];
		if (ch.limited && (out->peak[k].at_lo | out->peak[k].at_hi))
			continue;       /* a maximum on a bound: its mirror is one only if the search finds it */
		fill_peak(&ch, t, &pk);
		int dup = -1;
		for (int j = 0; j < out->count && dup < 0; j++)
			if (j != k && same_peak(n, pk.theta, pk.value, &out->peak[j]))
				dup = j;
		if (dup >= 0 && pk.value > out->peak[dup].value)
			out->peak[dup] = pk;    /* a search that stopped short of the mirror */
		if (dup >= 0 || !isfinite(pk.value) || same_peak(n, pk.theta, pk.value, &out->peak[k]))
			continue;
		if (!append(out, &room, &pk))
			goto fail;
	}
	/* best first; a maximum that a replacement made a duplicate of a higher
	 * one goes, and so do maxima at 1e-9 of the best or below (a measure
	 * that is zero there: singular) */
	qsort(out->peak, (size_t)out->count, sizeof *out->peak, by_value);
	int kept = 0;
	for (int k = 0; k < out->count; k++) {
		bool dup = !(out->peak[k].value > 1e-9 * out->peak[0].value);
		for (int j = 0; j < kept && !dup; j++)
			dup = same_peak(n, out->peak[k].theta, out->peak[k].value, &out->peak[j]);
		if (!dup)
			out->peak[kept++] = out->peak[k];
	}
	out->count = kept;
	/* how many searches reached the best */
	if (out->count) {
		double best = out->peak[0].value;
		for (int k = 0; k < nfound; k++)
			if (found[k] >= best - 1e-9 * fabs(best))
				out->reached++;
	}
	/* mirror images: (2 phi - theta1, -theta2, ..) */
	for (int k = 0; k < out->count; k++) {
		double mx[MAXN], bestd = 1e9;
		mx[0] = ft_angle_wrap(2 * phi - out->peak[k].theta[0]);
		for (int i = 1; i < n; i++)
			mx[i] = ft_angle_wrap(-out->peak[k].theta[i]);
		for (int j = 0; j < out->count; j++) {
			double dist = torus_distance(n, mx, out->peak[j].theta);
			if (same_peak(n, mx, out->peak[k].value, &out->peak[j]) && dist < bestd) {
				bestd = dist;
				out->peak[k].mirror = j;
			}
		}
	}
done:
	st = FT_OK;
fail:
	if (st != FT_OK)
		ft_manifold_peaks_free(out);
	gsl_qrng_free(q);
	free(found);
	free(s);
	free(ch.pieces);
	return st;
}

/* Keep of out's maxima those within the limits, the mirror indices
 * renumbered (-1 for a mirror gone). */
static bool keep_within(const ft_chain *c, ft_manifold_peaks *out)
{
	int *map = malloc(sizeof *map * ((size_t)out->count + 1)), kept = 0;

	if (!map)
		return false;
	for (int k = 0; k < out->count; k++)
		map[k] = ft_chain_outside(c, out->peak[k].theta) < 0 ? kept++ : -1;
	for (int k = 0; k < out->count; k++)
		if (map[k] >= 0) {
			ft_peak pk = out->peak[k];
			pk.mirror = pk.mirror >= 0 ? map[pk.mirror] : -1;
			out->peak[map[k]] = pk;
		}
	out->count = kept;
	free(map);
	return true;
}

ft_status ft_manifold_maxima(ft_eval *e, ft_measure_id m, const double x[2], const ft_manifold_opts *o,
                             ft_manifold_peaks *out)
{
	const ft_chain *c = ft_measure_eval_chain(e);
	ft_status st;

	if (!ft_chain_limited(c) || (o && o->local) || (x[0] == 0 && x[1] == 0))
		return search(e, m, x, o, true, out);
	/* the global maximum: the search without limits, if its best is inside them */
	if ((st = search(e, m, x, o, false, out)) != FT_OK)
		return st;
	if (out->count > 0 && ft_chain_outside(c, out->peak[0].theta) < 0) {
		out->unconstrained = true;
		if (keep_within(c, out))
			return FT_OK;
		ft_manifold_peaks_free(out);
		return FT_ENOMEM;
	}
	ft_manifold_peaks_free(out);
	return search(e, m, x, o, true, out);
}

void ft_manifold_peaks_free(ft_manifold_peaks *p)
{
	free(p->peak);
	p->peak = NULL;
	p->count = 0;
}
