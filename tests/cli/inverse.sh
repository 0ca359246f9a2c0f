# ftanalyze inverse: the kfm inverse that section V describes, eq. (17),
# inverse tables, and bad input.
. "$(dirname "$0")/lib.sh"
P="ftanalyze:"
no_input

# the kfm inverse of section V
"$FT" inverse --radii 0:3:0.01 -P 17 --no-header >"$tmp/inv"
awk 'NR == 1 { exit !($1 == 0 && ($2 - 120)^2 < 1e-12 && ($3 - 120)^2 < 1e-12) }' "$tmp/inv"
check "r = 0: theta2 = theta3 = 120 degrees" test $? -eq 0
awk '$1 == 1 { exit !(($2 - 60)^2 < 1e-8 && ($3 - 120)^2 < 1e-8 && ($4 - sqrt(0.5))^2 < 1e-28 && $6 == "1/2/3") }' "$tmp/inv"
check "r = 1: the kfm optimum (60, 120), sqrt(1/2), all three failures tied" test $? -eq 0
awk 'END { exit !($1 == 3 && ($2)^2 < 1e-12 && ($3)^2 < 1e-12) }' "$tmp/inv"
check "r = 3: stretched out, theta2 = theta3 = 0" test $? -eq 0
awk 'NR > 1 && $1 < 2.955 { if (($2 - a)^2 + ($3 - b)^2 > 3^2) bad = 1 } { a = $2; b = $3 } END { exit bad }' "$tmp/inv"
check "the kfm inverse is continuous: under 3 degrees per 0.01 m (but near r = 3, where it goes as sqrt(3 - r))" test $? -eq 0
awk '$1 > 0 && $1 < 3 && $5 != 2 { bad = 1 } END { exit bad }' "$tmp/inv"
check "it stays in one region (2) for 0 < r < 3" test $? -eq 0
awk '$1 > 1.005 && $1 < 2.995 && $6 != "1/3" { bad = 1 } $1 > 0.005 && $1 < 0.995 && $6 != "2/3" { bad = 1 } END { exit bad }' "$tmp/inv"
check "it follows the ridge sigma2(1J) = sigma2(3J) for r > 1 and sigma2(2J) = sigma2(3J) for r < 1" test $? -eq 0

# eq. (17): --point puts the end effector where asked
awk 'BEGIN { srand(11); for (i = 0; i < 40; i++) { r = 0.05 + 2.9 * rand(); a = 6.283185307 * rand(); printf "%.17g,%.17g\n", r * cos(a), r * sin(a) } }' >"$tmp/pts"
: >"$tmp/cfg"
while read -r p; do "$FT" inverse --point "$p" -P 17 --no-header >>"$tmp/cfg"; done <"$tmp/pts"
awk '{ print $3, $4, $5 }' "$tmp/cfg" | "$FT" measure -e -m km -P 17 --no-header | paste -d' ' "$tmp/cfg" - |
	awk '{ if (($1 - $10)^2 + ($2 - $11)^2 > 1e-22) bad = 1; n++ } END { exit bad || n != 40 }'
check "--point X,Y: eq. (17) puts the end effector at (X, Y) to 1e-11, 40 random points" test $? -eq 0

# inverse tables: written by inverse, read by --table
cp "$tmp/inv" "$tmp/table"     # the table above, 0 to 3 in steps of 0.01
"$FT" inverse --point 1,0 --table "$tmp/table" -P 17 --no-header >"$tmp/tp"
awk '{ exit !(($4 - 60)^2 < 1e-8 && ($5 - 120)^2 < 1e-8) }' "$tmp/tp"
check "--table: a row's radius gives the row" test $? -eq 0
"$FT" inverse --point 1.234,0.5 --table "$tmp/table" -P 17 --no-header | awk '{ print $4, $5 }' >"$tmp/a"
"$FT" inverse --point 1.234,0.5 -P 17 --no-header | awk '{ print $4, $5 }' >"$tmp/b"
paste -d' ' "$tmp/a" "$tmp/b" | awk '{ exit !(($1 - $3)^2 + ($2 - $4)^2 < 0.05^2) }'
check "--table: between rows, interpolation within 0.05 degrees of the direct optimum" test $? -eq 0
# --table: the configuration reaches the point however coarse the table (rows
# 0.5 m apart): forward kinematics by hand, the sums of cosines and sines
"$FT" inverse --radii 0:3:0.5 -o "$tmp/coarse"
{ echo 0,2.7; echo 2.9999999,0; awk 'BEGIN { srand(12); for (i = 0; i < 12; i++) { r = 3 * sqrt(rand()); a = 6.283185307 * rand()
	printf "%.17g,%.17g\n", r * cos(a), r * sin(a) } }'; } >"$tmp/pts2"
