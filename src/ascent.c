/* ascent: epsilon-steepest ascent for a minimum of smooth pieces, and
 * Wolfe's least-norm point of a convex hull.  See ascent_impl.h. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "ascent_impl.h"

#define MAXD 32
#define TWO_PI 6.283185307179586476925286766559
#define MAXS (MAXD + 1)         /* a corral is affinely independent: d + 1 points at most */

void ft_ascent_defaults(ft_ascent *a, int d, int npieces, ft_ascent_fn fn, void *ctx)
{
	a->d = d;
	a->npieces = npieces;
	a->fn = fn;
	a->ctx = ctx;
	a->h = 1e-7;
	a->eps0 = 1e-2;
	a->eps_min = 1e-10;
	a->gtol = 1e-9;
	a->step_max = 0.1;
	a->max_iter = 2000;
	a->families = 0;
	a->family0 = 0;
}

/* Cholesky of the k x k matrix A (row-major, lower triangle into L);
 * false if it is not numerically positive definite. */
static bool cholesky(const double *A, int k, double *L)
{
	for (int i = 0; i < k; i++)
		for (int j = 0; j <= i; j++) {
			double s = A[i * k + j];
			for (int q = 0; q < j; q++)
				s -= L[i * k + q] * L[j * k + q];
			if (i == j) {
				if (!(s > 1e-14 * A[i * k + i]))
					return false;
				L[i * k + i] = sqrt(s);
			} else {
				L[i * k + j] = s / L[j * k + j];
			}
		}
	return true;
}

/* The minimizer of q(v) = |sum v_i P_i|^2 / 2 + c . v over the affine hull
 * of the corral S (k points), weights v summing to 1: with A = G + e e^T (G
 * the Gram matrix; Wolfe's augmented form, positive definite exactly when
 * the points are affinely independent), v = kappa A^-1 e - A^-1 c, kappa
 * = (1 + e . A^-1 c) / e . A^-1 e.  ridge (>= 0) is added to A's diagonal.
 * False if A is not numerically positive definite. */
static bool affine_min(const double *g, int d, const double *c, const int *S, int k, double ridge,
                       double *v)
{
	double A[MAXS * MAXS], L[MAXS * MAXS], rhs[2][MAXS], u[2][MAXS], sa = 0, sb = 0;

	for (int i = 0; i < k; i++)
		for (int j = 0; j <= i; j++) {
			double s = 1 + (i == j ? ridge : 0);
			for (int q = 0; q < d; q++)
				s += g[S[i] * d + q] * g[S[j] * d + q];
			A[i * k + j] = A[j * k + i] = s;
		}
	if (!cholesky(A, k, L))
		return false;
	for (int i = 0; i < k; i++) {
		rhs[0][i] = 1;
		rhs[1][i] = c ? c[S[i]] : 0;
	}
	for (int r = 0; r < 2; r++) {
		for (int i = 0; i < k; i++) {   /* L y = rhs, then L^T u = y */
			double s = rhs[r][i];
			for (int q = 0; q < i; q++)
				s -= L[i * k + q] * u[r][q];
			u[r][i] = s / L[i * k + i];
		}
		for (int i = k - 1; i >= 0; i--) {
			double s = u[r][i];
			for (int q = i + 1; q < k; q++)
				s -= L[q * k + i] * u[r][q];
			u[r][i] = s / L[i * k + i];
		}
	}
	for (int i = 0; i < k; i++) {
		sa += u[0][i];
		sb += u[1][i];
	}
	if (!(sa > 0))
		return false;
	double kappa = (1 + sb) / sa;
	for (int i = 0; i < k; i++)
		v[i] = kappa * u[0][i] - u[1][i];
	return true;
}

static void combine(const double *g, int d, const int *S, const double *w, int k, double *p)
{
	for (int q = 0; q < d; q++)
		p[q] = 0;
	for (int i = 0; i < k; i++)
		for (int q = 0; q < d; q++)
			p[q] += w[i] * g[S[i] * d + q];
}

static double dot(const double *a, const double *b, int d)
{
	double s = 0;

	for (int q = 0; q < d; q++)
		s += a[q] * b[q];
	return s;
}

/* A family of pieces at x (ascent_impl.h): u^T A u = m + h cos psi + b
 * sin psi for the unit u at angle psi / 2, with the gradients of m, h, b;
 * its member psi is sqrt(u^T A u), of gradient (gm + cos psi gh + sin psi
 * gb) / (2 sqrt(u^T A u)). */
typedef struct {
	int id;
	double m, h, b;
	double gm[MAXD], gh[MAXD], gb[MAXD];
} family;

static double member_value(const family *F, double psi)
{
	return sqrt(fmax(F->m + F->h * cos(psi) + F->b * sin(psi), 1e-300));
}

