/* measure_row: ft_measure_eval_run at the configurations of a row, four at
 * a time in the lanes of a vector, with the same values bit for bit.
 *
 * Each lane does exactly the arithmetic of the fast path of measure.c and
 * linalg.c, operation for operation and in the same order: IEEE addition,
 * multiplication, division and square root are correctly rounded in a
 * vector lane as in a scalar register, and the build forbids contracting a
 * product and a sum into one FMA (-ffp-contract=off), so a sweep comes out
 * byte for byte as it does one configuration at a time, on any machine.
 * Sines and cosines are libm's, lane by lane.  The links before the joint
 * that varies along the row are the same for all its points and are
 * computed once.  A lane that leaves the common path (a matrix whose
 * squares ft_linalg_sv2 would rescale, a Cholesky pivot that fails, a
 * result out of a double's range, an angle that is not finite) is done
 * again by ft_measure_eval_run, which also gives its status.
 *
 * Written by hand, not by a library call, since the work per configuration
 * is a few 2 x p matrices: LAPACK's call overhead alone would exceed it.
 * Compiled once for the baseline instruction set (ft_measure_row_generic)
 * and on x86-64 once more with AVX2 (ft_measure_row_avx2, FT_ROW_SUFFIX),
 * chosen at run time by measure.c. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#if defined(__SSE2__)
#include <immintrin.h>
#endif
#include "linalg_impl.h"     /* the scalar kernels mirrored here, SV2_QMIN, SV2_QMAX */
#include "measure_impl.h"

/* Every vector function here is inlined: no vector crosses a call. */
#pragma GCC diagnostic ignored "-Wpsabi"
/* Loops of a constant count peeled whole (-O3's -fpeel-loops): the sizes
 * are constants in row()'s specializations, and -O2 alone keeps many of
 * these loops (about 40 % more instructions).  No effect on the values:
 * the operations and their order are the same.  Not under AddressSanitizer,
 * whose tests need no speed: instrumented, the peeled code took two
 * minutes to compile per copy of this file, a minute unpeeled. */
#if defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
#pragma GCC optimize("peel-loops")
#endif

#ifndef FT_ROW_SUFFIX
#define FT_ROW_SUFFIX generic
#endif
#define FT_ROW_CAT(a, b) a##b
#define FT_ROW_NAME(a, b) FT_ROW_CAT(a, b)

#define W 4
typedef double vd __attribute__((vector_size(8 * W)));
typedef long long vm __attribute__((vector_size(8 * W)));

#define INLINE static inline __attribute__((always_inline))

INLINE vd splat(double x) { return (vd){x, x, x, x}; }
INLINE vd vsel(vm m, vd a, vd b) { return (vd)(((vm)a & m) | ((vm)b & ~m)); }
INLINE vd vabs(vd x) { return (vd)((vm)x & ~(vm)splat(-0.0)); }

INLINE vd vsqrt(vd x)
{
#if defined(__AVX__)
	return (vd)_mm256_sqrt_pd((__m256d)x);
#elif defined(__SSE2__)
	__m128d lo = _mm_sqrt_pd(_mm_set_pd(x[1], x[0])), hi = _mm_sqrt_pd(_mm_set_pd(x[3], x[2]));
	return (vd){lo[0], lo[1], hi[0], hi[1]};
#else
	return (vd){sqrt(x[0]), sqrt(x[1]), sqrt(x[2]), sqrt(x[3])};
#endif
}

INLINE vm not_finite(vd x) { return ~(vabs(x) <= splat(INFINITY)); }

/* Two groups of W configurations go through the kernel together, each
 * statement done for the one and then the other (FORG), so that their
 * chains of dependent operations (a Cholesky factor's square roots and
 * divisions, sv2's) overlap in the processor: one group's chain alone,
 * longer than the processor's window of instructions, kept it waiting on
 * each result.  Each group's operations are those of one group alone, so
 * the values are the same.  Measured (one thread, the two kernels built
 * alike, without LTO, and run in turn):
 * 1.2 to 1.3 times faster for 5, 6 and 8 links (the general code), 1.26
 * for the 8-link arm's dfm with two joints locked, 2 to 4 % for the
 * paper's arm, whose code with every size a constant overlapped much of
 * it already, and 5 % slower for the 8-link kfm with 28 screened sets (a
 * set is computed exactly where any of eight lanes needs it, not four).
 * Three groups were slower than two (the registers spill).
 * FT_ROW_GROUPS=1 (the fuzz build, meson.build) makes it one group: clang
 * with the sanitizers took six times as long to compile two. */
#ifndef FT_ROW_GROUPS
#define FT_ROW_GROUPS 2
#endif
#define G FT_ROW_GROUPS
_Static_assert(G * W <= FT_ROW_LANES, "the screen's room (measure.c) holds FT_ROW_LANES lanes");
#define FORG for (int g = 0; g < G; g++)
typedef vd vg[G];               /* a vector per group */
typedef vm mg[G];

INLINE bool any(const mg m)
{
	vm o = m[0];

	for (int g = 1; g < G; g++)
		o |= m[g];
	return o[0] | o[1] | o[2] | o[3];
}

INLINE void vdot(int p, const vg *a, const vg *b, int stride, vg s)
{
	FORG s[g] = splat(0);
	for (int j = 0; j < p; j++)
		FORG s[g] += a[j * stride][g] * b[j * stride][g];
}

