# ftanalyze optimum: the numbers against derived values and symmetries, the
# files it writes, and its bad input.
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

done_testing
