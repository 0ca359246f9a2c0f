#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "ascent_impl.h"
#include "ftanalyze/gradient.h"
#include "ftanalyze/inertia.h"
#include "ftanalyze/jacobian.h"
#include "ftanalyze/linalg.h"
#include "measure_impl.h"

/* The pieces' A = X X^T and dA / d theta_i, in the evaluator's normalised
 * units (measure_impl.h), are written here rather than taken from LAPACK:
 * they are sums of 2-vectors over the links, and the only factorization,
 * FM's Cholesky, is the evaluator's own (ft_linalg_chol_factor). */
/* Every piece enters the direction's hull as FT_GRAD_MEMBERS points: its
 * sigma_2 and the members sqrt(u^T A u) at u turned j pi / FT_GRAD_MEMBERS
 * (j = 1 .. FT_GRAD_MEMBERS - 1) from the least eigenvector: smooth
 * functions at least sigma_2 whose gradients sample the ellipse that
 * sigma_2's generalized gradient fills at isotropy, and which, far from
 * it, lie well above sigma_2 and drop out of the band.  Members tied to
 * the eigenvector move smoothly with theta wherever sigma_1 > sigma_2,
 * and taken always (not from a threshold of sigma_1 / sigma_2 on) they
 * enter the hull only through the band, continuously: the direction stays
 * smooth between changes of the hull's support.  (Members generated as the
 * hull problem needs them, as the optimum searches' ascent does, move in
 * steps, and an adaptive integrator following such a direction crawls.) */
#define FT_GRAD_MEMBERS 8
#define FT_GRAD_POINTS (FT_GRAD_HULL_MAX * FT_GRAD_MEMBERS)

struct ft_grad {
	ft_eval *e;             /* the measure's values (robot units) and the subsets */
	ft_measure_id m;
	bool dyn;
	int n, p, npieces;
	const int *keep;        /* npieces rows of p working joints */
	double *value;          /* npieces */
	double *A;              /* npieces x 3: A11, A12, A22 (normalised units) */
	double *dA;             /* npieces x 3 n: dA11, dA12, dA22 per joint */
	double *dM;             /* n x n x n: dM / d theta_i, column-major, i slowest */
	double *W;              /* p x 2 n: the solves */
	double *F;              /* p x p: FM, then its factor */
	double *hull;           /* FT_GRAD_HULL_MAX x n: the hull problem's points */
	double *pts, *pv;       /* FT_GRAD_POINTS x n gradients and their values: the candidates */
	int *idx;               /* FT_GRAD_POINTS: the candidates within the band */
	char *in;               /* FT_GRAD_POINTS: in the working set */
	double *price;          /* FT_GRAD_POINTS */
};

ft_status ft_grad_create(const ft_chain *c, ft_measure_id m, int k, ft_grad **out)
{
	ft_status st;
	ft_grad *g;
	int n = c->n;

	*out = NULL;
	if (m != FT_KM && m != FT_DM && m != FT_KFM && m != FT_DFM)
		return FT_EINVAL;
	bool fault = ft_measure_fault(m);
	ft_eval_problem why;
	if ((st = ft_measure_eval_check(c, k, 1u << m, &why)) != FT_OK)
		return st;
	if (!(g = calloc(1, sizeof *g)))
		return FT_ENOMEM;
	if ((st = ft_measure_eval_create(c, k, 1u << m, &g->e)) != FT_OK) {
		free(g);
		return st;
	}
	g->m = m;
	g->dyn = ft_measure_dynamic(m);
	g->n = n;
	g->p = fault ? n - k : n;
	g->npieces = fault ? ft_measure_eval_nsubsets(g->e) : 1;
	g->keep = fault ? g->e->keep : g->e->all;
	size_t P = (size_t)g->npieces, N = (size_t)n, p = (size_t)g->p;
	g->value = malloc(sizeof(double) * P);
	g->A = malloc(sizeof(double) * 3 * P);
	g->dA = malloc(sizeof(double) * 3 * N * P);
	g->dM = g->dyn ? malloc(sizeof(double) * N * N * N) : NULL;
	g->W = malloc(sizeof(double) * p * 2 * N);
	g->F = malloc(sizeof(double) * p * p);
	g->hull = malloc(sizeof(double) * FT_GRAD_HULL_MAX * N);
	g->pts = malloc(sizeof(double) * FT_GRAD_POINTS * N);
	g->pv = malloc(sizeof(double) * FT_GRAD_POINTS);
	g->idx = malloc(sizeof(int) * FT_GRAD_POINTS);
	g->in = malloc(FT_GRAD_POINTS);
	g->price = malloc(sizeof(double) * FT_GRAD_POINTS);
	if (!g->idx || !g->in || !g->price || !g->value || !g->A || !g->dA || (g->dyn && !g->dM) || !g->W || !g->F || !g->hull || !g->pts || !g->pv) {
		ft_grad_free(g);
		return FT_ENOMEM;
	}
	*out = g;
	return FT_OK;
}