: >"$tmp/cfg2"
while read -r p; do "$FT" inverse --point "$p" --table "$tmp/coarse" -P 17 --no-header >>"$tmp/cfg2"; done <"$tmp/pts2"
awk '{ d = 3.14159265358979323846 / 180; a = $3 * d; b = a + $4 * d; c = b + $5 * d
	x = cos(a) + cos(b) + cos(c); y = sin(a) + sin(b) + sin(c)
	if (!(($1 - x)^2 + ($2 - y)^2 <= 1e-18)) bad = 1; n++ } END { exit bad || n != 14 }' "$tmp/cfg2"
check "--table with rows 0.5 m apart: the end effector at (X, Y) to 1e-9, 14 points (0,2.7 among them)" test $? -eq 0
# --radii in any order, repeated: a table sorted and merged, that --table reads
"$FT" inverse --radii 2,0.5,2,1.5,0.5 -o "$tmp/unsorted"
awk '!/^#/ { r = r " " $1 } END { exit r != " 0.5 1.5 2" }' "$tmp/unsorted"
check "--radii 2,0.5,2,1.5,0.5: the rows of 0.5, 1.5 and 2, in order, once each" test $? -eq 0
"$FT" inverse --point 0.7,1 --table "$tmp/unsorted" --no-header >"$tmp/up"
check "... and --table reads that table back" test $? -eq 0 -a -s "$tmp/up"
"$FT" inverse --radii 1.5,1.5 -o "$tmp/dup"
check "--radii 1.5,1.5: one row" test "$(grep -vc '^#' "$tmp/dup")" -eq 1
"$FT" inverse -m dfm --region 2 --radii 0.5,1.5,2.5 --no-header | awk '{ if ($5 != 2) bad = 1; n++ } END { exit bad || n != 3 }'
check "--region 2: the dfm inverse confined to region 2" test $? -eq 0

# radius-ranges.sh: the radii reachable on a contour nest as the level rises,
# and the kfm optimum's radius 1 stays inside them
sh "$SRC/scripts/figures/radius-ranges.sh" "$FT" kfm "0.1 0.4 0.7" "$tmp/rr"
awk '$1 == 2 { if ($3 > 1 || $4 < 1 || (n && ($3 < lo || $4 > hi))) bad = 1; lo = $3; hi = $4; n++ }
	END { exit bad || n != 3 }' "$tmp/rr"
check "radius ranges of kfm contours in region 2 nest and hold r = 1" test $? -eq 0

# an arm with a hole in its workspace (lengths 1, 2, 5: radii 2 = 2 * 5 - 8 to 8):
# the default radii span it, every row at its radius (theta1 = 0:
# x = 1 + 2 cos t2 + 5 cos(t2 + t3), y = 2 sin t2 + 5 sin(t2 + t3))
"$FT" --lengths 1,2,5 --masses 1,1,1 inverse --scan 90 -P 17 --no-header -o "$tmp/hole"
awk 'BEGIN { d = 3.14159265358979323846 / 180 }
	{ x = 1 + 2 * cos($2 * d) + 5 * cos(($2 + $3) * d); y = 2 * sin($2 * d) + 5 * sin(($2 + $3) * d)
	  if (!((sqrt(x * x + y * y) - $1)^2 <= 1e-18)) bad = 1; if (NR == 1) first = $1; last = $1; n++ }
	END { exit bad || n != 301 || first != 2 || last != 8 }' "$tmp/hole"
check "lengths 1,2,5: the default radii run from 2 to 8 in 301 rows, each configuration at its radius" test $? -eq 0
# bad input
fails 2 "$P --radii: radius 1 is inside the workspace's inner hole (radii 2 to 8)" "inverse: a radius in the hole" \
	"$FT" --lengths 1,2,5 --masses 1,1,1 inverse --radii 3,1
fails 2 "$P --radii: radius 3.0000001 is out of the workspace of this arm (out of reach)" \
	"inverse: a radius just beyond the reach" "$FT" inverse --radii 1,3.0000001
fails 2 "$P --point: (1, 0.5) is 1.1180339887498949 m from the base, inside the workspace's inner hole (radii 2 to 8)" \
	"inverse: a point in the hole" "$FT" --lengths 1,2,5 --masses 1,1,1 inverse --point 1,0.5
