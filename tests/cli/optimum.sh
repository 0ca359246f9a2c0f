# ftanalyze optimum: the numbers against derived values and symmetries, the
# files it writes, and its bad input.
. "$(dirname "$0")/lib.sh"
P="ftanalyze:"
no_input

# the isotropic optimum, derived in tests/unit/test_measure.c
"$FT" optimum -m km -P 17 --no-header >"$tmp/km"
awk '{ exit !(($2 - sqrt(1.5))^2 < 1e-28 && ($4 - 60)^2 < 1e-16 && ($5 - 120)^2 < 1e-16 && $8 == "yes") }' "$tmp/km"
check "km's global maximum: sqrt(3/2) at (60, 120), its mirror an equal maximum ('yes': its rank is not printed)" test $? -eq 0
"$FT" optimum -P 17 --no-header >"$tmp/kfm"
awk '{ exit !(($2 - sqrt(0.5))^2 < 1e-30 && ($4 - 60)^2 < 1e-10 && $7 == "1/2/3" && $9 == 2) }' "$tmp/kfm"
check "kfm's global maximum: sqrt(1/2) at (60, 120), all three failures tied, in region 2" test $? -eq 0

# --local: every maximum, each with its mirror image at the same value
"$FT" optimum --local -P 17 --no-header >"$tmp/loc"
check "kfm has 12 local maxima, one per region" test "$(wc -l <"$tmp/loc")" -eq 12
awk '{ v[$1] = $2; m[$1] = $8; t2[$1] = $4; t3[$1] = $5; reg[$9]++ }
	END { for (r in v) { q = m[r]; if (m[q] != r || (v[q] - v[r])^2 > 1e-26 * v[r]^2 ||
	                     (t2[q] + t2[r])^2 > 1e-8 || (t3[q] + t3[r])^2 > 1e-8) exit 1 }
	      n = 0; for (g in reg) { n++; if (reg[g] != 1) exit 1 } exit n != 12 }' "$tmp/loc"
check "mirror pairs at (-theta2, -theta3) with equal values, one maximum in each of 12 regions" test $? -eq 0
awk '{ print $2 }' "$tmp/loc" >"$tmp/v"
awk 'NR > 1 && $1 > p + 1e-12 * p { bad = 1 } { p = $1 } END { exit bad }' "$tmp/v"
check "--local is sorted best first (values within 1e-12 count as tied)" test $? -eq 0
"$FT" optimum -m kfm --radians -P 17 --no-header | awk '{ exit !(($4 - atan2(0, -1) / 3)^2 < 1e-14) }'
check "--radians: theta2 = pi/3" test $? -eq 0

# every maximum is at least every measure value of a 0.5-degree sweep (km's
# and kfm's optimum from above)
"$FT" optimum -m dm -P 17 --no-header >"$tmp/dm"
"$FT" optimum -m dfm -P 17 --no-header >"$tmp/dfm"
for m in km dm kfm dfm; do
	best=$("$FT" sweep -m $m -s 0.5 -P 17 --no-header | awk 'NF && $3 > b { b = $3 } END { printf "%.17g", b }')
	awk -v b="$best" '{ exit !($2 >= b - 1e-13) }' "$tmp/$m"
	check "$m: the optimum beats every point of a 0.5-degree sweep" test $? -eq 0
done

# a 4-link arm: the optimum beats 20000 random configurations, mirror pairs hold
R4="--lengths 1,0.8,0.6,0.4 --masses 1,1,1,1"
"$FT" $R4 optimum -m kfm --local -P 17 --no-header >"$tmp/o4"
awk 'BEGIN { srand(5); for (i = 0; i < 20000; i++) printf "0 %.6f %.6f %.6f\n", 360*rand()-180, 360*rand()-180, 360*rand()-180 }' |
	"$FT" $R4 measure -m kfm -P 17 --no-header | awk '$5 > b { b = $5 } END { printf "%.17g\n", b }' >"$tmp/b4"
awk -v b="$(cat "$tmp/b4")" 'NR == 1 { exit !($2 >= b - 1e-13 && $9 == 2) }' "$tmp/o4"
check "4 links: the global kfm maximum beats 20000 random configurations and has its mirror ranked 2" test $? -eq 0

