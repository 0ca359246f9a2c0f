#include <stdio.h>
#include <math.h>
#include <string.h>
#include "ftanalyze/failure.h"

void ft_lock_joint(const ft_chain *c, const double *theta, int j, ft_locked *out)
{
	double pos[2 * FT_MAX_LINKS + 2], abs_[FT_MAX_LINKS];
	int n = c->n, m = 0;

	ft_chain_positions(c, theta, pos, NULL);
	memset(out, 0, sizeof *out);
	/* the reduced chain's links as (from-joint, to-joint) position pairs */
	int from[FT_MAX_LINKS], to[FT_MAX_LINKS];
	if (j == 0) {
		for (int i = 1; i < n; i++, m++) {
			from[m] = i;
			to[m] = i + 1;
		}
		out->cx = pos[2];
		out->cy = pos[3];
	} else {
		for (int i = 0; i < n; i++) {
			if (i == j - 1) {               /* links j-1 and j (0-based) merge */
				from[m] = i;
				to[m] = i + 2;
				out->reduced.mass[m] = c->mass[i] + c->mass[i + 1];
				m++;
				i++;
				continue;
			}
			from[m] = i;
			to[m] = i + 1;
			out->reduced.mass[m] = c->mass[i];
			m++;
		}
	}
	out->reduced.n = m;
	snprintf(out->reduced.name, sizeof out->reduced.name, "%.40s-locked%d", c->name, j + 1);
	double sum = 0, longest = 0;
	for (int i = 0; i < m; i++) {
		double dx = pos[2 * to[i]] - pos[2 * from[i]], dy = pos[2 * to[i] + 1] - pos[2 * from[i] + 1];
		out->reduced.length[i] = hypot(dx, dy);
		if (j == 0)
			out->reduced.mass[i] = c->mass[i + 1];
		abs_[i] = atan2(dy, dx);
		out->theta[i] = i ? remainder(abs_[i] - abs_[i - 1], 2 * 3.14159265358979323846) : abs_[i];
		sum += out->reduced.length[i];
		longest = fmax(longest, out->reduced.length[i]);
	}
	ft_chain_default_rods(&out->reduced);
	out->rmax = sum;
	out->rmin = fmax(0, 2 * longest - sum);
}

int ft_locked_reaches(const ft_locked *l, double x, double y)
{
	double r = hypot(x - l->cx, y - l->cy);

	return r >= l->rmin - 1e-12 && r <= l->rmax + 1e-12;
}