fails 2 "$P --radii: '0:3' is not LO:HI:STEP" "a malformed radius range" "$FT" inverse --radii 0:3
fails 2 "$P --radii: 'x' is not a finite number" "a malformed radius" "$FT" inverse --radii 1,x
fails 2 "$P --point: (3, 3) is 4.2426406871192848 m from the base, out of the workspace of this arm" \
	"a point out of reach" "$FT" inverse --point 3,3
fails 2 "$P --region: there is no region 13: this arm has 12 (ftanalyze regions)" "no such region" "$FT" inverse --region 13
fails 2 "$P --table goes with --point" "--table without --point" "$FT" inverse --table x
printf '# r theta2 theta3\n0 1 2\n0.5 1 x\n' >"$tmp/bad"
fails 1 "$P $tmp/bad:3: column 3: 'x' is not a finite number" "a malformed inverse table" \
	"$FT" inverse --point 0.2,0 --table "$tmp/bad"
printf '0 1 2\n0.5 1 2\n0.5 1 2\n' >"$tmp/bad"
fails 1 "$P $tmp/bad:3: radius 0.5 does not exceed the previous row's 0.5" "radii not increasing" \
	"$FT" inverse --point 0.2,0 --table "$tmp/bad"
printf '0 1 2\n' >"$tmp/bad"
fails 1 "$P $tmp/bad: an inverse table needs at least 2 rows, found 1" "a table of one row" \
	"$FT" inverse --point 0.2,0 --table "$tmp/bad"
printf '0 1 2\n1 1 2\n' >"$tmp/bad"
fails 1 "$P $tmp/bad: radius 2 is outside the table's 0 to 1" "a point outside the table" \
	"$FT" inverse --point 2,0 --table "$tmp/bad"
fails 1 "$P /nonexistent: cannot open: No such file or directory" "a missing table" \
	"$FT" inverse --point 1,0 --table /nonexistent

# 4 links and more: the best point of each self-motion manifold
A4="--lengths 0.4,0.3,0.2,0.1 --masses 4,3,2,1"
"$FT" $A4 inverse --radii 0.1:0.9:0.2 -P 17 --no-header >"$tmp/inv4"
awk '!/^#/ { n++ } END { exit n != 5 }' "$tmp/inv4"
check "4 links: a row per radius" test $? -eq 0
awk '!/^#/ { pi = atan2(0, -1); a = $2 * pi / 180; b = a + $3 * pi / 180; c = b + $4 * pi / 180
	x = 0.4 + 0.3 * cos(a) + 0.2 * cos(b) + 0.1 * cos(c); y = 0.3 * sin(a) + 0.2 * sin(b) + 0.1 * sin(c)
	if ((sqrt(x * x + y * y) - $1)^2 > 1e-24) bad = 1 } END { exit bad }' "$tmp/inv4"
check "4 links: every row's configuration at its radius to 1e-12 (forward kinematics in awk)" test $? -eq 0
awk '!/^#/ { print 0, $2, $3, $4 }' "$tmp/inv4" | "$FT" $A4 measure -m kfm -P 17 --no-header | paste -d' ' "$tmp/inv4" - |
	awk '{ if (($5 - $NF)^2 > 1e-30) bad = 1 } END { exit bad }'
check "4 links: the value column is the measure at the row's configuration" test $? -eq 0
# the optimum is at least the best of a 1-degree grid of the manifold (selfmotion, another sampler)
bad=0
for r in 0.1 0.5 0.9; do
	grid=$("$FT" $A4 selfmotion --radius $r -m kfm --feasible-only --step 1 -P 17 --no-header |
		awk '!/^#/ && NF && $NF > m { m = $NF } END { printf "%.17g", m }')
	awk -v r=$r -v g="$grid" '!/^#/ && $1 == r { found = 1; if ($5 < g - 1e-12) bad = 1 } END { exit bad || !found }' "$tmp/inv4" || bad=1
