/* ascent: a local maximum of f(x) = min_s f_s(x), x in R^d, the f_s smooth
 * (the fault measures: one piece per locked-joint set; km, dm and the rest:
 * one piece; a smallest singular value as a family, below).  Private to
 * the core: optimum.c (c-space) and manifold.c (on a self-motion manifold,
 * in a chart) climb with it.
 *
 * The method is epsilon-steepest ascent for a minimum of smooth functions
 * (Lemarechal's epsilon-descent, turned upside down): at x, the pieces
 * within eps (1 + |f|) of the minimum are active; their gradients (central
 * differences of step h) span a convex hull whose least-norm element g is
 * the steepest ascent direction of the minimum, to first order, when those
 * pieces are the ones that matter (where several tie, as at the paper's
 * optimum, the gradient of any single one zigzags; g does not).  The step
 * is that of a quadratic model: the dual of max t - p^T B^-1 p / 2 subject
 * to t <= (f_i - f) + g_i . p over the active pieces, which is the least
 * over the hull of |L^T G w|^2 / 2 + (f_i - f) . w (B = L L^T), p = B G w:
 * the offsets f_i - f keep pieces that are not quite tied from pulling as
 * if they were, and B, a Powell-damped BFGS inverse Hessian of -f's
 * Lagrangian (from the changes of G w), follows ridges that curve.  B
 * starts as I.  A line search along p tries t 2^j from t = 1 (B = I: the t
 * of a first-order rise of eps (1 + |f|)): j = 0, 1, .. while f rises (the
 * step at most step_max), else j = -1 .. -30 until f rises by more than
 * round-off (4 ulps of 1 + |f|).  After a step eps grows tenfold (at most
 * eps0); with no step that raises f, B returns to I, or if it is I, eps
 * shrinks tenfold, down to eps_min.  The climb ends when |g| <= gtol at
 * eps_min, or no step helps at eps_min, or 16 line searches gained less
 * than 1e-12 (1 + |f|) (a creep along a ridge): x is a first-order local
 * maximum (Clarke-stationary) to that tolerance: f within about
 * max(eps_min, 1e-12) (1 + |f|) of the maximum at a vertex where pieces
 * tie, x within about 1e-8 along directions where f is smooth (round-off
 * in f).
 *
 * The minimum over the hull (offsets or none) is found by Wolfe's
 * least-norm point algorithm (1976, finite, exact up to round-off), the
 * linear term carried along, on m <= FT_ASCENT_MAX_PIECES points and the
 * families' members it generates. */
#ifndef FTANALYZE_ASCENT_IMPL_H
#define FTANALYZE_ASCENT_IMPL_H

#include <stdbool.h>

#define FT_ASCENT_MAX_PIECES 64         /* active pieces considered, the lowest kept */

/* f and its pieces at x: *f = min of pieces[0 .. npieces - 1] (for one
 * piece, pieces[0] = *f).  Returns 0, or non-zero where x is outside the
 * domain or the evaluation failed: such points never win. */
typedef int (*ft_ascent_fn)(void *ctx, const double *x, double *pieces, double *f);

typedef struct {
	int d;                  /* dimensions, 1 .. 32 */
	int npieces;            /* pieces of each evaluation, 1 .. */
	ft_ascent_fn fn;
	void *ctx;
	double h;               /* central-difference step, in x's units (1e-7 for radians) */
	double eps0, eps_min;   /* relative to |f|: from eps0 down to eps_min */
	double gtol;            /* |g| below this (in f per unit x) is stationary */
	double step_max;        /* no step longer than this (x's units) */
	int max_iter;           /* line searches at most */
	int families, family0;  /* families of pieces (below): pieces family0 + 4 q + 0..3, q < families */
} ft_ascent;

