# ftanalyze simulate and the path format: the spiral's clues, tracking on the
# path, the corners, the paper's t = 75 configuration, locked joints on the
# way (--lock, 3 and 5 links), and bad paths and options.
. "$(dirname "$0")/lib.sh"
P="ftanalyze:"
SPIRAL=$SRC/data/paths/spiral.path
# the first reconstruction, for the tests of features calibrated on it
OLD=$SRC/tests/cli/spiral-v1.path
# the path's end time, from its waypoints and speed
END=$(awk '$1 == "speed" { v = $2 } $1 == "point" { n++; if (n > 1) t += sqrt(($2 - x)^2 + ($3 - y)^2) / v; x = $2; y = $3 } END { printf "%.17g", t }' "$SPIRAL")
END6=$(awk -v t="$END" 'BEGIN { printf "%.6g", t }')
no_input
"$FT" inverse --radii 0:3:0.01 -o "$tmp/inv"

# the reconstruction meets section VI's clues (read back through simulate)
"$FT" simulate --path "$SPIRAL" --method inverse --table "$tmp/inv" --dt 0.05 -P 17 --no-header >"$tmp/si"
awk '{ t[NR] = $1; s[NR] = $2; x[NR] = $3; y[NR] = $4 }
	END { n = 0
	      for (i = 2; i <= NR; i++) if (t[i] == t[i-1] && s[i] != s[i-1]) c[++n] = t[i]
	      ok = n == 17 && (c[1] - 20)^2 < 1e-18 && (c[2] - 40)^2 < 1e-18 && (c[3] - 55)^2 < 1e-18
	      for (i = 1; i <= NR; i++) if ((t[i] - 75)^2 < 1e-18) ok = ok && (x[i]^2 + (y[i] - 1)^2 < 1e-24)
	      exit !ok }' "$tmp/si"
check "the spiral turns at t = 20, 40 and 55 (17 corners) and passes x = [0, 1] at t = 75" test $? -eq 0
awk 'NR > 1 && $1 > p && $2 == s { v = sqrt(($3 - a)^2 + ($4 - b)^2) / ($1 - p); if (!mn || v < mn) mn = v; if (v > mx) mx = v }
	{ p = $1; s = $2; a = $3; b = $4; r = sqrt($3^2 + $4^2); if (r > rmax) rmax = r; if (!rmin || r < rmin) rmin = r }
	END { exit !((mx - mn) < 1e-9 && rmin < 0.11 && rmax > 2.89) }' "$tmp/si"
check "at constant speed, from r = 2.9 to r = 0.1" test $? -eq 0

# the inverse function: on the path exactly, the optimum at t = 75
awk '$NF > 1e-12 { bad = 1 } END { exit bad }' "$tmp/si"
check "the inverse function puts the end effector on the path (1e-12)" test $? -eq 0
awk '($1 - 75)^2 < 1e-18 { if (($8 - 60)^2 > 1e-12 || ($9 - 120)^2 > 1e-12 || ($12 - sqrt(0.5))^2 > 1e-24) bad = 1; n++ } END { exit bad || n != 2 }' "$tmp/si"
check "at t = 75 the kfm inverse is at the global optimum (60, 120), kfm = sqrt(1/2)" test $? -eq 0
awk 'NR > 2 && $2 == s2 && s2 == s1 && $1 - p2 > 0.09 {
	a = ($7 - p7)^2 + ($8 - p8)^2 + ($9 - p9)^2
	q = sqrt(a) / ($1 - p2) * atan2(0, -1) / 180
	if ((q - m1)^2 > (0.01 * m1 + 1e-3)^2) bad++; n++ }
	{ p2 = p1; p1 = $1; s2 = s1; s1 = $2; p7 = q7; p8 = q8; p9 = q9; q7 = $7; q8 = $8; q9 = $9; m1 = $10 }
	END { exit bad > n / 100 || n < 1000 }' "$tmp/si"
check "its joint-velocity norm matches central differences of its angles in time (1%, but where the inverse bends at r = 1)" test $? -eq 0

