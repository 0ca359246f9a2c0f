#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_min.h>
#include "ftanalyze/selfmotion.h"

#define PI 3.14159265358979323846

void ft_selfmotion_workspace(const ft_chain *c, double *rmin, double *rmax)
{
	double sum = 0, longest = 0;

	for (int i = 0; i < c->n; i++) {
		sum += c->length[i];
		longest = fmax(longest, c->length[i]);
	}
	*rmin = fmax(0, 2 * longest - sum);
	*rmax = sum;
}

int ft_selfmotion_intervals(const ft_chain *c, double r, ft_psi_interval out[2])
{
	double l1 = c->length[0], l2 = c->length[1], l3 = c->length[2];
	double dmin = fabs(l2 - l3), dmax = l2 + l3, a, b, rmin, rmax;

	if (c->n != 3)
		return 0;
	ft_selfmotion_workspace(c, &rmin, &rmax);
	if (!(r >= rmin) || r > rmax)
		return 0;
	if (r == 0) {           /* D = l1 whatever psi, in [dmin, dmax] since rmin = 0 */
		out[0] = (ft_psi_interval){-PI, PI, true};
		return 1;
	}
	/* D^2 = r^2 + l1^2 - 2 r l1 cos psi must lie in [dmin^2, dmax^2] */
	double chi = (r * r + l1 * l1 - dmin * dmin) / (2 * r * l1);   /* cos psi <= chi */
	double clo = (r * r + l1 * l1 - dmax * dmax) / (2 * r * l1);   /* cos psi >= clo */
	/* r is in the annulus, so some psi is allowed: at its edges, where the
	 * interval shrinks to one psi, round-off may put chi below -1, clo above
	 * 1 or a above b */
	chi = fmax(chi, -1);
	clo = fmin(clo, 1);
	a = chi >= 1 ? 0 : acos(chi);
	b = clo <= -1 ? PI : acos(clo);
	if (a > b)
		a = b = (a + b) / 2;
	if (a == 0 && b == PI) {
		out[0] = (ft_psi_interval){-PI, PI, true};
		return 1;
	}
	if (a == 0) {
		out[0] = (ft_psi_interval){-b, b, false};
		return 1;
	}
	if (b == PI) {
		out[0] = (ft_psi_interval){a, 2 * PI - a, false};
		return 1;
	}
	out[0] = (ft_psi_interval){a, b, false};
	out[1] = (ft_psi_interval){-b, -a, false};
	return 2;
}

bool ft_selfmotion_config(const ft_chain *c, double r, double psi, int sigma, double theta[3])
{
	double l1 = c->length[0], l2 = c->length[1], l3 = c->length[2];
	double px = r - l1 * cos(psi), py = -l1 * sin(psi);     /* joint 2 to end effector */
	double D2 = px * px + py * py;
	double k = (D2 - l2 * l2 - l3 * l3) / (2 * l2 * l3);

	if (k > 1 + 1e-9 || k < -1 - 1e-9)     /* round-off at the ends of an interval */
		return false;
	double t3 = sigma * acos(fmax(-1, fmin(1, k)));
	double phi2 = atan2(py, px) - atan2(l3 * sin(t3), l2 + l3 * cos(t3));
	theta[0] = psi;
	theta[1] = remainder(phi2 - psi, 2 * PI);
	theta[2] = t3;
	return true;
}

double ft_theta1(const ft_chain *c, double phi, double t2, double t3)
{
	double th[3] = {0, t2, t3}, x[2];

	ft_chain_end(c, th, x);
	return remainder(phi - atan2(x[1], x[0]), 2 * PI);
}

struct along {
	ft_eval *e;
	ft_measure_id m;
	double r;
	int sigma;
	bool failed;
};

static double measure_at(struct along *a, double psi, double theta[3])
{
	ft_result res;
	double th[3];

	if (!theta)
		theta = th;
	if (!ft_selfmotion_config(ft_eval_chain(a->e), a->r, psi, a->sigma, theta))
		return -INFINITY;
	if (ft_eval_run(a->e, theta, &res) != FT_OK) {
		a->failed = true;
		return -INFINITY;
	}
	return res.value[a->m];
}

static double neg(double psi, void *p)
{
	double f = measure_at(p, psi, NULL);
	return isfinite(f) ? -f : 1e300;
}

static int by_value(const void *pa, const void *pb)
{
	const ft_curve_max *a = pa, *b = pb;

	if (a->value != b->value)
		return a->value > b->value ? -1 : 1;
	if (a->theta[2] != b->theta[2])
		return a->theta[2] > b->theta[2] ? -1 : 1;
	return (a->theta[1] < b->theta[1]) - (a->theta[1] > b->theta[1]);
}

