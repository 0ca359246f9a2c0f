#include <stddef.h>
#include "ftanalyze/jacobian.h"

void ft_jacobian(const ft_chain *c, const double *theta, double *J)
{
	double pos[2 * FT_MAX_LINKS + 2];

	ft_chain_positions(c, theta, pos, NULL);
	ft_jacobian_from(c, pos, J);
}

void ft_jacobian_from(const ft_chain *c, const double *pos, double *J)
{
	int n = c->n;

	/* Joint j turns everything beyond it about pos[j]: d x / d theta_j is
	 * the end effector's offset from joint j turned by 90 degrees. */
	for (int j = 0; j < n; j++) {
		J[2 * j] = -(pos[2 * n + 1] - pos[2 * j + 1]);
		J[2 * j + 1] = pos[2 * n] - pos[2 * j];
	}
}
