# ftanalyze workspace: the paper's arm's annuli against closed forms derived
# here (awk), areas against pi (b^2 - a^2) of the printed radii, the locked
# arm's annulus, the optimum's limits read back, csv, the boundary circles,
# and bad input of every kind.
. "$(dirname "$0")/lib.sh"
P="ftanalyze:"
no_input

# unit links, joints 2 and 3 in [90, 105] and [90, 115]: before a failure
# the least |tip| is at a corner; joint 2 (or 3) locked at alpha leaves
# segments 2 cos(alpha / 2) and 1, so r >= |2 cos 45 - 1| = sqrt 2 - 1;
# joint 1 locked anywhere needs r + 1 <= 2
"$FT" workspace --artificial -,90:105,90:115 -P 17 >"$tmp/w"
check "workspace runs" test $? -eq 0
awk 'function c(d) { return cos(d * atan2(0, -1) / 180) }
	function dist(a, b) { x = 1 + c(a) + c(a + b); y = sqrt(1 - c(a)^2) * (a > 0 ? 1 : -1); s = 0; return 0 }
	$1 == "reachable" { if ($5^2 > 1e-28 || ($6 - 3)^2 > 1e-28) bad = 1; r++ }
	$1 == "tolerant" { if (($5 - (sqrt(2) - 1))^2 > 1e-18 || ($6 - 1)^2 > 1e-18) bad = 1; t++ }
	!/^#/ { pi = atan2(0, -1); if ($7 != 0 && (($7 - pi * ($6^2 - $5^2)) / $7)^2 > 1e-20) bad = 1 }
	END { exit bad || r != 1 || t != 1 }' "$tmp/w"
check "reachable [0, 3]; tolerant [sqrt 2 - 1, 1]; each area pi (r_out^2 - r_in^2)" test $? -eq 0
# the pre-failure annulus: the least |tip| over the box, by the awk's own
# scan of its edges (the least of 1 + e(a) + e(a + b) is on an edge here)
awk 'BEGIN { pi = atan2(0, -1); m = 9
	for (i = 0; i <= 15000; i++) for (e = 0; e < 4; e++) {
		a = (e == 0 ? 90 : e == 1 ? 105 : 90 + 15 * i / 15000) * pi / 180
		b = (e == 2 ? 90 : e == 3 ? 115 : 90 + 25 * i / 15000) * pi / 180
		x = 1 + cos(a) + cos(a + b); y = sin(a) + sin(a + b); d = sqrt(x * x + y * y); if (d < m) m = d }
	printf "%.17g\n", m }' >"$tmp/min"
awk -v m="$(cat "$tmp/min")" '$1 == "prefailure" { if (($5 - m)^2 > 1e-12 || ($6 - 1)^2 > 1e-18) bad = 1; n++ }
	END { exit bad || n != 1 }' "$tmp/w"
check "prefailure: r_in the least |tip| over the box (awk edge scan, to 1e-6), r_out 1 (at 90, 90) to 1e-9" test $? -eq 0
grep -q '^# failure-tolerant area 2.60258056[0-9]* m^2.*most restrictive failure: joint [23]$' "$tmp/w"
check "the summary: area 2 pi (sqrt 2 - 1) = 2.60258 and the binding failure" test $? -eq 0

# the locked arm: joint 2 at 100 degrees, annulus [|m - 1|, m + 1] about the base
"$FT" workspace --lock 2@100 -P 17 >"$tmp/l"
awk '$1 == "locked" { m = 2 * cos(50 * atan2(0, -1) / 180); if (($5 - (m - 1))^2 > 1e-26 || ($6 - (m + 1))^2 > 1e-26 || $3 != 0 || $4 != 0) bad = 1; n++ }
	END { exit bad || n != 1 }' "$tmp/l"
check "--lock 2@100: the annulus [2 cos 50 - 1, 2 cos 50 + 1]" test $? -eq 0
"$FT" workspace --lock 1@30 -P 17 >"$tmp/l"
awk '$1 == "locked" { pi = atan2(0, -1); if (($3 - cos(pi / 6))^2 > 1e-28 || ($4 - 0.5)^2 > 1e-28 || $5^2 > 1e-28 || ($6 - 2)^2 > 1e-28) bad = 1; n++ }
	END { exit bad || n != 1 }' "$tmp/l"
check "--lock 1@30: the annulus [0, 2] about (cos 30, sin 30)" test $? -eq 0