done
check "4 links: each row beats every point of a 1-degree grid of its manifold" test $bad -eq 0
# (a table of 100 radii, its header read here, read back by --table below)
"$FT" $A4 inverse --radii 0:0.99:0.01 -P 17 >"$tmp/t4"
grep -q '^# r theta2 theta3 theta4 kfm region ties$' "$tmp/t4"
check "4 links: the column names r theta2 theta3 theta4 kfm region ties" test $? -eq 0
awk '/^# jump between r = / { n++ } END { exit n < 1 }' "$tmp/t4"
check "4 links: the jumps of the best maximum to another branch are reported" test $? -eq 0
# the branch through a start: continuous, never above the global best
"$FT" $A4 inverse --radii 0.3:0.9:0.02 --start=-90,-30,-30 -P 17 --no-header >"$tmp/br"
"$FT" $A4 inverse --radii 0.3:0.9:0.02 -P 17 --no-header | grep -v '^#' >"$tmp/gl"
awk 'NR > 1 { d = 0; for (i = 2; i <= 4; i++) { t = $i - p[i]; t -= 360 * int(t / 360); if (t > 180) t -= 360; if (t < -180) t += 360; if (t * t > d) d = t * t }
	if (d > 10^2) bad = 1 } { for (i = 2; i <= 4; i++) p[i] = $i } END { exit bad || NR < 20 }' "$tmp/br"
check "--start: the branch followed moves under 10 degrees per 0.02 m" test $? -eq 0
grep -v '^#' "$tmp/br" | paste -d' ' - "$tmp/gl" | awk '{ if ($5 > $12 + 1e-12) bad = 1 } END { exit bad }'
check "--start: the branch is nowhere above the global best" test $? -eq 0
# --point and a 4-link table read back
"$FT" $A4 inverse --point 0.3,0.2 --table "$tmp/t4" -P 17 --no-header >"$tmp/p4"
awk '{ pi = atan2(0, -1); a = $3 * pi / 180; b = a + $4 * pi / 180; c = b + $5 * pi / 180; d = c + $6 * pi / 180
	x = 0.4 * cos(a) + 0.3 * cos(b) + 0.2 * cos(c) + 0.1 * cos(d); y = 0.4 * sin(a) + 0.3 * sin(b) + 0.2 * sin(c) + 0.1 * sin(d)
	exit !((x - 0.3)^2 + (y - 0.2)^2 < 1e-22) }' "$tmp/p4"
check "4 links, --table: the interpolated configuration reaches the point to 1e-11" test $? -eq 0
"$FT" $A4 inverse --point 0.3,0.2 -P 17 --no-header >"$tmp/q4"
paste -d' ' "$tmp/p4" "$tmp/q4" | awk '{ exit !(($7 - $14)^2 < 1e-6) }'
check "4 links, --table: the value within 1e-3 of the direct optimum's" test $? -eq 0
fails 2 "$P --start: for 4 links or more; the curves of a 3-link arm are scanned (--scan, --region)" \
	"--start on a 3-link arm" "$FT" inverse --start 10,20
fails 2 "$P --starts: for 4 links or more; the curves of a 3-link arm are scanned (--scan, --region)" \
	"--starts on a 3-link arm" "$FT" inverse --starts 100
fails 2 "$P --region: the regions of inverse functions are those of 3-link arms; for 4 links follow a branch with --start" \
	"--region on a 4-link arm" "$FT" $A4 inverse --region 1
fails 2 "$P --start: 2 angles for a robot of 4 joints: give theta2 .. theta4" \
	"--start with too few angles" "$FT" $A4 inverse --start 10,20
fails 2 "$P inverse: a robot of 2 links has no redundancy: its configurations at a radius are two elbows, not a manifold to optimize over" \
	"a 2-link arm" "$FT" --lengths 1,1 --masses 1,1 inverse -m km
fails 1 "$P $tmp/t4:7: a table for a 4-link arm (its columns r theta2 .. theta4); this robot has 5" \
	"a 4-link table for a 5-link arm" "$FT" --lengths 1,1,1,1,1 --masses 1,1,1,1,1 inverse --point 1,0 --table "$tmp/t4"

# joint limits: every row inside them (awk's own test) and on its curve
# (awk's forward kinematics, theta1 = 0 for the end effector on the x axis:
# its distance r); no point of a curve inside: a comment line, no row
L="--limits -,0:90,-90:90"
"$FT" $L inverse --radii 0.5:2.5:0.25 -P 17 >"$tmp/il"
check "limits: inverse exits 0" test $? -eq 0
awk 'function rad(a) { return a * atan2(0, -1) / 180 }
	/^#/ || NF == 0 { next }
	{ e = 1e-12    # the degrees round-off of a bound in radians
	  if ($2 < -e || $2 > 90 + e || $3 < -90 - e || $3 > 90 + e) exit 1
	  p2 = rad($2); p3 = p2 + rad($3)
	  x = 1 + cos(p2) + cos(p3); y = sin(p2) + sin(p3)
	  if ((sqrt(x * x + y * y) - $1)^2 > 1e-20) exit 1; n++ }
	END { exit n != 7 }' "$tmp/il"