/* linalg.c's sv2 lane by lane; bad gets the lanes it would rescale. */
INLINE void vsv2(int p, const vg *r0, const vg *r1, int stride, vg s0, vg s1, mg bad)
{
	vg q0, q1, x, q, n0, n1, c, d;
	mg ok, swap;

	vdot(p, r0, r0, stride, q0);
	vdot(p, r1, r1, stride, q1);
	vdot(p, r0, r1, stride, x);
	FORG {
		ok[g] = (q0[g] <= splat(SV2_QMAX)) & (q1[g] <= splat(SV2_QMAX)) &
		        ((q0[g] >= splat(SV2_QMIN)) | (q1[g] >= splat(SV2_QMIN)));
		swap[g] = q1[g] > q0[g];
		q[g] = vsel(swap[g], q1[g], q0[g]);
		n0[g] = vsqrt(q[g]);
		n1[g] = splat(0);
		c[g] = x[g] / q[g];     /* a*b == b*a: the swap cannot matter */
		d[g] = c[g] * n0[g];
	}
	for (int j = 0; j < p; j++)
		FORG {
			vd a = r0[j * stride][g], b = r1[j * stride][g];
			vd e = vsel(swap[g], a, b) - c[g] * vsel(swap[g], b, a);
			n1[g] += e * e;
		}
	FORG {
		n1[g] = vsqrt(n1[g]);
		vd hp = vsqrt((n0[g] + n1[g]) * (n0[g] + n1[g]) + d[g] * d[g]);
		vd hq = vsqrt((n0[g] - n1[g]) * (n0[g] - n1[g]) + d[g] * d[g]);
		s0[g] = (hp + hq) / 2;
		s1[g] = n0[g] * n1[g] / s0[g];
		bad[g] |= ~ok[g];
	}
}

/* linalg.c's chol_solve2 lane by lane; the lanes whose pivot is not
 * positive go to bad (their values are then meaningless). */
INLINE void vchol_solve2(int p, vg *A, vg *B, mg bad)
{
	for (int j = 0; j < p; j++) {
		vg djj;
		FORG djj[g] = A[j + p * j][g];
		for (int k = 0; k < j; k++)
			FORG djj[g] -= A[j + p * k][g] * A[j + p * k][g];
		FORG {
			bad[g] |= ~(djj[g] > splat(0));
			djj[g] = vsqrt(djj[g]);
			A[j + p * j][g] = djj[g];
		}
		for (int i = j + 1; i < p; i++) {
			vg v;
			FORG v[g] = A[i + p * j][g];
			for (int k = 0; k < j; k++)
				FORG v[g] -= A[i + p * k][g] * A[j + p * k][g];
			FORG A[i + p * j][g] = v[g] / djj[g];
		}
	}
	for (int c = 0; c < 2; c++) {
		vg *b = B + p * c;
		for (int i = 0; i < p; i++) {
			vg v;
			FORG v[g] = b[i][g];
			for (int k = 0; k < i; k++)
				FORG v[g] -= A[i + p * k][g] * b[k][g];
			FORG b[i][g] = v[g] / A[i + p * i][g];
		}
		for (int i = p - 1; i >= 0; i--) {
			vg v;
			FORG v[g] = b[i][g];
			for (int k = i + 1; k < p; k++)
				FORG v[g] -= A[k + p * i][g] * b[k][g];
			FORG b[i][g] = v[g] / A[i + p * i][g];
		}
	}
}

/* svals_dyn's work once FM (A, p x p) and FJ^T (X, p x 2) are in place,
 * d[j] the diagonal of FM. */
INLINE void vdyn_from(int p, vg *A, vg *X, const vg *d, vg s0, vg s1, mg bad)
{
	vchol_solve2(p, A, X, bad);
	for (int j = 0; j < p; j++)
		FORG bad[g] |= A[j + p * j][g] * A[j + p * j][g] <= FT_PIVOT_MIN * d[j][g];
	vsv2(p, X, X + p, 1, s0, s1, bad);
}

/* measure.c's svals_dyn on the fast path: the singular values of
 * FM^-1 FJ^T for the p joints keep[]. */
INLINE void vsvals_dyn(int n, int p, const int *keep, const vg *J, const vg *M, vg s0, vg s1,
                       mg bad)
{
	vg A[p * p], X[2 * p], d[p];    /* sized by p: arrays once p is a constant */

	for (int b = 0; b < p; b++) {
		int kb = keep[b];
		FORG {
			X[b][g] = J[2 * kb][g];
			X[b + p][g] = J[2 * kb + 1][g];
			d[b][g] = M[kb * (n + 1)][g];
		}
		for (int a = 0; a < p; a++)
			FORG A[a + p * b][g] = M[keep[a] + n * kb][g];
	}
	vdyn_from(p, A, X, d, s0, s1, bad);
}

/* Subset f's working joints: the table's, or for one locked joint
 * (p = n - 1) all but joint f, computed so that the compiler knows them. */
INLINE const int *working(const ft_eval *e, int n, int p, int f, int *buf)
{
	if (p != n - 1)
		return e->keep + f * p;
	for (int q = 0; q < p; q++)
		buf[q] = q + (q >= f);
	return buf;
}

/* Failure set keep's sigma_min (into s1) exactly as measure.c computes
 * it: sv2 of the kept columns of J (kfm), or svals_dyn (dfm). */
INLINE void set_sigma(int n, int p, const int *keep, const vg *J, const vg *M, bool dyn, mg bad,
                      vg s1)
{
	vg s0, Jr[2 * p];

	if (dyn) {
		vsvals_dyn(n, p, keep, J, M, s0, s1, bad);
		return;
	}
	for (int q = 0; q < p; q++)
		FORG {
			Jr[2 * q][g] = J[2 * keep[q]][g];
			Jr[2 * q + 1][g] = J[2 * keep[q] + 1][g];
		}
	vsv2(p, Jr, Jr + 1, 2, s0, s1, bad);
}

/* The minimum of set_sigma over all nsub sets, the first one first (as
 * measure.c's set_min takes it). */
INLINE void all_min(const ft_eval *e, int n, int p, int nsub, const vg *J, const vg *M, bool dyn,
                    int *buf, mg bad, vg best)
{
	for (int f = 0; f < nsub; f++) {
		vg s1;
		set_sigma(n, p, working(e, n, p, f, buf), J, M, dyn, bad, s1);
		FORG best[g] = f == 0 ? s1[g] : vsel(s1[g] < best[g], s1[g], best[g]);
	}
}