# the pseudoinverse: open loop stays on the path; a corner shows a jump in |theta-dot|
"$FT" simulate --path "$SPIRAL" --dt 0.05 -P 17 --no-header >"$tmp/sp"
awk '$NF > 1e-9 { bad = 1 } END { exit bad }' "$tmp/sp"
check "the pseudoinverse tracks the spiral open loop to 1e-9 m (odeiv2 tolerance 1e-10)" test $? -eq 0
awk '($1 - 95)^2 < 1e-18 { q[++n] = $10; x[n] = $5 } END { exit !(n == 2 && (q[1] - q[2])^2 > 1e-4 && x[1] == x[2]) }' "$tmp/sp"
check "at the corner t = 95 one position, two joint-velocity norms" test $? -eq 0
"$FT" simulate --path "$SPIRAL" --dt 0.05 -P 17 --no-header --table "$tmp/inv" | head -1 | cut -d' ' -f7-9 >"$tmp/a"
head -1 "$tmp/si" | cut -d' ' -f7-9 >"$tmp/b"
check "both start from the inverse function's configuration" cmp "$tmp/a" "$tmp/b"
# closed loop: an initial error of the end effector decays as exp(-K t)
init=$(head -1 "$tmp/si" | awk '{ printf "%.17g,%.17g,%.17g", $7, $8 + 1, $9 }')
"$FT" simulate --path "$SPIRAL" --initial "$init" --gain 2 --dt 0.5 -P 17 --no-header >"$tmp/sg"
awk 'NR == 1 { e0 = $NF } $1 == 2 { e2 = $NF } END { exit !(e0 > 1e-3 && (e2 / (e0 * exp(-4)) - 1)^2 < 0.05^2) }' "$tmp/sg"
check "--gain 2: an initial tracking error decays as exp(-2 t) (5%)" test $? -eq 0

# bad paths and options
p() { printf "$1" >"$tmp/bad.path"; }
p 'speed 0.1\npoint 1 0\npont 1 1\n'
fails 1 "$P $tmp/bad.path:3: unknown key 'pont'" "unknown key in a path" "$FT" simulate --path "$tmp/bad.path"
p 'point 1 0\npoint 1 1\n'
fails 1 "$P $tmp/bad.path: waypoints need a 'speed' line" "waypoints without a speed" "$FT" simulate --path "$tmp/bad.path"
p 'speed 0.1\npoint 1 0\npoint 1 0\n'
fails 1 "$P $tmp/bad.path:3: the same point as the line before: a segment of length 0" "a zero-length segment" \
	"$FT" simulate --path "$tmp/bad.path"
p 'speed -1\npoint 1 0\npoint 1 1\n'
fails 1 "$P $tmp/bad.path:1: speed -1 is not positive" "a negative speed" "$FT" simulate --path "$tmp/bad.path"
p 'sample 0 1 0\nsample 0 1 1\n'
fails 1 "$P $tmp/bad.path:2: time 0 does not exceed the previous sample's 0" "samples out of order" \
	"$FT" simulate --path "$tmp/bad.path"
p 'speed 0.1\npoint 1 0\nsample 1 1 1\n'
fails 1 "$P $tmp/bad.path:3: 'point' and 'sample' lines do not mix" "points and samples mixed" \
	"$FT" simulate --path "$tmp/bad.path"
p 'speed 0.1\npoint 1 nan\n'
fails 1 "$P $tmp/bad.path:2: 'point' value 2: 'nan' is not a finite number" "NaN in a path" \
	"$FT" simulate --path "$tmp/bad.path"
p 'speed 0.1\npoint 1 0\n'
fails 1 "$P $tmp/bad.path: a path needs at least 2 points, found 1" "a path of one point" \
	"$FT" simulate --path "$tmp/bad.path"
p 'speed 0.1\npoint 1 0\npoint 4 0\n'
fails 1 "$P $tmp/bad.path: point 2, (4, 0), is 4 m from the base, beyond the reach of 3 m" "a path that leaves the workspace" \
	"$FT" simulate --path "$tmp/bad.path"
p 'speed 1\nstart 1e6\npoint 1 0\npoint 1 1e-12\n'
fails 1 "$P $tmp/bad.path: segment 1, 1e-12 m long, is too short for its time 1000000 to advance at speed 1" \
	"a segment too short for its time to advance (found by fuzzing)" "$FT" simulate --path "$tmp/bad.path"
fails 1 "$P /nonexistent.path: cannot open: No such file or directory" "a missing path" \
	"$FT" simulate --path /nonexistent.path
fails 2 "$P simulate: give the path to follow with --path FILE" "no path" "$FT" simulate
fails 2 "$P --method: unknown method 'magic' (pinv, gradient or inverse)" "unknown method" "$FT" simulate --path "$SPIRAL" --method magic
fails 2 "$P --initial: 2 angles for a robot of 3 joints" "a short initial configuration" \
	"$FT" simulate --path "$SPIRAL" --initial 1,2
fails 2 "$P --dt: '0' is not a positive number" "zero time step" "$FT" simulate --path "$SPIRAL" --dt 0
fails 2 "$P simulate: --initial is required for a robot of 4 joints unless an inverse table gives the start" \
	"4 links with the pseudoinverse and neither --initial nor a table" \
	"$FT" --lengths 1,1,0.5,0.5 --masses 1,1,1,1 simulate --path "$SPIRAL"

