# Every kind of bad input: the exact message on stderr and the exit status
# (1 data, numeric or I/O failure; 2 usage), as ftanalyze(1) documents.
. "$(dirname "$0")/lib.sh"
P="ftanalyze:"
no_input

# usage errors: exit 2
fails 2 "$P unknown command 'frob' (ftanalyze --help lists them)" "unknown command" "$FT" frob
fails 2 "$P unknown option '--bogus' (ftanalyze help)" "unknown global option" "$FT" --bogus measure
fails 2 "$P measure: unknown option '--bogus' (ftanalyze help measure)" "unknown command option" "$FT" measure --bogus
fails 2 "$P measure: option '--failures' needs a value" "option without its value" "$FT" measure --failures
fails 2 "$P option '--robot' needs a value" "global option without its value" "$FT" --robot
fails 2 "$P help: unknown command 'frob'" "help for an unknown command" "$FT" help frob
fails 2 "$P --measures: unknown measure 'xyz' (km, dm, kfm, dfm, manip, dmanip, cond, dcond, kdet, rfm, sfm, sdfm, ekfm, edfm, erfm, esfm, esdfm or all)" \
	"unknown measure" "$FT" measure -m km,xyz 0 0 0
fails 2 "$P --measures: 'km' given twice" "measure given twice" "$FT" measure -m km,km 0 0 0
fails 2 "$P --measures: '' is not a list of measures" "empty measure list" "$FT" measure -m '' 0 0 0
fails 2 "$P unknown preset 'nope' (ftanalyze robot --list shows them)" "unknown preset" "$FT" --preset nope measure 0 0 0
fails 2 "$P --robot and --preset exclude each other" "--robot with --preset" "$FT" --robot x --preset paper measure 0 0 0
fails 2 "$P --lengths: 'x' is not a finite number" "malformed length" "$FT" --lengths 1,x,1 measure 0 0 0
fails 2 "$P --lengths: '1e' is not a finite number" "partial number in a length" "$FT" --lengths 1,1e,1 measure 0 0 0
fails 2 "$P --lengths: 'nan' is not a finite number" "NaN length" "$FT" --lengths 1,nan,1 measure 0 0 0
fails 2 "$P --lengths: 'inf' is not a finite number" "infinite length" "$FT" --lengths 1,1,inf measure 0 0 0
fails 2 "$P --lengths: empty entry in '1,,1'" "empty entry in a list" "$FT" --lengths 1,,1 measure 0 0
fails 2 "$P --lengths: link 2: length 0 is not positive" "zero length" "$FT" --lengths 1,0,1 measure 0 0 0
fails 2 "$P --lengths: link 2: length -1 is not positive" "negative length" "$FT" measure --lengths 1,-1,1 0 0 0
fails 2 "$P --masses: link 2: mass -1 is negative" "negative mass" "$FT" --masses 1,-1,1 measure 0 0 0
fails 2 "$P --masses: 2 values but the robot has 3 links" "wrong number of masses" "$FT" --masses 1,1 measure 0 0 0
fails 2 "$P --lengths: 4 links but the robot has 3 masses: give --masses too" \
	"more lengths without masses" "$FT" --lengths 1,1,1,1 measure 0 0 0 0
fails 2 "$P --lengths: 1 link: a chain needs 2 to 32" "a robot with one link" "$FT" --lengths 1 measure 0
fails 2 "$P --lengths: 33 links: a chain needs 2 to 32" "a robot with 33 links" \
	"$FT" --lengths "$(seq -s, 1 33)" measure 0
fails 2 "$P --failures: 0 is out of range [1, 30]" "--failures 0" "$FT" measure -k 0 0 0 0
fails 2 "$P --failures: 'x' is not an integer" "--failures x" "$FT" measure -k x 0 0 0
fails 2 "$P --failures: 2 locked joints leave fewer than 2 of the 3 joints (at most 1 for this robot)" \
	"too many locked joints" "$FT" measure -k 2 0 0 0