void ft_grad_free(ft_grad *g)
{
	if (!g)
		return;
	ft_measure_eval_free(g->e);
	free(g->value);
	free(g->A);
	free(g->dA);
	free(g->dM);
	free(g->W);
	free(g->F);
	free(g->hull);
	free(g->pts);
	free(g->pv);
	free(g->idx);
	free(g->in);
	free(g->price);
	free(g);
}

int ft_grad_npieces(const ft_grad *g) { return g->npieces; }

static double cross(double ax, double ay, double bx, double by) { return ax * by - ay * bx; }

/* dM / d theta_i for every i, from M = sum_l m_l Jc_l^T Jc_l + I_l w_l^T w_l
 * (the second term constant): with column a of Jc_l perp(q_l - p_a) and
 * its derivative -(q_l - p_max(i, a)), entry (a, b) of dM_i is
 * sum over l >= max(a, b, i) of m_l (cross(q_l - p_max(i, a), q_l - p_b) -
 * cross(q_l - p_a, q_l - p_max(i, b))), since perp(x) . y = cross(x, y).
 * O(n^4) multiply-adds, some 4000 for 8 links. */
static void inertia_derivatives(const ft_chain *c, const double *pos, const double *dir, double *dM)
{
	int n = c->n;
	double q[2 * FT_MAX_LINKS];

	for (int l = 0; l < n; l++) {
		q[2 * l] = pos[2 * l] + c->com[l] * dir[2 * l];
		q[2 * l + 1] = pos[2 * l + 1] + c->com[l] * dir[2 * l + 1];
	}
	for (int i = 0; i < n; i++)
		for (int b = 0; b < n; b++)
			for (int a = 0; a <= b; a++) {
				int ia = a > i ? a : i, ib = b > i ? b : i, l0 = ib;
				double s = 0;
				for (int l = l0; l < n; l++) {
					double qx = q[2 * l], qy = q[2 * l + 1];
					s += c->mass[l] * (cross(qx - pos[2 * ia], qy - pos[2 * ia + 1], qx - pos[2 * b],
					                         qy - pos[2 * b + 1]) -
					                   cross(qx - pos[2 * a], qy - pos[2 * a + 1], qx - pos[2 * ib],
					                         qy - pos[2 * ib + 1]));
				}
				dM[(size_t)i * n * n + a + (size_t)n * b] = dM[(size_t)i * n * n + b + (size_t)n * a] = s;
			}
}