/* Screening the failure sets, for many of them (FT_SCREEN_MIN or more).
 * The minimum over the sets is the one exact value (sv2's, as above) that
 * is smallest; it is enough to compute it exactly for the sets that can
 * attain it.  A cheap estimate Q of each set's sigma_min^2 with a bound E
 * on |Q - sigma_min^2| (sigma_min as sv2 computes it) rules out every set
 * whose Q - E exceeds min (Q + E): its exact value is larger than some
 * other set's.  The sets left (most often one) are computed exactly, so
 * the minimum is bit for bit the one of all sets; when the bounds are
 * loose (near-singular or ill-conditioned matrices) more sets are left, up
 * to all of them. */

#define EPS 0x1p-52
#define TINY 0x1p-900   /* an absolute floor of the bounds, below which squares may underflow */

/* lambda_min of the 2 x 2 Gram matrix [a b; b c] (a, c >= 0) and its trace. */
INLINE vd lambda_min(vd a, vd b, vd c, vd *tr)
{
	vd h = (a - c) * 0.5;

	*tr = a + c;
	return *tr * 0.5 - vsqrt(h * h + b * b);
}

/* The exact minimum over the sets the screen leaves: those with
 * Q[f] - E[f] <= hi (E NULL: Q[f] <= hi), a NaN estimate among them. */
INLINE void left_min(const ft_eval *e, int n, int p, const vg *J, const vg *M, bool dyn,
                     const vg *Q, const vg *E, const vg hi, mg bad, vg best)
{
	FORG best[g] = splat(INFINITY);
	for (int f = 0; f < e->nsub; f++) {
		mg cand;
		vg s1;
		FORG cand[g] = ~((E ? Q[f][g] - E[f][g] : Q[f][g]) > hi[g]);
		if (!any(cand))
			continue;
		set_sigma(n, p, e->keep + f * p, J, M, dyn, bad, s1);
		FORG best[g] = vsel(cand[g] & (s1[g] < best[g]), s1[g], best[g]);
	}
}

/* kfm: Q from the Gram matrix of J less the locked columns' squares:
 * |Q - sigma_min^2| is a few ulps of J's trace T (the subtractions, and
 * lambda_min's own), and sv2's error in sigma_min^2 a few ulps of the
 * set's trace; so with one bound E = c eps T for every set, the sets left
 * are those with Q <= min Q + 2 E. */
INLINE void kfm_screened(const ft_eval *e, int n, int p, int k, const vg *J, mg bad, vg best)
{
	vg *Q = (vg *)(void *)e->screen, xx[n], xy[n], yy[n], qmin, ga, gb, gc, hi;

	FORG {
		qmin[g] = splat(INFINITY);
		ga[g] = gb[g] = gc[g] = splat(0);
	}
	for (int q = 0; q < n; q++)
		FORG {
			xx[q][g] = J[2 * q][g] * J[2 * q][g];
			xy[q][g] = J[2 * q][g] * J[2 * q + 1][g];
			yy[q][g] = J[2 * q + 1][g] * J[2 * q + 1][g];
			ga[g] += xx[q][g];
			gb[g] += xy[q][g];
			gc[g] += yy[q][g];
		}
	for (int f = 0; f < e->nsub; f++) {
		const int *F = e->locked + f * k;
		FORG {
			vd a = ga[g], b = gb[g], c = gc[g], tr;
			for (int r = 0; r < k; r++) {
				a -= xx[F[r]][g];
				b -= xy[F[r]][g];
				c -= yy[F[r]][g];
			}
			Q[f][g] = lambda_min(a, b, c, &tr);
			qmin[g] = vsel(Q[f][g] < qmin[g], Q[f][g], qmin[g]);
		}
	}
	FORG hi[g] = qmin[g] + (ga[g] + gc[g]) * (2 * 16.0 * (n + 4) * EPS) + TINY;
	left_min(e, n, p, J, NULL, false, Q, NULL, hi, bad, best);
}

/* dfm: with W = M^-1 and X = J W, the set's matrix J_K (M_KK)^-1 is
 * Y = X_K - X_F H, H = (W_FF)^-1 W_FK (the inverse of a principal
 * submatrix as a Schur complement of W): O(p k) per set instead of a
 * Cholesky.  W carries an error of about n eps kappa ||W||, kappa =
 * ||M||_F ||W||_F >= cond(M), which Y's formula amplifies at most by
 * (1 + ||H||)^2; so |Y's error| <= delta = 32 n eps kappa ||J||_F ||W||_F
 * (1 + ||H||_F)^2 (a generous constant), |Q - sigma_min^2| <= 2 ||Y||_F
 * delta + delta^2, and the exact path's own error, a few ulps of tr times
 * cond(M_KK) <= kappa, is added.  Cholesky of M: a lane whose pivot fails
 * goes to bad.  (Its loops have FORG inside, around each statement.) */
