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

/* What X is for the base measure's sets: FJ (km, kfm, and rfm's
 * determinants), FJ FM^-1 (dm, dfm), SJ_F (sfm) or (J M^-1)_a (sdfm). */
enum kind { KIN, DYN, SWING, SWINGDYN };

struct ft_grad {
	ft_eval *e;             /* the measure's values (robot units) and the subsets */
	ft_measure_id m;
	ft_measure_id base;     /* m, or the measure whose sets an expected m weighs */
	enum kind kind;
	bool dyn, rfm, expect;
	int n, p, k, npieces;
	int nsets;              /* the base's sets: npieces, or the expected measure's terms */
	const int *keep;        /* nsets rows of p working joints */
	const int *locked;      /* nsets rows of k locked joints (sfm) */
	const double *weight;   /* nsets: an expected measure's w_F */
	double *value;          /* npieces */
	double *sval;           /* nsets: each set's value (robot units) */
	double *A;              /* nsets x 3: A11, A12, A22 (normalised units) */
	double *dA;             /* nsets x 3 n: dA11, dA12, dA22 per joint */
	double Aall[3], *dAall; /* rfm: J J^T and its derivatives (3 n) */
	double detall;          /* rfm: det(J J^T), sum of the squared minors */
	double *dM;             /* n x n x n: dM / d theta_i, column-major, i slowest */
	double *W;              /* n x 2 n: the solves */
	double *F;              /* n x n: FM, M_ff or M, then its factor */
	double *Xf, *dXf;       /* sdfm: M^-1 J^T (n x 2) and its derivatives (n x 2 per joint) */
	double *tmp;            /* n: one set's gradient */
	double *hull;           /* FT_GRAD_HULL_MAX x n: the hull problem's points */
	double *pts, *pv;       /* FT_GRAD_POINTS x n gradients and their values: the candidates */
	int *idx;               /* FT_GRAD_POINTS: the candidates within the band */
	char *in;               /* FT_GRAD_POINTS: in the working set */
	double *price;          /* FT_GRAD_POINTS */
};

/* The measures with a gradient here: every sigma_2 measure, rfm, the
 * free-swinging ones and the expected values of the fault measures. */
static bool has_gradient(ft_measure_id m)
{
	return m == FT_KM || m == FT_DM || m == FT_KFM || m == FT_DFM || m == FT_RFM || m == FT_SFM ||
	       m == FT_SDFM || ft_measure_expected(m);
}

static enum kind kind_of(ft_measure_id b)
{
	switch (b) {
	case FT_DM:
	case FT_DFM: return DYN;
	case FT_SFM: return SWING;
	case FT_SDFM: return SWINGDYN;
	default: return KIN;
	}
}

