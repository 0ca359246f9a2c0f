#include "ftanalyze/inertia.h"

void ft_inertia(const ft_chain *c, const double *theta, double *M)
{
	double pos[2 * FT_MAX_LINKS + 2], dir[2 * FT_MAX_LINKS];

	ft_chain_positions(c, theta, pos, dir);
	ft_inertia_from(c, pos, dir, M);
}

void ft_inertia_from(const ft_chain *c, const double *pos, const double *dir, double *M)
{
	double cx[FT_MAX_LINKS], cy[FT_MAX_LINKS];
	int n = c->n;

	for (int i = 0; i < n; i++) {
		cx[i] = pos[2 * i] + c->com[i] * dir[2 * i];
		cy[i] = pos[2 * i + 1] + c->com[i] * dir[2 * i + 1];
	}
	/* Joint j moves link i >= j's centre of mass with velocity
	 * perp(c_i - p_j) per unit rate and turns it at unit rate, so
	 *   M_jk = sum_{i >= max(j,k)} m_i (c_i - p_j).(c_i - p_k) + I_i. */
	for (int j = 0; j < n; j++) {
		for (int k = j; k < n; k++) {
			double s = 0;
			for (int i = k; i < n; i++) {
				double dxj = cx[i] - pos[2 * j], dyj = cy[i] - pos[2 * j + 1];
				double dxk = cx[i] - pos[2 * k], dyk = cy[i] - pos[2 * k + 1];
				s += c->mass[i] * (dxj * dxk + dyj * dyk) + c->inertia[i];
			}
			M[j + n * k] = M[k + n * j] = s;
		}
	}
}