# the optimum: its limits, read back through --artificial, give its area
"$FT" workspace --optimize -P 17 >"$tmp/o"
check "--optimize runs" test $? -eq 0
lim=$(sed -n 's/^# artificial limits (degrees; - for the physical range): \(.*\) (optimal, --optimize)$/\1/p' "$tmp/o" | tr ' ' ',')
"$FT" workspace --artificial "$lim" -P 17 >"$tmp/back"
a1=$(awk '$1 == "tolerant" { print $7 }' "$tmp/o"); a2=$(awk '$1 == "tolerant" { print $7 }' "$tmp/back")
awk -v a="$a1" -v b="$a2" 'BEGIN { exit !(a > 2.6 && (a - b)^2 < 1e-16) }'
check "the optimal limits ($lim) read back give the same area ($a1)" test $? -eq 0

grep -q '^# optimizer: Nelder-Mead simplex multistart, its best polished by a projected gradient ascent on the limits (gradient sampling at kinks, a compass search last) from 16 Halton starts; [0-9]* trial areas evaluated$' "$tmp/o"
check "--optimize: the header names the optimizer and counts its evaluations" test $? -eq 0
# the simplex alone reaches no larger area; the closed form 2 pi (sqrt 2 - 1) bounds both
"$FT" workspace --optimize --optimizer simplex -P 17 >"$tmp/os"
check "--optimizer simplex runs" test $? -eq 0
a3=$(awk '$1 == "tolerant" { print $7 }' "$tmp/os")
awk -v g="$a1" -v s="$a3" 'BEGIN { w = 2 * atan2(0, -1) * (sqrt(2) - 1); exit !(s <= g + 1e-12 && (g - w)^2 < 1e-16 && (s - w)^2 < 1e-14) }'
check "--optimizer simplex: area $a3 <= the gradient method's $a1, both 2 pi (sqrt 2 - 1) to 1e-7 and 1e-8" test $? -eq 0
"$FT" workspace --optimize -P 17 -T 1 >"$tmp/o1"
cmp -s "$tmp/o1" "$tmp/o"
check "--optimize -T 1: the same bytes as on every processor" test $? -eq 0
fails 2 "$P --optimizer: 'newton' is not gradient or simplex" "--optimizer: bad" "$FT" workspace --optimize --optimizer newton
fails 2 "$P workspace: --optimizer chooses --optimize's method: give --optimize too" "--optimizer without --optimize" \
	"$FT" workspace --optimizer simplex

# a physical limit on joint 3 (the lock-angle branch and bound): the optimum
# read back is a local maximum, no change of 1e-3 rad in one limit raising
# its area by more than 1e-7 of it
"$FT" --limits -,-,-150:150 workspace --optimize --starts 2 -P 17 >"$tmp/ol"
check "--optimize with joint 3 limited runs" test $? -eq 0
set -- $(sed -n 's/^# artificial limits (degrees; - for the physical range): \(.*\) (optimal, --optimize)$/\1/p' "$tmp/ol")
al=$(awk '$1 == "tolerant" { s += $7 } END { printf "%.17g", s }' "$tmp/ol")
bad=0 tried=0
for i in 1 2 3 4; do
	for sg in -1 1; do
		art=$(echo "$2 $3" | awk -v i=$i -v sg=$sg '{ split($1 ":" $2, v, ":"); v[i] += sg * 0.001 * 180 / atan2(0, -1)
			if (v[1] > v[2] || v[3] > v[4] || v[3] < -150 || v[4] > 150) print "skip"; else printf "-,%.17g:%.17g,%.17g:%.17g", v[1], v[2], v[3], v[4] }')
		[ "$art" = skip ] && continue
		a=$("$FT" --limits -,-,-150:150 workspace --artificial "$art" -P 17 | awk '$1 == "tolerant" { s += $7 } END { printf "%.17g", s }')
		awk -v a="$a" -v b="$al" 'BEGIN { exit !(a <= b * (1 + 1e-7)) }' || bad=1
		tried=$((tried + 1))
	done
done
check "--optimize with joint 3 limited: area $al > 0.4, a local maximum ($tried changes of 1e-3 rad)" test $bad -eq 0 -a $tried -ge 4 -a "$(awk -v a="$al" 'BEGIN { print (a > 0.4) }')" -eq 1

# csv and the boundary circles
"$FT" workspace --artificial -,90:105,90:115 -f csv --boundary "$tmp/b" >"$tmp/c"
awk -F, 'NR == 1 { if ($0 != "set,annulus,centre_x,centre_y,r_in,r_out,area,area_error") bad = 1; next }
	{ if (NF != 8) bad = 1; n++ } END { exit bad || n != 3 }' "$tmp/c"
check "csv: the header row, then 3 rows of 8 fields" test $? -eq 0
awk '!/^#/ && NF == 4 { r = sqrt($3^2 + $4^2); if ($1 == "tolerant" && (r - 1)^2 > 1e-18 && (r - (sqrt(2) - 1))^2 > 1e-18) bad = 1; n++ }
	END { exit bad || n == 0 }' "$tmp/b"
check "--boundary: the tolerant circles have radii 1 and sqrt 2 - 1" test $? -eq 0