fails 2 "$P --failures: C(32, 16) locked-joint subsets exceed the limit of 100000" \
	"too many locked-joint subsets" "$FT" --lengths "$(seq -s, 1 32)" --masses "$(seq -s, 1 32)" measure -k 16 0
fails 2 "$P kfm and dfm need a redundant arm of 3 or more joints; this robot has 2 (--measures km,dm,manip,dmanip,cond,dcond work)" \
	"fault tolerance of a 2-link arm" "$FT" --lengths 1,1 --masses 1,1 measure 0 0
fails 2 "$P kdet needs a redundant arm of 3 or more joints; this robot has 2 (--measures km,dm,manip,dmanip,cond,dcond work)" \
	"kdet of a 2-link arm: the message names the measure asked for" "$FT" --lengths 1,1 --masses 1,1 measure -m kdet 0 0
fails 2 "$P --precision: 18 is out of range [1, 17]" "--precision 18" "$FT" measure -P 18 0 0 0
fails 2 "$P --format: unknown format 'xml' (text or csv)" "unknown format" "$FT" measure -f xml 0 0 0
fails 2 "$P arguments: expected 3 angles, found 2" "too few angles as arguments" "$FT" measure 0 60
fails 2 "$P arguments: expected 3 angles, found more than 3" "too many angles as arguments" "$FT" measure 0 1 2 3
fails 2 "$P arguments: angle 3: '1.2.3' is not a finite number" "malformed argument" "$FT" measure 0 60 1.2.3
fails 2 "$P arguments: angle 3: 'nan' is not a finite number" "NaN argument" "$FT" measure 0 60 nan
fails 2 "$P argument 2: expected 3 angles, found 2" "short comma-separated argument" "$FT" measure 0,60,120 0,0
fails 2 "$P robot: unexpected argument 'x'" "robot takes no arguments" "$FT" robot x
check "usage errors print nothing on stdout" test ! -s "$tmp/out"

# bad lines on the input: exit 1, after every earlier line
input '0 60 120\n0 1 2e\n'
fails 1 "$P <stdin>:2: angle 3: '2e' is not a finite number" "partial number on a line" "$FT" measure
check "the good line before it was written" test "$(grep -vc '^#' "$tmp/out")" -eq 1
input '0 nan 1\n'
fails 1 "$P <stdin>:1: angle 2: 'nan' is not a finite number" "NaN on a line" "$FT" measure
input '0 1 -inf\n'
fails 1 "$P <stdin>:1: angle 3: '-inf' is not a finite number" "infinity on a line" "$FT" measure
input '0 1 1e999\n'
fails 1 "$P <stdin>:1: angle 3: '1e999' is not a finite number" "out-of-range number on a line" "$FT" measure
input '# c\n\n0 1\n'
fails 1 "$P <stdin>:3: expected 3 angles, found 2" "too few angles on a line" "$FT" measure
input '0 1 2 3\n'
fails 1 "$P <stdin>:1: expected 3 angles, found more than 3" "too many angles on a line" "$FT" measure
input '0,,1,2\n'
fails 1 "$P <stdin>:1: empty value between commas" "empty value on a line" "$FT" measure
input '0 1 2\0003\n'
fails 1 "$P <stdin>:1: NUL byte in line: not a text file" "binary input" "$FT" measure
awk 'BEGIN { printf "0"; for (i = 0; i < 200000; i++) printf " 1"; printf "\n" }' >"$tmp/in"
fails 1 "$P <stdin>:1: expected 3 angles, found more than 3" "an overlong line (400 kB)" "$FT" measure
: >"$tmp/in"
"$FT" measure --no-header <"$tmp/in" >"$tmp/out" 2>"$tmp/err"
rc=$?
check "empty input: no rows, no message, status 0" sh -c '[ "$2" -eq 0 ] && [ ! -s "$0" ] && [ ! -s "$1" ]' "$tmp/out" "$tmp/err" $rc
no_input
fails 1 "$P /nonexistent/configs: cannot open: No such file or directory" "missing input file" \
	"$FT" measure -i /nonexistent/configs
