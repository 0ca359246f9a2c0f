# ftanalyze failure: each joint locked at t = 75 of the spiral (the paper's
# outcomes, the annuli derived by hand, Monte Carlo areas), without a table,
# a 4-link arm with one and two joints locked at once (annuli derived from
# the configuration, areas by Monte Carlo), the grid's span for any reach,
# and bad input.
. "$(dirname "$0")/lib.sh"
P="ftanalyze:"
SPIRAL=$SRC/data/paths/spiral.path
# the first reconstruction, for the tests of features calibrated on it
OLD=$SRC/tests/cli/spiral-v1.path
END=$(awk '$1 == "speed" { v = $2 } $1 == "point" { n++; if (n > 1) t += sqrt(($2 - x)^2 + ($3 - y)^2) / v; x = $2; y = $3 } END { printf "%.17g", t }' "$SPIRAL")
END6=$(awk -v t="$END" 'BEGIN { printf "%.6g", t }')
no_input
"$FT" inverse --radii 0:3:0.01 -o "$tmp/inv"

# failure at t = 75: the paper's outcomes for the kfm inverse, and areas
"$FT" failure --path "$SPIRAL" --table "$tmp/inv" -P 17 --draw "$tmp/draw" --grid "$tmp/grid" >"$tmp/f"
awk '$1 == "inverse" && $2 == 3 { exit !($6^2 < 1e-24 && ($7 - 2)^2 < 1e-24 && $10 == "completes") }' "$tmp/f"
check "kfm inverse, joint 3 locked at t = 75: no inner boundary, r <= 2, the path completes (section VI)" test $? -eq 0
awk '$1 == "inverse" && $2 == 1 { exit !(($4 - sqrt(3) / 2)^2 < 1e-24 && ($5 - 0.5)^2 < 1e-24 && ($7 - 2)^2 < 1e-24) }' "$tmp/f"
check "joint 1 locked: the circle of radius 2 about the end of link 1 (at 30 degrees)" test $? -eq 0
awk '$2 == 2 && $10 ~ /^fails/ { n++ } END { exit n != 2 }' "$tmp/f"
check "joint 2 locked: neither inverse completes the path (section VI)" test $? -eq 0
awk '$1 == "pinv" || $1 == "inverse" { if ($10 == "completes" && ($8 != "-" || $9 > 0)) bad = 1
	# at t = 75 the end effector is at (0, 1): on the boundary of its annulus the
	# locked arm starts singular (stretched or folded) and fails at once
	d = sqrt($4^2 + ($5 - 1)^2); edge = (d - $6)^2 < 1e-18 || (d - $7)^2 < 1e-18
	if ($10 ~ /^fails/) { split($10, f, ":"); if ($8 == "-" || (f[2] < $8 - 0.1 && !(edge && f[2] == 75 && f[3] == "singular"))) bad = 1 } n++ } END { exit bad || n != 6 }' "$tmp/f"
check "a locked arm completes exactly when the rest of the path stays in its annulus, else fails where it leaves, or at once from its annulus's boundary" test $? -eq 0
# the guaranteed workspace's area against an independent Monte Carlo estimate
area=$(awk '/^# inverse at t = 75/ { for (i = 1; i <= NF; i++) if ($i == "workspace") print $(i + 1) }' "$tmp/f")
awk -v A="$area" 'BEGIN { srand(3); n = 400000; c1 = sqrt(3) / 2; s1 = 0.5
	for (i = 0; i < n; i++) { x = 6 * rand() - 3; y = 6 * rand() - 3; r = sqrt(x * x + y * y)
		if ((x - c1)^2 + (y - s1)^2 <= 4 && r >= sqrt(3) - 1 && r <= sqrt(3) + 1 && r <= 2) hit++ }
	est = 36 * hit / n; exit !((A - est)^2 < (0.02 * est)^2) }'
check "the guaranteed workspace of the kfm inverse ($area m^2) matches Monte Carlo on its derived annuli (2%)" test $? -eq 0
awk '$1 == "arm" && $2 == 1 { x = $4; y = $5 } END { exit !(x^2 + (y - 1)^2 < 1e-18) }' "$tmp/draw"
check "--draw: the kfm inverse's arm ends at x = [0, 1]" test $? -eq 0
fails 2 "$P --at: 120 is not inside the path's time 0 to $END6" "a failure time after the path" \
	"$FT" failure --path "$SPIRAL" --table "$tmp/inv" --at 120
fails 2 "$P failure: give the path (--path FILE)" "failure without a path" "$FT" failure --table "$tmp/inv"