/* Piece s's A and dA (normalised units) from J, M, dM at pos. */
static ft_status piece(ft_grad *g, int s, const double *pos, const double *J, const double *M)
{
	int n = g->n, p = g->p, ex = 2 * n;
	const int *keep = g->keep + (size_t)s * p;
	double *A = g->A + 3 * s, *dA = g->dA + (size_t)3 * n * s, *W = g->W, *F = g->F;
	double X[2 * FT_MAX_LINKS], D[2 * FT_MAX_LINKS];   /* X and dX_i, as p x 2 (X^T) */

	/* X^T: FJ^T, or FM^-1 FJ^T, p x 2 */
	for (int b = 0; b < p; b++) {
		X[b] = J[2 * keep[b]];
		X[b + p] = J[2 * keep[b] + 1];
	}
	if (g->dyn) {
		for (int b = 0; b < p; b++)
			for (int a = 0; a < p; a++)
				F[a + (size_t)p * b] = M[keep[a] + (size_t)n * keep[b]];
		/* X^T = FM^-1 FJ^T, then for each i the two columns of
		 * FM^-1 (dFJ_i^T - dFM_i X^T): one factor, every solve */
		if (ft_linalg_chol_factor(p, F) != 0)
			return FT_EINERTIA;
		ft_linalg_chol_subst(p, F, 2, X);
		for (int i = 0; i < n; i++) {
			const double *dMi = g->dM + (size_t)i * n * n;
			double *R = W + (size_t)p * 2 * i;
			for (int a = 0; a < p; a++) {
				int ja = keep[a], jm = ja > i ? ja : i;
				/* column ja of dJ_i is -(p_e - p_max(i, ja)): dJ^T's row a */
				double s0 = -(pos[ex] - pos[2 * jm]), s1 = -(pos[ex + 1] - pos[2 * jm + 1]);
				for (int b = 0; b < p; b++) {
					double mab = dMi[ja + (size_t)n * keep[b]];
					s0 -= mab * X[b];
					s1 -= mab * X[b + p];
				}
				R[a] = s0;
				R[a + p] = s1;
			}
		}
		ft_linalg_chol_subst(p, F, 2 * n, W);
	}
	double a11 = 0, a12 = 0, a22 = 0;
	for (int b = 0; b < p; b++) {
		a11 += X[b] * X[b];
		a12 += X[b] * X[b + p];
		a22 += X[b + p] * X[b + p];
	}
	A[0] = a11;
	A[1] = a12;
	A[2] = a22;
	for (int i = 0; i < n; i++) {
		if (g->dyn) {
			memcpy(D, W + (size_t)p * 2 * i, sizeof(double) * 2 * p);
		} else {
			for (int a = 0; a < p; a++) {
				int jm = keep[a] > i ? keep[a] : i;
				D[a] = -(pos[ex] - pos[2 * jm]);
				D[a + p] = -(pos[ex + 1] - pos[2 * jm + 1]);
			}
		}
		/* dA = dX X^T + X dX^T */
		double d11 = 0, d12 = 0, d22 = 0;
		for (int b = 0; b < p; b++) {
			d11 += 2 * D[b] * X[b];
			d12 += D[b] * X[b + p] + X[b] * D[b + p];
			d22 += 2 * D[b + p] * X[b + p];
		}
		dA[3 * i] = d11;
		dA[3 * i + 1] = d12;
		dA[3 * i + 2] = d22;
	}
	return FT_OK;
}

/* The least eigenvector of the 2 x 2 symmetric A: (cos a, sin a). */
static void least_vector(const double *A, double u[2])
{
	double a = 0.5 * atan2(2 * A[1], A[0] - A[2]) + FT_PI / 2;
	u[0] = cos(a);
	u[1] = sin(a);
}

/* Every piece's value (robot units), A and dA (normalised), *f the minimum
 * and *fx the factor from normalised to robot units. */
static ft_status all_pieces(ft_grad *g, const double *theta, double *f, double *fx)
{
	const ft_chain *cs = &g->e->cs;
	double pos[2 * FT_MAX_LINKS + 2], dir[2 * FT_MAX_LINKS], J[2 * FT_MAX_LINKS], M[FT_MAX_LINKS * FT_MAX_LINKS];
	ft_result r;
	ft_status st;

	if ((st = ft_measure_eval_run(g->e, theta, &r)) != FT_OK)
		return st;
	*fx = g->e->fx[g->m];
	if (!(*fx > 0))
		return FT_ERANGE;
	*f = r.value[g->m];
	if (ft_measure_fault(g->m))
		memcpy(g->value, r.each[g->m], sizeof(double) * (size_t)g->npieces);
	else
		g->value[0] = *f;
	ft_chain_positions(cs, theta, pos, dir);
	ft_jacobian_from(cs, pos, J);
	if (g->dyn) {
		ft_inertia_from(cs, pos, dir, M);
		inertia_derivatives(cs, pos, dir, g->dM);
	}
	for (int s = 0; s < g->npieces; s++)
		if ((st = piece(g, s, pos, J, M)) != FT_OK)
			return st;
	return FT_OK;
}

/* Piece s's gradient in robot units: u^T dA u / (2 sigma_2), sigma_2 in
 * normalised units. */
