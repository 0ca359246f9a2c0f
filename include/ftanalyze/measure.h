/* measure: the paper's dexterity and fault-tolerance measures.
 *
 *   km   = sigma_min(J)                          eq. (3)
 *   dm   = sigma_min(J M^-1)                     eq. (7)
 *   kfm  = min_F sigma_min(FJ)                   eq. (9)
 *   dfm  = min_F sigma_min(FJ FM^-1)             eq. (11)
 *
 * F runs over the k-subsets of locked joints (the paper's k = 1): FJ drops
 * the columns in F, FM the rows and columns in F.  Also the manipulability
 * (product of the singular values) and the condition number
 * (sigma_max / sigma_min, +inf at a singularity) of J and of J M^-1, and,
 * when the failure Jacobians are square (n - k = 2), kdet = min_F |det FJ|
 * with the signed determinants per subset: their zero lines are kfm's.
 * sigma_min is the second singular value: the workspace is the plane.
 *
 *   rfm  = min_F sqrt(det(FJ FJ^T) / det(J J^T))
 *
 * the relative manipulability of Roberts, Yu and Maciejewski (IEEE T-RO
 * 24(5), 2008): the share of the manipulability that survives the locked
 * set F.  By Cauchy-Binet both determinants are sums of squared 2 x 2
 * minors of J, over the kept column pairs and over all pairs; rfm is
 * dimensionless, at most sqrt(C(n-2, k) / C(n, k)) (ft_measure_rfm_bound),
 * and NaN where J is singular (every minor zero: 0/0, with no limit, the
 * ratio depending on the direction of approach).
 *
 *   sfm  = min_F sigma_min(SJ_F),        SJ_F = J_a - J_f M_ff^-1 M_fa
 *   sdfm = min_F sigma_min((J M^-1)_a) = min_F sigma_min(SJ_F S_F^-1)
 *
 * the free-swinging failures of English and Maciejewski (IEEE T-RA 14(4),
 * 1998): the joints F (f) fail with no torque instead of locking, the
 * others (a) work.  At rest and without gravity M theta'' = tau with
 * tau_f = 0 gives theta''_f = -M_ff^-1 M_fa theta''_a, so x'' = SJ_F
 * theta''_a: SJ_F, the free-swinging Jacobian, takes the healthy joints'
 * accelerations to the end effector's.  Per unit of healthy torque x'' =
 * J M^-1 tau: the columns a of J M^-1, which by the block inverse of M
 * are SJ_F S_F^-1, S_F = M_aa - M_af M_ff^-1 M_fa the healthy joints'
 * effective inertia (the Schur complement, (M^-1)_aa = S_F^-1).  So sfm
 * is kfm with the failed joints free instead of locked (SJ_F = FJ where
 * M_fa = 0: a free joint the others do not drive stays put), and sdfm
 * dfm (FJ FM^-1, FM = M_aa) with the failed joints' reaction.  Both need M
 * (they count as dynamic); sfm scales as l, sdfm as 1 / (m l).
 *
 *   ekfm = sum_F w_F sigma_min(FJ),  likewise edfm, erfm, esfm, esdfm
 *
 * the expected values of kfm, dfm, rfm, sfm and sdfm's per-set values
 * when the joints fail independently with the robot's failure
 * probabilities p_i (ft_chain.pfail) and exactly k of them have failed:
 * w_F = P(F | k failed) = prod_F p_i prod_~F (1 - p_j) / (the same summed
 * over all k-sets), ft_measure_weights; with equal probabilities (the
 * default) the mean over the C(n, k) sets.  Weighing failures by how
 * likely each joint is to fail is the direction of the group's later work
 * (issue 16); this form, independent joints conditioned on exactly k
 * failures, is this tool's own (no equation of a paper).
 * Every set enters (no screening), sets of weight 0 are left out (a NaN or
 * infinite value of theirs too).  Each scales as its base measure.  Not
 * fault measures in the sense of ft_measure_fault: their value is no
 * minimum over the sets, so ft_result has no each[] or worst[] for them. */
#ifndef FTANALYZE_MEASURE_H
#define FTANALYZE_MEASURE_H