# the certified cells: joint 1 limited, so auto takes them; the header
# names the method, each row's area is the middle of its bracket, and an
# IN cell's centre lies within 2 of the tip of link 1 at some angle in
# [0, 90] (links 2, 3 free reach the disc of radius 2 about it; awk's own
# scan of joint 1)
"$FT" --limits 0:90,-,- workspace --depth 6 -P 17 --boundary "$tmp/cells" >"$tmp/g"
check "joint 1 limited: runs" test $? -eq 0
grep -q '^# method: certified cells, a quadtree of depth 6 over ' "$tmp/g"
check "joint 1 limited: the header names the certified cells" test $? -eq 0
awk '!/^#/ { if (NF != 7 || $3 < 0 || $4 > $5 || (($2 - ($4 + $5) / 2)^2 > 1e-20) || ($3 - ($5 - $4) / 2)^2 > 1e-20) bad = 1; n++ }
	$1 == "reachable" { pi = atan2(0, -1); if ($5 < 4 * pi || $5 > 9 * pi) bad = 1 }
	END { exit bad || n != 3 }' "$tmp/g"
check "cells: 3 rows, area the middle of [area_lo, area_hi], the reachable bracket's top in [4 pi, 9 pi]" test $? -eq 0
awk '!/^#/ { if (NF != 5 || ($2 != "in" && $2 != "unknown") || $5 <= 0) bad = 1; n++ }
	$1 == "reachable" && $2 == "in" { m = 9; for (t = 0; t <= 900; t++) { a = t / 10 * atan2(0, -1) / 180
		d = sqrt(($3 - cos(a))^2 + ($4 - sin(a))^2); if (d < m) m = d }; if (m > 2 + 1e-3) bad = 1; k++ }
	END { exit bad || n == 0 || k == 0 }' "$tmp/cells"
check "--boundary with cells: set state x y half; IN cells within 2 of link 1's tip" test $? -eq 0
"$FT" workspace --method grid --depth 5 >"$tmp/g2"
check "--method grid on a free joint 1 runs" test $? -eq 0
awk '$1 == "reachable" { pi = atan2(0, -1); if (!($4 <= 9 * pi && 9 * pi <= $5)) bad = 1; n++ } END { exit bad || n != 1 }' "$tmp/g2"
check "--method grid: the reachable bracket holds pi 3^2" test $? -eq 0
"$FT" workspace --method annuli --artificial -,90:105,90:115 -P 17 >"$tmp/a1"
cmp -s "$tmp/a1" "$tmp/w"
check "--method annuli and auto give the same bytes where joint 1 is free" test $? -eq 0
printf 'name limited\nlength 1 0.8 0.6\nmass 1 1 1\nlimits -60:60 - -150:150\n' >"$tmp/lim.robot"
"$FT" --robot "$tmp/lim.robot" workspace --depth 5 --lock 2@40 >"$tmp/g3" 2>"$tmp/e3"
check "a robot file with joint 1 limited, --lock: runs" test $? -eq 0
grep -q '^locked' "$tmp/g3"
check "a robot file with joint 1 limited, --lock: the locked row" test $? -eq 0
# --optimize on the cells (joint 1 limited), coarse (--depth 6: the search
# at depths 4 and 5) from the start -20:20,-30:30,-90:90: the header says
# what was optimized and that it is not certified; the limits found, read
# back through --artificial, give the same tolerant row (the rows certify
# these limits); they are inside the physical range 0:90 of joint 1; the
# certified lower bound is no less than the start's; -T 1 and -T 2 agree
"$FT" --limits -60:60,-,-150:150 --lengths 1,0.8,0.6 workspace --depth 6 --artificial -20:20,-30:30,-90:90 -P 17 >"$tmp/gs"
"$FT" --limits -60:60,-,-150:150 --lengths 1,0.8,0.6 workspace --optimize --starts 2 --depth 6 --artificial -20:20,-30:30,-90:90 -P 17 -T 2 >"$tmp/go"
check "--optimize on the cells runs" test $? -eq 0
grep -q '^# optimizer: on the cells, every joint.s limits: .*maximizing area(IN) at depth [45], its best polished at depth 5 .* from 2 Halton starts; [0-9]* trial sets evaluated; optimal for that figure as far as the search found, not certified: the rows below certify these limits. sets at depth 6; ' "$tmp/go"
check "--optimize on the cells: the header names the figure, the depths and that it is not certified" test $? -eq 0
lim=$(sed -n 's/^# artificial limits (degrees; - for the physical range): \(.*\) (optimal, --optimize)$/\1/p' "$tmp/go" | tr ' ' ',')
"$FT" --limits -60:60,-,-150:150 --lengths 1,0.8,0.6 workspace --depth 6 --artificial "$lim" -P 17 >"$tmp/gb"
grep '^tolerant' "$tmp/go" >"$tmp/t1"; grep '^tolerant' "$tmp/gb" >"$tmp/t2"
cmp -s "$tmp/t1" "$tmp/t2"
check "--optimize on the cells: the limits ($lim) read back give the same tolerant row" test $? -eq 0
echo "$lim" | awk -F, '{ split($1, a, ":"); exit !(NF == 3 && a[1] >= -60 && a[2] <= 60 && a[1] <= a[2]) }'
check "--optimize on the cells: joint 1's limits inside its physical -60:60" test $? -eq 0
awk 'FNR == 1 { f++ } $1 == "tolerant" { lo[f] = $4 } END { exit !(lo[2] >= lo[1] && lo[2] > 0) }' "$tmp/gs" "$tmp/go"
check "--optimize on the cells: the certified lower bound no less than the start's" test $? -eq 0
"$FT" --limits -60:60,-,-150:150 --lengths 1,0.8,0.6 workspace --optimize --starts 2 --depth 6 --artificial -20:20,-30:30,-90:90 -P 17 -T 1 >"$tmp/go1"
cmp -s "$tmp/go" "$tmp/go1"
check "--optimize on the cells -T 1: the same bytes as -T 2" test $? -eq 0
# without a start (the search's own limits), read back likewise
"$FT" --limits 0:90,-,- workspace --optimize --starts 2 --depth 6 -P 17 -T 2 >"$tmp/gn"
lim=$(sed -n 's/^# artificial limits (degrees; - for the physical range): \(.*\) (optimal, --optimize)$/\1/p' "$tmp/gn" | tr ' ' ',')
"$FT" --limits 0:90,-,- workspace --depth 6 --artificial "$lim" -P 17 >"$tmp/gnb"
grep '^tolerant' "$tmp/gn" >"$tmp/t1"; grep '^tolerant' "$tmp/gnb" >"$tmp/t2"
cmp -s "$tmp/t1" "$tmp/t2" && ! grep -q -e '--artificial' "$tmp/gn"
check "--optimize on the cells, no start: the limits found ($lim) read back give the same tolerant row" test $? -eq 0
fails 2 "$P --method: 'fast' is not annuli, grid or auto" "--method: bad" "$FT" workspace --method fast
fails 2 "$P --depth: 15 is out of range [1, 14]" "--depth: too deep" "$FT" workspace --depth 15
fails 2 "$P workspace: joint 1 has limits (physical or --artificial): the workspace is computed for arms whose first joint turns freely, where every workspace is a union of annuli about the base" \
	"--method annuli with joint 1 limited: refused" "$FT" workspace --method annuli --artificial 0:10,-,-