# without --table: the pseudoinverse alone, from the kfm inverse's start, as
# with the table (whose start is the same configuration to interpolation)
"$FT" failure --path "$SPIRAL" -P 17 --grid "$tmp/gp" >"$tmp/fp"
awk '!/^#/ { n++; if ($1 != "pinv") bad = 1 } END { exit bad || n != 3 }' "$tmp/fp"
check "without --table: the three pinv rows alone" test $? -eq 0
check "without --table: the header says the pseudoinverse only" grep -q '^# path .*, no inverse table: the pseudoinverse only' "$tmp/fp"
awk '$1 == "pinv" { print $2, $9 }' "$tmp/f" >"$tmp/a"
awk '$1 == "pinv" { print $2, $9 }' "$tmp/fp" >"$tmp/b"
awk 'NR == FNR { o[$1] = $2; next } { d = $2 - o[$1]; if (d * d > 1e-8) bad = 1 } END { exit bad }' "$tmp/a" "$tmp/b"
check "without --table: the pinv rows as with it (outside fractions to 1e-4)" test $? -eq 0
awk '!/^#/ && NF { if (NF != 3) bad = 1; n++ } END { exit bad || n != 321 * 321 }' "$tmp/gp"
check "without --table: --grid has the columns x y pinv" test $? -eq 0

# The annuli of a locked arm, derived here from the configuration the header
# gives: the locked joints' rigid bodies as chords between the free joints'
# positions, the base the first free joint, and the annulus by induction
# ([a, b] and a chord L turning at its end reach [max(0, a - L, L - b), b + L]).
# Prints "set cx cy rmin rmax" for every set the table has (its column 2).
annuli() {
	awk -v L="$1" -v who="$2" '
	BEGIN { n = split(L, len, ","); d = atan2(0, -1) / 180 }
	$0 ~ "^# " who " at t = " { for (i = 1; i <= NF; i++) if ($i == "theta") { for (j = 1; j <= n; j++) th[j] = $(i + 1 + j) } }
	!/^#/ && $1 == who { sets[++ns] = $2 }
	END {
		a = 0; px[1] = 0; py[1] = 0
		for (j = 1; j <= n; j++) { a += th[j] * d; px[j + 1] = px[j] + len[j] * cos(a); py[j + 1] = py[j] + len[j] * sin(a) }
		for (s = 1; s <= ns; s++) {
			split(sets[s], lk, "+"); for (j = 1; j <= n; j++) locked[j] = 0
			for (q in lk) locked[lk[q]] = 1
			f0 = 0; lo = 0; hi = 0
			for (j = 1; j <= n; j++) {
				if (locked[j]) continue
				if (!f0) f0 = j
				for (nx = j + 1; nx <= n && locked[nx]; nx++) ;
				c = sqrt((px[nx] - px[j])^2 + (py[nx] - py[j])^2)
				lo = lo - c > c - hi ? lo - c : c - hi; if (lo < 0) lo = 0; hi += c
			}
			printf "%s %.17g %.17g %.17g %.17g\n", sets[s], px[f0], py[f0], lo, hi
		}
	}' "$3"
}
# the table's annuli against them (1e-9 m: the angles in the header have 10 digits)
same_annuli() {
	annuli "$1" "$2" "$3" >"$tmp/want"
	awk -v who="$2" '!/^#/ && $1 == who { print $2, $4, $5, $6, $7 }' "$3" >"$tmp/got"
	awk 'NR == FNR { w[$1] = $0; next } { split(w[$1], a, " "); n++
		for (i = 2; i <= 5; i++) if ((a[i] - $i)^2 > 1e-18) bad = 1 } END { exit bad || n == 0 }' "$tmp/want" "$tmp/got"
}
same_annuli 1,1,1 inverse "$tmp/f"
check "the kfm inverse's annuli at t = 75 derived from its configuration" test $? -eq 0

# a 4-link arm without a table, from --initial: the end effector at the
# start of the path, every joint locked in turn, then every pair
R4="--lengths 0.4,0.3,0.2,0.1 --masses 4,3,2,1"
init4=0,30,60,60
start4=$(awk 'BEGIN { d = atan2(0, -1) / 180; split("0.4,0.3,0.2,0.1", L, ","); split("0,30,60,60", A, ",")
	for (i = 1; i <= 4; i++) { a += A[i] * d; x += L[i] * cos(a); y += L[i] * sin(a) } printf "%.17g %.17g", x, y }')
printf 'speed 0.05\npoint %s\npoint 0.3 0.5\npoint -0.2 0.4\n' "$start4" >"$tmp/p4"
"$FT" $R4 failure --path "$tmp/p4" --initial $init4 --at 5 -P 17 --draw "$tmp/d4" >"$tmp/f4"
check "4 links, no table: rows for joints 1 to 4, pinv only" \
	awk '!/^#/ { s = s " " $1 ":" $2 } END { exit s != " pinv:1 pinv:2 pinv:3 pinv:4" }' "$tmp/f4"