# --lock: the kfm inverse, joint 3 locked at t = 75 (a corner of the
# spiral): the rest of the path completes (section VI), joint 3 frozen
"$FT" simulate --path "$SPIRAL" --method inverse --table "$tmp/inv" --lock 3@75 --dt 0.5 -P 17 >"$tmp/l3"
check "--lock 3@75 with the kfm inverse: the run completes" test $? -eq 0
check "--lock: the header lists the lock" grep -q '^# locks: joint 3 at t = 75; from each on the pseudoinverse' "$tmp/l3"
check "--lock: the column names end with locked" grep -q '^# t segment xd yd x y theta1 theta2 theta3 qdot km kfm err locked$' "$tmp/l3"
awk '!/^#/ && $1 == 75 { s = s " " $2 ":" $14 } END { exit s != " 5:- 6:- 6:3" }' "$tmp/l3"
check "--lock at a corner: the corner's two rows, then the lock's, locked 3" test $? -eq 0
awk -v E="$END" '!/^#/ { if ($14 == "3") { if (v == "") v = $9; if ($9 != v) bad = 1; n++ } else if (n) bad = 1
	if ($13 > 1e-9) bad = 1; last = $1 } END { exit bad || n < 40 || (last - E)^2 > 1e-12 }' "$tmp/l3"
check "--lock 3@75: from the lock to the end theta3 is exactly the same, the end effector on the path (1e-9)" test $? -eq 0
"$FT" simulate --path "$SPIRAL" --method inverse --table "$tmp/inv" --dt 0.5 -P 17 --no-header >"$tmp/i3"
"$FT" simulate --path "$SPIRAL" --method inverse --table "$tmp/inv" --lock 3@75 --dt 0.5 -P 17 --no-header |
	awk '$1 < 75 || ($1 == 75 && $14 == "-") { NF = 13; print }' >"$tmp/l3b"
awk '$1 <= 75' "$tmp/i3" >"$tmp/i3b"
check "--lock: before the lock, the rows of the run without it" cmp "$tmp/i3b" "$tmp/l3b"

# a 5-link arm from --initial: joint 2 at t = 1.25, then joints 1 and 4 at
# once at t = 3, each row at a lock twice, the locked angles frozen
R5="--lengths 0.5,0.4,0.3,0.2,0.1 --masses 5,4,3,2,1"
awk 'BEGIN { d = atan2(0, -1) / 180; split("0.5,0.4,0.3,0.2,0.1", L, ","); split("10,20,30,40,50", A, ",")
	for (i = 1; i <= 5; i++) { a += A[i] * d; x += L[i] * cos(a); y += L[i] * sin(a) }
	printf "speed 0.05\npoint %.17g %.17g\npoint %.17g %.17g\npoint %.17g %.17g\n", x, y, x - 0.2, y + 0.1, x - 0.3, y - 0.1 }' >"$tmp/p5"
"$FT" $R5 simulate --path "$tmp/p5" --initial 10,20,30,40,50 --lock 1+4@3 --lock 2@1.25 --dt 0.25 -P 17 >"$tmp/l5"
check "5 links, --lock 2@1.25 --lock 1+4@3: the run completes" test $? -eq 0
check "5 links: the header lists the locks in time" grep -q '^# locks: joint 2 at t = 1.25; joints 1+4 at t = 3; ' "$tmp/l5"
awk '!/^#/ && ($1 == 1.25 || $1 == 3) { s = s " " $1 ":" $NF } END { exit s != " 1.25:- 1.25:2 3:2 3:1+2+4" }' "$tmp/l5"
check "5 links: each lock's row twice, before and after" test $? -eq 0
awk '!/^#/ { if ($NF != "-") { if (t2 == "") t2 = $8; if ($8 != t2) bad = 1 }
	if ($NF == "1+2+4") { if (t1 == "") { t1 = $7; t4 = $10 } if ($7 != t1 || $10 != t4) bad = 1; n++ }
	if ($(NF - 1) > 1e-9) bad = 1 } END { exit bad || n < 20 }' "$tmp/l5"
check "5 links: theta2 frozen from 1.25, theta1 and theta4 from 3, on the path (1e-9)" test $? -eq 0

# the locked arm loses the path: joints 2 and 3 of the kfm inverse locked at
# t = 75.25 leave the circle about the base through the end effector, which
# the row of 75.5 is off; every row before it is written
fails 1 "$P simulate: t = 75.5: the path leaves the workspace of the arm with joints 2+3 locked" \
	"--lock 2+3 on a 3-link arm: the path leaves the circle at the next row" \
	"$FT" simulate --path "$SPIRAL" --method inverse --table "$tmp/inv" --lock 2+3@75.25 --dt 0.5 --no-header
awk 'END { exit !($1 == 75.25 && $NF == "2+3") }' "$tmp/out"
check "the rows before it written, the last the lock's" test $? -eq 0
fails 1 "$P simulate: t = 75.5: the path leaves the workspace of the arm with joints 2+3 locked" \
	"the same with -o: the message, and no file" \
	"$FT" simulate --path "$SPIRAL" --method inverse --table "$tmp/inv" --lock 2+3@75.25 --dt 0.5 -o "$tmp/lost"