fails 1 "$P /: read error: Is a directory" "unreadable input" "$FT" measure -i /
if [ -w /dev/full ]; then
	fails 1 "$P <stdout>: write error: No space left on device" "write failure on stdout" \
		sh -c '"$0" measure 0 60 120 >/dev/full' "$FT"
fi

# robot files: exit 1 with FILE:LINE
R=$tmp/x.robot
robot() { printf "$1" >"$R"; }
fails 1 "$P /nonexistent.robot: cannot open robot file: No such file or directory" "missing robot file" \
	"$FT" --robot /nonexistent.robot measure 0 0 0
fails 1 "$P /: read error: Is a directory" "unreadable robot file" "$FT" --robot / measure 0 0 0
robot 'length 1 1 1\nmass 1 1 1\nlenght 2\n'
fails 1 "$P $R:3: unknown key 'lenght'" "unknown key" "$FT" --robot "$R" measure 0 0 0
robot '# arm\nlength\nmass 1 1 1\n'
fails 1 "$P $R:2: 'length' needs a value" "key without a value" "$FT" --robot "$R" measure 0 0 0
robot 'length 1 0 1\nmass 1 1 1\n'
fails 1 "$P $R:1: link 2: length 0 is not positive" "zero length in a file" "$FT" --robot "$R" measure 0 0 0
robot 'length 1 1 1\nmass 1 -1 1\n'
fails 1 "$P $R:2: link 2: mass -1 is negative" "negative mass in a file" "$FT" --robot "$R" measure 0 0 0
robot 'length 1 1 1\nmass 1 1 1\ninertia 1 -1 1\n'
fails 1 "$P $R:3: link 2: inertia -1 is negative" "negative inertia" "$FT" --robot "$R" measure 0 0 0
robot 'length 1 1 1\nmass 1 1\n'
fails 1 "$P $R:2: 'mass' has 2 values but 'length' has 3" "wrong count in a file" "$FT" --robot "$R" measure 0 0 0
robot 'length 1 1 1\nmass 1 1 1\nlength 1 1 1\n'
fails 1 "$P $R:3: 'length' given twice (first on line 1)" "key given twice" "$FT" --robot "$R" measure 0 0 0
robot 'length 1 1 1\n'
fails 1 "$P $R: no 'mass' line" "missing key" "$FT" --robot "$R" measure 0 0 0
robot ''
fails 1 "$P $R: no 'length' line" "empty robot file" "$FT" --robot "$R" measure 0 0 0
robot 'length 1\nmass 1\n'
fails 1 "$P $R:1: 1 link: a chain needs 2 to 32" "one link in a file" "$FT" --robot "$R" measure 0
robot "length $(seq -s' ' 1 33)\nmass 1\n"
fails 1 "$P $R:1: 'length' has more than 32 values: a chain has at most 32 links" "33 links in a file" \
	"$FT" --robot "$R" measure 0
robot 'length 1 1.2.3 1\nmass 1 1 1\n'
fails 1 "$P $R:1: 'length' value 2: '1.2.3' is not a finite number" "malformed number in a file" \
	"$FT" --robot "$R" measure 0 0 0
robot 'length 1 1 1\nmass 1 nan 1\n'
fails 1 "$P $R:2: 'mass' value 2: 'nan' is not a finite number" "NaN in a file" "$FT" --robot "$R" measure 0 0 0
robot 'length 1 1 1\nmass 1/0 1 1\n'
fails 1 "$P $R:2: 'mass' value 1: '1/0' is not a finite number" "division by zero in a file" \
	"$FT" --robot "$R" measure 0 0 0
