# Section VI's statements on a path, recomputed here apart from
# scripts/make-spiral.py's scoring and from ftanalyze's own numbers where
# they can be: |theta-dot| by finite differences of the simulated angles
# (not the qdot column), the locked arms' annuli from the configurations at
# t = 75 (chords between the free joints, as in failure.sh) and the rest of
# the path sampled from the path file's waypoints and speed (not failure's
# unreachable and outside columns).  Prints "name yes|no number" per statement.
#   awk -f spiral-verdicts.awk PATH PINV-SIM INVERSE-SIM FAILURE
# (the simulate tables with --dt 0.05 -P 17, the failure output -P 17).
function wrap(a) { while (a > 180) a -= 360; while (a <= -180) a += 360; return a }
function abs(x) { return x < 0 ? -x : x }
# |theta-dot| (rad/s) at row i of method m: central differences inside a
# segment, second-order one-sided at its ends
function rate(m, i, d, j, k, s, h) {
	if (S[m, i - 1] == S[m, i] && S[m, i + 1] == S[m, i] && T[m, i - 1] < T[m, i] && T[m, i] < T[m, i + 1]) {
		h = T[m, i + 1] - T[m, i - 1]; s = 0
		for (j = 1; j <= 3; j++) { d = A[m, i + 1, j] - A[m, i - 1, j]; s += d * d }
		return sqrt(s) / h * DEG
	}
	k = (S[m, i + 1] == S[m, i] && T[m, i + 1] > T[m, i]) ? 1 : -1
	h = abs(T[m, i + k] - T[m, i]); s = 0
	for (j = 1; j <= 3; j++) { d = (-3 * A[m, i, j] + 4 * A[m, i + k, j] - A[m, i + 2 * k, j]) / 2; s += d * d }
	return sqrt(s) / h * DEG
}
# an angle of method m moving more than 10 degrees next to row i
function big(m, i, j) { for (j = 1; j <= 3; j++) if (abs(A[m, i + 1, j] - A[m, i, j]) > 10 || (i > 1 && abs(A[m, i, j] - A[m, i - 1, j]) > 10)) return 1; return 0 }
# the row of method m at corner time t on segment g
function row(m, t, g, i) { for (i = 1; i <= N[m]; i++) if (abs(T[m, i] - t) < 1e-9 && S[m, i] == g) return i; return 0 }
function jump(m, t, g, a, b) { a = rate(m, row(m, t, g)); b = rate(m, row(m, t, g + 1)); return abs(b - a) / (a > b ? a : b) }
# U: both ends of segment g 1.2 times its lowest |theta-dot| or more, the lowest inside
function ushape(m, g, i, lo, il, first, last, q) {
	lo = -1
	for (i = 1; i <= N[m]; i++) if (S[m, i] == g) {
		q = rate(m, i); if (!first) first = i; last = i
		if (lo < 0 || q < lo) { lo = q; il = i } }
	U = (rate(m, first) < rate(m, last) ? rate(m, first) : rate(m, last)) / lo
	return il != first && il != last && U > 1.2
}
# the point of the path at time t
function at(t, i, u) {
	for (i = 1; i < np && tk[i + 1] < t; i++) ;
	u = (t - tk[i]) / (tk[i + 1] - tk[i]); PX = px[i] + u * (px[i + 1] - px[i]); PY = py[i] + u * (py[i + 1] - py[i])
}
# the annulus of method m with joint j locked (lengths 1): base, r_min, r_max
function annulus(m, j, a, k, x, y, nx, c, lo, hi, f0) {
	a = 0; x[1] = 0; y[1] = 0
	for (k = 1; k <= 3; k++) { a += C[m, k] * DEG; x[k + 1] = x[k] + cos(a); y[k + 1] = y[k] + sin(a) }
	f0 = 0; lo = 0; hi = 0
	for (k = 1; k <= 3; k++) {
		if (k == j) continue
		if (!f0) f0 = k
		for (nx = k + 1; nx <= 3 && nx == j; nx++) ;
		c = sqrt((x[nx] - x[k])^2 + (y[nx] - y[k])^2)
		lo = lo - c > c - hi ? lo - c : c - hi; if (lo < 0) lo = 0; hi += c
	}
	BX = x[f0]; BY = y[f0]; RLO = lo; RHI = hi
}
# outside fraction of the rest of the path (after t = 75) for method m,
# joint j; FIRST the first time outside, ATEND 1 when all after it is out too
function outside(m, j, n, i, t, d, out, k) {
	annulus(m, j); n = 4000; out = 0; FIRST = -1; ATEND = 1
	for (i = 1; i <= n; i++) {
		t = 75 + (tk[np] - 75) * i / n; at(t); d = sqrt((PX - BX)^2 + (PY - BY)^2)
		k = d < RLO - 1e-9 || d > RHI + 1e-9
		if (k) { out++; if (FIRST < 0) FIRST = t } else if (FIRST >= 0) ATEND = 0
	}
	return out / n
}
BEGIN { DEG = atan2(0, -1) / 180; f = 0 }
FNR == 1 { f++ }
f == 1 && $1 == "speed" { v = $2 }
f == 1 && $1 == "point" { np++; px[np] = $2; py[np] = $3; tk[np] = np == 1 ? 0 : tk[np - 1] + sqrt(($2 - px[np - 1])^2 + ($3 - py[np - 1])^2) / v }
(f == 2 || f == 3) && !/^#/ { m = f - 1; i = ++N[m]; T[m, i] = $1; S[m, i] = $2; X[m, i] = $3; Y[m, i] = $4
	for (j = 1; j <= 3; j++) A[m, i, j] = $(6 + j) }
