# ftanalyze optimum and regions: the numbers against derived values and
# symmetries, the files they write, and their bad input.
. "$(dirname "$0")/lib.sh"
P="ftanalyze:"
no_input

# the isotropic optimum, derived in tests/unit/test_measure.c
"$FT" optimum -m km -P 17 --no-header >"$tmp/km"
awk '{ exit !(($2 - sqrt(1.5))^2 < 1e-28 && ($4 - 60)^2 < 1e-16 && ($5 - 120)^2 < 1e-16 && $8 == 2) }' "$tmp/km"
check "km's global maximum: sqrt(3/2) at (60, 120), its mirror ranked 2" test $? -eq 0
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
"$FT" optimum --local -P 17 --no-header | awk '{ print $2 }' >"$tmp/v"
awk 'NR > 1 && $1 > p + 1e-12 * p { bad = 1 } { p = $1 } END { exit bad }' "$tmp/v"
check "--local is sorted best first (values within 1e-12 count as tied)" test $? -eq 0
"$FT" optimum -m kfm --radians -P 17 --no-header | awk '{ exit !(($4 - atan2(0, -1) / 3)^2 < 1e-14) }'
check "--radians: theta2 = pi/3" test $? -eq 0

# every maximum is at least every measure value of a 0.5-degree sweep
for m in km dm kfm dfm; do
	best=$("$FT" sweep -m $m -s 0.5 -P 17 --no-header | awk 'NF && $3 > b { b = $3 } END { printf "%.17g", b }')
	"$FT" optimum -m $m -P 17 --no-header | awk -v b="$best" '{ exit !($2 >= b - 1e-13) }'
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

# regions
"$FT" regions --no-header >"$tmp/r"
check "the unit arm's kfm map has 12 regions (derived in tests/unit/test_optimum.c)" test "$(wc -l <"$tmp/r")" -eq 12
awk '{ f += $3 } NR % 2 == 0 && $2 != p { bad = 1 } { p = $2 } END { exit bad || f >= 1 || f < 0.98 }' "$tmp/r"
check "their areas come in mirror pairs and fill the torus but the singular lines" test $? -eq 0
"$FT" regions -m dfm --no-header | awk '{ print $1, $2, $4 }' >"$tmp/rd"
awk '{ print $1, $2, $4 }' "$tmp/r" >"$tmp/rk"
check "kfm and dfm have the same regions (the kinematics bounds both)" cmp "$tmp/rk" "$tmp/rd"
for s in 0.5 2 5; do
	check "12 regions on a $s-degree grid too" test "$("$FT" regions --no-header -s $s | wc -l)" -eq 12
done
"$FT" regions -s 10 --grid "$tmp/grid" >/dev/null
awk '!/^#/ && NF { n++; if ($3 < 0 || $3 > 12) bad = 1; if ($1 == -180) first[$2] = $3; if ($1 == 180) last[$2] = $3 }
	END { for (k in first) if (first[k] != last[k]) bad = 1; exit bad || n != 37 * 37 }' "$tmp/grid"
check "--grid: 37 x 37 ids, the row at +180 repeating -180" test $? -eq 0
"$FT" --lengths 1,1,1,1 --masses 1,1,1,1 regions --axes 3,4 --at 2=40 --no-header >"$tmp/r4"
check "regions of a 4-link arm with two joints locked, in a plane" test -s "$tmp/r4"
awk 'length($4) != 6 || $4 !~ /^[-+]+$/ { exit 1 }' "$tmp/r4"
check "... with the signs of its six failure determinants" test $? -eq 0

# 9 links, two free: C(9, 7) = 36 failure determinants, more than 32; the signs
# of each region against the determinants by hand at its representative point
# (theta2, theta3 there, the rest as --at gives them): det [J_i J_j] of the free joints i < j,
# J_i = (-(y - y_i), x - x_i), locked sets in lexicographic order
nine="--lengths 1,1,1,1,1,1,1,1,1 --masses 1,1,1,1,1,1,1,1,1"
"$FT" $nine regions --axes 2,3 --at 4=40,5=-70,6=50,7=100,8=-30,9=75 -s 10 >"$tmp/r9" 2>"$tmp/r9e"
check "9 links: regions run clean (status 0, nothing on stderr: no out-of-bounds write under UBSan)" \
	test $? -eq 0 -a ! -s "$tmp/r9e"
