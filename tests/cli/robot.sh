# ftanalyze robot, the presets, the robot options and the help texts.
. "$(dirname "$0")/lib.sh"
no_input

golden robot-paper.txt "robot prints the default arm exactly" "$FT" robot
golden robot-list.txt "robot --list names the presets" "$FT" robot --list

# round trip: what robot prints reads back to the same robot
"$FT" --preset paper-heavy robot >"$tmp/heavy.robot"
"$FT" --robot "$tmp/heavy.robot" robot >"$tmp/again"
check "robot output reads back unchanged" cmp "$tmp/heavy.robot" "$tmp/again"
"$FT" --robot - robot <"$tmp/heavy.robot" >"$tmp/again"
check "--robot - reads standard input" cmp "$tmp/heavy.robot" "$tmp/again"

# thin uniform rods: com = l/2, I = m l^2 / 12, recomputed for new lengths and masses
"$FT" --lengths 2,2,3 --masses 0.3,0.6,1.2 robot >"$tmp/r"
awk '$1 == "com" { if ($2 != 1 || $3 != 1 || $4 != 1.5) exit 1 }
     $1 == "inertia" { if (($2 - 0.1)^2 > 1e-30 || ($3 - 0.2)^2 > 1e-30 || ($4 - 0.9)^2 > 1e-30) exit 1 }' "$tmp/r"
check "thin-rod centres and inertias follow --lengths and --masses" test $? -eq 0
check "the name records the overrides" grep -q '^name *paper+lengths+masses$' "$tmp/r"
"$FT" --preset paper-heavy robot >"$tmp/r"
awk '$1 == "mass" { if ($2 != 0.8 || $3 != 0.1 || $4 != 0.1) exit 1 }' "$tmp/r"
check "paper-heavy has Fig. 3's masses 0.8, 0.1, 0.1 kg" test $? -eq 0
"$FT" robot | awk '$1 == "mass" { exit !($2 == 1/3 && $3 == 1/3 && $4 == 1/3) }'
check "paper's masses are exactly 1/3 kg to double precision" test $? -eq 0

# explicit centres of mass and inertias are kept when masses change
printf 'length 1 1 1\nmass 1 1 1\ncom 0.2 0.3 0.4\ninertia 0.01 0.02 0.03\n' >"$tmp/x.robot"
"$FT" --robot "$tmp/x.robot" --masses 2,2,2 robot >"$tmp/r"
awk '$1 == "com" { c = ($2 == 0.2 && $3 == 0.3 && $4 == 0.4) } $1 == "inertia" { i = ($2 == 0.01 && $4 == 0.03) }
     END { exit !(c && i) }' "$tmp/r"
check "explicit com and inertia survive --masses" test $? -eq 0

# help
"$FT" help measure >"$tmp/h1"; "$FT" measure --help >"$tmp/h2"
check "help measure is measure --help" cmp "$tmp/h1" "$tmp/h2"
"$FT" --help >"$tmp/h1"; "$FT" help >"$tmp/h2"
check "help is --help" cmp "$tmp/h1" "$tmp/h2"
check "--help lists every command" sh -c 'grep -q "^  measure " "$0" && grep -q "^  robot " "$0"' "$tmp/h1"
"$FT" --version >"$tmp/v"
check "--version names the version, LAPACK and GSL" grep -q '^ftanalyze [0-9.]* (LAPACK [0-9.]*, GSL [0-9.]*)$' "$tmp/v"
"$FT" >"$tmp/out" 2>"$tmp/err"
check "no command: usage on stderr, exit 2" sh -c '[ $0 -eq 2 ] && grep -q "^usage: ftanalyze" "$1"' $? "$tmp/err"

# joint limits: --limits and the robot file's 'limits' key
P="ftanalyze:"
"$FT" --limits -,-90:90,10:350 robot >"$tmp/rl"
check "--limits: the robot prints them, degrees, - for a free joint" grep -q '^limits   - -90:90 10:350$' "$tmp/rl"
"$FT" --robot "$tmp/rl" robot | tail -1 >"$tmp/rl2"
check "a robot file with limits reads back the same" sh -c 'tail -1 "$0" | cmp -s - "$1"' "$tmp/rl" "$tmp/rl2"
for bad in "-,90:-90,-|joint 2: '90:-90' has LO not below HI" "-,-180:180,-|joint 2: '-180:180' spans a whole turn or more: give - for a joint without limits" \
	"-,-90:90|2 values but the robot has 3 joints" "-,-400:0,-|joint 2: '-400:0' reaches beyond -360 to 360 degrees" \
	"-,a:b,-|joint 2: 'a:b' is not LO:HI with two finite numbers (degrees)" "-,,-|empty entry in '-,,-'"; do
	fails 2 "$P --limits: ${bad#*|}" "--limits ${bad%%|*}" "$FT" --limits "${bad%%|*}" robot
done
printf 'length 1 1 1\nmass 1 1 1\nlimits - 0 -\n' >"$tmp/bl.robot"
fails 1 "$P $tmp/bl.robot:3: 'limits' value 2: '0' is not LO:HI (degrees) or - (no limit)" "a bad limit in a robot file" \
	"$FT" --robot "$tmp/bl.robot" robot
printf 'length 1 1 1\nmass 1 1 1\nlimits - -\n' >"$tmp/bl.robot"
fails 1 "$P $tmp/bl.robot:3: 'limits' has 2 values but 'length' has 3" "too few limits in a robot file" \
	"$FT" --robot "$tmp/bl.robot" robot