robot 'name a b\nlength 1 1 1\nmass 1 1 1\n'
fails 1 "$P $R:1: 'name' takes one word" "name of two words" "$FT" --robot "$R" measure 0 0 0
robot '\177ELF\001\000\000garbage\n'
fails 1 "$P $R:1: NUL byte in line: not a robot file" "binary robot file" "$FT" --robot "$R" measure 0 0 0
robot 'length 1 1 1\nmass 1/3 1/'
fails 1 "$P $R:2: 'mass' value 2: '1/' is not a finite number" "a truncated robot file" "$FT" --robot "$R" measure 0 0 0
robot 'length 1 1 1\nmass 1,,1 1\n'
fails 1 "$P $R:2: empty value between commas" "empty value in a file" "$FT" --robot "$R" measure 0 0 0

# masses that make M singular
robot 'length 1 1 1\nmass 1 1 0\n'
fails 1 "$P $R: link 3 has neither mass nor inertia, so the inertia matrix is singular and dm is undefined" \
	"massless last link with a dynamic measure" "$FT" --robot "$R" measure 0 0 0
"$FT" --robot "$R" measure -m km,kfm 0 60 120 >"$tmp/out" 2>&1
check "kinematic measures need no masses" test $? -eq 0
robot 'length 1 1 1\nmass 0 0 1\ncom 0 0 0\ninertia 0 0 0\n'
input '0 60 120\n0 0 0\n'
fails 1 "$P <stdin>:1: inertia matrix singular at this configuration (its leading minor of order 3 vanishes to working precision): check the masses and inertias of link 3" \
	"a point mass: M singular at every configuration" "$FT" --robot "$R" measure


# messages: the exact wording, singular and plural
fails 2 "$P --measures: 'all' stands alone (it is every measure but kdet, rfm, sfm, sdfm and the expected ones)" "'all' with other measures" \
	"$FT" measure -m all,km 0 0 0
fails 2 "$P --measures: 'all' stands alone (it is every measure but kdet, rfm, sfm, sdfm and the expected ones)" "'all' twice" \
	"$FT" measure -m all,all 0 0 0
fails 2 "$P kdet needs square failure Jacobians: 1 locked joint of 4 leaves 3, not 2 (use --failures 2)" \
	"one locked joint: singular" "$FT" --lengths 1,1,1,1 --masses 1,1,1,1 measure -m kdet 0 0 0 0
fails 2 "$P kdet needs square failure Jacobians: 2 locked joints of 5 leave 3, not 2 (use --failures 3)" \
	"two locked joints: plural" "$FT" --lengths 1,1,1,1,1 --masses 1,1,1,1,1 measure -m kdet -k 2 0 0 0 0 0
fails 2 "$P --shard: 2 shards for 1 row of theta2" "one row: singular" "$FT" sweep -R 0:1 -s 2 --shard 1/2
fails 1 "$P nonexistent-$$: cannot open: No such file or directory" "a missing input file with a header" \
	"$FT" measure -i "nonexistent-$$"
check "nothing on stdout when the input cannot be opened" test ! -s "$tmp/out"
fails 1 "$P /: read error: Is a directory" "an unreadable input into a file" "$FT" measure -i / -o "$tmp/m.out"
check "no output file when the input cannot be read" test ! -e "$tmp/m.out"
fails 2 "$P --step: theta2 from -180 to 180 in steps of 1e-300 asks for 3.6e+302 points; the limit is 100000000 per axis" \
	"a count of 303 digits in 3 significant digits" "$FT" sweep --step 1e-300
fails 2 "$P --radii: '0:3:1e-300' asks for 3e+300 radii; the limit is 1000000" \
	"a count of radii in 3 significant digits" "$FT" inverse --radii 0:3:1e-300
fails 2 "$P --step: 1e-300 asks for 3.6e+302 x 3.6e+302 points; the limit is 20000 per axis" \
	"regions: a count in 3 significant digits" "$FT" regions -s 1e-300
robot 'length 1 1 1\nmass 1 1 1\ninertia 1 inf 1\n'
fails 1 "$P $R:3: 'inertia' value 2: 'inf' is not a finite number" "an infinite inertia in a file" \
	"$FT" --robot "$R" measure 0 0 0