INLINE void dfm_screened(const ft_eval *e, int n, int p, int k, const vg *J, const vg *M, mg bad,
                         vg best)
{
	vg *Q = (vg *)(void *)e->screen, *E = Q + e->nsub, hi;
	vg L[n * n], Wm[n * n], X[2 * n], rd[n];
	vg nm, nw, nj, nx, kappa, scale;

	FORG {
		hi[g] = splat(INFINITY);
		nm[g] = nw[g] = nj[g] = nx[g] = splat(0);
	}
	for (int j = 0; j < n; j++) {           /* L L^T = M, lower triangle */
		vg d;
		FORG d[g] = M[j + n * j][g];
		for (int q = 0; q < j; q++)
			FORG d[g] -= L[j + n * q][g] * L[j + n * q][g];
		FORG {
			bad[g] |= ~(d[g] > splat(0));
			d[g] = vsqrt(d[g]);
			L[j + n * j][g] = d[g];
			rd[j][g] = 1 / d[g];
		}
		for (int i = j + 1; i < n; i++) {
			vg v;
			FORG v[g] = M[i + n * j][g];
			for (int q = 0; q < j; q++)
				FORG v[g] -= L[i + n * q][g] * L[j + n * q][g];
			FORG L[i + n * j][g] = v[g] * rd[j][g];
		}
	}
	for (int c = 0; c < n; c++) {           /* W = M^-1, column c: L L^T w = e_c */
		vg *w = Wm + n * c;
		for (int i = 0; i < n; i++) {
			vg v;
			FORG v[g] = splat(i == c);
			for (int q = c; q < i; q++)
				FORG v[g] -= L[i + n * q][g] * w[q][g];
			FORG w[i][g] = i < c ? splat(0) : v[g] * rd[i][g];
		}
		for (int i = n - 1; i >= 0; i--) {
			vg v;
			FORG v[g] = w[i][g];
			for (int q = i + 1; q < n; q++)
				FORG v[g] -= L[q + n * i][g] * w[q][g];
			FORG w[i][g] = v[g] * rd[i][g];
		}
	}
	for (int i = 0; i < n * n; i++)
		FORG {
			nm[g] += M[i][g] * M[i][g];
			nw[g] += Wm[i][g] * Wm[i][g];
		}
	for (int q = 0; q < n; q++) {           /* X = J W */
		vg x, y;
		FORG x[g] = y[g] = splat(0);
		for (int i = 0; i < n; i++)
			FORG {
				x[g] += J[2 * i][g] * Wm[i + n * q][g];
				y[g] += J[2 * i + 1][g] * Wm[i + n * q][g];
			}
		FORG {
			X[2 * q][g] = x[g];
			X[2 * q + 1][g] = y[g];
			nj[g] += J[2 * q][g] * J[2 * q][g] + J[2 * q + 1][g] * J[2 * q + 1][g];
		}
	}
	FORG {
		nm[g] = vsqrt(nm[g]);
		nw[g] = vsqrt(nw[g]);
		kappa[g] = nm[g] * nw[g];
		scale[g] = 32.0 * n * EPS * kappa[g] * vsqrt(nj[g]) * nw[g];
		bad[g] |= not_finite(scale[g]);
	}
	vg Gm[k * k], H[k * p];
	for (int q = 0; q < 2 * n; q++)
		FORG nx[g] += X[q][g] * X[q][g];
	FORG nx[g] = vsqrt(nx[g]);
	for (int f = 0; f < e->nsub; f++) {
		const int *F = e->locked + f * k, *K = e->keep + f * p;
		vg a, b, c, gh;
		FORG a[g] = b[g] = c[g] = gh[g] = splat(0);
		for (int r = 0; r < k; r++) {
			for (int q = 0; q < k; q++)
				FORG Gm[r + k * q][g] = Wm[F[r] + n * F[q]][g];
			for (int q = 0; q < p; q++)
				FORG H[r + k * q][g] = Wm[F[r] + n * K[q]][g];
		}
		if (k == 1) {                   /* H = W_fK / w_ff */
			vg piv;
			FORG piv[g] = 1 / Gm[0][g];
			for (int q = 0; q < p; q++)
				FORG H[q][g] *= piv[g];
		} else if (k == 2) {            /* H = W_FF^-1 W_FK by the adjugate */
			vg piv;
			FORG piv[g] = 1 / (Gm[0][g] * Gm[3][g] - Gm[1][g] * Gm[1][g]);
			for (int q = 0; q < p; q++)
				FORG {
					vd h0 = H[2 * q][g], h1 = H[2 * q + 1][g];
					H[2 * q][g] = (Gm[3][g] * h0 - Gm[1][g] * h1) * piv[g];
					H[2 * q + 1][g] = (Gm[0][g] * h1 - Gm[1][g] * h0) * piv[g];
				}
		} else {                        /* Gauss-Jordan on the s.p.d. W_FF */
			for (int q = 0; q < k; q++) {
				vg piv;
				FORG piv[g] = 1 / Gm[q + k * q][g];
				for (int r = 0; r < k; r++) {
					if (r == q)
						continue;
					vg m;
					FORG m[g] = Gm[r + k * q][g] * piv[g];
					for (int cc = q; cc < k; cc++)
						FORG Gm[r + k * cc][g] -= m[g] * Gm[q + k * cc][g];
					for (int cc = 0; cc < p; cc++)
						FORG H[r + k * cc][g] -= m[g] * H[q + k * cc][g];
				}
			}
			for (int r = 0; r < k; r++) {
				vg piv;
				FORG piv[g] = 1 / Gm[r + k * r][g];
				for (int cc = 0; cc < p; cc++)
					FORG H[r + k * cc][g] *= piv[g];
			}
		}
		for (int q = 0; q < p; q++) {
			vg x, y;
			FORG {
				x[g] = X[2 * K[q]][g];
				y[g] = X[2 * K[q] + 1][g];
			}
			for (int r = 0; r < k; r++)
				FORG {
					x[g] -= X[2 * F[r]][g] * H[r + k * q][g];
					y[g] -= X[2 * F[r] + 1][g] * H[r + k * q][g];
					gh[g] += H[r + k * q][g] * H[r + k * q][g];
				}
			FORG {
				a[g] += x[g] * x[g];
				b[g] += x[g] * y[g];
				c[g] += y[g] * y[g];
			}
		}
		/* with gh = ||H||_F^2, no square root: (1 + ||H||)^2 <= 2 (1 + gh), and
		 * sqrt(tr) = ||Y||_F <= ||X||_F (1 + ||H||) <= ||X||_F (3 + gh) / 2 */
		FORG {
			vd delta = scale[g] * 2 * (1 + gh[g]), tr;
			Q[f][g] = lambda_min(a[g], b[g], c[g], &tr);
			E[f][g] = nx[g] * (3 + gh[g]) * delta + delta * delta +
			          tr * (16.0 * (p + 4) * EPS) * kappa[g] + TINY;
			hi[g] = vsel(Q[f][g] + E[f][g] < hi[g], Q[f][g] + E[f][g], hi[g]);
		}
	}
	left_min(e, n, p, J, M, true, Q, E, hi, bad, best);
}