/* A family stands for a continuum of pieces: the smallest singular value
 * sigma_2 of a 2 x p matrix X(x) is the minimum over unit u of |X^T u| =
 * sqrt(u^T A u), A = X X^T, each smooth where positive, and sigma_2 has a
 * kink where it is isotropic (sigma_1 = sigma_2), often at a maximum (the
 * paper's km optimum), where no finite set of the |X^T u| spans its
 * subdifferential.  A family is four pieces: sigma_2 itself, then
 * sqrt(u^T A u) for u at 0, 45 and 90 degrees, which give A and its
 * gradient, so every member.  Where sigma_2 is within eps of f and near
 * isotropy (sigma_1^2 <= 1.5 sigma_2^2), the ascent takes the members
 * within eps of f as they are needed (the member of least derivative
 * along Wolfe's current point, a one-dimensional search over their arc)
 * in place of the four pieces; farther from isotropy sigma_2 is smooth and
 * taken as a plain piece (A's entries there lose to cancellation the
 * digits of sigma_1 / sigma_2), and the other three are ignored.  The
 * members' values must be at least sigma_2's; where a family cannot be
 * active they may be anything that is (sigma_2 itself, say).
 *
 * Defaults for angles in radians: h 1e-7, eps0 1e-2, eps_min 1e-10, gtol
 * 1e-9 (times 1 + |f|), step_max 0.1, max_iter 2000, no families. */
void ft_ascent_defaults(ft_ascent *a, int d, int npieces, ft_ascent_fn fn, void *ctx);

/* Climb from x (d values) to a first-order local maximum: x and *f receive
 * it.  Returns true if it got there (stationary as above), false if
 * max_iter ran out (x and *f the best point so far) or the start itself is
 * outside the domain, or no memory (*f = -inf). */
bool ft_ascent_climb(const ft_ascent *a, double *x, double *f);

/* Is x first-order stationary at relative tolerance eps (active pieces
 * within eps (1 + |f|) of the minimum)?  Yes if the least-norm element g
 * of the active gradients' hull has |g| <= gtol (1 + |f|), or if no step
 * along g of length min(step_max, 4 eps (1 + |f|) / |g|), halved down to
 * 1e-12, raises f by more than 1e-12 (1 + |f|) (the difference quotients
 * are then round-off, or straddle a kink inside a piece).  f is
 * re-evaluated at x (the argument is not used).  dir (d values, may be
 * NULL) receives g if not stationary (an ascent direction: some step along
 * it raises f), else 0.  False, dir 0, outside the domain. */
bool ft_ascent_stationary(const ft_ascent *a, const double *x, double f, double eps, double *dir);

/* The least-norm point of the convex hull of the m points g[i * d .. i * d
 * + d - 1]: lambda (m weights, >= 0, sum 1) and the point p (d values).
 * Wolfe's algorithm.  Returns false if m < 1 or m > FT_ASCENT_MAX_PIECES. */
bool ft_ascent_min_norm(const double *g, int m, int d, double *lambda, double *p);

/* A family by its quadratic form: u^T A u = m + h cos psi + b sin psi over
 * psi = 2 alpha, u = (cos alpha, sin alpha), and the gradients gm, gh, gb
 * (d values each) of m, h and b. */
typedef struct {
	double m, h, b;
	const double *gm, *gh, *gb;
} ft_ascent_form;

/* The point p = sum w_i P_i (d values) of the weights w >= 0, sum 1, that
 * minimize |sum w_i P_i|^2 / 2 + sum w_i c_i over the points g[i * d ..]
 * (m of them, 0 <= m <= FT_ASCENT_MAX_PIECES) with offsets c (m values,
 * NULL: none) and the members of the families F[0 .. nf - 1] (nf <=
 * FT_ASCENT_MAX_PIECES) whose value sqrt(u^T A u) is within tol of f, each
 * offset by its value - f when c is given: the hull problem of the ascent's
 * step (Wolfe's algorithm, members generated as needed).  False if m + nf
 * < 1, or m, nf or d out of range. */
bool ft_ascent_hull(const double *g, const double *c, int m, int d, const ft_ascent_form *F, int nf, double f,
                    double tol, double *p);

#endif