# measure and sweep mark the configurations outside them nan, and only those
"$FT" --limits -,-90:90,10:350 measure -P 17 --no-header 0,30,60 0,100,60 0,30,5 0,-450,-360 >"$tmp/ml"
check "measure: within the limits, values; outside, nan (100 beyond 90, 5 in the gap, -450 = -90 within but -360 = 0 not)" \
	test "$(awk '{ print ($4 == "nan") }' "$tmp/ml" | tr -d '\n')" = "0111"
"$FT" --limits -,-90:90,10:350 sweep --step 5 -m kfm --no-header >"$tmp/sl"
awk 'NF { a = $2 % 360; if (a < 0) a += 360; b = $1; out = (b < -90 || b > 90) || (a < 10 || a > 350)
	if (out != ($3 == "nan")) bad++; n++ } END { exit bad || n != 73 * 73 }' "$tmp/sl"
check "sweep: nan exactly at the grid points outside the limits (awk's own test)" test $? -eq 0
"$FT" --limits -,-150:150,-150:150 simulate --path "$SRC/tests/cli/spiral-v1.path" -o "$tmp/none" >/dev/null 2>"$tmp/se"
check "simulate stops at a limit: status 1, the joint, the limits and the bracket of times named" \
	sh -c '[ $0 -eq 1 ] && grep -q "^ftanalyze: simulate: joint 2 leaves its limits (-150 to 150 degrees) between t = 75.2.* and t = 75.2.*" "$1" && [ ! -e "$2" ]' $? "$tmp/se" "$tmp/none"

"$FT" --limits -,-90:90,- regions --no-header >"$tmp/rl" 2>"$tmp/rle"
check "regions takes a robot with limits (tests/cli/regions.sh tests what it makes of them)" \
	sh -c '[ $0 -eq 0 ] && [ ! -s "$1" ] && [ -s "$2" ]' $? "$tmp/rle" "$tmp/rl"
printf 'speed 0.1\npoint 1 2\npoint 0.5 1.5\n' >"$tmp/fb.path"
"$FT" --lengths 1,1,1,1 --masses 1,1,1,1 --limits -,-90:90,-,- failure --path "$tmp/fb.path" --initial 0,30,60,60 \
	--at 1 -o "$tmp/fb" 2>"$tmp/fbe"
check "failure takes a limit on the base of a locked arm of three free joints (tests/cli/failure.sh checks its reach)" \
	sh -c '[ $0 -eq 0 ] && [ ! -s "$1" ] && [ "$(grep -vc "^#" "$2")" -eq 4 ]' $? "$tmp/fbe" "$tmp/fb"
# joint 3 within [-150, 150]: after joint 1 locks at t = 75 the locked
# arm's pseudoinverse reaches joint 3's limit (a verdict of its own)
"$FT" --limits -,-,-150:150 failure --path "$SRC/tests/cli/spiral-v1.path" -P 17 >"$tmp/fl"
awk '$1 == "pinv" && $2 == 1 { if ($NF !~ /^fails:[0-9.]*:limit$/) bad = 1; n++ } END { exit bad || n != 1 }' "$tmp/fl"
check "failure with joint 3 limited: joint 1's locked arm stops at joint 3's limit (fails:T:limit)" test $? -eq 0
# the reduced chain's radii with a limit beyond its base: links 2 and 3
# about joint 2, theta3 within 150 degrees: [|l2 + l3 e(150)|, 2]
awk '$1 == "pinv" && $2 == 1 { r = sqrt((1 + cos(150 * atan2(0, -1) / 180))^2 + sin(150 * atan2(0, -1) / 180)^2)
	if (($6 - r)^2 > 1e-16 || ($7 - 2)^2 > 1e-16) bad = 1; n++ } END { exit bad || n != 1 }' "$tmp/fl"
check "its annulus: [|1 + e(150 deg)|, 2], the least distance inside joint 3's limits" test $? -eq 0
fails 1 "$P failure: the pseudoinverse leaves the joint limits at t = 96.9, before the failure at t = 97: the task is not feasible for it inside the limits" \
	"failure after the pseudoinverse left the limits" "$FT" --limits -,-,-100:100 failure --path "$SRC/tests/cli/spiral-v1.path" --at 97
"$FT" --limits -,-,-150:150 survival --path "$SRC/tests/cli/spiral-v1.path" --every 10 >"$tmp/sv"
awk '!/^#/ { v[$3]++; n++ } END { exit !(n == 27 && v["limit"] + v["singular"] + v["unreachable"] + v["off-path"] + v["survived"] == 27) }' "$tmp/sv"
check "survival takes limits: 27 events with their verdicts" test $? -eq 0
grep -q 'or a joint leaves its limits (limit)$' "$tmp/sv"
check "survival's header names the limit verdict" test $? -eq 0
# (the integrator's step times, which the last digits of floating point move: a pattern)
"$FT" --limits -,-,-100:100 survival --path "$SRC/tests/cli/spiral-v1.path" --every 10 -o "$tmp/none" 2>"$tmp/se"
check "survival when the method leaves the limits: status 1, the joint, its limits and the times named, nothing written" \
	sh -c '[ $0 -eq 1 ] && grep -q "^ftanalyze: survival: --method pinv: joint 3 leaves its limits (-100 to 100 degrees) between t = 96\.07.* and t = 97\.34.*, before any failure: the task is not feasible for this method inside the limits$" "$1" && [ ! -e "$2" ]' $? "$tmp/se" "$tmp/none"
"$FT" --limits -,-,- optimum --no-header >"$tmp/o1"
"$FT" optimum --no-header >"$tmp/o2"
check "--limits -,-,-: no limits, the same optimum" cmp "$tmp/o1" "$tmp/o2"

done_testing