#define ETA 0x1p-21
#define EPSA(p) (16.0 * (p) * EPS)

INLINE vm vseli(vm m, vm a, vm b) { return (a & m) | (b & ~m); }
INLINE vm spliti(long long x) { return (vm){x, x, x, x}; }

/* Set pick's (per lane) value, lane by lane set_sigma's (into s1):
 * column q of its matrix is column q of J where pick > q, else column
 * q + 1. */
INLINE void pick_sigma(int n, int p, const mg pick, const vg *J, const vg *M, bool dyn, mg bad,
                       vg s1)
{
	mg gq[p];
	vg s0;

	for (int q = 0; q < p; q++)
		FORG gq[q][g] = pick[g] > spliti(q);
	if (dyn) {
		vg A[p * p], X[2 * p], d[p];
		for (int b = 0; b < p; b++)
			FORG {
				vm gb = gq[b][g];
				X[b][g] = vsel(gb, J[2 * b][g], J[2 * b + 2][g]);
				X[b + p][g] = vsel(gb, J[2 * b + 1][g], J[2 * b + 3][g]);
				d[b][g] = vsel(gb, M[b * (n + 1)][g], M[(b + 1) * (n + 1)][g]);
				for (int a = 0; a < p; a++)
					A[a + p * b][g] = vsel(gq[a][g], vsel(gb, M[a + n * b][g], M[a + n * (b + 1)][g]),
					                       vsel(gb, M[a + 1 + n * b][g], M[a + 1 + n * (b + 1)][g]));
			}
		vdyn_from(p, A, X, d, s0, s1, bad);
		return;
	}
	vg Jr[2 * p];
	for (int q = 0; q < p; q++)
		FORG {
			Jr[2 * q][g] = vsel(gq[q][g], J[2 * q][g], J[2 * q + 2][g]);
			Jr[2 * q + 1][g] = vsel(gq[q][g], J[2 * q + 1][g], J[2 * q + 3][g]);
		}
	vsv2(p, Jr, Jr + 1, 2, s0, s1, bad);
}

/* The lanes where set f is ruled out by best (step 3 above). */
INLINE vm ruled_out(vd best, vd lo, vd th, vd al, vd be, vm can)
{
	vd B = (1 + 2 * ETA) * al * (best * best) + be + TINY, r = th - B;

	r = vsel(r > splat(0), r, splat(0));
	return can & (B * B < lo) & (B * r < lo);
}

#ifdef FT_ROW_STATS
/* groups of W configurations by [dfm][the number of exact passes] */
long FT_ROW_NAME(ft_row_passes_, FT_ROW_SUFFIX)[2][FT_SCREEN_MIN + 1];
#define COUNT_PASSES(dyn, k) (FT_ROW_NAME(ft_row_passes_, FT_ROW_SUFFIX)[dyn][k]++)
#include <stdio.h>
__attribute__((destructor)) static void print_passes(void)
{
	for (int d = 0; d < 2; d++)
		for (int k = 1; k <= FT_SCREEN_MIN; k++)
			if (FT_ROW_NAME(ft_row_passes_, FT_ROW_SUFFIX)[d][k])
				fprintf(stderr, "%s: %ld groups with %d exact passes\n",
				        d ? "dfm" : "kfm", FT_ROW_NAME(ft_row_passes_, FT_ROW_SUFFIX)[d][k], k);
}
#else
#define COUNT_PASSES(dyn, k) ((void)0)
#endif

/* all_min for one locked joint and n sets (n <= 5; dfm with p = 2 only),
 * into best.  The two groups take their passes together: a group whose
 * lanes are all done takes part in the other's with no lane active. */