same_annuli 0.4,0.3,0.2,0.1 pinv "$tmp/f4"
check "4 links: each locked joint's annulus as derived from the configuration at T" test $? -eq 0
awk '/^# pinv at t = 5:/ { for (i = 1; i <= NF; i++) if ($i == "theta") for (j = 1; j <= 4; j++) t[j] = $(i + 1 + j) }
	END { d = atan2(0, -1) / 180; split("0.4,0.3,0.2,0.1", L, ",")
	      for (i = 1; i <= 4; i++) { a += t[i] * d; x += L[i] * cos(a); y += L[i] * sin(a) }
	      # the path at t = 5: 0.25 m along the first segment
	      split(S, s0, " "); dx = 0.3 - s0[1]; dy = 0.5 - s0[2]; l = sqrt(dx * dx + dy * dy)
	      exit !((x - s0[1] - 0.25 * dx / l)^2 + (y - s0[2] - 0.25 * dy / l)^2 < 1e-16) }' S="$start4" "$tmp/f4"
check "4 links: the configuration at T puts the end effector on the path" test $? -eq 0
awk '$1 == "arm" && $2 == 1 { bad = 1 } $1 == "circle" && $3 !~ /^[1-4]$/ { bad = 1 } END { exit bad }' "$tmp/d4"
check "4 links, --draw: only the pseudoinverse's arm, circles labelled by joint" test $? -eq 0
"$FT" $R4 failure --path "$tmp/p4" --initial $init4 --at 5 --failures 2 -P 17 --grid "$tmp/g4" >"$tmp/f42"
check "--failures 2: the six pairs in lexicographic order" \
	awk '!/^#/ { s = s " " $2 } END { exit s != " 1+2 1+3 1+4 2+3 2+4 3+4" }' "$tmp/f42"
check "--failures 2: the header names the sets" grep -q '^# path .*; each set of 2 joints locked at once (6 sets) at t = 5$' "$tmp/f42"
same_annuli 0.4,0.3,0.2,0.1 pinv "$tmp/f42"
check "--failures 2: each pair's annulus as derived from the configuration at T" test $? -eq 0
check "--failures 2: two locked angles a row" \
	awk '!/^#/ { if (split($3, a, ",") != 2) bad = 1 } END { exit bad }' "$tmp/f42"
# the guaranteed workspace of the pairs: a Monte Carlo estimate on the derived
# annuli against the reported area (2%), and the grid against membership
annuli 0.4,0.3,0.2,0.1 pinv "$tmp/f42" >"$tmp/an"
area=$(awk '/^# pinv at t = 5/ { for (i = 1; i <= NF; i++) if ($i == "workspace") print $(i + 1) }' "$tmp/f42")
awk -v A="$area" 'NR == FNR { cx[NR] = $2; cy[NR] = $3; lo[NR] = $4; hi[NR] = $5; m = NR; next }
	END { srand(5); n = 400000
	      for (i = 0; i < n; i++) { x = 2 * rand() - 1; y = 2 * rand() - 1; in_ = 1
		for (k = 1; k <= m; k++) { r = sqrt((x - cx[k])^2 + (y - cy[k])^2); if (r < lo[k] || r > hi[k]) { in_ = 0; break } }
		hit += in_ }
	      est = 4 * hit / n; exit !(hit > 1000 && (A - est)^2 < (0.02 * est)^2) }' "$tmp/an" /dev/null
check "--failures 2: the guaranteed workspace ($area m^2) matches Monte Carlo on the derived annuli (2%)" test $? -eq 0
awk 'NR == FNR { cx[NR] = $2; cy[NR] = $3; lo[NR] = $4; hi[NR] = $5; m = NR; next }
	!/^#/ && NF == 3 { in_ = 1; edge = 1
		for (k = 1; k <= m; k++) { r = sqrt(($1 - cx[k])^2 + ($2 - cy[k])^2)
			if (r < lo[k] || r > hi[k]) in_ = 0
			e = r - lo[k]; if (e < 0) e = -e; if (e < edge) edge = e; e = r - hi[k]; if (e < 0) e = -e; if (e < edge) edge = e }
		if (edge > 1e-5) { n++; if (in_ != $3) bad++ } }
	END { exit bad || n < 100000 }' "$tmp/an" "$tmp/g4"
check "--failures 2, --grid: 1 exactly where every derived annulus holds the point" test $? -eq 0
"$FT" $R4 failure --path "$tmp/p4" --initial $init4 --at 5 --failures 3 >"$tmp/f43"
check "--failures 3 (one joint free): circles, r_min = r_max, which the straight path leaves at once" \
	awk '!/^#/ { n++; if ($6 != $7 || $10 !~ /^fails:5(\.01)?:unreachable$/) bad = 1 } END { exit bad || n != 4 }' "$tmp/f43"