f == 4 && /^# (pinv|inverse) at t = 75:/ { m = $2 == "pinv" ? 1 : 2; for (j = 1; j <= 3; j++) C[m, j] = $(8 + j) }
END {
	for (g = 1; g <= 3; g++) {
		a = ushape(1, g); ua = U; b = ushape(2, g); ub = U
		printf "U-%d %s %.4f\n", g, (a && b) ? "yes" : "no", (ua < ub) ? ua : ub }
	for (c = 20; c <= 40; c += 20) {
		g = c / 20; a = jump(1, c, g); b = jump(2, c, g); if (b > a) a = b
		printf "no-jump-%d %s %.4f\n", c, (a < 0.2) ? "yes" : "no", a }
	# the segment ending at t = 95: the second last
	a = jump(1, 95, np - 2); b = jump(2, 95, np - 2); if (b < a) a = b
	printf "jump-95 %s %.4f\n", (a > 0.3) ? "yes" : "no", a
	# rows where an angle moves more than 10 degrees in a step are where the
	# kfm inverse jumps between branches (the path crossing r = 1), which
	# simulate's qdot, differences along x'_d, does not see: left out
	for (i = 1; i <= N[1]; i++) {
		if (big(2, i)) { skipped++; continue }
		if (T[1, i] < 47.5) { s1 += rate(1, i); s2 += rate(2, i) } else { s3 += rate(1, i); s4 += rate(2, i) } }
	printf "first-half %s %.4f\n", (s2 / s1 > 0.8 && s2 / s1 < 1.25) ? "yes" : "no", s2 / s1
	printf "second-half %s %.4f\n", (s4 / s3 < 1) ? "yes" : "no", s4 / s3
	printf "jumps %d\n", skipped
	for (i = 1; i <= N[2]; i++) if (abs(T[2, i] - 75) < 1e-9) break
	printf "optimum-75 %s %.6f\n", (X[2, i]^2 + (Y[2, i] - 1)^2 < 1e-18 && abs(A[2, i, 2] - 60) < 1e-6 && abs(A[2, i, 3] - 120) < 1e-6) ? "yes" : "no", A[2, i, 3]
	printf "pinv-folded %s %.4f\n", (abs(wrap(C[1, 3])) > 150) ? "yes" : "no", abs(wrap(C[1, 3]))
	p = outside(1, 1); q = outside(2, 1)
	printf "joint-1 %s %.4f\n", (q == 0 && p > 0) ? "yes" : "no", p
	p = outside(1, 2); pe = ATEND; pf = FIRST; q = outside(2, 2); qe = ATEND
	printf "joint-2 %s %.4f\n", (p > 0 && q > p && pe && qe && pf > 95) ? "yes" : "no", q - p
	p = outside(1, 3); pf = FIRST; q = outside(2, 3)
	printf "joint-3 %s %.4f\n", (q == 0 && p > 0 && pf - 75 < 0.5) ? "yes" : "no", pf - 75
}
