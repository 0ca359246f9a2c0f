#include <math.h>
#include "ftanalyze/angle.h"

#define PI FT_PI

double ft_angle_from_deg(double deg)
{
	if (fabs(deg) > 360)
		deg = remainder(deg, 360);      /* exact */
	return deg * (PI / 180);
}

double ft_angle_reduce(double rad)
{
	if (fabs(rad) > 2 * PI)
		rad = atan2(sin(rad), cos(rad));
	return rad;
}

double ft_angle_to_rad(double x, bool radians)
{
	return radians ? ft_angle_reduce(x) : ft_angle_from_deg(x);
}

double ft_angle_wrap(double t)
{
	t = fmod(t + PI, 2 * PI);
	return (t < 0 ? t + 2 * PI : t) - PI;
}

bool ft_torus_near(int d, const double *a, const double *b, double r)
{
	double s = 0, past = r * r * (1 + 1e-9);

	for (int i = 0; i < d && s <= past; i++) {
		double t = fabs(a[i] - b[i]);
		if (t > PI)
			t = 2 * PI - t;
		s += t * t;
	}
	return sqrt(s) < r;
}