# bad input
fails 2 "$P workspace: joint 3: the artificial range (or the lock angle) is not inside the joint's physical limits" \
	"artificial outside physical: refused" "$FT" --limits -,-,-30:30 workspace --artificial -,-,0:40
fails 2 "$P --failures: 2 joints locked of 3 leave no workspace of area (1 to 1 for this robot)" \
	"K = 2 on 3 links: refused" "$FT" workspace -k 2
fails 2 "$P workspace: when joint 1 locks, joint 2 becomes the locked arm's base, and it has physical limits: that workspace is not an annulus, which this command does not compute yet" \
	"joint 2 limited, --method annuli: refused" "$FT" --limits -,-90:90,- workspace --method annuli
fails 2 "$P workspace: --optimize finds the artificial limits: give it or --artificial, not both (on the annuli; on the certified cells --artificial is a start)" \
	"--optimize with --artificial on the annuli" "$FT" workspace --optimize --artificial -,-,-
fails 2 "$P --artificial: 2 values but the robot has 3 joints" "--artificial: too few" "$FT" workspace --artificial -,-
fails 2 "$P --artificial: joint 2: 'x' is not LO:HI (degrees) or - (no limit)" "--artificial: not a range" \
	"$FT" workspace --artificial -,x,-
fails 2 "$P --lock: '4@10' is not J@A with a joint 1 to 3 and an angle in degrees" "--lock: no joint 4" \
	"$FT" workspace --lock 4@10
fails 2 "$P --lock: more than 1 joints locked leave no workspace of area (the robot has 3)" "--lock: two on 3 links" \
	"$FT" workspace --lock 2@10,3@20
fails 2 "$P workspace: a robot of 2 links keeps no workspace of area after a failure (3 to 32 links)" "2 links" \
	"$FT" --lengths 1,1 --masses 1,1 workspace
fails 2 "$P --boundary: '$tmp/same' is also -o's file: each output needs its own" "--boundary and -o one file" \
	"$FT" workspace -o "$tmp/same" --boundary "$tmp/same"
check "nothing written for a refused command" test ! -e "$tmp/same"
done_testing