# bad input: nothing on standard output, no -o file
fails 2 "$P failure: --initial is required for a robot of 4 joints unless an inverse table gives the start" \
	"4 links, no table, no --initial" "$FT" $R4 failure --path "$tmp/p4" --at 5 -o "$tmp/no"
fails 2 "$P --failures: 0 is out of range [1, 31]" "--failures 0" \
	"$FT" $R4 failure --path "$tmp/p4" --initial $init4 --at 5 --failures 0 -o "$tmp/no"
fails 2 "$P --failures: 4 locked joints leave no free joint of the 4 (at most 3 for this robot)" "--failures n" \
	"$FT" $R4 failure --path "$tmp/p4" --initial $init4 --at 5 --failures 4 -o "$tmp/no"
fails 2 "$P --failures: 3 locked joints leave no free joint of the 3 (at most 2 for this robot)" "--failures 3 of 3" \
	"$FT" failure --path "$SPIRAL" -k 3 -o "$tmp/no"
fails 2 "$P --failures: 'two' is not an integer" "--failures two" "$FT" failure --path "$SPIRAL" --failures two
fails 2 "$P --failures: C(32, 16) locked-joint subsets exceed the limit of 100000" "too many sets" \
	"$FT" --lengths "$(seq -s, 1 32)" --masses "$(seq -s, 1 32)" failure --path "$SPIRAL" -k 16 --initial "$(seq -s, 1 32)"
fails 2 "$P --initial: 3 angles for a robot of 4 joints" "--initial of the wrong length" \
	"$FT" $R4 failure --path "$tmp/p4" --initial 0,30,60 --at 5 -o "$tmp/no"
printf 'speed 0.05\npoint 0.6 0.2\npoint 0.3 0.5\n' >"$tmp/p4b"
fails 2 "$P --initial: the end effector is at (0.5732050808, 0.4), 0.201787 m from the start of the path (0.6, 0.2)" \
	"--initial away from the start of the path" "$FT" $R4 failure --path "$tmp/p4b" --initial $init4 --at 2 -o "$tmp/no"
fails 2 "$P --at: 50 is not inside the path's time 0 to 16.0167" "4 links, --at after the path" \
	"$FT" $R4 failure --path "$tmp/p4" --initial $init4 --at 50 -o "$tmp/no"
check "no -o output after any of these errors" test ! -e "$tmp/no"

# failure --grid spans the arm's reach: lengths 2,2,2 reach 6 (the paper's arm, 3,
# keeps its [-3.2, 3.2]); no point beyond the reach is in a guaranteed workspace
R222="--lengths 2,2,2 --masses 1,1,1"
"$FT" $R222 inverse --radii 0:6:0.25 --scan 180 -o "$tmp/ik222"
printf 'sample 0 3 0\nsample 10 0 3\nsample 20 -3 1\n' >"$tmp/p222"
"$FT" $R222 failure --path "$tmp/p222" --table "$tmp/ik222" --at 5 --grid "$tmp/g222" >/dev/null
awk '!/^#/ && NF { n++; if (n == 1 || $1 < lo) lo = $1; if (n == 1 || $1 > hi) hi = $1
	if ($1 * $1 + $2 * $2 > 36 * (1 + 1e-9) && ($3 != 0 || $4 != 0)) bad = 1; inside += $3 + $4 }
	END { exit bad || n != 321 * 321 || !(lo <= -6 && lo >= -6.6 && hi >= 6 && hi <= 6.6 && lo == -hi) || !inside }' "$tmp/g222"
check "failure --grid, lengths 2,2,2: 321 x 321 points reaching +-6 (within 10%), 0 beyond the reach" test $? -eq 0
printf 'sample 0 1.5 0\nsample 10 0 1.5\n' >"$tmp/p111"
"$FT" inverse --radii 0:3:0.25 --scan 180 -o "$tmp/ik111"
"$FT" failure --path "$tmp/p111" --table "$tmp/ik111" --at 5 --grid "$tmp/g111" >/dev/null
awk '!/^#/ && NF { n++; if (n == 1 || $1 < lo) lo = $1; if ($1 > hi) hi = $1 } END { exit n != 321 * 321 || lo != -3.2 || hi != 3.2 }' "$tmp/g111"
check "failure --grid, the paper's arm: [-3.2, 3.2]" test $? -eq 0

# a 4-link inverse table: both arms analysed, the inverse arm on the path at T
A4="--lengths 0.4,0.3,0.2,0.1 --masses 4,3,2,1"
printf 'speed 0.1\npoint 0.5 0.3\npoint 0.3 0.5\npoint -0.2 0.6\npoint 0.5 0.3\n' >"$tmp/p4.path"
"$FT" $A4 inverse --radii 0:0.99:0.01 -P 17 -o "$tmp/t4"
"$FT" $A4 failure --path "$tmp/p4.path" --table "$tmp/t4" --at 3 -P 17 >"$tmp/f4"
awk '!/^#/ && $1 == "inverse" { n++ } END { exit n != 4 }' "$tmp/f4"
check "4 links with a 4-link table: a row per joint for the inverse" test $? -eq 0