static void member_gradient(const family *F, int d, double psi, double *g)
{
	double c = cos(psi), s = sin(psi), v = 2 * member_value(F, psi);

	for (int i = 0; i < d; i++)
		g[i] = (F->gm[i] + c * F->gh[i] + s * F->gb[i]) / v;
}

/* The hull problem: points g (m of them, in the metric's coordinates),
 * offsets c (NULL: none), families F (nf, gradients in the same
 * coordinates) whose members within tol of f take part (offset by their
 * value - f where c is given). */
typedef struct {
	int d, m, nf;
	const double *g, *c;
	const family *F;
	double f, tol;
} hull;

#define GEN_MAX 64              /* family members taken into one hull problem */

/* The active arc of F: psi = mid + s half, |s| <= 1, where sqrt(u^T A u)
 * <= f + tol (u^T A u = m + r cos(psi - psi0), least at psi0 + pi).  False
 * if none is. */
static bool active_arc(const hull *H, const family *F, double *mid, double *half)
{
	double r = hypot(F->h, F->b), lim = H->f + H->tol, kappa;

	*mid = atan2(F->b, F->h) + TWO_PI / 2;
	if (r <= 0) {
		*half = TWO_PI / 2;
		return F->m <= lim * lim;
	}
	kappa = (lim * lim - F->m) / r;
	if (kappa < -1)
		return false;
	*half = kappa >= 1 ? TWO_PI / 2 : TWO_PI / 2 - acos(kappa);
	return true;
}

/* The oracle's objective at psi = mid + t half: x . g_psi + c_psi (c_psi
 * = value - f, none where f is NaN). */
typedef struct {
	double sm, sh, sb, m, h, b, mid, half, f;
} oracle_t;

static double oracle_phi(const oracle_t *o, double t, double *dphi)
{
	double psi = o->mid + t * o->half, c = cos(psi), s = sin(psi);
	double v2 = fmax(o->m + o->h * c + o->b * s, 1e-300), v = sqrt(v2);
	double N = o->sm + o->sh * c + o->sb * s, dN = -o->sh * s + o->sb * c;
	double dv = (-o->h * s + o->b * c) / (2 * v);
	bool off = !isnan(o->f);

	if (dphi)
		*dphi = o->half * (dN / (2 * v) - N * dv / (2 * v2) + (off ? dv : 0));
	return N / (2 * v) + (off ? v - o->f : 0);
}

/* The active member of family F minimizing x . g_psi + c_psi: 9 samples
 * over its arc and the near-isotropic closed form, then regula falsi
 * (Illinois) on the derivative in the bracket around the best.  False if
 * no member is active. */
static bool member_oracle(const hull *H, const family *F, const double *x, double *out)
{
	double sm = 0, sh = 0, sb = 0, mid, half;

	if (!active_arc(H, F, &mid, &half))
		return false;
	for (int i = 0; i < H->d; i++) {
		sm += x[i] * F->gm[i];
		sh += x[i] * F->gh[i];
		sb += x[i] * F->gb[i];
	}
	oracle_t o = {sm, sh, sb, F->m, F->h, F->b, mid, half, H->c ? H->f : NAN};
	double best = 0, fb = oracle_phi(&o, 0, NULL);
	double closed = remainder(atan2(-sb, -sh) - mid, TWO_PI) / half;
	if (fabs(closed) <= 1 && oracle_phi(&o, closed, NULL) < fb) {
		best = closed;
		fb = oracle_phi(&o, closed, NULL);
	}
	for (int q = 0; q <= 8; q++) {
		double t = -1 + q / 4.0, ft = oracle_phi(&o, t, NULL);
		if (ft < fb) {
			fb = ft;
			best = t;
		}
	}
	double lo = fmax(best - 0.25, -1), hi = fmin(best + 0.25, 1), dlo, dhi;
	double flo = oracle_phi(&o, lo, &dlo), fhi = oracle_phi(&o, hi, &dhi);
	if (flo < fb) {
		fb = flo;
		best = lo;
	}
	if (fhi < fb) {
		fb = fhi;
		best = hi;
	}
	if (dlo < 0 && dhi > 0) {
		int side = 0;
		for (int it = 0; it < 40 && hi - lo > 1e-9; it++) {
			double t = (lo * dhi - hi * dlo) / (dhi - dlo), dt;
			double ft = oracle_phi(&o, t, &dt);
			if (ft < fb) {
				fb = ft;
				best = t;
			}
			if (dt == 0)
				break;
			if (dt < 0) {
				lo = t;
				dlo = dt;
				if (side == -1)
					dhi /= 2;
				side = -1;
			} else {
				hi = t;
				dhi = dt;
				if (side == 1)
					dlo /= 2;
				side = 1;
			}
		}
	}
	*out = mid + best * half;
	return true;
}

/* The hull problem's answer: weights of the points, and of the family
 * members taken (family index into H->F, psi, weight). */