check "... the header counts 36 failure Jacobians" grep -q '^# [0-9]* regions bounded by the singular lines of the 36 failure Jacobians' "$tmp/r9"
grep -v '^#' "$tmp/r9" | awk 'BEGIN { d = 3.14159265358979323846 / 180 }
	{ split("0 0 0 40 -70 50 100 -30 75", th); th[2] = $8 * d; th[3] = $9 * d; for (k = 4; k <= 9; k++) th[k] *= d
	  px[1] = py[1] = a = 0
	  for (k = 1; k <= 9; k++) { a += th[k]; px[k + 1] = px[k] + cos(a); py[k + 1] = py[k] + sin(a) }
	  n = 0
	  for (i = 1; i <= 9; i++) for (j = i + 1; j <= 9; j++) {
		det = -(py[10] - py[i]) * (px[10] - px[j]) + (px[10] - px[i]) * (py[10] - py[j])
		key = ""; for (k = 1; k <= 9; k++) if (k != i && k != j) key = key k
		n++; K[n] = key; S[K[n]] = det > 0 ? "+" : "-"
	  }
	  for (x = 2; x <= n; x++) for (y = x; y > 1 && K[y - 1] > K[y]; y--) { t = K[y]; K[y] = K[y - 1]; K[y - 1] = t }
	  want = ""; for (x = 1; x <= n; x++) want = want S[K[x]]
	  if ($4 != want) bad = 1; rows++ }
	END { exit bad || rows == 0 }'
check "... and each region its 36 signs, as the determinants by hand say" test $? -eq 0

# bad input
fails 2 "$P --measure: one measure at a time ('km,kfm')" "two measures" "$FT" optimum -m km,kfm
fails 2 "$P --measures: unknown measure 'xx' (km, dm, kfm, dfm, manip, dmanip, cond, dcond, kdet or all)" \
	"unknown measure" "$FT" optimum -m xx
fails 2 "$P --scan: 3 is out of range [4, 100000]" "too coarse a scan" "$FT" optimum --scan 3
fails 2 "$P --scan: 100000 points per angle over 2 angles is 1e+10 grid points; the limit is 2e8" \
	"too fine a scan" "$FT" optimum --scan 100000
fails 2 "$P optimum: unexpected argument 'x'" "an argument" "$FT" optimum x
fails 2 "$P kfm and dfm need a redundant arm of 3 or more joints; this robot has 2 (--measures km,dm,manip,dmanip,cond,dcond work)" \
	"kfm of a 2-link arm" "$FT" --lengths 1,1 --masses 1,1 optimum
fails 2 "$P --step: '7' is not a positive step that divides 360" "a step that does not divide 360" "$FT" regions -s 7
fails 2 "$P regions: give --axes for a robot of 4 joints (the regions lie in a plane of two)" \
	"regions of a 4-link arm without axes" "$FT" --lengths 1,1,1,1 --masses 1,1,1,1 regions
fails 2 "$P regions need a redundant arm of 3 or more joints; this robot has 2" "regions of a 2-link arm" \
	"$FT" --lengths 1,1 --masses 1,1 regions
fails 2 "$P regions: unknown option '-k' (ftanalyze help regions)" "regions fix k themselves" "$FT" regions -k 1
fails 2 "$P regions: --measure km: regions are bounded by the singular failure Jacobians, so they report a fault-tolerance measure (kfm, dfm or kdet)" \
	"regions of km refused" "$FT" regions -m km
fails 2 "$P regions: --measure dm: regions are bounded by the singular failure Jacobians, so they report a fault-tolerance measure (kfm, dfm or kdet)" \
	"regions of dm refused" "$FT" regions -m dm
fails 1 "$P /nonexistent/r.txt: cannot create: No such file or directory" "regions into a missing directory" \
	"$FT" regions --grid /nonexistent/r.txt

done_testing
