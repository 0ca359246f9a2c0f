/* The fast path's kernels, inlined where they are called: ft_linalg_sv2
 * and ft_linalg_chol_solve2 (linalg.c) and the evaluator (measure.c), so
 * that each is compiled for the sizes of small arms in place.  Private to
 * the core. */
#ifndef FTANALYZE_LINALG_IMPL_H
#define FTANALYZE_LINALG_IMPL_H

#include <math.h>

/* The fast path below is specialized by the compiler for the sizes of
 * small arms: each kernel is an always-inline function of p, called with
 * constant p = 2, 3, 4 and once more for any other p. */
#if defined(__GNUC__)
#define FT_INLINE static inline __attribute__((always_inline))
#else
#define FT_INLINE static inline
#endif

FT_INLINE double dot(int p, const double *a, const double *b, int stride)
{
	double s = 0;

	for (int j = 0; j < p; j++)
		s += a[j * stride] * b[j * stride];
	return s;
}

/* sv2 below forms squares directly (not by hypot), which is exact enough
 * and fast while the larger row's squared norm q0 lies in [2^-900, 2^900]:
 * then no square that matters under- or overflows.  Outside it the matrix
 * is first scaled by the power of two that brings its largest entry into
 * [1, 2), exactly. */
#define SV2_QMIN 0x1p-900
#define SV2_QMAX 0x1p+900
#define SV2_PMAX 32

/* The LQ closed form of ft_linalg_sv2, given the rows' squared norms q0 and q1,
 * max(q0, q1) in [SV2_QMIN, SV2_QMAX]. */
FT_INLINE void sv2_from(int p, const double *r0, const double *r1, int stride, double q0,
                        double q1, double s[2])
{
	double n0, n1 = 0, d, c, hp, hq;

	if (q1 > q0) {          /* the larger row first */
		const double *t = r0;
		r0 = r1;
		r1 = t;
		q0 = q1;
	}
	n0 = sqrt(q0);
	c = dot(p, r0, r1, stride) / q0;        /* r1 = c r0 + residual */
	d = c * n0;
	for (int j = 0; j < p; j++) {
		double e = r1[j * stride] - c * r0[j * stride];
		n1 += e * e;
	}
	n1 = sqrt(n1);
	hp = sqrt((n0 + n1) * (n0 + n1) + d * d);
	hq = sqrt((n0 - n1) * (n0 - n1) + d * d);
	s[0] = (hp + hq) / 2;
	s[1] = n0 * n1 / s[0];
}

/* ft_linalg_sv2 for a matrix out of sv2_from's range: scaled by 2^-x, x the
 * exponent of its largest entry, and the singular values by 2^x (which
 * overflow to inf only if they exceed DBL_MAX).  Entries that are not
 * finite give what the closed form gives. */
static inline void sv2_scaled(int p, const double *r0, const double *r1, int stride, double s[2])
{
	double m = 0, t[2 * SV2_PMAX];
	int x;

	for (int j = 0; j < p; j++) {
		double a = fabs(r0[j * stride]), b = fabs(r1[j * stride]);
		if (!(a <= m))
			m = a;
		if (!(b <= m))
			m = b;
	}
	if (m == 0) {
		s[0] = s[1] = 0;
		return;
	}
	if (!isfinite(m) || p > SV2_PMAX) {
		sv2_from(p, r0, r1, stride, dot(p, r0, r0, stride), dot(p, r1, r1, stride), s);
		return;
	}
	x = ilogb(m);
	for (int j = 0; j < p; j++) {
		t[2 * j] = ldexp(r0[j * stride], -x);
		t[2 * j + 1] = ldexp(r1[j * stride], -x);
	}
	sv2_from(p, t, t + 1, 2, dot(p, t, t, 2), dot(p, t + 1, t + 1, 2), s);
	s[0] = ldexp(s[0], x);
	s[1] = ldexp(s[1], x);
}

FT_INLINE void sv2(int p, const double *r0, const double *r1, int stride, double s[2])
{
	double q0 = dot(p, r0, r0, stride), q1 = dot(p, r1, r1, stride);

	if (q0 <= SV2_QMAX && q1 <= SV2_QMAX && (q0 >= SV2_QMIN || q1 >= SV2_QMIN))
		sv2_from(p, r0, r1, stride, q0, q1, s);
	else
		sv2_scaled(p, r0, r1, stride, s);
}

/* The Cholesky factor L of the s.p.d. p x p A (column-major, lower
 * triangle read and overwritten): 0, or the order of the first leading
 * minor that is not positive definite. */
FT_INLINE int chol_factor(int p, double *A)
{
	for (int j = 0; j < p; j++) {
		double djj = A[j + p * j];
		for (int k = 0; k < j; k++)
			djj -= A[j + p * k] * A[j + p * k];
		if (!(djj > 0))
			return j + 1;
		djj = sqrt(djj);
		A[j + p * j] = djj;
		for (int i = j + 1; i < p; i++) {
			double v = A[i + p * j];
			for (int k = 0; k < j; k++)
				v -= A[i + p * k] * A[j + p * k];
			A[i + p * j] = v / djj;
		}
	}
	return 0;
}

/* Solve L L^T X = B for the nrhs columns of B (p x nrhs), L from chol_factor. */
FT_INLINE void chol_subst(int p, const double *A, int nrhs, double *B)
{
	for (int c = 0; c < nrhs; c++) {   /* L y = b, then L^T x = y */
		double *b = B + p * c;
		for (int i = 0; i < p; i++) {
			double v = b[i];
			for (int k = 0; k < i; k++)
				v -= A[i + p * k] * b[k];
			b[i] = v / A[i + p * i];
		}
		for (int i = p - 1; i >= 0; i--) {
			double v = b[i];
			for (int k = i + 1; k < p; k++)
				v -= A[k + p * i] * b[k];
			b[i] = v / A[i + p * i];
		}
	}
}

FT_INLINE int chol_solve2(int p, double *A, double *B)
{
	int info = chol_factor(p, A);

	if (info == 0)
		chol_subst(p, A, 2, B);
	return info;
}

/* sv2 and chol_solve2 with the sizes of small arms as constants */
FT_INLINE void sv2_small(int p, const double *r0, const double *r1, int stride, double s[2])
{
	switch (p) {
	case 2: sv2(2, r0, r1, stride, s); break;
	case 3: sv2(3, r0, r1, stride, s); break;
	case 4: sv2(4, r0, r1, stride, s); break;
	default: sv2(p, r0, r1, stride, s);
	}
}

FT_INLINE int chol_solve2_small(int p, double *A, double *B)
{
	switch (p) {
	case 2: return chol_solve2(2, A, B);
	case 3: return chol_solve2(3, A, B);
	case 4: return chol_solve2(4, A, B);
	default: return chol_solve2(p, A, B);
	}
}

#endif