typedef struct {
	double lambda[FT_ASCENT_MAX_PIECES];
	int ngen, gfam[GEN_MAX];
	double gpsi[GEN_MAX], gw[GEN_MAX];
} hull_answer;

/* min over the convex hull of the points and the family members of
 * |sum w_i P_i|^2 / 2 + sum w_i c_i (c NULL: 0, the least-norm point), by
 * Wolfe's algorithm (1976, "Finding the nearest point in a polytope"), the
 * linear term carried along and the families' members generated as they
 * are needed (Wolfe's major cycle asks only for the point least in the
 * objective's derivative, which for a family is a one-dimensional search
 * over psi): a corral S of affinely independent points with weights w > 0
 * minimizing the objective over their affine hull; a major cycle adds the
 * point j whose partial derivative x . P_j + c_j is least while it is below
 * the mean x . x + c . w (to a tolerance relative to the largest |P|^2 +
 * |c|), a minor cycle moves from w towards the affine minimizer v of S
 * until a weight vanishes and drops that point.  With offsets, a point
 * affinely dependent on the corral is taken with a tiny ridge on the Gram
 * matrix.  p receives the combination. */
static void hull_qp(const hull *H, hull_answer *ans, double *p)
{
	int d = H->d, m = H->m, S[MAXS], k = 1, nw = m;
	double W[(FT_ASCENT_MAX_PIECES + GEN_MAX) * MAXD], cW[FT_ASCENT_MAX_PIECES + GEN_MAX];
	int wfam[FT_ASCENT_MAX_PIECES + GEN_MAX];
	double wpsi[FT_ASCENT_MAX_PIECES + GEN_MAX];
	double w[MAXS], v[MAXS], x[MAXD], scale = 0, cw;

	memcpy(W, H->g, sizeof(double) * (size_t)(m * d));
	for (int j = 0; j < m; j++) {
		cW[j] = H->c ? H->c[j] : 0;
		wfam[j] = -1;
		scale = fmax(scale, dot(W + j * d, W + j * d, d) + fabs(cW[j]));
	}
	for (int q = 0; q < H->nf; q++) {   /* the scale of the families: their axes */
		const family *F = &H->F[q];
		double v0 = 2 * member_value(F, 0), g0 = sqrt(dot(F->gm, F->gm, d)) + sqrt(dot(F->gh, F->gh, d)) +
		            sqrt(dot(F->gb, F->gb, d));
		scale = fmax(scale, g0 * g0 / (v0 * v0) + (H->c ? fabs(v0 / 2 - H->f) : 0));
	}
	/* the start: the best point, or a family's lowest member */
	int s0 = -1;
	double q0 = INFINITY;
	for (int j = 0; j < m; j++) {
		double qj = dot(W + j * d, W + j * d, d) / 2 + cW[j];
		if (qj < q0) {
			q0 = qj;
			s0 = j;
		}
	}
	for (int q = 0; q < H->nf && s0 < 0; q++) {
		double zero[MAXD] = {0}, psi;
		if (!member_oracle(H, &H->F[q], zero, &psi))
			continue;
		member_gradient(&H->F[q], d, psi, W);
		cW[0] = H->c ? member_value(&H->F[q], psi) - H->f : 0;
		wfam[0] = q;
		wpsi[0] = psi;
		s0 = 0;
		nw = 1;
	}
	if (s0 < 0) {                   /* nothing active: p = 0 */
		memset(p, 0, sizeof(double) * (size_t)d);
		memset(ans->lambda, 0, sizeof(double) * (size_t)m);
		ans->ngen = 0;
		return;
	}
	S[0] = s0;
	w[0] = 1;
	combine(W, d, S, w, k, x);
	cw = cW[s0];
	for (int major = 0; major < 10 * (m + GEN_MAX) + 100; major++) {
		double xx = dot(x, x, d), mean = xx + cw;
		if (!H->c && xx <= 1e-30 * scale)
			break;
		int jbest = -1, fbest = -1;
		double best = INFINITY, psibest = 0;
		for (int j = 0; j < m; j++) {
			double sj = dot(x, W + j * d, d) + cW[j];
			if (sj < best) {
				best = sj;
				jbest = j;
			}
		}
		for (int q = 0; q < H->nf; q++) {
			double psi, g[MAXD];
			if (!member_oracle(H, &H->F[q], x, &psi))
				continue;
			member_gradient(&H->F[q], d, psi, g);
			double sq = dot(x, g, d) + (H->c ? member_value(&H->F[q], psi) - H->f : 0);
			if (sq < best) {
				best = sq;
				fbest = q;
				psibest = psi;
				jbest = -1;
			}
		}
		if (best >= mean - 1e-12 * scale || k == MAXS || k > d)
			break;
		if (fbest >= 0) {
			if (nw == m + GEN_MAX)
				break;
			member_gradient(&H->F[fbest], d, psibest, W + nw * d);
			cW[nw] = H->c ? member_value(&H->F[fbest], psibest) - H->f : 0;
			wfam[nw] = fbest;
			wpsi[nw] = psibest;
			jbest = nw++;
		}
		bool in = false;
		for (int i = 0; i < k; i++)
			in |= S[i] == jbest;
		if (in)
			break;
		S[k] = jbest;
		w[k++] = 0;
		for (int minor = 0; minor < MAXS + 1; minor++) {
			if (!affine_min(W, d, cW, S, k, 0, v) &&
			    !(H->c && affine_min(W, d, cW, S, k, 1e-10 * (1 + scale), v))) {
				k--;            /* the new point is dependent: x stays */
				goto done;
			}
			bool pos = true;
			for (int i = 0; i < k; i++)
				pos &= v[i] > 1e-12;
			if (pos) {
				memcpy(w, v, sizeof(double) * (size_t)k);
				break;
			}
			double theta = 1;
			for (int i = 0; i < k; i++)
				if (v[i] <= 1e-12 && w[i] - v[i] > 0)
					theta = fmin(theta, w[i] / (w[i] - v[i]));
			int kk = 0;
			for (int i = 0; i < k; i++) {
				double wi = w[i] + theta * (v[i] - w[i]);
				if (wi > 1e-12) {
					S[kk] = S[i];
					w[kk++] = wi;
				}
			}
			if (kk == 0) {          /* round-off: keep the best single point */
				S[0] = jbest;
				w[0] = 1;
				kk = 1;
			}
			k = kk;
		}
		double sum = 0, cy = 0;
		for (int i = 0; i < k; i++)
			sum += w[i];
		for (int i = 0; i < k; i++) {
			w[i] /= sum;
			cy += w[i] * cW[S[i]];
		}
		double y[MAXD];
		combine(W, d, S, w, k, y);
		if (dot(y, y, d) / 2 + cy > xx / 2 + cw)        /* round-off: no progress */
			break;
		memcpy(x, y, sizeof(double) * (size_t)d);
		cw = cy;
	}
done:
	for (int j = 0; j < m; j++)
		ans->lambda[j] = 0;
	ans->ngen = 0;
	for (int i = 0; i < k; i++) {
		if (S[i] < m) {
			ans->lambda[S[i]] = w[i];
		} else {
			ans->gfam[ans->ngen] = wfam[S[i]];
			ans->gpsi[ans->ngen] = wpsi[S[i]];
			ans->gw[ans->ngen++] = w[i];
		}
	}
	combine(W, d, S, w, k, p);
}

