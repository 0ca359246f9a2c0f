# ftanalyze measure: output against golden files, and the numbers against
# closed forms and symmetries derived independently of the code.
. "$(dirname "$0")/lib.sh"
CONF=$SRC/tests/data/configs.txt

no_input
golden measure-isotropic.txt "measure 0 60 120: the paper's four measures with the header" \
	"$FT" measure 0 60 120
cp "$CONF" "$tmp/in"
golden measure-stdin.txt "configurations on stdin: comments, blank lines, commas, tabs" \
	"$FT" measure
golden measure-per-failure.txt "--per-failure: each locked joint and the worst" \
	"$FT" measure --per-failure
golden measure-csv.txt "--format csv" "$FT" measure --format csv -m km,kfm -p
golden measure-all.txt "--measures all" "$FT" measure -m all
golden measure-heavy.txt "--preset paper-heavy (Fig. 3's arm)" "$FT" --preset paper-heavy measure
golden measure-noheader.txt "--no-header --precision 17" "$FT" measure --no-header -P 17 -m km,kfm
no_input
golden measure-k2.txt "--failures 2 on a 4-link arm" \
	"$FT" measure --lengths 1,1,1,1 --masses 0.25,0.25,0.25,0.25 -k 2 -p 0 30 60 90
golden measure-args.txt "comma-separated configurations as arguments, robot options after the command" \
	"$FT" measure 0,60,120 10,20,30 --lengths 1,0.5,0.25 --masses 1/3,1/3,1/3

# the zero lines: the locked joint's value is round-off, and so is dfm's
"$FT" measure -P 17 -p -i "$SRC/tests/data/singular.txt" >"$tmp/s" 2>&1
awk '!/^#/ { if ($6 > 1e-14 || $11 > 1e-13) bad = 1; n++ } END { exit bad || n != 6 }' "$tmp/s"
check "kfm and dfm vanish on every zero line of tests/data/singular.txt" test $? -eq 0
awk 'NR == 5 { exit !($4 == 0 && $5 == 0) }' "$tmp/s"
check "km and dm are exactly 0 at the reach singularity" test $? -eq 0

# km and kfm against the closed form (tests/cli/closed-form.awk)
cat "$CONF" "$SRC/tests/data/singular.txt" | "$FT" measure >"$tmp/m" 2>&1
check "km and kfm agree with the closed form of the unit arm on every line" \
	awk -f "$SRC/tests/cli/closed-form.awk" "$tmp/m"
awk 'BEGIN { srand(7); for (i = 0; i < 2000; i++) printf "%.6f %.6f %.6f\n", 360*rand()-180, 360*rand()-180, 360*rand()-180 }' >"$tmp/rand"
"$FT" measure -P 15 <"$tmp/rand" >"$tmp/m" 2>&1
check "and on 2000 random configurations" awk -f "$SRC/tests/cli/closed-form.awk" "$tmp/m"

# mirror symmetry: (theta2, theta3) -> (-theta2, -theta3) reflects the arm,
# so every measure is unchanged; and theta1 changes nothing.
awk '{ printf "%.17g %.17g %.17g\n", -$1 + 17, -$2, -$3 }' "$tmp/rand" | "$FT" measure -P 15 >"$tmp/mirror" 2>&1
paste "$tmp/m" "$tmp/mirror" | awk '!/^#/ { for (i = 4; i <= 7; i++) if ((($i - $(i+7)) / (1 + $i))^2 > 1e-24) { print NR ": " $0; bad = 1 } } END { exit bad }' >"$tmp/d"
check "mirror images and any theta1 give the same measures" test ! -s "$tmp/d"

# radians: the same configurations in radians give the same measures
awk '{ printf "%.17g %.17g %.17g\n", $1 * atan2(0, -1) / 180, $2 * atan2(0, -1) / 180, $3 * atan2(0, -1) / 180 }' "$tmp/rand" |
	"$FT" measure --radians -P 15 >"$tmp/rad" 2>&1
paste "$tmp/m" "$tmp/rad" | awk '!/^#/ { for (i = 4; i <= 7; i++) if ((($i - $(i+7)) / (1 + $i))^2 > 1e-24) { print NR ": " $0; bad = 1 } } END { exit bad }' >"$tmp/d"
check "--radians gives the same measures as degrees" test ! -s "$tmp/d"

# the end effector: x = sum_i cos(theta1 + .. + thetai) for unit links
"$FT" measure -e -P 15 -m km <"$tmp/rand" | awk '!/^#/ { pi = atan2(0, -1)
	a = $1 * pi / 180; b = a + $2 * pi / 180; c = b + $3 * pi / 180
	x = cos(a) + cos(b) + cos(c); y = sin(a) + sin(b) + sin(c)
	if (($4 - x)^2 + ($5 - y)^2 > 1e-26 || ($6 - sqrt(x * x + y * y))^2 > 1e-26) bad = 1; n++ }
	END { exit bad || n != 2000 }'
check "--end-effector: x, y, r by the closed form" test $? -eq 0

# --lapack: LAPACK's dgesvd and dpotrf give the same numbers to round-off
"$FT" measure --lapack -P 17 -m all <"$tmp/rand" >"$tmp/lap"
"$FT" measure -P 17 -m all <"$tmp/rand" >"$tmp/fast"
paste "$tmp/lap" "$tmp/fast" | awk '!/^#/ { for (i = 4; i <= 9; i++) if (($i - $(i+11))^2 > 1e-26 * (1 + $i^2)) bad = 1; n++ }
	END { exit bad || n != 2000 }'
check "--lapack agrees with the fast path to 1e-13" test $? -eq 0
check "the header says which path" grep -q '; LAPACK path$' "$tmp/lap"

# negative operands are angles, not options
"$FT" measure -60 0 -120 >"$tmp/neg" 2>&1
check "negative numbers as arguments are angles" grep -q '^-60 0 -120 ' "$tmp/neg"

# dm scales as 1/c with the masses (thin rods)
"$FT" measure -m dm,dfm -P 15 --no-header 0 60 120 >"$tmp/a"
"$FT" measure -m dm,dfm -P 15 --no-header --masses 2/3,2/3,2/3 0 60 120 >"$tmp/b"
paste "$tmp/a" "$tmp/b" | awk '{ if ((($4 - 2 * $9) / $4)^2 > 1e-26 || (($5 - 2 * $10) / $5)^2 > 1e-26) exit 1 }'
check "doubling every mass halves dm and dfm" test $? -eq 0

# a bad line stops the run after every earlier line is written
input '0 60 120\n0 0 0\n0 1.2.3 4\n0 1 2\n'
fails 1 "ftanalyze: <stdin>:3: angle 2: '1.2.3' is not a finite number" \
	"a bad line stops the run with its line number" "$FT" measure --no-header
check "the lines before it were written" test "$(wc -l <"$tmp/out")" -eq 2
no_input

done_testing