ft_status ft_grad_create(const ft_chain *c, ft_measure_id m, int k, ft_grad **out)
{
	ft_status st;
	ft_grad *g;
	int n = c->n;

	*out = NULL;
	if ((int)m < 0 || m >= FT_NMEASURES || !has_gradient(m))
		return FT_EINVAL;
	bool sets = ft_measure_subsets(m), expect = ft_measure_expected(m);
	ft_measure_id base = ft_measure_base(m);
	/* an expected measure's evaluator also keeps its base's per-set values
	 * (the same computation: the expected value's bits do not change) */
	unsigned want = 1u << m | (expect ? 1u << base : 0);
	ft_eval_problem why;
	if ((st = ft_measure_eval_check(c, k, want, &why)) != FT_OK)
		return st;
	if (!(g = calloc(1, sizeof *g)))
		return FT_ENOMEM;
	if ((st = ft_measure_eval_create(c, k, want, &g->e)) != FT_OK) {
		free(g);
		return st;
	}
	g->m = m;
	g->base = base;
	g->kind = kind_of(base);
	g->rfm = base == FT_RFM;
	g->expect = expect;
	g->dyn = ft_measure_dynamic(base);
	g->n = n;
	g->k = sets ? k : 0;
	g->p = sets ? n - k : n;
	g->nsets = sets ? ft_measure_eval_nsubsets(g->e) : 1;
	g->npieces = expect ? 1 : g->nsets;
	g->keep = sets ? g->e->keep : g->e->all;
	g->locked = g->e->locked;
	g->weight = g->e->weight;
	size_t S = (size_t)g->nsets, N = (size_t)n;
	g->value = malloc(sizeof(double) * (size_t)g->npieces);
	g->sval = malloc(sizeof(double) * S);
	g->A = malloc(sizeof(double) * 3 * S);
	g->dA = malloc(sizeof(double) * 3 * N * S);
	g->dAall = malloc(sizeof(double) * 3 * N);
	g->dM = g->dyn ? malloc(sizeof(double) * N * N * N) : NULL;
	g->W = malloc(sizeof(double) * N * 2 * N);
	g->F = malloc(sizeof(double) * N * N);
	g->Xf = malloc(sizeof(double) * 2 * N);
	g->dXf = malloc(sizeof(double) * N * 2 * N);
	g->tmp = malloc(sizeof(double) * N);
	g->hull = malloc(sizeof(double) * FT_GRAD_HULL_MAX * N);
	g->pts = malloc(sizeof(double) * FT_GRAD_POINTS * N);
	g->pv = malloc(sizeof(double) * FT_GRAD_POINTS);
	g->idx = malloc(sizeof(int) * FT_GRAD_POINTS);
	g->in = malloc(FT_GRAD_POINTS);
	g->price = malloc(sizeof(double) * FT_GRAD_POINTS);
	if (!g->idx || !g->in || !g->price || !g->value || !g->sval || !g->A || !g->dA || !g->dAall ||
	    (g->dyn && !g->dM) || !g->W || !g->F || !g->Xf || !g->dXf || !g->tmp || !g->hull || !g->pts || !g->pv) {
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
	free(g->sval);
	free(g->A);
	free(g->dA);
	free(g->dAall);
	free(g->dM);
	free(g->W);
	free(g->F);
	free(g->Xf);
	free(g->dXf);
	free(g->tmp);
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

/* Component c of column j of dJ / d theta_i: -(p_e - p_max(i, j)). */
static double dJ(const double *pos, int n, int i, int j, int c)
{
	int jm = j > i ? j : i;
	return -(pos[2 * n + c] - pos[2 * jm + c]);
}

/* A = X X^T and dA / d theta_i = dX_i X^T + X dX_i^T from X^T (p x 2) and
 * the dX_i^T (p x 2 each, D + 2 p i). */
static void gram(int n, int p, const double *X, const double *D, double *A, double *dA)
{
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
		const double *Di = D + (size_t)2 * p * i;
		double d11 = 0, d12 = 0, d22 = 0;
		for (int b = 0; b < p; b++) {
			d11 += 2 * Di[b] * X[b];
			d12 += Di[b] * X[b + p] + X[b] * Di[b + p];
			d22 += 2 * Di[b + p] * X[b + p];
		}
		dA[3 * i] = d11;
		dA[3 * i + 1] = d12;
		dA[3 * i + 2] = d22;
	}
}

/* sdfm's X = M^-1 J^T for every joint (n x 2) and its derivatives
 * M^-1 (dJ_i^T - dM_i X): one factor of M, 2 n solves; each set takes its
 * rows a. */
static ft_status swing_dyn_all(ft_grad *g, const double *pos, const double *J, const double *M)
{
	int n = g->n;
	double *F = g->F, *X = g->Xf, *W = g->dXf;

	memcpy(F, M, sizeof(double) * (size_t)n * n);
	for (int b = 0; b < n; b++) {
		X[b] = J[2 * b];
		X[b + n] = J[2 * b + 1];
	}
	if (ft_linalg_chol_factor(n, F) != 0)
		return FT_EINERTIA;
	ft_linalg_chol_subst(n, F, 2, X);
	for (int i = 0; i < n; i++) {
		const double *dMi = g->dM + (size_t)i * n * n;
		double *R = W + (size_t)n * 2 * i;
		for (int a = 0; a < n; a++)
			for (int c = 0; c < 2; c++) {
				double s = dJ(pos, n, i, a, c);
				for (int b = 0; b < n; b++)
					s -= dMi[a + (size_t)n * b] * X[b + n * c];
				R[a + n * c] = s;
			}
	}
	ft_linalg_chol_subst(n, F, 2 * n, W);
	return FT_OK;
}

/* Set s's A and dA (normalised units) from J, M, dM at pos: X^T and each
 * dX_i^T, then gram. */
static ft_status piece(ft_grad *g, int s, const int *keep, int p, const double *pos, const double *J,
                       const double *M, double *A, double *dA)
{
	int n = g->n, k = g->k;
	double *W = g->W, *F = g->F;
	double X[2 * FT_MAX_LINKS], D[2 * FT_MAX_LINKS * FT_MAX_LINKS];  /* X^T, then the dX_i^T (p x 2 each) */

	switch (g->kind) {
	case KIN:
		for (int b = 0; b < p; b++) {
			X[b] = J[2 * keep[b]];
			X[b + p] = J[2 * keep[b] + 1];
		}
		for (int i = 0; i < n; i++)
			for (int a = 0; a < p; a++) {
				D[2 * p * i + a] = dJ(pos, n, i, keep[a], 0);
				D[2 * p * i + a + p] = dJ(pos, n, i, keep[a], 1);
			}
		break;
	case DYN:
		for (int b = 0; b < p; b++) {
			X[b] = J[2 * keep[b]];
			X[b + p] = J[2 * keep[b] + 1];
			for (int a = 0; a < p; a++)
				F[a + (size_t)p * b] = M[keep[a] + (size_t)n * keep[b]];
		}
		/* X^T = FM^-1 FJ^T, then for each i the two columns of
		 * FM^-1 (dFJ_i^T - dFM_i X^T): one factor, every solve */
		if (ft_linalg_chol_factor(p, F) != 0)
			return FT_EINERTIA;
		ft_linalg_chol_subst(p, F, 2, X);
		for (int i = 0; i < n; i++) {
			const double *dMi = g->dM + (size_t)i * n * n;
			double *R = W + (size_t)p * 2 * i;
			for (int a = 0; a < p; a++) {
				double s0 = dJ(pos, n, i, keep[a], 0), s1 = dJ(pos, n, i, keep[a], 1);
				for (int b = 0; b < p; b++) {
					double mab = dMi[keep[a] + (size_t)n * keep[b]];
					s0 -= mab * X[b];
					s1 -= mab * X[b + p];
				}
				R[a] = s0;
				R[a + p] = s1;
			}
		}
		ft_linalg_chol_subst(p, F, 2 * n, W);
		memcpy(D, W, sizeof(double) * 2 * (size_t)p * n);
		break;
	case SWING: {
		/* SJ^T = J_a^T - M_af Z, Z = M_ff^-1 J_f^T (k x 2); then
		 * dZ_i = M_ff^-1 (dJ_f,i^T - dM_ff,i Z) (one factor of M_ff,
		 * 2 n solves) and dSJ_i^T = dJ_a,i^T - dM_af,i Z - M_af dZ_i */
		const int *lock = g->locked + (size_t)s * k;
		double Z[2 * FT_MAX_LINKS];
		for (int b = 0; b < k; b++) {
			Z[b] = J[2 * lock[b]];
			Z[b + k] = J[2 * lock[b] + 1];
			for (int a = 0; a < k; a++)
				F[a + (size_t)k * b] = M[lock[a] + (size_t)n * lock[b]];
		}
		if (ft_linalg_chol_factor(k, F) != 0)
			return FT_EINERTIA;
		ft_linalg_chol_subst(k, F, 2, Z);
		for (int b = 0; b < p; b++)
			for (int c = 0; c < 2; c++) {
				double y = J[2 * keep[b] + c];
				for (int q = 0; q < k; q++)
					y -= M[keep[b] + (size_t)n * lock[q]] * Z[q + k * c];
				X[b + p * c] = y;
			}
		for (int i = 0; i < n; i++) {
			const double *dMi = g->dM + (size_t)i * n * n;
			double *R = W + (size_t)k * 2 * i;
			for (int a = 0; a < k; a++)
				for (int c = 0; c < 2; c++) {
					double v = dJ(pos, n, i, lock[a], c);
					for (int q = 0; q < k; q++)
						v -= dMi[lock[a] + (size_t)n * lock[q]] * Z[q + k * c];
					R[a + k * c] = v;
				}
		}
		ft_linalg_chol_subst(k, F, 2 * n, W);
		for (int i = 0; i < n; i++) {
			const double *dMi = g->dM + (size_t)i * n * n, *dZ = W + (size_t)k * 2 * i;
			for (int b = 0; b < p; b++)
				for (int c = 0; c < 2; c++) {
					double v = dJ(pos, n, i, keep[b], c);
					for (int q = 0; q < k; q++) {
						size_t bq = keep[b] + (size_t)n * lock[q];
						v -= dMi[bq] * Z[q + k * c] + M[bq] * dZ[q + k * c];
					}
					D[2 * p * i + b + p * c] = v;
				}
		}
		break;
	}
	case SWINGDYN:
		for (int b = 0; b < p; b++)
			for (int c = 0; c < 2; c++) {
				X[b + p * c] = g->Xf[keep[b] + n * c];
				for (int i = 0; i < n; i++)
					D[2 * p * i + b + p * c] = g->dXf[(size_t)2 * n * i + keep[b] + n * c];
			}
		break;
	}
	gram(n, p, X, D, A, dA);
	return FT_OK;
}

/* The least eigenvector of the 2 x 2 symmetric A: (cos a, sin a). */
static void least_vector(const double *A, double u[2])
{
	double a = 0.5 * atan2(2 * A[1], A[0] - A[2]) + FT_PI / 2;
	u[0] = cos(a);
	u[1] = sin(a);
}

/* Every set's value (robot units), A and dA (normalised), *f the measure
 * and *fx the factor from normalised to robot units of the sets' values. */
static ft_status all_pieces(ft_grad *g, const double *theta, double *f, double *fx)
{
	const ft_chain *cs = &g->e->cs;
	int n = g->n;
	double pos[2 * FT_MAX_LINKS + 2], dir[2 * FT_MAX_LINKS], J[2 * FT_MAX_LINKS], M[FT_MAX_LINKS * FT_MAX_LINKS];
	ft_result r;
	ft_status st;

	if ((st = ft_measure_eval_run(g->e, theta, &r)) != FT_OK)
		return st;
	*fx = g->e->fx[g->base];
	if (!(*fx > 0))
		return FT_ERANGE;
	*f = r.value[g->m];
	if (ft_measure_subsets(g->m))
		memcpy(g->sval, r.each[g->base], sizeof(double) * (size_t)g->nsets);
	else
		g->sval[0] = *f;
	if (g->expect)
		g->value[0] = *f;
	else
		memcpy(g->value, g->sval, sizeof(double) * (size_t)g->nsets);
	ft_chain_positions(cs, theta, pos, dir);
	ft_jacobian_from(cs, pos, J);
	if (g->dyn) {
		ft_inertia_from(cs, pos, dir, M);
		inertia_derivatives(cs, pos, dir, g->dM);
	}
	if (g->kind == SWINGDYN && (st = swing_dyn_all(g, pos, J, M)) != FT_OK)
		return st;
	if (g->rfm) {
		/* J J^T and its derivatives; det(J J^T) by Cauchy-Binet, the
		 * sum of the squared minors (as the evaluator's), no cancelling */
		piece(g, 0, g->e->all, n, pos, J, M, g->Aall, g->dAall);
		double all = 0;
		for (int i = 0; i < n; i++)
			for (int j = i + 1; j < n; j++) {
				double d = J[2 * i] * J[2 * j + 1] - J[2 * j] * J[2 * i + 1];
				all += d * d;
			}
		g->detall = all;
	}
	for (int s = 0; s < g->nsets; s++) {
		if (g->expect && g->weight[s] == 0)
			continue;       /* left out, as by the evaluator */
		if ((st = piece(g, s, g->keep + (size_t)s * g->p, g->p, pos, J, M, g->A + 3 * s,
		                g->dA + (size_t)3 * n * s)) != FT_OK)
			return st;
	}
	return FT_OK;
}

/* Set s's gradient in robot units.  sigma_2: u^T dA u / (2 sigma_2),
 * sigma_2 in normalised units.  rfm: rho^2 = det A_F / det A, so
 * d rho = rho / 2 (d log det A_F - d log det A), d log det A = tr(A^-1 dA)
 * = (a22 dA11 - 2 a12 dA12 + a11 dA22) / det A, det A_F = rho^2 det A. */
static void set_gradient(const ft_grad *g, int s, double fx, double *grad)
{
	const double *A = g->A + 3 * s, *dA = g->dA + (size_t)3 * g->n * s;
	double sig = g->sval[s] / fx;

	if (g->rfm) {
		const double *B = g->Aall, *dB = g->dAall;
		double rho = g->sval[s], det = g->detall;
		for (int i = 0; i < g->n; i++) {
			double tf = A[2] * dA[3 * i] - 2 * A[1] * dA[3 * i + 1] + A[0] * dA[3 * i + 2];
			double ta = (B[2] * dB[3 * i] - 2 * B[1] * dB[3 * i + 1] + B[0] * dB[3 * i + 2]) / det;
			grad[i] = rho > 0 && det > 0 ? tf / (2 * rho * det) - rho / 2 * ta : 0;
		}
		return;
	}
	double u[2];
	least_vector(A, u);
	for (int i = 0; i < g->n; i++) {
		double q = u[0] * u[0] * dA[3 * i] + 2 * u[0] * u[1] * dA[3 * i + 1] + u[1] * u[1] * dA[3 * i + 2];
		grad[i] = sig > 0 ? q / (2 * sig) * fx : 0;
	}
}

/* Piece s's gradient: set s's, or an expected measure's sum_F w_F of its
 * sets' (those of weight 0 left out). */
static void piece_gradient(ft_grad *g, int s, double fx, double *grad)
{
	if (!g->expect) {
		set_gradient(g, s, fx, grad);
		return;
	}
	memset(grad, 0, sizeof(double) * (size_t)g->n);
	for (int q = 0; q < g->nsets; q++) {
		if (g->weight[q] == 0)
			continue;
		set_gradient(g, q, fx, g->tmp);
		for (int i = 0; i < g->n; i++)
			grad[i] += g->weight[q] * g->tmp[i];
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
	/* their points: the pieces and, for sigma_2, the members; values in
	 * robot units, gradients projected on the null space */
	double *pv = g->pv, *pg = g->pts, R2 = 0;
	for (int q = 0; q < cnt; q++) {
		int s = order[q];
		const double *A = g->A + 3 * s, *dA = g->dA + (size_t)3 * n * s;
		pv[npt] = g->value[s];
		piece_gradient(g, s, fx, pg + (size_t)npt * n);
		npt++;
		/* members only for a sigma_2 piece: rfm's are smooth where J has
		 * full rank, an expected measure is one piece */
		if (g->rfm || g->expect)
			continue;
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