# --draw: the arm, links of the robot's lengths, ending where the angles say
"$FT" --lengths 1,0.8,0.5 --masses 1,1,1 optimum -m km --draw "$tmp/arm" -P 17 --no-header >"$tmp/o"
awk 'NR == FNR { t2 = $4 * atan2(0, -1) / 180; t3 = $5 * atan2(0, -1) / 180; next }
	/^#/ || !NF { next }
	{ x[n] = $1; y[n] = $2; n++ }
	END { if (n != 4 || x[0] != 0 || y[0] != 0) exit 1
	      L[1] = 1; L[2] = 0.8; L[3] = 0.5
	      for (i = 1; i < 4; i++) if (((x[i] - x[i-1])^2 + (y[i] - y[i-1])^2 - L[i]^2)^2 > 1e-26) exit 1
	      ex = 1 + 0.8 * cos(t2) + 0.5 * cos(t2 + t3); ey = 0.8 * sin(t2) + 0.5 * sin(t2 + t3)
	      exit ((x[3] - ex)^2 + (y[3] - ey)^2 > 1e-24) }' "$tmp/o" "$tmp/arm"
check "--draw: joint positions with the links' lengths and the end effector by the closed form" test $? -eq 0

# bad input
fails 2 "$P --measure: one measure at a time ('km,kfm')" "two measures" "$FT" optimum -m km,kfm
fails 2 "$P --measures: unknown measure 'xx' (km, dm, kfm, dfm, manip, dmanip, cond, dcond, kdet, rfm, sfm, sdfm, ekfm, edfm, erfm, esfm, esdfm or all)" \
	"unknown measure" "$FT" optimum -m xx
fails 2 "$P --scan: 3 is out of range [4, 100000]" "too coarse a scan" "$FT" optimum --scan 3
fails 2 "$P --scan: 100000 points per angle over 2 angles is 1e+10 grid points; the limit is 2e8" \
	"too fine a scan" "$FT" optimum --scan 100000
fails 2 "$P optimum: unexpected argument 'x'" "an argument" "$FT" optimum x
fails 2 "$P kfm needs a redundant arm of 3 or more joints; this robot has 2 (--measures km,dm,manip,dmanip,cond,dcond work)" \
	"kfm of a 2-link arm" "$FT" --lengths 1,1 --masses 1,1 optimum

# optima on a self-motion manifold: --point and --radius
"$FT" optimum --point 0,1 -P 17 --no-header >"$tmp/pt"
awk '{ exit !(($2 - sqrt(0.5))^2 < 1e-28 && ($3 - 30)^2 < 1e-16 && ($4 - 60)^2 < 1e-16 && ($5 - 120)^2 < 1e-16 && $7 == "1/2/3") }' "$tmp/pt"
check "--point 0,1: the isotropic optimum of section IV, (30, 60, 120), sqrt(1/2), all three tied" test $? -eq 0
bad=0
for m in km kfm dm dfm; do
	for r in 0.3 1.1 2.2; do
		"$FT" optimum --radius $r -m $m -P 17 --no-header >"$tmp/or"
		"$FT" inverse --radii $r -m $m -P 17 --no-header >"$tmp/ir"
		paste -d' ' "$tmp/or" "$tmp/ir" | awk '{ d2 = ($4 < 0 ? -$4 : $4) - ($11 < 0 ? -$11 : $11); d3 = ($5 < 0 ? -$5 : $5) - ($12 < 0 ? -$12 : $12)
			exit !(($2 - $13)^2 <= (1e-9 * $13)^2 && d2 * d2 < 1e-6 && d3 * d3 < 1e-6) }' || bad=1
	done
done
check "3 links: --radius R is inverse's maximum at R (value to 1e-9, angles up to the mirror), four measures, three radii" test $bad -eq 0
A4="--lengths 0.4,0.3,0.2,0.1 --masses 4,3,2,1"
"$FT" $A4 optimum --point 0.5,0.3 --local -P 17 --no-header >"$tmp/p4"
awk '{ pi = atan2(0, -1); a = $3 * pi / 180; b = a + $4 * pi / 180; c = b + $5 * pi / 180; d = c + $6 * pi / 180
	x = 0.4 * cos(a) + 0.3 * cos(b) + 0.2 * cos(c) + 0.1 * cos(d); y = 0.4 * sin(a) + 0.3 * sin(b) + 0.2 * sin(c) + 0.1 * sin(d)
	if ((x - 0.5)^2 + (y - 0.3)^2 > 1e-24) bad = 1; n++ } END { exit bad || n < 2 }' "$tmp/p4"
