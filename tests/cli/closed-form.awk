# Closed-form km and kfm of the unit 3-link arm, from the vectors r_i from
# joint i to the end effector (theta1 = 0 without loss of generality):
#   J J^T = sum r_i r_i^T,  km^2 = (T - sqrt(T^2 - 4 D)) / 2 with
#   T = sum |r_i|^2 and D = sum_{i<j} cross(r_i, r_j)^2 (Cauchy-Binet);
#   each failure keeps two r's: the same formula on the pair.
# Reads the tool's output (theta1 theta2 theta3 km dm kfm dfm) and prints
# every line where a column differs by more than 1e-9.
function sv2(T, D,   d) { d = T * T - 4 * D; if (d < 0) d = 0; return sqrt(2 * D / (T + sqrt(d) + 1e-300)) }
function cross(i, j) { return X[i] * Y[j] - Y[i] * X[j] }
/^#/ || NF == 0 { next }
{
	pi = atan2(0, -1); t2 = $2 * pi / 180; t3 = $3 * pi / 180
	X[3] = cos(t2 + t3); Y[3] = sin(t2 + t3)
	X[2] = cos(t2) + X[3]; Y[2] = sin(t2) + Y[3]
	X[1] = 1 + X[2]; Y[1] = Y[2]
	for (i = 1; i <= 3; i++) N[i] = X[i] * X[i] + Y[i] * Y[i]
	km = sv2(N[1] + N[2] + N[3], cross(1, 2)^2 + cross(1, 3)^2 + cross(2, 3)^2)
	k1 = sv2(N[2] + N[3], cross(2, 3)^2)
	k2 = sv2(N[1] + N[3], cross(1, 3)^2)
	k3 = sv2(N[1] + N[2], cross(1, 2)^2)
	kfm = k1; if (k2 < kfm) kfm = k2; if (k3 < kfm) kfm = k3
	if ((km - $4)^2 > 1e-18 || (kfm - $6)^2 > 1e-18) {
		printf "line %d: km %s (closed form %.12g), kfm %s (closed form %.12g)\n", NR, $4, km, $6, kfm
		bad = 1
	}
	n++
}
END { if (n == 0) { print "no data"; exit 1 } exit bad }