bool ft_ascent_min_norm(const double *g, int m, int d, double *lambda, double *p)
{
	hull H = {d, m, 0, g, NULL, NULL, 0, 0};
	hull_answer ans;

	if (m < 1 || m > FT_ASCENT_MAX_PIECES || d < 1 || d > MAXD)
		return false;
	hull_qp(&H, &ans, p);
	memcpy(lambda, ans.lambda, sizeof(double) * (size_t)m);
	return true;
}

bool ft_ascent_hull(const double *g, const double *c, int m, int d, const ft_ascent_form *F, int nf, double f,
                    double tol, double *p)
{
	static const double none[1] = {0};
	family fam[FT_ASCENT_MAX_PIECES];
	hull_answer ans;

	if (m < 0 || m > FT_ASCENT_MAX_PIECES || nf < 0 || nf > FT_ASCENT_MAX_PIECES || m + nf < 1 || d < 1 ||
	    d > MAXD)
		return false;
	for (int q = 0; q < nf; q++) {
		fam[q] = (family){q, F[q].m, F[q].h, F[q].b, {0}, {0}, {0}};
		memcpy(fam[q].gm, F[q].gm, sizeof(double) * (size_t)d);
		memcpy(fam[q].gh, F[q].gh, sizeof(double) * (size_t)d);
		memcpy(fam[q].gb, F[q].gb, sizeof(double) * (size_t)d);
	}
	hull H = {d, m, nf, m ? g : none, c, fam, f, tol};
	hull_qp(&H, &ans, p);
	return true;
}

/* The state of a climb at x: the pieces there, the active regular pieces
 * and families with their gradients; pt is scratch for trial points. */
typedef struct {
	double *px, *pt;
	int act[FT_ASCENT_MAX_PIECES], na;
	double grad[FT_ASCENT_MAX_PIECES * MAXD];
	int nf;
	family F[FT_ASCENT_MAX_PIECES];
	double f, tol;          /* the minimum at x, and the tolerance of the active sets */
} state;

static state *state_alloc(int npieces)
{
	state *s = malloc(sizeof *s);

	if (!s)
		return NULL;
	s->px = malloc(sizeof(double) * (size_t)npieces);
	s->pt = malloc(sizeof(double) * (size_t)npieces);
	if (s->px && s->pt)
		return s;
	free(s->px);
	free(s->pt);
	free(s);
	return NULL;
}