check "4 links, --point: every maximum puts the end effector at (0.5, 0.3) to 1e-12 (forward kinematics in awk)" test $? -eq 0
awk '{ v[$1] = $2; t1[$1] = $3; t2[$1] = $4; m[$1] = $9 } END {
	phi = atan2(0.3, 0.5) * 180 / atan2(0, -1)
	for (q in v) { p = m[q]; if (!(p in v)) exit 1; d = t1[p] - (2 * phi - t1[q]); d -= 360 * int(d / 360)
		if (d > 180) d -= 360; if (d < -180) d += 360
		if ((v[p] - v[q])^2 > (1e-7 * v[q])^2 || d * d > 1e-6 || (t2[p] + t2[q])^2 > 1e-6) exit 1 } }' "$tmp/p4"
check "4 links, --point --local: mirror images (2 phi - theta1, -theta2, ..) paired, equal values" test $? -eq 0
grid=$("$FT" $A4 selfmotion --radius 0.58309518948453 -m kfm --feasible-only --step 1 -P 17 --no-header |
	awk '!/^#/ && NF && $NF > m { m = $NF } END { printf "%.17g", m }')
awk -v g="$grid" 'NR == 1 { exit !($2 >= g - 1e-12) }' "$tmp/p4"
check "4 links, --point: the optimum beats every point of a 1-degree grid of the manifold (selfmotion)" test $? -eq 0
fails 2 "$P --point: the end effector at 1.4142135623730951 m from the base is out of the workspace of this arm (radii 0 to 0.9999999999999999)" \
	"--point out of reach" "$FT" $A4 optimum --point 1,1
fails 2 "$P --radius: '-1' is not a distance (a finite number, at least 0)" "--radius negative" "$FT" optimum --radius -1
fails 2 "$P --point: --scan is for the c-space grid; on a manifold the search is set by --starts" \
	"--point with --scan" "$FT" optimum --point 0,1 --scan 100
fails 2 "$P --radius: a robot of 2 links has no redundancy: its configurations at a point are two elbows, not a manifold to optimize over" \
	"--radius on a 2-link arm" "$FT" --lengths 1,1 --masses 1,1 optimum -m km --radius 1

# beyond 4 links: the Sobol multistart (ftanalyze(1), optimum)
R6="--lengths 1,0.9,0.8,0.7,0.6,0.5 --masses 1,1,1,1,1,1"
"$FT" $R6 optimum -m kfm -P 17 >"$tmp/o6"
grep -q '^# maxima of kfm: 32768 Sobol starts over theta2\.\.theta6, [0-9]* refined by Nelder-Mead and epsilon-steepest ascent, [0-9]* of them to the end, [1-9][0-9]* of those reaching the best value (within 1e-9 relative), [0-9]* true local maxima' "$tmp/o6"
check "6 links: the header names the multistart, its starts and how many refinements reached the best value" test $? -eq 0
awk 'BEGIN { srand(7); for (i = 0; i < 20000; i++) { printf "0"; for (j = 0; j < 5; j++) printf " %.6f", 360 * rand() - 180; printf "\n" } }' |
	"$FT" $R6 measure -m kfm -P 17 --no-header | awk '$7 > b { b = $7 } END { printf "%.17g\n", b }' >"$tmp/b6"
awk -v b="$(cat "$tmp/b6")" '!/^#/ { exit !($2 >= b - 1e-13) }' "$tmp/o6"
check "6 links: the global kfm maximum beats 20000 random configurations" test $? -eq 0
# the mirror column without --local: never a rank (that row is not printed)
bad=0
for args in "optimum" "optimum -m km" "$R4 optimum -m dfm" "$R6 optimum -m km"; do
	# shellcheck disable=SC2086
	"$FT" $args --no-header | awk '{ m = $(NF - 1); exit !(m == "yes" || m == "self" || m == "-") }' || bad=1