INLINE void few_min(int n, int p, const vg *J, const vg *M, bool dyn, mg bad, vg best)
{
	vg lo[n], th[n], al[n], be[n], num[n], den[n];
	mg can[n], done[n];

	vg c[n];                        /* the squared column norms of J */

	for (int q = 0; q < n; q++)
		FORG c[q][g] = J[2 * q][g] * J[2 * q][g] + J[2 * q + 1][g] * J[2 * q + 1][g];
	if (dyn) {
		for (int f = 0; f < n; f++)     /* p = 2, n = 3: K = {a, b} */
			FORG {
				int a = f == 0, b = f == 2 ? 1 : 2;
				vd xa = J[2 * a][g], ya = J[2 * a + 1][g], xb = J[2 * b][g], yb = J[2 * b + 1][g];
				vd maa = M[a * (n + 1)][g], mbb = M[b * (n + 1)][g], mab = M[a + n * b][g];
				vd tj = c[a][g] + c[b][g], m = xa * yb - xb * ya, ml = vabs(m) - 0x1p-51 * tj;
				ml = vsel(ml > splat(0), ml, splat(0));
				vd mm = maa * mbb, m2 = mab * mab, tm = maa + mbb, tm2 = tm * tm;
				vd pm = mm + m2, d = mm - m2, dlo = d - 0x1p-51 * pm, dhi = d + 0x1p-51 * pm;
				bad[g] |= ~(dlo > 0x1p-36 * pm) | ~(maa >= splat(0x1p-500)) | ~(mbb >= splat(0x1p-500));
				vd z00 = xa * mbb - xb * mab, z01 = xb * maa - xa * mab;
				vd z10 = ya * mbb - yb * mab, z11 = yb * maa - ya * mab;
				vd tz = z00 * z00 + z01 * z01 + z10 * z10 + z11 * z11;
				vd tzh = (1 + 0x1p-19) * tz + 0x1p-77 * (tm2 * tj);
				vd d3 = dlo * dlo * dlo, dh2 = dhi * dhi;
				vd gg = (2 * EPSA(p)) * tm2 + (32.0 * (p + 4) * EPS) * dhi;
				can[f][g] = (2 * EPSA(p)) * tm2 <= dlo;
				lo[f][g] = (ml * ml) * (d3 * d3) * (1 - 0x1p-30) - TINY;
				th[f][g] = dh2 * tzh;
				al[f][g] = dh2 * dh2;
				be[f][g] = ((1 + 1 / ETA) * (1 + 0x1p-20)) * (gg * gg) * tzh;
				num[f][g] = m * m;
				den[f][g] = tz;
			}
	} else {
		vg mn[n * n], ml[n * n];
		for (int a = 0; a < n; a++)
			for (int b = a + 1; b < n; b++)
				FORG {
					vd m = J[2 * a][g] * J[2 * b + 1][g] - J[2 * b][g] * J[2 * a + 1][g];
					vd l = vabs(m) - 0x1p-51 * (c[a][g] + c[b][g]);
					l = vsel(l > splat(0), l, splat(0));
					mn[a + n * b][g] = m * m;
					ml[a + n * b][g] = l * l;
				}
		for (int f = 0; f < n; f++)
			FORG {
				vd tj = splat(0), dt = splat(0), dl = splat(0);
				for (int a = 0; a < n; a++) {
					if (a == f)
						continue;
					tj += c[a][g];
					for (int b = a + 1; b < n; b++)
						if (b != f) {
							dt += mn[a + n * b][g];
							dl += ml[a + n * b][g];
						}
				}
				can[f][g] = ~spliti(0);
				lo[f][g] = dl * (1 - 0x1p-30) - TINY;
				th[f][g] = (1 + 0x1p-30) * tj;
				al[f][g] = splat(1);
				be[f][g] = ((1 + 1 / ETA) * (1 + 0x1p-20) * (16.0 * (p + 4) * EPS) *
				            (16.0 * (p + 4) * EPS)) * tj;
				num[f][g] = dt;
				den[f][g] = tj;
			}
	}
	/* step 2: the least num / den, the first one of equals */
	mg pick, act;
	FORG {
		vd bn = num[0][g], bd = den[0][g];
		pick[g] = spliti(0);
		act[g] = ~spliti(0);
		best[g] = splat(INFINITY);
		for (int f = 1; f < n; f++) {
			vm lt = num[f][g] * bd < bn * den[f][g];
			pick[g] = vseli(lt, spliti(f), pick[g]);
			bn = vsel(lt, num[f][g], bn);
			bd = vsel(lt, den[f][g], bd);
		}
	}
	for (int f = 0; f < n; f++)
		FORG done[f][g] = spliti(0);
	for (int pass = 1;; pass++) {
		vg s1;
		pick_sigma(n, p, pick, J, M, dyn, bad, s1);
		FORG {
			best[g] = vsel(act[g] & (s1[g] < best[g]), s1[g], best[g]);
			for (int f = 0; f < n; f++)
				done[f][g] |= act[g] & (pick[g] == spliti(f));
			act[g] = spliti(0);
			for (int f = n - 1; f >= 0; f--) {      /* step 4: each lane's first set left */
				vm left = ~done[f][g] & ~bad[g] &
				          ~ruled_out(best[g], lo[f][g], th[f][g], al[f][g], be[f][g], can[f][g]);
				pick[g] = vseli(left, spliti(f), pick[g]);
				act[g] |= left;
			}
		}
		if (!any(act)) {
			COUNT_PASSES(dyn, pass);
			return;
		}
	}
}

/* Sines and cosines through a cache keyed by the angle's bits: libm's own
 * values, computed once for each angle (the same bits in, the same bits
 * out), since a sweep meets the same link angles again and again (the
 * paper's arm, 0.1 degree steps: 13 million configurations, 39505
 * distinct angles of its last link).  Direct-mapped, 2^FT_TRIG_BITS
 * entries (768 KiB), each filled at first with the angle +0 and its
 * values; the index is the top bits of the key times an odd constant
 * (Fibonacci hashing).  Those 13 million angles miss it 13 % of the time
 * (2^13 entries: 45 %, 2^17: 3.5 %), a 0.5 degree sweep's 1 %.  tc NULL
 * (no memory for it): libm every time. */
static struct ft_trig *trig_cache(ft_eval *e)
{
	if (!e->trig && (e->trig = malloc(sizeof *e->trig << FT_TRIG_BITS)))
		for (int i = 0; i < 1 << FT_TRIG_BITS; i++)
			e->trig[i] = (struct ft_trig){0, cos(0.0), sin(0.0)};
	return e->trig;
}

INLINE unsigned long long trig_key(double b)
{
	unsigned long long k;

	memcpy(&k, &b, sizeof k);
	return k;
}

INLINE struct ft_trig *trig_slot(struct ft_trig *tc, unsigned long long k)
{
	return tc + ((k * 0x9E3779B97F4A7C15ull) >> (64 - FT_TRIG_BITS));
}

INLINE void trig(struct ft_trig *tc, double b, double *c, double *s)
{
	if (!tc) {
		*c = cos(b);
		*s = sin(b);
		return;
	}
	unsigned long long k = trig_key(b);
	struct ft_trig *t = trig_slot(tc, k);
	if (t->key != k) {
		t->key = k;
		t->c = cos(b);
		t->s = sin(b);
	}
	*c = t->c;
	*s = t->s;
}

/* The row's fixed part: links 0 .. j-1, as ft_chain_positions has them,
 * and the lists of measures to unscale and to leave 0. */
struct prefix {
	double a, x, y;                 /* the angle of link j-1 and the position of joint j */
	double pos[2 * MAXN + 2], dir[2 * MAXN];
	int scaled[FT_NMEASURES], nscaled;      /* requested, with e->ex[m] != 0 */
	int unwanted[FT_NMEASURES], nunwanted;  /* not requested */
};

/* The measures at G groups of W configurations, t the angles of joint j:
 * into v[m], and the lanes to do again into bad. */