check "a run that loses the path publishes no -o file" test ! -e "$tmp/lost"
"$FT" simulate --path "$SPIRAL" --lock 2@40 --dt 1 --no-header >"$tmp/l2" 2>"$tmp/l2e"
check "the pseudoinverse with joint 2 locked at 40 ends singular (status 1), with a message naming the lock" \
	sh -c '[ $0 -eq 1 ] && grep -q "^ftanalyze: simulate: the integration failed at t = .* (a singular configuration of the arm with joint 2 locked?)$" "$1"' $? "$tmp/l2e"

# --lock: bad values, each a usage error naming the option, nothing written
no_output() { check "$1: no -o file" test ! -e "$tmp/no"; }
fails 2 "$P --lock: '0@1': joint 0 is not a joint (they are numbered from 1)" "--lock 0@1" \
	"$FT" simulate --path "$SPIRAL" --lock 0@1 -o "$tmp/no"
fails 2 "$P --lock: '9@1': joint 9 is not a joint of this robot (1 to 3)" "--lock 9@1 on 3 links" \
	"$FT" simulate --path "$SPIRAL" --lock 9@1 -o "$tmp/no"
fails 2 "$P --lock: '6@1': joint 6 is not a joint of this robot (1 to 5)" "--lock 6@1 on 5 links" \
	"$FT" $R5 simulate --path "$tmp/p5" --initial 10,20,30,40,50 --lock 6@1 -o "$tmp/no"
fails 2 "$P --lock: '2@': time '' is not a finite number" "--lock 2@" "$FT" simulate --path "$SPIRAL" --lock 2@ -o "$tmp/no"
fails 2 "$P --lock: '2@x': time 'x' is not a finite number" "--lock 2@x" "$FT" simulate --path "$SPIRAL" --lock 2@x
fails 2 "$P --lock: '2' is not JOINT@TIME (such as 2@40, or 1+3@40 for two joints at once)" "--lock 2" \
	"$FT" simulate --path "$SPIRAL" --lock 2
fails 2 "$P --lock: '@40': '' is not a joint number" "--lock @40" "$FT" simulate --path "$SPIRAL" --lock @40
fails 2 "$P --lock: '1+@40': '' is not a joint number" "--lock 1+@40" "$FT" simulate --path "$SPIRAL" --lock 1+@40
fails 2 "$P --lock: '-1@40': '-1' is not a joint number" "--lock -1@40" "$FT" simulate --path "$SPIRAL" --lock -1@40
fails 2 "$P --lock: '1+1@40': joint 1 given twice" "--lock 1+1@40" "$FT" simulate --path "$SPIRAL" --lock 1+1@40
fails 2 "$P --lock: '2@-1': time -1 is not inside the path's time 0 to $END6" "--lock 2@-1, before the path" \
	"$FT" simulate --path "$SPIRAL" --lock 2@-1 -o "$tmp/no"
fails 2 "$P --lock: '2@0': time 0 is not inside the path's time 0 to $END6" "--lock at the path's start" \
	"$FT" simulate --path "$SPIRAL" --lock 2@0
fails 2 "$P --lock: '2@200': time 200 is not inside the path's time 0 to $END6" "--lock after the path" \
	"$FT" simulate --path "$SPIRAL" --lock 2@200
fails 2 "$P --lock: joint 2 locks twice ('2@40' and '2@50')" "--lock 2@40 --lock 2@50" \
	"$FT" simulate --path "$SPIRAL" --lock 2@40 --lock 2@50 -o "$tmp/no"
fails 2 "$P --lock: joint 3 locks twice ('1+3@40' and '3@50')" "--lock 1+3@40 --lock 3@50" \
	"$FT" simulate --path "$SPIRAL" --lock 1+3@40 --lock 3@50
fails 2 "$P simulate: option '--lock' needs a value" "--lock without its value" "$FT" simulate --path "$SPIRAL" --lock
no_output "every bad --lock"
check "usage errors print nothing on stdout" test ! -s "$tmp/out"

# runs that always end: rows, path times, tolerance, gain and integrator
# steps are bounded; each case under timeout 10, so that it cannot hang.
# Samples at 0, 3 and 5 s: at --dt 1 rows at t = 0 ... 5 (6 times), the
# corner at 3 twice: 7 rows; at --dt 2^-21 the times k 2^-21, k = 0 ...
# 5 2^21 (10485761), the corner at 3 = 3 2^21 dt twice: 10485762 rows.
printf 'sample 0 1 0\nsample 3 1 1\nsample 5 0.5 1\n' >"$tmp/s.path"
timeout 10 "$FT" simulate --path "$tmp/s.path" --dt 1 --max-rows 7 --no-header >"$tmp/r7" 2>&1
check "--max-rows 7: a path of 5 s at --dt 1 with one corner makes its 7 rows" \
	awk 'END { exit !(NR == 7) }' "$tmp/r7"