robot 'length 1e160 1 1\nmass 1 1 1\n'
fails 1 "$P $R: link 1: inertia m l^2 / 12 overflows a double: give the lengths and masses in other units" \
	"an inertia that overflows is not finite, not negative" "$FT" --robot "$R" measure 0 0 0

# refused, not silently taken: repeated keys, conflicting options, tiny numbers
fails 2 "$P --at: joint 1 given twice in '1=5,1=6'" "sweep: a joint twice in one --at" "$FT" sweep --at 1=5,1=6
fails 2 "$P --at: joint 1 given twice in '1=5 1=6'" "regions: a joint twice in one --at" "$FT" regions --at '1=5 1=6'
at34=$(awk 'BEGIN { for (i = 1; i <= 34; i++) printf "%s1=0", (i > 1 ? "," : "") }')
fails 2 "$P --at: more than 32 joints in '$at34'" "34 joints in one --at" "$FT" sweep --at "$at34"
"$FT" sweep -n 2 --at 1=5 --at 1=6 >"$tmp/at" 2>&1
check "a later --at overrides an earlier one's joint" grep -q '; fixed: theta1 = 6$' "$tmp/at"
"$FT" --lengths 1,1,1,1 --masses 1,1,1,1 sweep -n 2 --at 1=5 --at 4=6 >"$tmp/at" 2>&1
check "--at given twice: the joints of both are fixed" grep -q '; fixed: theta1 = 5, theta4 = 6$' "$tmp/at"
fails 2 "$P --radius and --radii exclude each other" "selfmotion -R with --radii" "$FT" selfmotion -R 1 --radii 2
fails 2 "$P --radius and --radii exclude each other" "selfmotion --radii with -R" "$FT" selfmotion --radii 1,2 -R 1
"$FT" selfmotion -R 1 -R 2 -n 4 >"$tmp/sm" 2>&1
check "a repeated --radius overrides" sh -c '! grep -q "^1 " "$0" && grep -q "^2 " "$0"' "$tmp/sm"
fails 2 "$P --point and --radii exclude each other" "inverse --point with --radii" "$FT" inverse --radii 1,2 --point 1,0
fails 2 "$P --point: 'x' is not a finite number" "one message for a malformed --point" "$FT" inverse --point x,1
fails 2 "$P --point: '1' is not X,Y" "--point with one number" "$FT" inverse --point 1
fails 2 "$P measure: --input and configurations as arguments exclude each other" "measure -i with arguments" \
	"$FT" measure -i /dev/null 0 0 0
robot 'length 1 1 1\nmass 1e-300/1e300 1 1\n'
fails 1 "$P $R:2: 'mass' value 1: '1e-300/1e300' is too small (subnormal: below 2.2e-308)" \
	"a fraction that underflows to 0" "$FT" --robot "$R" measure 0 0 0
robot 'length 1 1 1\nmass 1 1 1\ninertia 1e-310 1 1\n'
fails 1 "$P $R:3: 'inertia' value 1: '1e-310' is too small (subnormal: below 2.2e-308)" \
	"a subnormal number in a file" "$FT" --robot "$R" measure 0 0 0
fails 2 "$P arguments: angle 3: '1e-308' is too small (subnormal: below 2.2e-308)" \
	"a decimal subnormal angle" "$FT" measure 0 0 1e-308
fails 2 "$P arguments: angle 3: '0x1p-1074' is too small (subnormal: below 2.2e-308)" \
	"a hexadecimal subnormal angle, the same rule" "$FT" measure 0 0 0x1p-1074
"$FT" measure --no-header 0 0 0x1p-1022 >"$tmp/out" 2>&1
check "the smallest normal double is accepted" test $? -eq 0
fails 2 "$P --masses: '1e-400' is too small (subnormal: below 2.2e-308)" "a number that underflows in a list" \
	"$FT" --masses 1,1e-400,1 measure 0 0 0
