/* chain: a planar serial chain of n revolute joints.
 *
 * Link i (0-based) runs from joint i to joint i+1; joint angles are relative
 * (theta[i] is the angle of link i from link i-1, theta[0] from the x axis),
 * radians throughout the core.  Units: metres, kilograms, kg m^2. */
#ifndef FTANALYZE_CHAIN_H
#define FTANALYZE_CHAIN_H

#include <stdbool.h>
#include "ftanalyze/status.h"

#define FT_MIN_LINKS 2
#define FT_MAX_LINKS 32
#define FT_NAME_MAX 64

#define FT_PI 3.14159265358979323846    /* the double nearest pi */

typedef struct {
	int n;                          /* number of links and joints */
	char name[FT_NAME_MAX];         /* preset or file name, for headers */
	double length[FT_MAX_LINKS];    /* > 0 */
	double mass[FT_MAX_LINKS];      /* >= 0 */
	double com[FT_MAX_LINKS];       /* distance of the centre of mass from joint i along link i */
	double inertia[FT_MAX_LINKS];   /* moment of inertia about the centre of mass, >= 0 */
	bool com_given;                 /* com[] came from the robot file, not the thin-rod default */
	bool inertia_given;             /* likewise inertia[] */
} ft_chain;

/* The field of a chain that ft_chain_check() found wrong. */
typedef enum {
	FT_FIELD_N,             /* n outside [FT_MIN_LINKS, FT_MAX_LINKS] */
	FT_FIELD_LENGTH,        /* a length not finite or <= 0 */
	FT_FIELD_MASS,          /* a mass not finite or < 0 */
	FT_FIELD_COM,           /* a centre-of-mass offset not finite */
	FT_FIELD_INERTIA,       /* an inertia not finite or < 0 */
} ft_chain_field;

/* Fill com[] and inertia[] for those not given explicitly: thin uniform rods,
 * com = l/2 and I = m l^2 / 12 (section IV of the paper). */
void ft_chain_default_rods(ft_chain *c);

/* Validate every field: FT_OK, or FT_EINVAL with the field in *what and
 * the offending link (0-based; -1 for n) in *link. */
ft_status ft_chain_check(const ft_chain *c, int *link, ft_chain_field *what);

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

/* t wrapped into [-pi, pi) (t - 2 pi k for the integer k that puts it
 * there, computed with fmod: exact for |t| < 2^52 pi). */
double ft_angle_wrap(double t);

/* The chain's reach: the sum of its link lengths, the outer radius of its
 * workspace. */
double ft_chain_reach(const ft_chain *c);

/* A user's joint angle in radians, reduced so that huge angles keep their
 * precision (the sum of the angles along the chain would lose it).
 * ft_deg_to_rad: deg * (pi / 180), pi the double nearest, for |deg| <= 360;
 * beyond, deg is first reduced to [-180, 180] by remainder(deg, 360), which
 * is exact.  ft_rad_reduce: rad for |rad| <= 2 pi, beyond it the angle in
 * [-pi, pi] with the same sine and cosine, from the C library's sin and cos
 * (which reduce by the true pi): within about 1e-16 of rad mod 2 pi for any
 * rad.  ft_angle_to_rad: either, by the unit. */
double ft_deg_to_rad(double deg);
double ft_rad_reduce(double rad);
double ft_angle_to_rad(double x, bool radians);

#endif