fails 2 "$P --dt: a path of 5 s in steps of 1 s asks for 7 rows; the limit is 6 (use a larger --dt or raise --max-rows)" \
	"--max-rows 6: one row too many, refused with the count" \
	timeout 10 "$FT" simulate --path "$tmp/s.path" --dt 1 --max-rows 6
fails 2 "$P --dt: a path of 5 s in steps of 4.76837e-07 s asks for 10485762 rows; the limit is 10000000 (use a larger --dt or raise --max-rows)" \
	"the default limit of 10 million rows, before any row" \
	timeout 10 "$FT" simulate --path "$tmp/s.path" --dt 4.76837158203125e-07
fails 2 "$P --dt: a path of 5 s in steps of 4.76837e-07 s asks for 10485762 rows; the limit is 10485761 (use a larger --dt or raise --max-rows)" \
	"the inverse function has the same rows and limit" \
	timeout 10 "$FT" simulate --path "$tmp/s.path" --method inverse --table "$tmp/inv" --dt 4.76837158203125e-07 --max-rows 10485761
fails 2 "$P --max-rows: 0 is out of range [1, 1000000000000000]" "--max-rows 0" \
	timeout 10 "$FT" simulate --path "$tmp/s.path" --max-rows 0
p 'speed 1e-300\npoint 1 0\npoint 1 1\n'
fails 1 "$P $tmp/bad.path:1: speed 1e-300 is too low: the path would end at t = 1e+300 s, beyond the limit of 1e+09 s on a path's times" \
	"a speed so low that the path would last 1e300 s" timeout 10 "$FT" simulate --path "$tmp/bad.path"
p 'sample 0 1 0\nsample 1e300 1 1\n'
fails 1 "$P $tmp/bad.path:2: time 1e+300 is beyond the limit of 1e+09 s on a path's times" \
	"a sample at t = 1e300" timeout 10 "$FT" simulate --path "$tmp/bad.path"
p 'start -2e9\nspeed 1\npoint 1 0\npoint 1 1\n'
fails 1 "$P $tmp/bad.path:1: start -2e+09 is beyond the limit of 1e+09 s on a path's times" \
	"a start at t = -2e9" timeout 10 "$FT" simulate --path "$tmp/bad.path"
p 'speed 1\nstart 999999998\npoint 1 0\npoint 1 1\n'
timeout 10 "$FT" simulate --path "$tmp/bad.path" --dt 0.5 --no-header -P 17 >"$tmp/late" 2>&1
check "a path ending at t = 999999999 s, inside the limit, runs: rows at 999999998, .5 and 999999999" \
	awk '{ t[NR] = $1 } END { exit !(NR == 3 && t[1] == 999999998 && t[2] == 999999998.5 && t[3] == 999999999) }' "$tmp/late"
# the 1 s path from (1, 0) to (1, 1)
printf 'speed 1\npoint 1 0\npoint 1 1\n' >"$tmp/1s.path"
fails 2 "$P --tol: '1e-300' is not a tolerance between 1e-14 and 1e-2" "--tol 1e-300, below double precision" \
	timeout 10 "$FT" simulate --path "$tmp/1s.path" --tol 1e-300
fails 2 "$P --tol: '1e-15' is not a tolerance between 1e-14 and 1e-2" "--tol 1e-15" \
	timeout 10 "$FT" simulate --path "$tmp/1s.path" --tol 1e-15
timeout 10 "$FT" simulate --path "$tmp/1s.path" --tol 1e-14 --no-header >"$tmp/t14" 2>&1
check "--tol 1e-14 runs: 11 rows, on the path to 1e-13 m" \
	awk '$NF > 1e-13 { bad = 1 } END { exit bad || NR != 11 }' "$tmp/t14"
# rk8pd is explicit, stable for steps up to about 5 / K: gain x dt / 5 steps between rows
fails 2 "$P --gain: 1e+09 with --dt 0.1 asks for about 2e+07 integrator steps between rows (gain x dt / 5); the limit is 100000 (use a smaller --gain or --dt, or raise --max-steps)" \
	"--gain 1e9 on a 1 s path: too stiff, refused at once" timeout 10 "$FT" simulate --path "$tmp/1s.path" --gain 1e9
fails 2 "$P --gain: 2000 with --dt 0.1 asks for about 40 integrator steps between rows (gain x dt / 5); the limit is 39 (use a smaller --gain or --dt, or raise --max-steps)" \
	"the stiffness limit follows --max-steps" timeout 10 "$FT" simulate --path "$tmp/1s.path" --gain 2000 --max-steps 39