input '0 0 -1e-320\n'
fails 1 "$P <stdin>:1: angle 3: '-1e-320' is too small (subnormal: below 2.2e-308)" "a subnormal on a line" "$FT" measure
no_input
fails 2 "$P --at: joint 1: '1e-310' is too small (subnormal: below 2.2e-308)" "a subnormal in --at" "$FT" sweep --at 1=1e-310
fails 2 "$P --step: '1e-310' is too small (subnormal: below 2.2e-308)" "a subnormal step" "$FT" sweep --step 1e-310
fails 2 "$P --radii: '1e-310' is too small (subnormal: below 2.2e-308)" "a subnormal radius" "$FT" inverse --radii 1,1e-310

# the limits of ftanalyze(1), LIMITS, not tested elsewhere
n128=0.$(awk 'BEGIN { for (i = 0; i < 125; i++) printf "0"; printf "1" }')
fails 2 "$P arguments: angle 3: '$n128' is longer than 127 characters" "a number over 127 characters" \
	"$FT" measure 0 0 "$n128"
"$FT" measure --no-header 0 0 "${n128%01}1" >"$tmp/out" 2>&1
check "a number of 127 characters is read" test $? -eq 0
fails 2 "$P --shard: 100001 is out of range [1, 100000]" "more than 100000 shards" "$FT" sweep --shard 1/100001
fails 2 "$P --step: 0.01 asks for 36000 x 36000 points; the limit is 20000 per axis" "regions: more than 20000 points per axis" \
	"$FT" regions -s 0.01
fails 2 "$P --radii: '0:3:1e-6' asks for 3000001 radii; the limit is 1000000" "more than 1000000 radii" \
	"$FT" inverse --radii 0:3:1e-6
fails 2 "$P --radii: '10:11:1e-6' asks for 1000001 radii; the limit is 1000000" "one radius over the limit" \
	"$FT" selfmotion --radii 10:11:1e-6
"$FT" selfmotion --radii 10:10.999999:1e-6 >"$tmp/out" 2>"$tmp/err"
rc=$?
check "1000000 radii are within the limit (and then refused as out of reach)" \
	sh -c '[ "$0" -eq 2 ] && grep -q "out of reach" "$1" && ! grep -q "asks for" "$1"' $rc "$tmp/err"
long=$(awk 'BEGIN { printf "0,0,"; for (i = 0; i < 4092; i++) printf "0"; printf "1" }')
fails 2 "$P argument 1: longer than 4095 characters" "an argument over 4095 characters" "$FT" measure "$long"
fails 2 "$P --lengths: longer than 4095 characters" "a list over 4095 characters" "$FT" --lengths "$long" measure 0 0 0
fails 2 "$P --at: longer than 4095 characters" "an --at list over 4095 characters" "$FT" sweep --at "1=$long"
fails 2 "$P --radii: longer than 4095 characters" "a radius range over 4095 characters" "$FT" inverse --radii "0:3:$long"
rm -f "$tmp/at" "$tmp/sm"

# LAPACK is opened on first use: one that cannot be opened stops --lapack
# with dlopen's message, and leaves the fast path and the pseudoinverse be
none=$tmp/no-such-lapacke.so
fails 1 "$P --lapack: LAPACK cannot be loaded: $none: cannot open shared object file: No such file or directory" \
	"--lapack without a loadable LAPACK" env FTANALYZE_LAPACKE="$none" "$FT" sweep --lapack
check "simulate's pseudoinverse without a loadable LAPACK (its 2 x n solve is the project's)" \
	env FTANALYZE_LAPACKE="$none" "$FT" simulate --path "$SRC/data/paths/spiral.path"
check "the fast path without a loadable LAPACK" env FTANALYZE_LAPACKE="$none" "$FT" sweep --step 30
env FTANALYZE_LAPACKE="$none" "$FT" --version >"$tmp/v"
if grep -q '^ftanalyze .* (LAPACK not found, GSL ' "$tmp/v"; then ok "--version without a loadable LAPACK"; else not_ok "--version without a loadable LAPACK" "$tmp/v"; fi

done_testing