static void state_free(state *s)
{
	if (!s)
		return;
	free(s->px);
	free(s->pt);
	free(s);
}

static double eval(const ft_ascent *a, const double *x, double *pieces)
{
	double f;

	if (a->fn(a->ctx, x, pieces, &f) != 0 || !(f == f))
		return -INFINITY;
	return f;
}

static bool in_family(const ft_ascent *a, int i)
{
	return i >= a->family0 && i < a->family0 + 4 * a->families;
}

/* Keep in list (n entries of value val[list[q]]) the value v at index i,
 * the lowest FT_ASCENT_MAX_PIECES. */
static void keep_lowest(int *list, int *n, const double *val, int i)
{
	if (*n < FT_ASCENT_MAX_PIECES) {
		list[(*n)++] = i;
		return;
	}
	int high = 0;
	for (int q = 1; q < *n; q++)
		if (val[list[q]] > val[list[high]])
			high = q;
	if (val[i] < val[list[high]])
		list[high] = i;
}

/* Is family q near isotropy at x: sigma_1^2 <= 1.5 sigma_2^2?  Only there
 * is it taken as a family: far from isotropy its sigma_2 is smooth, and
 * its members' gradients, from those of A's entries, would lose to
 * cancellation the digits that sigma_1 / sigma_2 has. */
static bool near_isotropic(const ft_ascent *a, const double *px, int q)
{
	const double *p = px + a->family0 + 4 * q;
	double A0 = p[1] * p[1], A90 = p[3] * p[3], m = (A0 + A90) / 2;

	return hypot((A0 - A90) / 2, p[2] * p[2] - m) <= 0.2 * m;
}

/* The active regular pieces and families at x (pieces px, minimum f):
 * within tol of f (a family by its sigma_2, which is a regular piece where
 * the family is not near isotropy), the lowest FT_ASCENT_MAX_PIECES of
 * each. */
static void active_lists(const ft_ascent *a, const double *px, double f, double tol, int *act, int *na,
                         int *fam, int *nf)
{
	*na = *nf = 0;
	for (int i = 0; i < a->npieces; i++)
		if (!in_family(a, i) && px[i] <= f + tol)
			keep_lowest(act, na, px, i);
	for (int q = 0; q < a->families; q++) {
		int i = a->family0 + 4 * q;
		if (!(px[i] <= f + tol))
			continue;
		if (near_isotropic(a, px, q))
			keep_lowest(fam, nf, px, i);
		else
			keep_lowest(act, na, px, i);
	}
	for (int q = 0; q < *nf; q++)
		fam[q] = (fam[q] - a->family0) / 4;
}

/* The gradients at x of the regular pieces act[0 .. na-1] into grad, and
 * the families fam[0 .. nf-1] into F, by central differences of step h
 * (one sided where a neighbour is outside the domain, 0 where both are);
 * px holds the pieces at x, s->pt is scratch. */
static void gradients(const ft_ascent *a, state *s, const double *x, const double *px, const int *act, int na,
                      double *grad, const int *fam, int nf, family *F)
{
	int d = a->d, idx[FT_ASCENT_MAX_PIECES * 4], n = 0;
	double y[MAXD], plus[FT_ASCENT_MAX_PIECES * 4], g[FT_ASCENT_MAX_PIECES * 4];

	for (int q = 0; q < na; q++)
		idx[n++] = act[q];
	for (int q = 0; q < nf; q++)
		for (int r = 1; r <= 3; r++)
			idx[n++] = a->family0 + 4 * fam[q] + r;
	memcpy(y, x, sizeof(double) * (size_t)d);
	for (int i = 0; i < d; i++) {
		y[i] = x[i] + a->h;
		bool okp = isfinite(eval(a, y, s->pt));
		for (int q = 0; q < n; q++)
			plus[q] = s->pt[idx[q]];
		y[i] = x[i] - a->h;
		bool okm = isfinite(eval(a, y, s->pt));
		y[i] = x[i];
		for (int q = 0; q < n; q++) {
			double fp = plus[q], fm = s->pt[idx[q]], f0 = px[idx[q]];
			g[q] = okp && okm ? (fp - fm) / (2 * a->h) : okp ? (fp - f0) / a->h : okm ? (f0 - fm) / a->h : 0;
			if (q < na)
				grad[q * d + i] = g[q];
		}
		for (int q = 0; q < nf; q++) {  /* a = p0^2, c = p90^2, m + b = p45^2 */
			int r = na + 3 * q;
			double p0 = px[idx[r]], p45 = px[idx[r + 1]], p90 = px[idx[r + 2]];
			double ga = 2 * p0 * g[r], g45 = 2 * p45 * g[r + 1], gc = 2 * p90 * g[r + 2];
			F[q].gm[i] = (ga + gc) / 2;
			F[q].gh[i] = (ga - gc) / 2;
			F[q].gb[i] = g45 - (ga + gc) / 2;
		}
	}
	for (int q = 0; q < nf; q++) {
		int r = na + 3 * q;
		double a0 = px[idx[r]] * px[idx[r]], a45 = px[idx[r + 1]] * px[idx[r + 1]];
		double a90 = px[idx[r + 2]] * px[idx[r + 2]];
		F[q].id = fam[q];
		F[q].m = (a0 + a90) / 2;
		F[q].h = (a0 - a90) / 2;
		F[q].b = a45 - F[q].m;
	}
}