# the first step is dt / 10 and GSL grows a step at most 5 times: after 2
# steps at most 0.6 dt is done, so the first interval needs 3
fails 1 "$P simulate: the integrator needed more than 2 steps between t = 0 and t = 0.1 (--gain or --tol too demanding, or --max-steps too low?)" \
	"--max-steps 2: the integrator's step limit, with the rows it lay between" \
	timeout 10 "$FT" simulate --path "$tmp/1s.path" --max-steps 2
timeout 10 "$FT" simulate --path "$tmp/1s.path" --max-steps 3 --no-header >"$tmp/m3" 2>&1
check "--max-steps 3 suffices for this smooth path: 11 rows" awk 'END { exit NR != 11 }' "$tmp/m3"
fails 2 "$P --max-steps: 0 is out of range [1, 1000000000]" "--max-steps 0" \
	timeout 10 "$FT" simulate --path "$tmp/1s.path" --max-steps 0
# progress moves inside a long integration: --dt 1 makes one interval of the
# whole 1 s path, where K = 3e5 takes some 6e4 steps (K dt / 5.2 for rk8pd),
# about a second: row by row, the bar could only show 0% and 100%
timeout 60 "$FT" simulate --path "$tmp/1s.path" --dt 1 --gain 3e5 --progress >/dev/null 2>"$tmp/pe"
tr '\r' '\n' <"$tmp/pe" >"$tmp/pg"
check "--progress: a slow integration between two rows shows its progress between 1% and 99%" \
	grep -Eq '^simulate \[[#.]*\] +([1-9]|[1-9][0-9])%' "$tmp/pg"
if command -v script >/dev/null 2>&1; then
	script -qfec "timeout 60 '$FT' simulate --path '$tmp/1s.path' --dt 1 --gain 3e5 >/dev/null" /dev/null |
		tr '\r' '\n' >"$tmp/tty"
	check "on a terminal too, without --progress" grep -Eq '^simulate \[[#.]*\] +([1-9]|[1-9][0-9])%' "$tmp/tty"
else
	ok "on a terminal too # SKIP script(1) is not installed"
fi

# the inverse method on a 4-link arm, with a 4-link table from inverse
A4="--lengths 0.4,0.3,0.2,0.1 --masses 4,3,2,1"
printf 'speed 0.1\npoint 0.5 0.3\npoint 0.3 0.5\npoint -0.2 0.6\npoint 0.5 0.3\n' >"$tmp/p4.path"
"$FT" $A4 inverse --radii 0:0.99:0.01 -P 17 -o "$tmp/t4"
"$FT" $A4 simulate --path "$tmp/p4.path" --method inverse --table "$tmp/t4" --dt 0.25 -P 17 --no-header >"$tmp/s4"
awk '{ pi = atan2(0, -1); a = $7 * pi / 180; b = a + $8 * pi / 180; c = b + $9 * pi / 180; d = c + $10 * pi / 180
	x = 0.4 * cos(a) + 0.3 * cos(b) + 0.2 * cos(c) + 0.1 * cos(d); y = 0.4 * sin(a) + 0.3 * sin(b) + 0.2 * sin(c) + 0.1 * sin(d)
	if ((x - $3)^2 + (y - $4)^2 > 1e-22) bad = 1; n++ } END { exit bad || n < 40 }' "$tmp/s4"
check "4 links, --method inverse: every row's configuration at the desired point to 1e-11 (forward kinematics in awk)" test $? -eq 0
# without a table, the inverse function is the global kfm maximum on the
# manifold of each x_d: the rows' kfm against optimum --point there
"$FT" $A4 simulate --path "$tmp/p4.path" --method inverse --dt 1 -P 17 --no-header >"$tmp/s4n"
bad=0
for row in 1 3; do
	set -- $(sed -n "${row}p" "$tmp/s4n")
	v=$("$FT" $A4 optimum --point "$3,$4" -P 17 --no-header | cut -d' ' -f2)
	awk -v a="${13}" -v b="$v" 'BEGIN { exit !((a - b)^2 <= (1e-9 * b)^2) }' || bad=1
done
check "4 links, --method inverse without a table: kfm at each row is optimum --point's maximum there (1e-9)" test $bad -eq 0

# the gradient method: a climb in place (two samples at one point) from
# (0, 90, 90) at (0, 1) ends at the isotropic configuration of section IV
printf 'sample 0 0 1\nsample 60 0 1\n' >"$tmp/still.path"
"$FT" simulate --path "$tmp/still.path" --method gradient --initial 0,90,90 --dt 2 -P 17 --no-header >"$tmp/gc"
awk 'NR > 1 && $12 < k - 1e-13 { bad = 1 } { k = $12; t1 = $7; t2 = $8; t3 = $9; e = $NF > e ? $NF : e }
	END { exit bad || (t1 - 30)^2 + (t2 - 60)^2 + (t3 - 120)^2 > 1e-8 || (k - sqrt(0.5))^2 > 1e-22 || e > 1e-10 }' "$tmp/gc"