static void piece_gradient(const ft_grad *g, int s, double fx, double *grad)
{
	const double *dA = g->dA + (size_t)3 * g->n * s;
	double u[2], sig = g->value[s] / fx;

	least_vector(g->A + 3 * s, u);
	for (int i = 0; i < g->n; i++) {
		double q = u[0] * u[0] * dA[3 * i] + 2 * u[0] * u[1] * dA[3 * i + 1] + u[1] * u[1] * dA[3 * i + 2];
		grad[i] = sig > 0 ? q / (2 * sig) * fx : 0;
	}
}

ft_status ft_grad_pieces(ft_grad *g, const double *theta, double *f, double *value, double *grad)
{
	double fx, fv;
	ft_status st = all_pieces(g, theta, &fv, &fx);

	if (st != FT_OK)
		return st;
	if (f)
		*f = fv;
	if (value)
		memcpy(value, g->value, sizeof(double) * (size_t)g->npieces);
	for (int s = 0; grad && s < g->npieces; s++)
		piece_gradient(g, s, fx, grad + (size_t)s * g->n);
	return FT_OK;
}

void ft_grad_project(int n, const double *Q, int r, double *v)
{
	for (int pass = 0; pass < 2; pass++)
		for (int q = 0; q < r; q++) {
			double s = 0;
			for (int i = 0; i < n; i++)
				s += Q[q * n + i] * v[i];
			for (int i = 0; i < n; i++)
				v[i] -= s * Q[q * n + i];
		}
}

void ft_grad_row_basis(int n, const double *J, double *Q, int *r)
{
	double n0 = 0, n1 = 0;

	for (int i = 0; i < n; i++) {
		n0 += J[2 * i] * J[2 * i];
		n1 += J[2 * i + 1] * J[2 * i + 1];
	}
	int first = n1 > n0;
	*r = 0;
	for (int k = 0; k < 2; k++) {
		int row = k == 0 ? first : 1 - first;
		double *q = Q + *r * n, s = 0;
		for (int i = 0; i < n; i++)
			q[i] = J[2 * i + row];
		ft_grad_project(n, Q, *r, q);
		for (int i = 0; i < n; i++)
			s += q[i] * q[i];
		/* a second row within round-off of the first's span is none */
		double scale = k == 0 ? fmax(n0, n1) : fmin(n0, n1);
		if (!(s > 0) || (k == 1 && s <= 1e-28 * fmax(n0, n1)) || !(scale > 0))
			continue;
		s = sqrt(s);
		for (int i = 0; i < n; i++)
			q[i] /= s;
		++*r;
	}
}


/* Is piece a below piece b (by value, then index)? */
static bool below(const double *v, int a, int b)
{
	return v[a] < v[b] || (v[a] == v[b] && a < b);
}