/* The state at x: active sets within tol of f, and their gradients. */
static void make_state(const ft_ascent *a, state *s, const double *x, double f, double tol)
{
	int fam[FT_ASCENT_MAX_PIECES];

	active_lists(a, s->px, f, tol, s->act, &s->na, fam, &s->nf);
	gradients(a, s, x, s->px, s->act, s->na, s->grad, fam, s->nf, s->F);
	s->f = f;
	s->tol = tol;
}

/* Keep of the state what is within tol of f (at the same x). */
static void shrink_state(const ft_ascent *a, state *s, double f, double tol)
{
	int k = 0, d = a->d;

	for (int q = 0; q < s->na; q++)
		if (s->px[s->act[q]] <= f + tol) {
			s->act[k] = s->act[q];
			memmove(s->grad + k * d, s->grad + q * d, sizeof(double) * (size_t)d);
			k++;
		}
	s->na = k;
	k = 0;
	for (int q = 0; q < s->nf; q++)
		if (s->px[a->family0 + 4 * s->F[q].id] <= f + tol)
			s->F[k++] = s->F[q];
	s->nf = k;
	s->f = f;
	s->tol = tol;
}

/* The aggregate gradient G w of an answer, in x's coordinates. */
static void aggregate(const ft_ascent *a, const state *s, const hull_answer *ans, double *gl)
{
	int d = a->d;
	double g[MAXD];

	for (int i = 0; i < d; i++) {
		gl[i] = 0;
		for (int q = 0; q < s->na; q++)
			gl[i] += ans->lambda[q] * s->grad[q * d + i];
	}
	for (int q = 0; q < ans->ngen; q++) {
		member_gradient(&s->F[ans->gfam[q]], d, ans->gpsi[q], g);
		for (int i = 0; i < d; i++)
			gl[i] += ans->gw[q] * g[i];
	}
}

/* The least-norm element gE of the active hull (points and families):
 * its norm. */
static double least_norm(const ft_ascent *a, const state *s, double *gE, hull_answer *ans)
{
	hull H = {a->d, s->na, s->nf, s->grad, NULL, s->F, s->f, s->tol};
	double p[MAXD];

	if (s->na + s->nf == 0) {
		memset(gE, 0, sizeof(double) * (size_t)a->d);
		return 0;
	}
	hull_qp(&H, ans, p);
	aggregate(a, s, ans, gE);
	return sqrt(dot(gE, gE, a->d));
}

/* The step of the quadratic model at x: the dual of max t - p^T B^-1 p / 2
 * subject to t <= (f_i - f) + g_i . p over the active pieces (and family
 * members) is the least of |L^T G w|^2 / 2 + (f_i - f) . w over their hull
 * (B = L L^T); then gl = G w and p = B gl.  The offsets keep the pieces
 * that are not tied from pulling the step as if they were.  False if B is
 * not positive definite or p is no ascent direction. */
static bool model_step(const ft_ascent *a, const state *s, const double *B, double f, hull_answer *ans,
                       double *gl, double *p)
{
	int d = a->d;
	double L[MAXD * MAXD], Gt[FT_ASCENT_MAX_PIECES * MAXD], c[FT_ASCENT_MAX_PIECES], pt[MAXD];
	family *T = s->nf ? malloc(sizeof *T * (size_t)s->nf) : NULL;

	if ((s->nf && !T) || s->na + s->nf == 0 || !cholesky(B, d, L)) {
		free(T);
		return false;
	}
#define LT(src, dst) for (int i = 0; i < d; i++) { \
		double v_ = 0; \
		for (int j = i; j < d; j++) \
			v_ += L[j * d + i] * (src)[j]; \
		(dst)[i] = v_; \
	}
	for (int q = 0; q < s->na; q++) {
		LT(s->grad + q * d, Gt + q * d);
		c[q] = s->px[s->act[q]] - f;
	}
	for (int q = 0; q < s->nf; q++) {
		T[q] = s->F[q];
		LT(s->F[q].gm, T[q].gm);
		LT(s->F[q].gh, T[q].gh);
		LT(s->F[q].gb, T[q].gb);
	}