int ft_selfmotion_maxima(ft_eval *e, ft_measure_id m, double r, int scan,
                         ft_curve_max *out, int max)
{
	const ft_chain *c = ft_eval_chain(e);
	ft_psi_interval iv[2];
	int ni = ft_selfmotion_intervals(c, r, iv), count = 0;
	gsl_min_fminimizer *gm = gsl_min_fminimizer_alloc(gsl_min_fminimizer_goldensection);

	if (!gm)
		return -1;
	for (int k = 0; k < ni; k++) {
		for (int sigma = 1; sigma >= -1; sigma -= 2) {
			struct along a = {e, m, r, sigma, false};
			double h = (iv[k].hi - iv[k].lo) / scan, f[3], x[3];
			/* a curve that is one point (r = reach) or that maps every psi
			 * to one (theta2, theta3) (r = 0): that configuration */
			double f0 = measure_at(&a, iv[k].lo, NULL), fm = measure_at(&a, (iv[k].lo + iv[k].hi) / 2, NULL);
			if (a.failed) {
				gsl_min_fminimizer_free(gm);
				return -1;
			}
			double t0[3], tm[3];
			bool one = iv[k].hi - iv[k].lo < 1e-12;
			if (!one && ft_selfmotion_config(c, r, iv[k].lo, sigma, t0) &&
			    ft_selfmotion_config(c, r, (iv[k].lo + iv[k].hi) / 2, sigma, tm))
				one = fabs(remainder(t0[1] - tm[1], 2 * PI)) < 1e-12 && fabs(t0[2] - tm[2]) < 1e-12 &&
				      f0 == fm;
			if (one) {
				if (count < max && isfinite(f0)) {
					ft_curve_max *cm = &out[count++];
					memset(cm, 0, sizeof *cm);
					cm->value = measure_at(&a, iv[k].lo, cm->theta);
					cm->sigma = sigma;
				}
				continue;
			}
			/* closed curves: the whole circle wraps; an interval's ends join
			 * the other branch, where theta3 = 0 or pi, and are not interior */
			int n = iv[k].whole ? scan : scan + 1;
			for (int i = 0; i < n; i++) {
				for (int q = 0; q < 3; q++) {
					int j = i + q - 1;
					if (iv[k].whole)
						j = (j + scan) % scan;
					else if (j < 0 || j > scan) {
						x[q] = NAN;
						f[q] = -INFINITY;
						continue;
					}
					x[q] = iv[k].lo + h * j;
					f[q] = measure_at(&a, x[q], NULL);
				}
				if (a.failed) {
					gsl_min_fminimizer_free(gm);
					return -1;
				}
				if (!(f[1] > -INFINITY) || f[1] <= f[0] || f[1] < f[2] || count == max)
					continue;
				double lo = iv[k].lo + h * (i - 1), hi = iv[k].lo + h * (i + 1), best = x[1];
				if (!iv[k].whole) {
					lo = fmax(lo, iv[k].lo);
					hi = fmin(hi, iv[k].hi);
				}
				/* golden section needs f(mid) above both ends: at an end of
				 * the interval the maximum is the end itself */
				if (lo < x[1] && x[1] < hi && neg(x[1], &a) < neg(lo, &a) && neg(x[1], &a) < neg(hi, &a)) {
					gsl_function fn = {neg, &a};
					if (gsl_min_fminimizer_set(gm, &fn, x[1], lo, hi) == GSL_SUCCESS) {
						for (int it = 0; it < 200; it++) {
							if (gsl_min_fminimizer_iterate(gm) != GSL_SUCCESS)
								break;
							double l = gsl_min_fminimizer_x_lower(gm), u = gsl_min_fminimizer_x_upper(gm);
							if (gsl_min_test_interval(l, u, 1e-12, 0) == GSL_SUCCESS)
								break;
						}
						best = gsl_min_fminimizer_x_minimum(gm);
					}
				}
				ft_curve_max *cm = &out[count++];
				memset(cm, 0, sizeof *cm);
				cm->value = measure_at(&a, best, cm->theta);
				cm->sigma = sigma;
				ft_result res;
				ft_eval_run(e, cm->theta, &res);
				if (res.each[m])
					for (int s = 0; s < ft_eval_nsubsets(e) && cm->nties < FT_MAX_LINKS; s++)
						if (fabs(res.each[m][s]) <= cm->value + 1e-7 * fmax(cm->value, 1e-300))
							cm->ties[cm->nties++] = s;
			}
		}
	}
	gsl_min_fminimizer_free(gm);
	/* merge maxima that two branches share where they join */
	for (int i = 0; i < count; i++)
		for (int j = i + 1; j < count; j++)
			if (fabs(remainder(out[i].theta[1] - out[j].theta[1], 2 * PI)) < 1e-7 &&
			    fabs(remainder(out[i].theta[2] - out[j].theta[2], 2 * PI)) < 1e-7) {
				if (out[j].value > out[i].value)
					out[i] = out[j];
				out[j--] = out[--count];
			}
	qsort(out, (size_t)count, sizeof *out, by_value);
	return count;
}