ft_status ft_grad_direction(ft_grad *g, const double *theta, const double *Q, int r, double *d, double *f)
{
	int n = g->n, cnt = 0, npt = 0;
	double fx, fv;
	ft_status st;

	memset(d, 0, sizeof(double) * (size_t)n);
	if ((st = all_pieces(g, theta, &fv, &fx)) != FT_OK)
		return st;
	*f = fv;
	if (!(fv > 0))
		return FT_ESINGULAR;
	/* the lowest FT_GRAD_HULL_MAX pieces, lowest first: the lowest points
	 * (a piece's members are above its sigma_2) are theirs */
	int order[FT_GRAD_HULL_MAX];
	for (int s = 0; s < g->npieces; s++) {
		if (cnt == FT_GRAD_HULL_MAX && !below(g->value, s, order[cnt - 1]))
			continue;
		int at = cnt < FT_GRAD_HULL_MAX ? cnt++ : cnt - 1;
		for (; at > 0 && below(g->value, s, order[at - 1]); at--)
			order[at] = order[at - 1];
		order[at] = s;
	}
	/* their points: sigma_2 and, near isotropy, the members; values in
	 * robot units, gradients projected on the null space */
	double *pv = g->pv, *pg = g->pts, R2 = 0;
	for (int q = 0; q < cnt; q++) {
		int s = order[q];
		const double *A = g->A + 3 * s, *dA = g->dA + (size_t)3 * n * s;
		pv[npt] = g->value[s];
		piece_gradient(g, s, fx, pg + (size_t)npt * n);
		npt++;
		double u[2], a2;
		least_vector(A, u);
		a2 = atan2(u[1], u[0]);
		for (int j = 1; j < FT_GRAD_MEMBERS; j++) {
			double a = a2 + FT_PI * j / FT_GRAD_MEMBERS, u0 = cos(a), u1 = sin(a), *h = pg + (size_t)npt * n;
			double v = sqrt(u0 * u0 * A[0] + 2 * u0 * u1 * A[1] + u1 * u1 * A[2]);
			if (!(v > 0))
				continue;
			for (int i = 0; i < n; i++)
				h[i] = (u0 * u0 * dA[3 * i] + 2 * u0 * u1 * dA[3 * i + 1] + u1 * u1 * dA[3 * i + 2]) / (2 * v) *
				       fx;
			pv[npt++] = v * fx;
		}
	}
	for (int q = 0; q < npt; q++) {
		double *h = pg + (size_t)q * n, s2 = 0;
		ft_grad_project(n, Q, r, h);
		for (int i = 0; i < n; i++)
			s2 += h[i] * h[i];
		R2 = fmax(R2, s2);
	}
	/* the hull problem in units where the offsets weigh 1: P / sqrt(f);
	 * points above f + 2 R^2 / f cannot be in its support */
	double scale = 1 / sqrt(fv), tol = 2 * R2 / fv, c[FT_GRAD_HULL_MAX], p[FT_MAX_LINKS];
	int cand = 0, *cidx = g->idx, ws[FT_GRAD_HULL_MAX], m = 0;
	char *in = g->in;
	double *price = g->price;
	for (int q = 0; q < npt; q++)
		if (pv[q] - fv <= tol) {
			double *h = pg + (size_t)q * n;
			for (int i = 0; i < n; i++)
				h[i] *= scale;
			pv[q] -= fv;            /* now the offset */
			in[cand] = 0;
			cidx[cand++] = q;
		}
	/* Wolfe's algorithm takes FT_GRAD_HULL_MAX points at a time: the
	 * lowest first; then, while points left out price below the solution's
	 * level (p . P_j + c_j below the least over the working set, which its
	 * support attains), the lowest-priced of them replace the working
	 * set's highest-priced points (column generation).  The answer is the
	 * one over every candidate, a continuous function of theta however
	 * many there are. */
	for (int q = 0; q < cand; q++) {
		int j = cidx[q];
		if (m == FT_GRAD_HULL_MAX && !below(pv, j, cidx[ws[m - 1]]))
			continue;
		int at = m < FT_GRAD_HULL_MAX ? m++ : m - 1;
		for (; at > 0 && below(pv, j, cidx[ws[at - 1]]); at--)
			ws[at] = ws[at - 1];
		ws[at] = q;
	}
	for (int q = 0; q < m; q++)
		in[ws[q]] = 1;
	for (int round = 0;; round++) {
		for (int q = 0; q < m; q++) {
			memcpy(g->hull + (size_t)q * n, pg + (size_t)cidx[ws[q]] * n, sizeof(double) * (size_t)n);
			c[q] = pv[cidx[ws[q]]];
		}
		if (m < 1 || !ft_ascent_hull(g->hull, c, m, n, p))
			return FT_EINVAL;
		if (m == cand || round == 32)
			break;
		double level = INFINITY, pp = 0;
		for (int i = 0; i < n; i++)
			pp += p[i] * p[i];
		for (int q = 0; q < cand; q++) {
			const double *h = pg + (size_t)cidx[q] * n;
			double v = pv[cidx[q]];
			for (int i = 0; i < n; i++)
				v += p[i] * h[i];
			price[q] = v;
			if (in[q])
				level = fmin(level, v);
		}
		/* up to 8 swaps a round: the lowest-priced outsider below the
		 * level against the highest-priced insider */
		int swaps = 0;
		for (; swaps < 8; swaps++) {
			int out = -1, hi = 0;
			for (int q = 0; q < cand; q++)
				if (!in[q] && price[q] < level - 1e-12 * (1 + pp) && (out < 0 || price[q] < price[out]))
					out = q;
			if (out < 0)
				break;
			for (int q = 1; q < m; q++)
				if (price[ws[q]] > price[ws[hi]])
					hi = q;
			in[out] = 1;
			in[ws[hi]] = 0;
			price[ws[hi]] = -INFINITY;      /* not chosen again this round */
			ws[hi] = out;
		}
		if (swaps == 0)
			break;
	}
	for (int i = 0; i < n; i++)
		d[i] = p[i] / scale;
	return FT_OK;
}