done
check "without --local the mirror column is yes, self or -, never the rank of an unprinted row" test $bad -eq 0
"$FT" $R6 optimum -m kfm --local --starts 4096 -P 17 --no-header >"$tmp/l6"
awk '{ v[$1] = $2; m[$1] = $(NF - 1) } END { for (r in v) { q = m[r]; if (q == "self") continue
	if (!(q in v) || m[q] != r || (v[q] - v[r])^2 > 1e-24 * v[r]^2) exit 1 } exit NR < 2 }' "$tmp/l6"
check "6 links --local: every mirror names a printed rank, whose mirror is the first, at the same value" test $? -eq 0
"$FT" $R6 optimum -m kfm --local --starts 4096 -P 17 --no-header --threads 1 >"$tmp/t1"
cmp -s "$tmp/t1" "$tmp/l6"
check "--threads 1 and the default threads print the same maxima" test $? -eq 0
fails 2 "$P --scan and --starts: one search at a time (the grid or the multistart)" "--scan with --starts" \
	"$FT" optimum --scan 100 --starts 100
fails 2 "$P --threads: 0 is out of range [1, 64]" "no threads" "$FT" optimum --threads 0

# joint limits: theta2 in [0, 60], theta3 in [-90, 90] degrees.  The best is
# (sqrt 5 - 1) / 2 at theta3 = 90 (locking joint 1 leaves links 2, 3 at a
# right angle: the matrix [1 0; 1 1]), a maximum on the bound 3+
L="--limits -,0:60,-90:90"
"$FT" $L optimum -P 17 --scan 40 --local >"$tmp/limh"
grep -v '^#' "$tmp/limh" >"$tmp/liml"
awk 'NR == 1 { exit !(($2 - (sqrt(5) - 1) / 2)^2 < 1e-26 && $5 == 90 && $NF == "3+") }' "$tmp/liml"
check "limits: the best kfm (sqrt 5 - 1)/2 at theta3 = 90, on joint 3's upper bound" test $? -eq 0
# every row inside the limits; its r (column 6) the forward kinematics of the angles
awk 'function rad(a) { return a * atan2(0, -1) / 180 }
	{ if ($4 < 0 || $4 > 60 || $5 < -90 || $5 > 90) exit 1
	  p1 = rad($3); p2 = p1 + rad($4); p3 = p2 + rad($5)
	  x = cos(p1) + cos(p2) + cos(p3); y = sin(p1) + sin(p2) + sin(p3)
	  if ((sqrt(x * x + y * y) - $6)^2 > 1e-20) exit 1 }
	END { exit NR < 2 }' "$tmp/liml"
check "limits --local: every maximum inside the limits, r its forward kinematics" test $? -eq 0
awk '$NF != "-" && $NF !~ /^[23][-+](\/[23][-+])?$/ { exit 1 }
	$NF ~ /2-/ && $4^2 > 1e-26 { exit 1 } $NF ~ /2\+/ && ($4 - 60)^2 > 1e-26 { exit 1 }
	$NF ~ /3-/ && ($5 + 90)^2 > 1e-26 { exit 1 }' "$tmp/liml"
check "limits --local: the bound column names the joints at a bound, there (to the degrees' round-off)" test $? -eq 0
"$FT" --limits 10:30,-,- optimum -P 17 --scan 60 --no-header | awk '{ exit !(($3 - 20)^2 < 1e-26 && ($2 - sqrt(0.5))^2 < 1e-30) }'
check "theta1 limited to [10, 30]: reported at 20, the unconstrained optimum otherwise" test $? -eq 0
"$FT" --limits -,0:90,90:150 optimum -P 17 --no-header >"$tmp/wide"
# the optimum without limits, above: the same but for its mirror (outside the limits: -)
cut -d' ' -f1-7,9 "$tmp/wide" >"$tmp/w7"
cut -d' ' -f1-7,9 "$tmp/kfm" | cmp -s - "$tmp/w7" && awk '{ exit !($8 == "-" && $NF == "-") }' "$tmp/wide"
check "limits around the unconstrained optimum: the same maximum, digit for digit, its mirror outside them (-)" test $? -eq 0
grep -q '^# joint limits in force: only maxima inside them' "$tmp/limh"
check "limits: the header says the maxima are inside them" test $? -eq 0