# joints 1 and 2 limited (the pseudoinverse keeps inside them up to t = 75):
# each locked arm's base joint has a limit, and its reach is the part of
# the annulus the limits sweep.  Joint 3 locked: the path point a second
# after it first leaves is certified out of reach, and the one halfway
# from the failure to then certified in, by brute force over joints 1 and
# 2 (reach-locked3.awk, independent of the tool)
LIM="--limits 20:305,0:160,-"
"$FT" $LIM failure --path "$OLD" -P 17 --draw "$tmp/dl" >"$tmp/fl"
check "limits on the locked arms' bases: the header says the reach is the part of the annulus they sweep" \
	grep -q "(where the locked arm's base joint has limits, the part of it they sweep)" "$tmp/fl"
lock3=$(awk '$1 == "pinv" && $2 == 3 { print $3 }' "$tmp/fl")
T3=$(awk '$1 == "pinv" && $2 == 3 { print $8 }' "$tmp/fl")
brute() { awk -v T="$1" -v G=300 -v A1=20 -v B1=305 -v A2=0 -v B2=160 -v L3="$lock3" -f "$SRC/tests/cli/reach-locked3.awk" "$OLD"; }
check "joint 3 locked at t = 75 with the base limited: the path leaves the reach (T = $T3), and a second later it is out" \
	test "$(awk -v t="$T3" 'BEGIN { exit !(t > 75 && t < 99) }' && brute "$(awk -v t="$T3" 'BEGIN { print t + 1 }')")" = out
check "joint 3 locked: halfway from the failure to T the path is in reach" \
	test "$(brute "$(awk -v t="$T3" 'BEGIN { print (75 + t) / 2 }')")" = in
awk '$1 == "circle" { bad = 1 } $1 == "arc" { n[$3]++ } END { exit bad || !n[1] || !n[2] || !n[3] }' "$tmp/dl"
check "--draw with the bases limited: arcs for every locked arm, no full circles" test $? -eq 0
"$FT" --limits -60:120,-90:90,-,- --lengths 0.4,0.3,0.2,0.1 --masses 4,3,2,1 failure --path "$tmp/p4" --initial $init4 --at 5 --failures 2 >"$tmp/fl4"
check "4 links, joints 1 and 2 limited, 2 locked at once: every pair analysed" \
	awk '!/^#/ { n++ } END { exit n != 6 }' "$tmp/fl4"
# joint 1 limited to [-30, 90] on a 4-link arm, one joint locked: joints 2,
# 3 or 4 locked leave a locked arm of three free joints whose base has the
# limit.  Where the rest of the path first leaves its reach (T), checked
# by brute force over the three free joints (reach-locked4.awk, independent
# of the tool): 0.2 s before T in reach, 0.2 s after out, and halfway from
# the failure to T in
printf 'speed 0.05\npoint %s\npoint 0.1 0.6\npoint -0.5 0.5\npoint -0.7 -0.1\n' "$start4" >"$tmp/p5"
"$FT" $R4 --limits -30:90,-,-,- failure --path "$tmp/p5" --initial $init4 --at 2 -P 17 --draw "$tmp/dl5" >"$tmp/fl5"
check "joint 1 limited, one joint locked: a row for every joint, each locked arm leaving its reach after the failure" \
	awk '!/^#/ { n++; if (!($8 > 2)) bad = 1 } END { exit bad || n != 4 }' "$tmp/fl5"