INLINE void group(const ft_eval *e, int n, int p, int j, const struct prefix *pre,
                  const double *theta, struct ft_trig *tc, const vg t, vg v[FT_NMEASURES], mg bad)
{
	const ft_chain *c = &e->cs;
	const unsigned want = e->want;
	const unsigned dyn = 1u << FT_DM | 1u << FT_DMANIP | 1u << FT_DCOND;
	vg pos[2 * n + 2], dir[2 * n], J[2 * n], M[n * n], s0, s1;
	int nsub = p == n - 1 ? n : e->nsub, all[n], buf[p];

	FORG {
		vd a = splat(pre->a), x = splat(pre->x), y = splat(pre->y);
		bad[g] = not_finite(t[g]);
		for (int i = 0; i < j; i++) {
			pos[2 * i][g] = splat(pre->pos[2 * i]);
			pos[2 * i + 1][g] = splat(pre->pos[2 * i + 1]);
			dir[2 * i][g] = splat(pre->dir[2 * i]);
			dir[2 * i + 1][g] = splat(pre->dir[2 * i + 1]);
		}
		pos[2 * j][g] = x;
		pos[2 * j + 1][g] = y;
		vd ca = splat(0), sa = splat(0);
		for (int i = j; i < n; i++) {
			vd b = a + (i == j ? t[g] : splat(theta[i]));
			vm same = (vm)b == (vm)a;
			/* a joint at 0 leaves the angle as it was, bit for bit: the same sine and cosine */
			if (i == j || !(same[0] & same[1] & same[2] & same[3]))
				for (int l = 0; l < W; l++) {
					double cl, sl;
					trig(tc, b[l], &cl, &sl);
					ca[l] = cl;
					sa[l] = sl;
				}
			a = b;
			x += c->length[i] * ca;
			y += c->length[i] * sa;
			pos[2 * i + 2][g] = x;
			pos[2 * i + 3][g] = y;
			dir[2 * i][g] = ca;
			dir[2 * i + 1][g] = sa;
		}
	}
	for (int q = 0; q < n; q++)     /* ft_jacobian_from */
		FORG {
			J[2 * q][g] = -(pos[2 * n + 1][g] - pos[2 * q + 1][g]);
			J[2 * q + 1][g] = pos[2 * n][g] - pos[2 * q][g];
		}
	if (want & (dyn | 1u << FT_DFM)) {      /* ft_inertia_from */
		vg cx[n], cy[n];
		for (int i = 0; i < n; i++)
			FORG {
				cx[i][g] = pos[2 * i][g] + c->com[i] * dir[2 * i][g];
				cy[i][g] = pos[2 * i + 1][g] + c->com[i] * dir[2 * i + 1][g];
			}
		for (int q = 0; q < n; q++)
			for (int k = q; k < n; k++) {
				vg s;
				FORG s[g] = splat(0);
				for (int i = k; i < n; i++)
					FORG {
						vd dxj = cx[i][g] - pos[2 * q][g], dyj = cy[i][g] - pos[2 * q + 1][g];
						vd dxk = cx[i][g] - pos[2 * k][g], dyk = cy[i][g] - pos[2 * k + 1][g];
						s[g] += c->mass[i] * (dxj * dxk + dyj * dyk) + c->inertia[i];
					}
				FORG M[q + n * k][g] = M[k + n * q][g] = s[g];
			}
	}
	if (want & (1u << FT_KM | 1u << FT_MANIP | 1u << FT_COND)) {
		vsv2(n, J, J + 1, 2, s0, s1, bad);
		FORG {
			v[FT_KM][g] = s1[g];
			v[FT_MANIP][g] = s0[g] * s1[g];
			if (want & 1u << FT_COND)       /* a division: only when asked for */
				v[FT_COND][g] = vsel(s1[g] > splat(0), s0[g] / s1[g], splat(INFINITY));
		}
	}
	if (want & dyn) {
		for (int q = 0; q < n; q++)
			all[q] = q;
		vsvals_dyn(n, n, all, J, M, s0, s1, bad);
		FORG {
			v[FT_DM][g] = s1[g];
			v[FT_DMANIP][g] = s0[g] * s1[g];
			if (want & 1u << FT_DCOND)
				v[FT_DCOND][g] = vsel(s1[g] > splat(0), s0[g] / s1[g], splat(INFINITY));
		}
	}
	if (want & 1u << FT_KFM) {
		if (nsub >= FT_SCREEN_MIN)
			kfm_screened(e, n, p, n - p, J, bad, v[FT_KFM]);
		else if (p == n - 1)
			few_min(n, p, J, M, false, bad, v[FT_KFM]);
		else
			all_min(e, n, p, nsub, J, M, false, buf, bad, v[FT_KFM]);
	}
	if (p == 2 && (want & 1u << FT_KDET)) {  /* FJ square: ft_measure_eval_create asks it */
		for (int f = 0; f < nsub; f++) {
			const int *keep = working(e, n, p, f, buf);
			FORG {
				vd u0 = J[2 * keep[0]][g], u1 = J[2 * keep[0] + 1][g];
				vd w0 = J[2 * keep[1]][g], w1 = J[2 * keep[1] + 1][g];
				vd d = vabs(u0 * w1 - w0 * u1);
				v[FT_KDET][g] = f == 0 ? d : vsel(d < v[FT_KDET][g], d, v[FT_KDET][g]);
			}
		}
	}
	if (want & 1u << FT_RFM) {          /* measure.c's rfm_run */
		vg m2[n * n], sum, tr, floor;
		mg live;
		FORG sum[g] = tr[g] = splat(0);
		for (int q = 0; q < n; q++)
			FORG tr[g] += J[2 * q][g] * J[2 * q][g] + J[2 * q + 1][g] * J[2 * q + 1][g];
		FORG floor[g] = FT_RFM_SINGULAR * n * DBL_EPSILON * tr[g];
		for (int i = 0; i < n; i++)
			for (int q = i + 1; q < n; q++)
				FORG {
					vd d = J[2 * i][g] * J[2 * q + 1][g] - J[2 * q][g] * J[2 * i + 1][g];
					m2[i * n + q][g] = d * d;
					sum[g] += m2[i * n + q][g];
				}
		FORG live[g] = sum[g] > floor[g] * floor[g];
		for (int f = 0; f < nsub; f++) {
			const int *keep = working(e, n, p, f, buf);
			FORG {
				vd kept = splat(0);
				for (int a = 0; a < p; a++)
					for (int b = a + 1; b < p; b++)
						kept += m2[keep[a] * n + keep[b]][g];
				vd rho = vsel(live[g], vsqrt(kept / sum[g]), splat(NAN));
				v[FT_RFM][g] = f == 0 ? rho : vsel(rho < v[FT_RFM][g], rho, v[FT_RFM][g]);
			}
		}
	}
	if (want & 1u << FT_DFM) {
		if (nsub >= FT_SCREEN_MIN)
			dfm_screened(e, n, p, n - p, J, M, bad, v[FT_DFM]);
		else if (p == 2 && n == 3)
			few_min(n, p, J, M, true, bad, v[FT_DFM]);
		else
			all_min(e, n, p, nsub, J, M, true, buf, bad, v[FT_DFM]);
	}
	for (int q = 0; q < pre->nscaled; q++) {         /* measure.c's unscale_all */
		int m = pre->scaled[q];
		FORG {
			vd s = v[m][g], r = s * e->fx[m];
			bad[g] |= (~not_finite(s) & (vabs(r) == splat(INFINITY))) | ((r == splat(0)) & (s != splat(0)));
			v[m][g] = r;
		}
	}
}