# limits on a manifold: 4 unit links, the end effector at (2, 0): every
# maximum inside the limits and at the point (awk's forward kinematics);
# none inside: a message, status 1
L4="--lengths 1,1,1,1 --masses 1,1,1,1 --limits -,0:60,-90:90,-45:45"
"$FT" $L4 optimum --radius 2 --local -P 17 --no-header >"$tmp/ml"
awk 'function rad(a) { return a * atan2(0, -1) / 180 }
	{ e = 1e-12
	  if ($4 < -e || $4 > 60 + e || $5 < -90 - e || $5 > 90 + e || $6 < -45 - e || $6 > 45 + e) exit 1
	  p = 0; x = 0; y = 0
	  for (i = 3; i <= 6; i++) { p += rad($i); x += cos(p); y += sin(p) }
	  if ((x - 2)^2 + y^2 > 1e-20) exit 1 }
	END { exit NR < 1 }' "$tmp/ml"
check "limits with --radius: every maximum inside them, the end effector at (2, 0)" test $? -eq 0
fails 1 "$P --radius: no configuration inside the joint limits on the manifold: none of 8192 starts on it, both elbows, is inside them" \
	"limits that no configuration at the radius meets" \
	"$FT" --lengths 1,1,1,1 --masses 1,1,1,1 --limits 0:10,0:10,0:10,0:10 optimum --radius 2

# rfm's maximum meets its bound: sqrt(1/3) for the paper's arm, with
# every joint tied; for the regular 4-link arm (tests/cli/measure.sh)
# sqrt(1/8) with two locked, below the bound sqrt(1/6)
"$FT" optimum -m rfm -S 24 --no-header >"$tmp/o" 2>&1
check "optimum -m rfm: sqrt(1/3), all three joints tied" \
	awk '{ if (($2 - sqrt(1/3))^2 > 1e-24 || $7 != "1/2/3") exit 1; n++ } END { exit n != 1 }' "$tmp/o"
L=0.76536686473017954
"$FT" --lengths $L,$L,$L,1 --masses 1,1,1,1 optimum -m rfm -k 2 -S 24 --no-header >"$tmp/o" 2>&1
check "4 links, two locked: sqrt(1/8)" awk '{ if (($2 - sqrt(0.125))^2 > 1e-20) exit 1; n++ } END { exit n != 1 }' "$tmp/o"
"$FT" optimum -m rfm --radius 1.5 --starts 256 --no-header >"$tmp/o" 2>&1
check "on the self-motion manifold of r = 1.5: sqrt(1/3)" \
	awk '{ if (($2 - sqrt(1/3))^2 > 1e-20 || $6 != 1.5) exit 1; n++ } END { exit n != 1 }' "$tmp/o"

# sfm and sdfm, minima over the failed joints of smooth pieces like kfm:
# the maximum is measure's value at its angles, at least every value of a
# 10-degree sweep, and its tied joints are tied in measure -p
for m in sfm sdfm; do
	"$FT" optimum -m $m -S 36 --no-header >"$tmp/o" 2>&1
	awk '{ print $3, $4, $5 }' "$tmp/o" | "$FT" measure -P 17 -m $m -p --no-header >"$tmp/me" 2>&1
	"$FT" sweep -s 10 -P 17 -m $m --no-header >"$tmp/sw" 2>&1
	check "optimum -m $m: measure's value at its angles, the tied joints tied" \
		awk 'NR == FNR { v = $2; nt = split($7, t, "/"); next }
		     { if (($4 - v)^2 > 1e-20 * v * v || nt < 2) exit 1
		       for (i = 1; i <= nt; i++) if (($(4 + t[i]) - v)^2 > 1e-14 * v * v) exit 1; n++ }
		     END { exit n != 1 }' "$tmp/o" "$tmp/me"
	check "optimum -m $m: no point of a 10-degree sweep above it" \
		awk 'NR == FNR { v = $2; next } NF && $3 > v * (1 + 1e-12) { exit 1 }' "$tmp/o" "$tmp/sw"
done
"$FT" optimum -m sfm -S 24 >"$tmp/o" 2>&1
check "optimum -m sfm: its ties are of failed joints, not locked ones" grep -q '; ties: the failed joints within 1e-7' "$tmp/o"
"$FT" optimum -m sfm --radius 1.5 --starts 256 --no-header >"$tmp/o" 2>&1
check "optimum -m sfm on the self-motion manifold of r = 1.5" \
	awk '{ if ($6 != 1.5 || !($2 > 0)) exit 1; n++ } END { exit n != 1 }' "$tmp/o"

done_testing