#include <stdbool.h>
#include "ftanalyze/chain.h"
#include "ftanalyze/status.h"

typedef enum {
	FT_KM, FT_DM, FT_KFM, FT_DFM,
	FT_MANIP, FT_DMANIP, FT_COND, FT_DCOND, FT_KDET, FT_RFM,
	FT_SFM, FT_SDFM,
	FT_EKFM, FT_EDFM, FT_ERFM, FT_ESFM, FT_ESDFM,
	FT_NMEASURES
} ft_measure_id;

/* The largest number of locked-joint subsets one evaluation may enumerate. */
#define FT_MAX_SUBSETS 100000L

const char *ft_measure_name(ft_measure_id id);
const char *ft_measure_title(ft_measure_id id);   /* one line, for help */
int ft_measure_lookup(const char *name);           /* id, or -1 */
bool ft_measure_dynamic(ft_measure_id id);         /* needs M */
bool ft_measure_fault(ft_measure_id id);           /* a minimum over locked subsets */
bool ft_measure_expected(ft_measure_id id);        /* an expectation over them (ekfm ..) */
bool ft_measure_subsets(ft_measure_id id);         /* either: needs k and the subsets */
/* The fault measure whose per-set values an expected one weighs (ekfm:
 * kfm), or id itself for any other. */
ft_measure_id ft_measure_base(ft_measure_id id);

/* The weights w[s] = P(F_s | exactly k failed) of the k-subsets F_s of the
 * n = c->n joints, in lexicographic order (as the evaluator's), the joints
 * failing independently with probabilities c->pfail (equal if
 * !c->pfail_given: w = 1 / C(n, k)).  Each product is formed as a
 * mantissa and a binary exponent, so none under- or overflows; a factor
 * 0 (p_i = 0 for i in F, p_j = 1 for j not in F) makes the weight exactly
 * 0.  FT_OK; FT_EINVAL if k is outside 1 .. n or every product is 0 (no k
 * joints can fail together: fewer than k joints with p > 0, or more than
 * k with p = 1), w then unset; FT_ELIMIT if C(n, k) > FT_MAX_SUBSETS. */
ft_status ft_measure_weights(const ft_chain *c, int k, double *w);

/* Number of k-subsets of n joints, or -1 if it exceeds FT_MAX_SUBSETS. */
long ft_measure_subset_count(int n, int k);

/* The next k-subset of 0 .. n-1 after a (ascending) in lexicographic
 * order, in place: true, or false after the last (a unchanged). */
bool ft_measure_next_subset(int *a, int k, int n);

/* The bound on rfm for n joints and k locked (1 <= k <= n - 2):
 * sqrt(C(n-2, k) / C(n, k)) = sqrt((n-k)(n-k-1) / (n(n-1))).  The sum over
 * F of rho_F^2 = det of the F x F block of the null-space projection of J
 * is the k-th elementary symmetric function of its eigenvalues (n - 2
 * ones, two zeros), C(n-2, k); the least of the C(n, k) terms is at most
 * their mean. */
double ft_measure_rfm_bound(int n, int k);


typedef struct ft_eval ft_eval;

/* The outcome of one evaluation.  value[id] is set for every requested
 * measure.  For the fault measures (kfm, dfm, kdet, rfm, sfm, sdfm), each[id] points into
 * the evaluator (valid until the next run) and holds the value for every
 * subset in subset order (kdet: the signed determinant), and worst[id] is
 * the first subset attaining the minimum. */
typedef struct {
	double value[FT_NMEASURES];
	const double *each[FT_NMEASURES];
	int worst[FT_NMEASURES];
	int bad_joint;          /* on FT_EINERTIA: 1-based order of the failing leading minor */
} ft_result;