/* The row for chain size n and p working joints per failure set, constants
 * where the caller can make them so. */
INLINE ft_status row(ft_eval *e, int n, int p, const double *theta, int j, const double *t,
                     long count, double *values, long *done, ft_result *r)
{
	struct prefix pre = {0};
	struct ft_trig *tc = trig_cache(e);
	double th[MAXN];

	for (int m = 0; m < FT_NMEASURES; m++)
		if (!(e->want & 1u << m))
			pre.unwanted[pre.nunwanted++] = m;
		else if (e->ex[m] != 0)
			pre.scaled[pre.nscaled++] = m;
	memcpy(th, theta, sizeof(double) * (size_t)n);
	for (int i = 0; i < j; i++) {   /* ft_chain_positions up to joint j */
		pre.a += theta[i];
		double ca = cos(pre.a), sa = sin(pre.a);
		pre.x += e->cs.length[i] * ca;
		pre.y += e->cs.length[i] * sa;
		pre.pos[2 * i + 2] = pre.x;
		pre.pos[2 * i + 3] = pre.y;
		pre.dir[2 * i] = ca;
		pre.dir[2 * i + 1] = sa;
	}
	for (long i0 = 0; i0 < count; i0 += G * W) {
		long lanes = count - i0 < G * W ? count - i0 : G * W;
		vg tv, v[FT_NMEASURES];
		mg bad;
		if (lanes == G * W)
			memcpy(tv, t + i0, sizeof tv);
		else            /* the last configuration again in the lanes past the row */
			FORG for (int l = 0; l < W; l++)
				tv[g][l] = t[i0 + (W * g + l < lanes ? W * g + l : lanes - 1)];
		/* the next step's entries of the cache on their way (its link
		 * angles as group() forms them): the cache is larger than L2 */
		for (long i = i0 + G * W; tc && i < i0 + 2 * G * W && i < count; i++) {
			double b = pre.a + t[i];
			__builtin_prefetch(trig_slot(tc, trig_key(b)));
			for (int q = j + 1; q < n; q++)
				__builtin_prefetch(trig_slot(tc, trig_key(b += theta[q])));
		}
		group(e, n, p, j, &pre, theta, tc, tv, v, bad);
		/* each of the FT_NMEASURES stored once, 0 where not requested (a
		 * memset of them first took 7 % of a sweep's time, in rep stos) */
		for (int q = 0; q < pre.nunwanted; q++)
			FORG v[pre.unwanted[q]][g] = splat(0);
		for (int l = 0; l < lanes; l++) {
			double *out = values + (i0 + l) * FT_NMEASURES;
			int g = l / W, lw = l % W;
			if (bad[g][lw]) {
				th[j] = t[i0 + l];
				ft_status st = ft_measure_eval_run(e, th, r);
				if (st != FT_OK) {
					*done = i0 + l;
					return st;
				}
				for (int m = 0; m < FT_NMEASURES; m++)
					if (e->want & 1u << m)
						v[m][g][lw] = r->value[m];
			}
			for (int m = 0; m < FT_NMEASURES; m++)
				out[m] = v[m][g][lw];
		}
	}
	*done = count;
	return FT_OK;
}

ft_status FT_ROW_NAME(ft_measure_row_, FT_ROW_SUFFIX)(ft_eval *e, const double *theta, int j,
                                                      const double *t, long count, double *values,
                                                      long *done, ft_result *r);

ft_status FT_ROW_NAME(ft_measure_row_, FT_ROW_SUFFIX)(ft_eval *e, const double *theta, int j,
                                                      const double *t, long count, double *values,
                                                      long *done, ft_result *r)
{
	int n = e->cs.n, p = n - (e->k ? e->k : 1);     /* p is used only with a fault measure */

	/* the usual arms, one joint locked, with every size a constant; then
	 * any other.  (8 links with two locked as constants took a third fewer
	 * instructions for dfm, but more than doubled this file's compile time.)
	 * FT_ROW_GENERIC_ONLY (the sanitizer and fuzz builds, meson.build)
	 * keeps the general case alone, a quarter of the code. */
#ifndef FT_ROW_GENERIC_ONLY
	if (n == 3 && p == 2)
		return row(e, 3, 2, theta, j, t, count, values, done, r);
	if (n == 4 && p == 3)
		return row(e, 4, 3, theta, j, t, count, values, done, r);
	if (n == 2)
		return row(e, 2, 1, theta, j, t, count, values, done, r);
#endif
	return row(e, n, p, theta, j, t, count, values, done, r);
}
