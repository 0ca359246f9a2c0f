#include <stddef.h>
#include <math.h>
#include "ftanalyze/chain.h"

#define PI FT_PI

void ft_chain_default_rods(ft_chain *c)
{
	for (int i = 0; i < c->n; i++) {
		if (!c->com_given)
			c->com[i] = c->length[i] / 2;
		if (!c->inertia_given)
			c->inertia[i] = c->mass[i] * c->length[i] * c->length[i] / 12;
	}
}

ft_status ft_chain_check(const ft_chain *c, int *link, ft_chain_field *what)
{
	*link = -1;
	*what = FT_FIELD_N;
	if (c->n < FT_MIN_LINKS || c->n > FT_MAX_LINKS)
		return FT_EINVAL;
	for (int i = 0; i < c->n; i++) {
		*link = i;
		if (!isfinite(c->length[i]) || c->length[i] <= 0)
			return *what = FT_FIELD_LENGTH, FT_EINVAL;
		if (!isfinite(c->mass[i]) || c->mass[i] < 0)
			return *what = FT_FIELD_MASS, FT_EINVAL;
		if (!isfinite(c->com[i]))
			return *what = FT_FIELD_COM, FT_EINVAL;
		if (!isfinite(c->inertia[i]) || c->inertia[i] < 0)
			return *what = FT_FIELD_INERTIA, FT_EINVAL;
		if (c->limited[i] && !(c->lo[i] >= -2 * FT_PI && c->hi[i] <= 2 * FT_PI && c->lo[i] < c->hi[i] &&
		                       c->hi[i] - c->lo[i] < 2 * FT_PI))
			return *what = FT_FIELD_LIMIT, FT_EINVAL;
		if (c->pfail_given && !(c->pfail[i] >= 0 && c->pfail[i] <= 1))
			return *what = FT_FIELD_PFAIL, FT_EINVAL;
	}
	*link = -1;
	return FT_OK;
}

bool ft_chain_limited(const ft_chain *c)
{
	for (int i = 0; i < c->n; i++)
		if (c->limited[i])
			return true;
	return false;
}

bool ft_chain_joint_within(const ft_chain *c, int j, double theta)
{
	if (!c->limited[j])
		return true;
	if (!isfinite(theta))
		return false;
	/* theta's representative in [lo, lo + 2 pi) */
	double w = fmod(theta - c->lo[j], 2 * FT_PI);
	if (w < 0)
		w += 2 * FT_PI;
	return c->lo[j] + w <= c->hi[j];
}

int ft_chain_outside(const ft_chain *c, const double *theta)
{
	for (int i = 0; i < c->n; i++)
		if (!ft_chain_joint_within(c, i, theta[i]))
			return i;
	return -1;
}

int ft_chain_last_massive(const ft_chain *c)
{
	for (int i = c->n - 1; i >= 0; i--)
		if (c->mass[i] > 0 || c->inertia[i] > 0)
			return i;
	return -1;
}

void ft_chain_positions(const ft_chain *c, const double *theta, double *pos, double *dir)
{
	double a = 0, x = 0, y = 0;

	pos[0] = pos[1] = 0;
	for (int i = 0; i < c->n; i++) {
		double ca, sa;
		a += theta[i];
		ca = cos(a);
		sa = sin(a);
		x += c->length[i] * ca;
		y += c->length[i] * sa;
		pos[2 * i + 2] = x;
		pos[2 * i + 3] = y;
		if (dir) {
			dir[2 * i] = ca;
			dir[2 * i + 1] = sa;
		}
	}
}

void ft_chain_end(const ft_chain *c, const double *theta, double x[2])
{
	double pos[2 * FT_MAX_LINKS + 2];

	ft_chain_positions(c, theta, pos, NULL);
	x[0] = pos[2 * c->n];
	x[1] = pos[2 * c->n + 1];
}


double ft_chain_reach(const ft_chain *c)
{
	double r = 0;

	for (int i = 0; i < c->n; i++)
		r += c->length[i];
	return r;
}
