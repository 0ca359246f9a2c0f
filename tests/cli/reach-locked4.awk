# Brute force over the three free joints of a 4-link arm (lengths L, joint
# J locked at LA degrees, joint 1 limited to [A1, B1] degrees, the others
# free): for the path point at time T (the path a polyline at constant
# speed), prints "out" when a branch and bound on the Lipschitz bound alone
# (the tip moves at most R_j |d theta_j|, R_j the links from joint j on)
# excludes every box of the free joints' ranges by 1e-9 m, "in" when
# Gauss-Newton from one of the 5 nearest points of a 16^3 grid lands on it
# (1e-12 m) with joint 1 inside its limits, else "undecided".
function tip(t,   i, a) {
	X = 0; Y = 0; a = 0
	for (i = 1; i <= 4; i++) { PX[i] = X; PY[i] = Y; a += t[i]; X += len[i] * cos(a); Y += len[i] * sin(a) }
}
/^speed/ { v = $2 }
/^point/ { n++; px[n] = $2; py[n] = $3 }
END {
	d = atan2(0, -1) / 180
	split(L, len, ",")
	for (i = 4; i >= 1; i--) R[i] = R[i + 1] + len[i]
	for (i = 2; i <= n; i++) s[i] = s[i - 1] + sqrt((px[i] - px[i - 1])^2 + (py[i] - py[i - 1])^2)
	D = T * v
	for (i = 2; i <= n && s[i] < D; i++);
	f = (D - s[i - 1]) / (s[i] - s[i - 1]); x = px[i - 1] + f * (px[i] - px[i - 1]); y = py[i - 1] + f * (py[i] - py[i - 1])
	for (j = 1; j <= 4; j++) if (j != J) fj[++nf] = j
	for (k = 1; k <= 3; k++) { lo[k] = (fj[k] == 1 ? A1 : -180) * d; hi[k] = (fj[k] == 1 ? B1 : 180) * d }
	t[J] = LA * d
	# out: every box excluded (depth first)
	top = 1; for (k = 1; k <= 3; k++) { SL[1, k] = lo[k]; SH[1, k] = hi[k] }
	out = 1
	while (top > 0) {
		for (k = 1; k <= 3; k++) { bl[k] = SL[top, k]; bh[k] = SH[top, k] }
		top--
		if (++boxes > 400000) { out = 0; break }
		m = 0; w = -1
		for (k = 1; k <= 3; k++) {
			t[fj[k]] = (bl[k] + bh[k]) / 2; e = R[fj[k]] * (bh[k] - bl[k]) / 2; m += e
			if (e > w) { w = e; cut = k }
		}
		tip(t)
		if (sqrt((X - x)^2 + (Y - y)^2) - m > 1e-9) continue
		if (w < 1e-9) { out = 0; break }
		mid = t[fj[cut]]
		top++; for (k = 1; k <= 3; k++) { SL[top, k] = bl[k]; SH[top, k] = bh[k] }; SH[top, cut] = mid
		top++; for (k = 1; k <= 3; k++) { SL[top, k] = bl[k]; SH[top, k] = bh[k] }; SL[top, cut] = mid
	}
	if (out) { print "out"; exit }
	# in: the 5 nearest grid points, then Gauss-Newton (the least-norm step)
	G = 16
	for (q = 1; q <= 5; q++) bd[q] = 1e9
	for (a = 0; a < G; a++) for (b = 0; b < G; b++) for (c = 0; c < G; c++) {
		u[1] = a; u[2] = b; u[3] = c
		for (k = 1; k <= 3; k++) t[fj[k]] = lo[k] + (u[k] + 0.5) * (hi[k] - lo[k]) / G
		tip(t); e = sqrt((X - x)^2 + (Y - y)^2)
		for (q = 1; q <= 5 && e >= bd[q]; q++);
		if (q > 5) continue
		for (r = 5; r > q; r--) { bd[r] = bd[r - 1]; for (k = 1; k <= 3; k++) bt[r, k] = bt[r - 1, k] }
		bd[q] = e; for (k = 1; k <= 3; k++) bt[q, k] = t[fj[k]]
	}
	for (q = 1; q <= 5; q++) {
		for (k = 1; k <= 3; k++) t[fj[k]] = bt[q, k]
		for (it = 0; it < 40; it++) {
			tip(t); ex = x - X; ey = y - Y
			A = 0; B = 0; C = 0
			for (k = 1; k <= 3; k++) { j = fj[k]; ux[k] = -(Y - PY[j]); uy[k] = X - PX[j]; A += ux[k]^2; B += ux[k] * uy[k]; C += uy[k]^2 }
			det = A * C - B * B
			if (det < 1e-14) break
			w0 = (C * ex - B * ey) / det; w1 = (A * ey - B * ex) / det
			for (k = 1; k <= 3; k++) t[fj[k]] += ux[k] * w0 + uy[k] * w1
		}
		tip(t)
		w1 = t[1] / d - A1; w1 -= 360 * int(w1 / 360); if (w1 < 0) w1 += 360
		if (sqrt((X - x)^2 + (Y - y)^2) < 1e-12 && (J == 1 || w1 <= B1 - A1)) { print "in"; exit }
	}
	print "undecided"
}