#undef LT
	hull H = {d, s->na, s->nf, Gt, c, T, f, s->tol};
	hull_qp(&H, ans, pt);
	free(T);
	aggregate(a, s, ans, gl);
	for (int i = 0; i < d; i++)
		p[i] = dot(B + i * d, gl, d);
	return dot(gl, p, d) > 0;
}

/* Powell-damped BFGS update of B, the inverse of the Hessian model H of
 * -f (of the Lagrangian sum w_i f_i), from the step sv and the change yv
 * of -G w: where s . y < s . H s / 5, y is replaced by theta y + (1 -
 * theta) H s with s . y = s . H s / 5 (Nocedal and Wright, 18.15), so that
 * B stays positive definite on ridges that curve.  The first update scales
 * B = I by s . y / y . y where that is positive. */
static void bfgs(int d, double *B, bool identity, const double *sv, const double *yv)
{
	double L[MAXD * MAXD], Hs[MAXD], r[MAXD], By[MAXD];
	double sy = dot(sv, yv, d), yy = dot(yv, yv, d);

	if (identity) {
		double g = sy > 0 ? sy / yy : 1;
		for (int i = 0; i < d; i++)
			for (int j = 0; j < d; j++)
				B[i * d + j] = i == j ? g : 0;
	}
	if (!cholesky(B, d, L))
		return;
	for (int i = 0; i < d; i++) {           /* H s = B^-1 s: L z = s, L^T Hs = z */
		double t = sv[i];
		for (int q = 0; q < i; q++)
			t -= L[i * d + q] * Hs[q];
		Hs[i] = t / L[i * d + i];
	}
	for (int i = d - 1; i >= 0; i--) {
		double t = Hs[i];
		for (int q = i + 1; q < d; q++)
			t -= L[q * d + i] * Hs[q];
		Hs[i] = t / L[i * d + i];
	}
	double sHs = dot(sv, Hs, d), theta = 1;
	if (!(sHs > 0))
		return;
	if (sy < 0.2 * sHs)
		theta = 0.8 * sHs / (sHs - sy);
	for (int i = 0; i < d; i++)
		r[i] = theta * yv[i] + (1 - theta) * Hs[i];
	double rs = dot(r, sv, d);
	if (!(rs > 0))
		return;
	for (int i = 0; i < d; i++)
		By[i] = dot(B + i * d, r, d);
	double rBr = dot(r, By, d), rho = 1 / rs;
	for (int i = 0; i < d; i++)
		for (int j = 0; j < d; j++)
			B[i * d + j] += rho * ((1 + rho * rBr) * sv[i] * sv[j] - By[i] * sv[j] - sv[i] * By[j]);
}