check "--method gradient in place at (0, 1): kfm never falls, ends at (30, 60, 120) with kfm = sqrt(1/2), the end effector still" test $? -eq 0
# km's maximum on the manifold of (1, 0) is isotropic (sigma1 = sigma2, a
# kink no single gradient resolves): the climb ends at (-60, 60, 120), km = sqrt(3/2)
printf 'sample 0 1 0\nsample 120 1 0\n' >"$tmp/one.path"
"$FT" simulate --path "$tmp/one.path" --method gradient --measure km -m km --initial -100.9926466,100.9926466,79.00735341 \
	--dt 40 -P 17 --no-header | tail -1 >"$tmp/gk"
awk '{ exit !((($7 + 60)^2 + ($8 - 60)^2 + ($9 - 120)^2) < 1e-12 && ($11 - sqrt(1.5))^2 < 1e-18) }' "$tmp/gk"
check "--method gradient --measure km at (1, 0): ends at the isotropic (-60, 60, 120), km = sqrt(3/2)" test $? -eq 0
# along the spiral: on the path open loop, and kfm higher on average than the pseudoinverse's
"$FT" simulate --path "$OLD" --method gradient -P 17 --no-header >"$tmp/sgr"
"$FT" simulate --path "$OLD" --dt 0.05 -P 17 --no-header >"$tmp/sp"
awk '$NF > 1e-9 { bad = 1 } END { exit bad }' "$tmp/sgr"
check "--method gradient tracks the spiral open loop to 1e-9 m" test $? -eq 0
paste -d ' ' "$tmp/sgr" "$tmp/sp" >/dev/null
ma=$(awk '{ s += $12 } END { print s / NR }' "$tmp/sgr"); mb=$(awk '{ s += $12 } END { print s / NR }' "$tmp/sp")
check "--method gradient: mean kfm along the spiral ($ma) above the pseudoinverse's ($mb)" \
	awk -v a="$ma" -v b="$mb" 'BEGIN { exit !(a > 2 * b) }'
# its kfm column is measure's at the row's angles
awk 'NR % 97 == 1 { print $7, $8, $9 }' "$tmp/sgr" | "$FT" measure -m kfm -P 17 --no-header | cut -d' ' -f4 >"$tmp/mk"
awk 'NR % 97 == 1 { print $12 }' "$tmp/sgr" >"$tmp/sk"
paste -d ' ' "$tmp/mk" "$tmp/sk" | awk '($1 - $2)^2 > (1e-13 * $2)^2 { bad = 1 } END { exit bad || NR < 10 }'
check "its kfm column equals measure's at the rows' angles (1e-13: the angles read back from 17 digits)" test $? -eq 0
# -m and --per-failure: the columns named as measure names them
"$FT" simulate --path "$tmp/still.path" --method gradient --initial 0,90,90 --dt 20 -m dfm,km -p >"$tmp/gp"
check "-m dfm,km -p: the measure columns after qdot, then err" \
	grep -q '^# t segment xd yd x y theta1 theta2 theta3 qdot dfm dfm_1 dfm_2 dfm_3 dfm_worst km err$' "$tmp/gp"
# refusals
for bad in "--method pinv --measure dfm|--measure goes with --method gradient or inverse; the pseudoinverse optimizes nothing" \
	"--null-gain 2|--null-gain goes with --method gradient" \
	"--method gradient --measure manip|--measure: 'manip' is not km, dm, kfm, dfm, rfm, sfm, sdfm, ekfm, edfm, erfm, esfm or esdfm" \
	"--method gradient --null-gain -1|--null-gain: '-1' is not a finite number at least 0" \
	"--method inverse --measure km|--measure: the inverse function maximizes kfm or dfm, not km" \
	"--method inverse --table $tmp/inv --measure dfm|--measure with --table: the table is the inverse function (of the measure it was made with)" \
	"--method gradient -k 2|--failures: 2 locked joints leave fewer than 2 of the 3 joints (at most 1 for this robot)" \
	"--method gradient -m km -k 2|--failures: 2 joints locked at once leave kfm of a 3-link arm undefined (1 to 1)" \
	"--method newton|--method: unknown method 'newton' (pinv, gradient or inverse)"; do
	fails 2 "$P ${bad#*|}" "simulate ${bad%%|*}" "$FT" simulate --path "$SPIRAL" ${bad%%|*}
done