/* Why an evaluator cannot be made for (chain, k, want). */
typedef enum {
	FT_EVAL_K_RANGE,        /* k outside 1 .. n - 2 for a fault or expected measure (or n out of range) */
	FT_EVAL_KDET_SQUARE,    /* kdet with k != n - 2: the failure Jacobians are not square */
	FT_EVAL_SUBSETS,        /* C(n, k) > FT_MAX_SUBSETS */
	FT_EVAL_MASSLESS,       /* a dynamic measure, and the last link has neither mass nor inertia */
	FT_EVAL_IMPOSSIBLE,     /* an expected measure, and no k joints can fail together (ft_measure_weights) */
} ft_eval_problem;

/* Can an evaluator be made for chain c, k simultaneously locked joints
 * (1 <= k <= n-2, ignored unless a fault measure is wanted; kdet needs
 * k = n-2) and the measures whose bits (1u << id) are set in want?  FT_OK;
 * FT_EINVAL (K_RANGE, KDET_SQUARE, IMPOSSIBLE), FT_ELIMIT (SUBSETS) or FT_EINERTIA
 * (MASSLESS: M is singular at every configuration), with *why. */
ft_status ft_measure_eval_check(const ft_chain *c, int k, unsigned want, ft_eval_problem *why);

/* Make that evaluator (the chain copied): ft_measure_eval_check's FT_EINVAL or
 * FT_ELIMIT, or FT_ENOMEM; *out is NULL unless FT_OK.  A massless last
 * link is not refused here: each dynamic evaluation then fails with
 * FT_EINERTIA. */
ft_status ft_measure_eval_create(const ft_chain *c, int k, unsigned want, ft_eval **out);
void ft_measure_eval_free(ft_eval *e);

/* Use LAPACK (dgesvd, dpotrf/dpotrs) for every singular value and solve
 * instead of the default fast path (ft_linalg_sv2, ft_linalg_chol_solve2), for
 * cross-checking.  The two agree to a few ulps of the matrix norms. */
void ft_measure_eval_set_lapack(ft_eval *e, bool lapack);

/* The evaluator's chain. */
const ft_chain *ft_measure_eval_chain(const ft_eval *e);

/* Number of locked-joint subsets, and subset s's k locked joints (0-based,
 * ascending). Subsets are in lexicographic order. */
int ft_measure_eval_nsubsets(const ft_eval *e);
const int *ft_measure_eval_subset(const ft_eval *e, int s);

/* Evaluate at theta (radians): r->value[m] for every requested m, 0 for
 * the others (as in a row, ft_measure_eval_row).  The evaluator works in units of length
 * and mass that are powers of two near the robot's largest length and mass
 * (exact: the results are bit for bit those in the robot's own units
 * wherever these do not under- or overflow), so any robot with finite
 * lengths, masses, offsets and inertias gets every measure to full
 * precision; km, kfm scale as l, dm, dfm as 1 / (m l), manip and kdet as
 * l^2, dmanip as 1 / (m l)^2, rfm not at all, sfm as l, sdfm as 1 / (m l).  FT_ERANGE if a measure itself does not fit
 * in a double. */
ft_status ft_measure_eval_run(ft_eval *e, const double *theta, ft_result *r);

/* Mark r as that of a configuration outside the chain's joint limits
 * (ft_chain_outside): every measure NaN, each subset's value NaN (each[]
 * pointing into the evaluator, as after a run) and no worst subset (-1).
 * The analyses that respect the limits call it where a configuration is
 * outside; ft_measure_eval_run itself computes the measures anywhere. */
void ft_measure_mark_outside(ft_eval *e, ft_result *r);

/* ft_measure_eval_run at the count configurations that differ only in
 * joint j, which takes the angles t[0 .. count-1] (radians; theta gives the
 * others): values[i * FT_NMEASURES + m] receives measure m at configuration
 * i for every requested m (0 for the others), the same values bit for bit,
 * several configurations at a time (the per-subset values are not kept).
 * FT_OK with *done = count; or the status of the first configuration that
 * fails, *done its index and *r its ft_result (bad_joint), the values
 * before it filled.  With sfm, sdfm or an expected measure requested the
 * row is done one configuration at a time by ft_measure_eval_run (so bit
 * for bit too). */
ft_status ft_measure_eval_row(ft_eval *e, const double *theta, int j, const double *t, long count,
                              double *values, long *done, ft_result *r);

#endif