bool ft_ascent_climb(const ft_ascent *a, double *x, double *f)
{
	int d = a->d;
	double gE[MAXD], p[MAXD], gl[MAXD], y[MAXD], eps = a->eps0, B[MAXD * MAXD];
	bool ok = false, identity = true;
	hull_answer *ans = malloc(sizeof *ans), *ansE = malloc(sizeof *ansE);
	state *s = NULL, *t = NULL;

	if (d < 1 || d > MAXD || a->npieces < 1 || !ans || !ansE || !(s = state_alloc(a->npieces)) ||
	    !(t = state_alloc(a->npieces))) {
		*f = -INFINITY;
		goto out;
	}
	*f = eval(a, x, s->px);
	if (!isfinite(*f))
		goto out;
	make_state(a, s, x, *f, eps * (1 + fabs(*f)));
	double past[16];        /* f at the last 16 iterations */
	for (int it = 0; it < a->max_iter; it++) {
		double scale = 1 + fabs(*f);
		if (it >= 16 && *f - past[it % 16] <= 1e-12 * scale) {
			ok = true;      /* 16 iterations gained less than 1e-12: a creep along a ridge */
			break;
		}
		past[it % 16] = *f;
		double gn = least_norm(a, s, gE, ansE);
		if (gn <= a->gtol * scale) {
			if (eps <= a->eps_min) {
				ok = true;
				break;
			}
			eps = fmax(eps / 10, a->eps_min);
			shrink_state(a, s, *f, eps * scale);
			continue;
		}
		/* the step of the quadratic model, B = I or the BFGS one */
		if (identity)
			for (int i = 0; i < d; i++)
				for (int j = 0; j < d; j++)
					B[i * d + j] = i == j;
		if (!model_step(a, s, B, *f, ans, gl, p)) {
			if (!identity) {
				identity = true;
				continue;
			}
			*ans = *ansE;
			memcpy(gl, gE, sizeof gE);
			memcpy(p, gE, sizeof gE);
		}
		/* t = t0 2^j: j = 0, 1, .. while f rises (to step_max), else j =
		 * -1 .. -30 until f rises by more than round-off; t0 = 1 for the
		 * BFGS model's step, for B = I a first-order rise of eps (1 + |f|) */
		double pn = sqrt(dot(p, p, d)), tmax = a->step_max / pn, fbest = *f, tbest = 0;
		double t0 = fmin(identity ? eps * scale / dot(gl, p, d) : 1, tmax);
		for (int j = 0; j < 60; j++) {
			double tj = fmin(ldexp(t0, j), tmax);
			for (int q = 0; q < d; q++)
				y[q] = x[q] + tj * p[q];
			double fy = eval(a, y, s->pt);
			if (!(fy > fbest))
				break;
			fbest = fy;
			tbest = tj;
			if (tj >= tmax)
				break;
		}
		double noise = 4 * DBL_EPSILON * scale;        /* a smaller rise is round-off */
		if (!(fbest > *f + noise))
			fbest = *f, tbest = 0;
		for (int j = 1; j <= 30 && tbest == 0; j++) {
			double tj = ldexp(t0, -j);
			for (int q = 0; q < d; q++)
				y[q] = x[q] + tj * p[q];
			double fy = eval(a, y, s->pt);
			if (fy > *f + noise) {
				fbest = fy;
				tbest = tj;
			}
		}
		if (tbest == 0) {
			if (!identity) {
				identity = true;        /* the metric misled: steepest ascent again */
				continue;
			}
			if (eps <= a->eps_min) {
				ok = true;              /* no step helps at the finest eps */
				break;
			}
			eps = fmax(eps / 10, a->eps_min);
			shrink_state(a, s, *f, eps * scale);
			continue;
		}
		/* the step; then at the new point the gradients of the old active
		 * pieces and families, for the BFGS pair, and the new state */
		double sv[MAXD], yv[MAXD], gnew[MAXD], xn[MAXD];
		for (int q = 0; q < d; q++) {
			xn[q] = x[q] + tbest * p[q];
			sv[q] = xn[q] - x[q];
		}
		double fn = eval(a, xn, t->px);
		int fam[FT_ASCENT_MAX_PIECES];
		for (int q = 0; q < s->nf; q++)
			fam[q] = s->F[q].id;
		gradients(a, t, xn, t->px, s->act, s->na, t->grad, fam, s->nf, t->F);
		t->na = s->na;
		memcpy(t->act, s->act, sizeof(int) * (size_t)s->na);
		t->nf = s->nf;
		aggregate(a, t, ans, gnew);
		for (int i = 0; i < d; i++)
			yv[i] = -(gnew[i] - gl[i]);
		memcpy(x, xn, sizeof(double) * (size_t)d);
		*f = fn;
		state *tmp = s;
		s = t;
		t = tmp;
		eps = fmin(eps * 10, a->eps0);
		make_state(a, s, x, *f, eps * (1 + fabs(*f)));
		/* the pair only where y stands out of the difference quotients'
		 * round-off (about DBL_EPSILON |f| / h in each) */
		if (sqrt(dot(yv, yv, d)) > 1e3 * DBL_EPSILON * (1 + fabs(*f)) / a->h) {
			bfgs(d, B, identity, sv, yv);
			identity = false;
		}
	}
out:
	free(ans);
	free(ansE);
	state_free(s);
	state_free(t);
	return ok;
}

/* Stationary if the least-norm element g of the active hull (families'
 * members included) is below gtol, or if no step along g, of lengths from
 * min(step_max, 4 eps (1 + |f|) / |g|) halving down to 1e-12, raises f by
 * more than 1e-12 (1 + |f|): there the difference quotients are round-off
 * or straddle a kink inside a piece. */
bool ft_ascent_stationary(const ft_ascent *a, const double *x, double f, double eps, double *dir)
{
	int d = a->d;
	state *s = NULL;
	hull_answer *ans = malloc(sizeof *ans);
	double g[MAXD] = {0}, y[MAXD];
	bool stationary = false;

	(void)f;
	if (d < 1 || d > MAXD || a->npieces < 1 || !ans || !(s = state_alloc(a->npieces)))
		goto out;
	double f0 = eval(a, x, s->px), scale = 1 + fabs(f0);
	if (!isfinite(f0))
		goto out;
	stationary = true;
	make_state(a, s, x, f0, eps * scale);
	double gn = least_norm(a, s, g, ans);
	if (gn <= a->gtol * scale)
		goto out;
	for (double len = fmin(a->step_max, 4 * eps * scale / gn); len >= 1e-12; len /= 2) {
		for (int q = 0; q < d; q++)
			y[q] = x[q] + len * g[q] / gn;
		if (eval(a, y, s->pt) > f0 + 1e-12 * scale) {
			stationary = false;
			break;
		}
	}
out:
	if (dir)
		for (int q = 0; q < d; q++)
			dir[q] = stationary ? 0 : g[q];
	free(ans);
	state_free(s);
	return stationary;
}