fails 2 "$P --null-gain: 1e+07 with --dt 0.1 asks for about 2e+05 integrator steps between rows (null gain x dt / 5); the limit is 100000 (use a smaller --null-gain or --dt, or raise --max-steps)" \
	"a --null-gain too stiff" "$FT" simulate --path "$SPIRAL" --method gradient --null-gain 1e7
printf 'speed 0.2\npoint 1.5 0.2\npoint 0.5 1.2\n' >"$tmp/p2.path"
fails 2 "$P --method inverse: a robot of 2 links has no redundancy: its configurations at a point are two elbows, no optimum to choose among" \
	"--method inverse on a 2-link arm" "$FT" --lengths 1,1 --masses 1,1 simulate --path "$tmp/p2.path" --method inverse -m km

fails 2 "$P --measure: the inverse function maximizes kfm or dfm, not sdfm" \
	"the inverse function refuses sdfm" "$FT" simulate --path "$SRC/data/paths/spiral.path" --method inverse --measure sdfm

# the gradient method for issue 16's measures (man: GRADIENT METHOD).  On a
# short path from the kfm inverse's start, with --null-gain 5: at the end
# the gradient method's configuration has the higher rfm, and ekfm with
# failure probabilities, than the pseudoinverse's, by measure at the
# printed angles
printf 'speed 0.5\npoint 1.6 0.6\npoint 0.6 1.6\n' >"$tmp/short.path"
PF="--failure-probability 0.1,0.3,0.05"
for m in rfm ekfm; do
	"$FT" $PF simulate --path "$tmp/short.path" -P 17 --no-header | tail -1 | cut -d' ' -f7-9 >"$tmp/e-pinv"
	"$FT" $PF simulate --path "$tmp/short.path" --method gradient --measure $m --null-gain 5 -m $m -P 17 --no-header \
		>"$tmp/e-grad-all"
	tail -1 "$tmp/e-grad-all" | cut -d' ' -f7-9 >"$tmp/e-grad"
	a=$("$FT" $PF measure -m $m -P 17 --no-header $(cat "$tmp/e-grad") | cut -d' ' -f4)
	b=$("$FT" $PF measure -m $m -P 17 --no-header $(cat "$tmp/e-pinv") | cut -d' ' -f4)
	check "--method gradient --measure $m: $m at the end ($a) above the pseudoinverse's ($b), by measure" \
		awk -v a="$a" -v b="$b" 'BEGIN { exit !(a > b + 0.005) }'
	awk '$NF > 1e-9 { bad = 1 } END { exit bad || NR < 20 }' "$tmp/e-grad-all"
	check "--method gradient --measure $m stays on the path (1e-9 m)" test $? -eq 0
done
# climbs in place at (0, 1) from (0, 90, 90): the measure never falls,
# rises, the end effector stays put; the free-swinging ones and an
# expected dynamic measure with failure probabilities (rfm is at its
# bound sqrt(1/3) there already: d = 0, the arm stays)
for m in sfm sdfm edfm rfm; do
	"$FT" $PF simulate --path "$tmp/still.path" --method gradient --measure $m -m $m --initial 0,90,90 --dt 4 \
		-P 17 --no-header >"$tmp/e-still"
	v0=$("$FT" $PF measure -m $m -P 17 --no-header 0 90 90 | cut -d' ' -f4)
	v1=$("$FT" $PF measure -m $m -P 17 --no-header $(tail -1 "$tmp/e-still" | cut -d' ' -f7-9) | cut -d' ' -f4)
	awk -v m=$m 'NR > 1 && $11 < k - 1e-13 { bad = 1 } { k = $11; e = $NF > e ? $NF : e }
		END { exit bad || e > 1e-10 || NR < 10 }' "$tmp/e-still"
	check "--method gradient --measure $m in place: $m never falls, the end effector still" test $? -eq 0
	if [ $m = rfm ]; then
		check "rfm at (0, 90, 90) is its bound sqrt(1/3) ($v0): the arm stays ($v1)" \
			awk -v a="$v0" -v b="$v1" 'BEGIN { exit !((a - sqrt(1/3))^2 < 1e-28 && (b - a)^2 < 1e-28) }'
	else
		check "--method gradient --measure $m in place: $m rises from $v0 to $v1 (by measure)" \
			awk -v a="$v0" -v b="$v1" 'BEGIN { exit !(b > 1.1 * a) }'
	fi
done
fails 1 "$P paper+pfail: every failure probability is 0: no joint can fail, so ekfm is undefined" \
	"the gradient method: ekfm with no joint able to fail" "$FT" --failure-probability 0,0,0 simulate \
	--path "$tmp/short.path" --method gradient --measure ekfm
fails 2 "$P --failures: 2 joints locked at once leave esfm of a 3-link arm undefined (1 to 1)" \
	"the gradient method: esfm with 2 of 3 joints locked" "$FT" simulate --path "$tmp/short.path" --method gradient \
	--measure esfm -k 2 -m km

done_testing
