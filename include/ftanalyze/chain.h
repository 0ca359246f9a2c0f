/* chain: a planar serial chain of n revolute joints.
 *
 * Link i (0-based) runs from joint i to joint i+1; joint angles are relative
 * (theta[i] is the angle of link i from link i-1, theta[0] from the x axis),
 * radians throughout the core.  Units: metres, kilograms, kg m^2. */
#ifndef FTANALYZE_CHAIN_H
#define FTANALYZE_CHAIN_H

#include <stdbool.h>
#include "ftanalyze/angle.h"
#include "ftanalyze/status.h"

#define FT_MIN_LINKS 2
#define FT_MAX_LINKS 32
#define FT_NAME_MAX 64


typedef struct {
	int n;                          /* number of links and joints */
	char name[FT_NAME_MAX];         /* preset or file name, for headers */
	double length[FT_MAX_LINKS];    /* > 0 */
	double mass[FT_MAX_LINKS];      /* >= 0 */
	double com[FT_MAX_LINKS];       /* distance of the centre of mass from joint i along link i */
	double inertia[FT_MAX_LINKS];   /* moment of inertia about the centre of mass, >= 0 */
	bool com_given;                 /* com[] came from the robot file, not the thin-rod default */
	bool inertia_given;             /* likewise inertia[] */
	/* Joint limits (physical, always in force): joint i keeps lo[i] <=
	 * theta[i] <= hi[i] modulo 2 pi (radians, lo < hi, hi - lo < 2 pi,
	 * both within +-2 pi) where limited[i]; a joint not limited turns
	 * freely (a zeroed chain has no limits). */
	bool limited[FT_MAX_LINKS];
	double lo[FT_MAX_LINKS], hi[FT_MAX_LINKS];
	/* Failure probabilities: pfail[i] in [0, 1], the probability that
	 * joint i fails during the task, the joints independently; they
	 * weigh the failure sets of the expected measures (measure.h,
	 * ft_measure_weights).  Where !pfail_given every joint is equally
	 * likely to fail (pfail[] unused). */
	bool pfail_given;
	double pfail[FT_MAX_LINKS];
} ft_chain;

/* The field of a chain that ft_chain_check() found wrong. */
typedef enum {
	FT_FIELD_N,             /* n outside [FT_MIN_LINKS, FT_MAX_LINKS] */
	FT_FIELD_LENGTH,        /* a length not finite or <= 0 */
	FT_FIELD_MASS,          /* a mass not finite or < 0 */
	FT_FIELD_COM,           /* a centre-of-mass offset not finite */
	FT_FIELD_INERTIA,       /* an inertia not finite or < 0 */
	FT_FIELD_LIMIT,         /* a joint limit not finite, lo >= hi, hi - lo >= 2 pi, or beyond +-2 pi */
	FT_FIELD_PFAIL,         /* a failure probability (pfail_given) outside [0, 1] */
} ft_chain_field;

/* Fill com[] and inertia[] for those not given explicitly: thin uniform rods,
 * com = l/2 and I = m l^2 / 12 (section IV of the paper). */
void ft_chain_default_rods(ft_chain *c);

/* Validate every field: FT_OK, or FT_EINVAL with the field in *what and
 * the offending link (0-based; -1 for n) in *link. */
ft_status ft_chain_check(const ft_chain *c, int *link, ft_chain_field *what);

/* Does some joint have a limit? */
bool ft_chain_limited(const ft_chain *c);

/* Is angle theta (radians, any value: taken modulo 2 pi) within joint j's
 * limits (always, for a joint not limited)?  The ends are within. */
bool ft_chain_joint_within(const ft_chain *c, int j, double theta);

/* The first joint (0-based) of configuration theta outside its limits, or
 * -1 if every one is within. */
int ft_chain_outside(const ft_chain *c, const double *theta);

/* The last link whose mass or inertia is non-zero, or -1 if none.  If it is
 * not n-1, the inertia matrix is singular at every configuration. */
int ft_chain_last_massive(const ft_chain *c);

/* Forward kinematics.  pos receives the n+1 joint positions as x,y pairs:
 * pos[0..1] is the base (origin), pos[2n..2n+1] the end effector.  dir
 * (may be NULL) receives the n unit link directions (cos phi_i, sin phi_i),
 * phi_i = theta_0 + .. + theta_i the absolute link angles. */
void ft_chain_positions(const ft_chain *c, const double *theta, double *pos, double *dir);

/* The end-effector position (x[0], x[1]). */
void ft_chain_end(const ft_chain *c, const double *theta, double x[2]);

/* The chain's reach: the sum of its link lengths, the outer radius of its
 * workspace. */
double ft_chain_reach(const ft_chain *c);


#endif