for J in 2 3 4; do
	LA=$(awk -v j=$J '$1 == "pinv" && $2 == j { print $3 }' "$tmp/fl5")
	TJ=$(awk -v j=$J '$1 == "pinv" && $2 == j { print $8 }' "$tmp/fl5")
	brute4() { awk -v T="$(awk -v t="$TJ" "BEGIN { print $1 }")" -v L=0.4,0.3,0.2,0.1 -v J=$J -v LA="$LA" -v A1=-30 -v B1=90 \
		-f "$SRC/tests/cli/reach-locked4.awk" "$tmp/p5"; }
	check "joint $J locked at t = 2, 3 free joints, the base limited: the path leaves the reach at T = $TJ (brute force: in 0.2 s before, out 0.2 s after, in halfway from the failure)" \
		test "$(brute4 't - 0.2') $(brute4 't + 0.2') $(brute4 '(2 + t) / 2')" = "in out in"
	# where the path leaves the reach it crosses its boundary: on one of the
	# arcs --draw gives this locked arm (within 2e-4 m of their polylines)
	awk -v T="$TJ" -v J=$J 'FNR == NR && $1 == "speed" { v = $2 } FNR == NR && $1 == "point" { n++; px[n] = $2; py[n] = $3 }
		FNR == NR { next }
		!started { started = 1; for (i = 2; i <= n; i++) s[i] = s[i - 1] + sqrt((px[i] - px[i - 1])^2 + (py[i] - py[i - 1])^2)
			D = T * v; for (i = 2; i <= n && s[i] < D; i++); f = (D - s[i - 1]) / (s[i] - s[i - 1])
			X = px[i - 1] + f * (px[i] - px[i - 1]); Y = py[i - 1] + f * (py[i] - py[i - 1]); best = 1e9 }
		$1 == "arc" && $3 == J { if (prev) { ux = $4 - lx; uy = $5 - ly; l2 = ux * ux + uy * uy
				f = l2 > 0 ? ((X - lx) * ux + (Y - ly) * uy) / l2 : 0; f = f < 0 ? 0 : f > 1 ? 1 : f
				e = sqrt((lx + f * ux - X)^2 + (ly + f * uy - Y)^2); if (e < best) best = e }
			lx = $4; ly = $5; prev = 1; next }
		{ prev = 0 }
		END { exit !(best < 2e-4) }' "$tmp/p5" "$tmp/dl5"
	check "--draw: joint $J locked, the point where the path leaves the reach lies on one of its arcs" test $? -eq 0
done
# --failure-mode free: the failed joint swings free (swing.h).  On the
# spiral from t = 75 with joint 3 free, resolved acceleration makes the
# error obey e'' + Kd e' + Kp e = 0 exactly; the arm starts on the path at
# the path's velocity, so the error comes from the corners alone, where x'_d
# jumps by dv: critically damped, e = dv t exp(-w t) peaks at dv / (e w),
# w = sqrt(Kp).  The largest is the corner at t = 95 (the earlier ones turn
# by 19 degrees), derived here from the path file.
dv=$(awk '$1 == "speed" { s = $2 } $1 == "point" { n++; x[n] = $2; y[n] = $3 }
	END { a = n - 2; b = n - 1; ux = x[b] - x[a]; uy = y[b] - y[a]; l = sqrt(ux * ux + uy * uy)
		vx = x[n] - x[b]; vy = y[n] - y[b]; m = sqrt(vx * vx + vy * vy)
		printf "%.17g", s * sqrt((vx / m - ux / l)^2 + (vy / m - uy / l)^2) }' "$OLD")
for g in 100,20 400,40; do
	"$FT" failure --path "$OLD" --failure-mode free --max-error 0.05 --gains $g -P 17 --trace "$tmp/tr$g" >"$tmp/fr$g"
	w=${g%,*}
	awk -v dv="$dv" -v w="$w" '$1 == "pinv" && $2 == 3 { want = dv / (exp(1) * sqrt(w)); n++
		exit !(NF == 7 && $6 == "completes" && ($7 - want)^2 < (1e-3 * want)^2) } END { exit n != 1 }' "$tmp/fr$g"
	check "free joint 3 at t = 75, gains $g: completes, its largest error dv / (e sqrt(Kp)) at the corner at t = 95 (0.1%)" test $? -eq 0
done
awk '/^# pinv at t = 75/ { for (j = 1; j <= 3; j++) { a[j] = $(8 + j); r[j] = $(13 + j) } }
	$1 == "pinv" { n++; if (($3 - a[$2])^2 > 1e-16 * a[$2]^2 || ($4 - r[$2])^2 > 1e-16 * r[$2]^2) bad = 1 }
	END { exit bad || n != 3 }' "$tmp/fr100,20"
check "free mode: the failed joint's angle and rate are the pseudoinverse's at T (the header's, 10 digits)" test $? -eq 0
# between corners the error is the last corner's decaying response: before
# t = 95, that of the corner at t = 93.33 (the one before has decayed by
# exp(-33)), dv' s exp(-10 s) a time s after it; and 0 before the first corner
awk '$1 == "speed" { v = $2 } $1 == "point" { n++; x[n] = $2; y[n] = $3; if (n > 1) tk[n] = tk[n - 1] + sqrt((x[n] - x[n - 1])^2 + (y[n] - y[n - 1])^2) / v }
	FNR != NR && !/^#/ && NF && $2 == 3 && $3 > 94.85 && $3 < 94.95 {
		if (!dv) { a = n - 3; b = n - 2; c = n - 1; ux = x[b] - x[a]; uy = y[b] - y[a]; l = sqrt(ux * ux + uy * uy)
			wx = x[c] - x[b]; wy = y[c] - y[b]; m = sqrt(wx * wx + wy * wy); dv = v * sqrt((wx / m - ux / l)^2 + (wy / m - uy / l)^2)
			tc = tk[b] }
		k++; s = $3 - tc; want = dv * s * exp(-10 * s); if (($13 - want)^2 > (0.01 * want)^2) bad = 1 }
	FNR != NR && !/^#/ && NF && $2 == 3 && $3 < 76.6 && $13 > 1e-12 { bad = 1 }
	END { exit bad || k != 9 }' "$OLD" "$tmp/tr100,20"