check "limits: 7 rows (r = 1 .. 2.5), each inside the limits and at its radius" test $? -eq 0
grep -qx '# r = 0.5: no configuration inside the joint limits on its self-motion curve' "$tmp/il"
check "limits: r = 0.5 has no configuration inside them (theta3 would exceed 90 degrees): a comment line" test $? -eq 0
"$FT" --limits -,0:10,0:10 inverse --radii 1,2 -P 17 --no-header >"$tmp/ie"
check "limits that no configuration at r meets: status 0, a comment line each, no row" \
	sh -c '[ $0 -eq 0 ] && [ "$(grep -c "no configuration inside the joint limits" "$1")" -eq 2 ] && ! grep -qv "^#" "$1"' $? "$tmp/ie"
"$FT" --limits 0:10,0:90,-90:90 inverse --point 0,1.5 -P 17 --no-header >"$tmp/ip"
awk 'function rad(a) { return a * atan2(0, -1) / 180 }
	{ e = 1e-12
	  if ($3 < -e || $3 > 10 + e || $4 < -e || $4 > 90 + e || $5 < -90 - e || $5 > 90 + e) exit 1
	  p1 = rad($3); p2 = p1 + rad($4); p3 = p2 + rad($5)
	  if ((cos(p1) + cos(p2) + cos(p3) - $1)^2 + (sin(p1) + sin(p2) + sin(p3) - $2)^2 > 1e-20) exit 1 }
	END { exit NR != 1 }' "$tmp/ip"
check "limits with --point: theta1 inside its limits too, the end effector at the point" test $? -eq 0
"$FT" --limits 80:100,0:90,-90:90 inverse --point 0,1.5 --no-header >"$tmp/ip0"
check "limits with --point and no configuration inside them there: a comment line, status 0" \
	sh -c '[ $0 -eq 0 ] && [ "$(cat "$1")" = "# r = 1.5: no configuration inside the joint limits on its self-motion curve" ]' $? "$tmp/ip0"
L4="--lengths 1,1,1,1 --masses 1,1,1,1 --limits -,0:60,-90:90,-45:45"
"$FT" $L4 inverse --radii 0.5:2.5:0.5 -P 17 --no-header >"$tmp/i4"
awk 'function rad(a) { return a * atan2(0, -1) / 180 }
	/^# r = / { none++; next } /^#/ { next }
	{ e = 1e-12
	  if ($2 < -e || $2 > 60 + e || $3 < -90 - e || $3 > 90 + e || $4 < -45 - e || $4 > 45 + e) exit 1
	  p = 0; x = 1; y = 0
	  for (i = 2; i <= 4; i++) { p += rad($i); x += cos(p); y += sin(p) }
	  if ((sqrt(x * x + y * y) - $1)^2 > 1e-20) exit 1; n++ }
	END { exit n != 3 || none != 2 }' "$tmp/i4"
check "4 links with limits: rows inside them at their radius, r = 0.5 and 1 a comment line (none inside)" test $? -eq 0

# rfm's inverse: its bound sqrt(1/3) on every self-motion curve from r = 1
"$FT" inverse -m rfm --radii 1,2,2.5 --scan 180 --no-header >"$tmp/inv" 2>&1
check "inverse -m rfm: sqrt(1/3) at r = 1, 2 and 2.5" \
	awk '!/^#/ { if (($4 - sqrt(1/3))^2 > 1e-20) exit 1; n++ } END { exit n != 3 }' "$tmp/inv"
# sfm's inverse: at each radius the value is measure's at the angles
"$FT" inverse -m sfm --radii 1.5,2.5 --scan 360 --no-header >"$tmp/inv" 2>&1
awk '!/^#/ { print 0, $2, $3 }' "$tmp/inv" | "$FT" measure -P 17 -m sfm --no-header >"$tmp/me" 2>&1
check "inverse -m sfm: measure's value at its angles" \
	awk 'NR == FNR { v[FNR] = $4; next } { if (($4 - v[FNR])^2 > 1e-20 * v[FNR]^2) exit 1; n++ } END { exit n != 2 }' \
	"$tmp/inv" "$tmp/me"
done_testing