check "--trace: the error between corners is the decaying response of the last one (1%), 0 before the first" test $? -eq 0
# the trace: the free joint's torque 0 (Newton-Euler from the rows' state
# and accelerations), and the kinetic energy changes by the torques' work
# (trapezoid on the rows, a corner's two rows of the same time joined)
awk '!/^#/ && NF { if ($12 * $12 > 1e-20 && $2 == 3) bad = 1; if (NF != 15) bad = 1; n[$2]++ } END { exit bad || !n[1] || !n[2] || n[3] < 2400 }' "$tmp/tr100,20"
check "--trace: 15 columns, a block per failed joint; joint 3's torque 0 on every row (1e-10 N m)" test $? -eq 0
awk '!/^#/ && NF && $2 == 3 { d = atan2(0, -1) / 180; p = 0; for (i = 0; i < 3; i++) p += $(10 + i) * $(7 + i) * d
	if (n++) w += (p + pp) / 2 * ($3 - tp); else e0 = $15; pp = p; tp = $3; e1 = $15 }
	END { exit !(e1 - e0 > 0.01 && (e1 - e0 - w)^2 < (0.01 * (e1 - e0))^2) }' "$tmp/tr100,20"
check "--trace: the kinetic energy's change is the healthy torques' work (1%)" test $? -eq 0
# a free base joint has no torque, and the others' are internal: the arm's
# angular momentum about the base, sum m (c x v) + I w from the trace's
# angles and rates (the thin rods of 1/3 kg here), stays as it was; with
# joint 2 free it does not
momentum() {
	awk -v J="$1" '!/^#/ && NF && $2 == J { d = atan2(0, -1) / 180; phi = 0; px[0] = 0; py[0] = 0; w = 0; L = 0
		for (i = 1; i <= 3; i++) { phi += $(3 + i) * d; q[i] = $(6 + i) * d; ux = cos(phi); uy = sin(phi)
			cx = px[i - 1] + 0.5 * ux; cy = py[i - 1] + 0.5 * uy; px[i] = px[i - 1] + ux; py[i] = py[i - 1] + uy
			w += q[i]; vx = 0; vy = 0
			for (j = 1; j <= i; j++) { vx -= q[j] * (cy - py[j - 1]); vy += q[j] * (cx - px[j - 1]) }
			L += (cx * vy - cy * vx) / 3 + w / 36 }
		if (!n++) L0 = L; if ((L - L0)^2 > m) m = (L - L0)^2 }
		END { printf "%d %.17g\n", n, sqrt(m) / L0 }' "$tmp/tr100,20"
}
check "--trace, joint 1 free: the angular momentum about the base constant (1e-8) over $(momentum 1 | cut -d' ' -f1) rows" \
	awk -v r="$(momentum 1)" 'BEGIN { split(r, a, " "); exit !(a[1] > 400 && a[2] < 1e-8) }'
check "--trace, joint 2 free: the angular momentum changes (the check above can fail)" \
	awk -v r="$(momentum 2)" 'BEGIN { split(r, a, " "); exit !(a[2] > 0.1) }'
# sigma_min(SJ_F) at T against measure's sfm per failure at the header's configuration
conf=$(sed -n 's/^# pinv at t = 75: theta = \([-0-9.e ]*\) degrees.*/\1/p' "$tmp/fr100,20")
"$FT" measure -m sfm --per-failure -P 17 --no-header $conf >"$tmp/sfm"
awk 'NR == FNR { for (j = 1; j <= 3; j++) s[j] = $(4 + j); next } $1 == "pinv" { if (($5 - s[$2])^2 > 1e-16 * s[$2]^2) bad = 1; n++ }
	END { exit bad || n != 3 }' "$tmp/sfm" "$tmp/fr100,20"
check "free mode: sigma at T is measure's sfm of each failed joint there (1e-8, the header's 10 digits)" test $? -eq 0
# K = 2 on a 4-link arm, both methods: the same against measure --failures 2
"$FT" $A4 failure --path "$tmp/p4.path" --table "$tmp/t4" --at 3 -P 17 --failure-mode free -k 2 >"$tmp/f4free"
for m in pinv inverse; do
	c4=$(sed -n "s/^# $m at t = 3: theta = \([-0-9.e ]*\) degrees.*/\1/p" "$tmp/f4free")
	"$FT" $A4 measure -m sfm --failures 2 --per-failure -P 17 --no-header $c4 >"$tmp/sfm4"
	awk -v m=$m 'NR == FNR { for (j = 1; j <= 6; j++) s[j] = $(5 + j); next }
		$1 == m { n++; if (($5 - s[n])^2 > 1e-16 * s[n]^2 || $6 !~ /^(completes|fails:[0-9.]*:(singular|off-path))$/) bad = 1 }
		END { exit bad || n != 6 }' "$tmp/sfm4" "$tmp/f4free"
	check "4 links, 2 joints free at once, $m: six sets, sigma at T measure's sfm per pair, a verdict each" test $? -eq 0
done
# at rest: the path holds still from t = 2 on, and the failure comes at t = 3:
# no velocity, no error, nothing moves
printf 'sample 0 1.5 0.5\nsample 2 1.2 1\nsample 4 1.2 1\n' >"$tmp/still"
"$FT" failure --path "$tmp/still" --at 3 --failure-mode free -P 17 --trace "$tmp/trs" >"$tmp/fs"
awk '$1 == "pinv" { n++; if ($4 * $4 > 1e-20 || $6 != "completes" || $7 > 1e-9) bad = 1 } END { exit bad || n != 3 }' "$tmp/fs"
check "at rest at the failure: zero rates, every joint free completes, error below 1e-9 m" test $? -eq 0
awk '!/^#/ && NF { if (!($2 in a)) for (i = 4; i <= 9; i++) a[$2, i] = $i; a[$2] = 1; r[$2]++
	for (i = 4; i <= 9; i++) if (($i - a[$2, i])^2 > 1e-14) bad = 1 } END { exit bad || r[1] != 101 || r[3] != 101 }' "$tmp/trs"
check "at rest: every row's angles and rates as at T (1e-7 degrees), t = 3 to 4 every 0.01 s" test $? -eq 0
# a point mass on a massless last link swings only along it: sigma_min(SJ_3) = 0, singular at once
printf 'length 1 1 1\nmass 1/3 1/3 0.5\ncom 0.5 0.5 1\ninertia 1/36 1/36 0\n' >"$tmp/pm.robot"
"$FT" --robot "$tmp/pm.robot" failure --path "$OLD" --at 98 --failure-mode free >"$tmp/fpm"
awk '$1 == "pinv" && $2 == 3 { n++; if (!($5 < 1e-12 && $6 == "fails:98:singular")) bad = 1 } END { exit bad || n != 1 }' "$tmp/fpm"
check "a point mass on a massless free last link: sigma 0, fails:98:singular" test $? -eq 0
# what the free mode refuses
fails 2 "$P --failure-mode: unknown mode 'swing' (locked or free)" "--failure-mode swing" \
	"$FT" failure --path "$SPIRAL" --failure-mode swing
fails 2 "$P --gains goes with --failure-mode free" "--gains in locked mode" "$FT" failure --path "$SPIRAL" --gains 1,2
fails 2 "$P --max-error goes with --failure-mode free" "--max-error in locked mode" \
	"$FT" failure --path "$SPIRAL" --failure-mode locked --max-error 0.1
fails 2 "$P --trace goes with --failure-mode free" "--trace in locked mode" "$FT" failure --path "$SPIRAL" --trace "$tmp/no"
fails 2 "$P --draw goes with --failure-mode locked: a free-swinging arm has no annulus or guaranteed workspace" \
	"--draw in free mode" "$FT" failure --path "$SPIRAL" --failure-mode free --draw "$tmp/no"
fails 2 "$P --grid goes with --failure-mode locked: a free-swinging arm has no annulus or guaranteed workspace" \
	"--grid in free mode" "$FT" failure --path "$SPIRAL" --failure-mode free --grid "$tmp/no"
fails 2 "$P --gains: '100' is not two finite gains KP,KD at least 0" "--gains of one value" \
	"$FT" failure --path "$SPIRAL" --failure-mode free --gains 100
fails 2 "$P --gains: '100,-1' is not two finite gains KP,KD at least 0" "a negative gain" \
	"$FT" failure --path "$SPIRAL" --failure-mode free --gains 100,-1
fails 2 "$P --max-error: '0' is not a positive finite number of metres" "--max-error 0" \
	"$FT" failure --path "$SPIRAL" --failure-mode free --max-error 0
fails 2 "$P --trace: '$tmp/no' is also -o's file: each output needs its own" "--trace and -o the same file" \
	"$FT" failure --path "$SPIRAL" --failure-mode free --trace "$tmp/no" -o "$tmp/no"
printf 'length 1 1 1\nmass 1/3 1/3 0\ninertia 1/36 1/36 0\n' >"$tmp/ml.robot"
fails 1 "$P failure: --failure-mode free: joint 3 cannot swing free: the links beyond it have no mass or inertia (M_ff is singular)" \
	"a massless free last link" "$FT" --robot "$tmp/ml.robot" failure --path "$SPIRAL" --at 98 --failure-mode free -o "$tmp/no"
check "no output after any of these errors" test ! -e "$tmp/no"
done_testing
