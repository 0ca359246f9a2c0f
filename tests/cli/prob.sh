# Failure probabilities: the robot key and --failure-probability, their
# errors, and the expected measures and the expected survival fraction
# against awk: ekfm of the unit 3-link arm from kfm's per-set closed forms
# (the vectors r_i from each joint to the end effector, as closed-form.awk)
# weighed by p_F = p_f prod_{j != f} (1 - p_j) over their sum; survival's
# expected row from the per-set fractions recomputed from the events.
. "$(dirname "$0")/lib.sh"
no_input

printf 'name three\nlength 1 1 1\nmass 1/3 1/3 1/3\nfailure-probability 1/10 1/5 3/10\n' >"$tmp/p.robot"

# the robot command prints the key, exactly, and reads it back
"$FT" --robot "$tmp/p.robot" robot >"$tmp/r"
check "robot prints failure-probability exactly" grep -q '^failure-probability 0.10000000000000001 0.20000000000000001 0.29999999999999999$' "$tmp/r"
"$FT" --robot "$tmp/r" robot >"$tmp/r2"
check "robot output with probabilities reads back unchanged" cmp "$tmp/r" "$tmp/r2"
"$FT" robot >"$tmp/r"
check "no probabilities: robot prints no failure-probability line" sh -c '! grep -q failure-probability "$0"' "$tmp/r"
"$FT" --failure-probability 0.5,0.25,1 robot >"$tmp/r"
check "--failure-probability sets them and names the robot" sh -c 'grep -q "^failure-probability 0.5 0.25 1$" "$0" && grep -q "^name *paper+pfail$" "$0"' "$tmp/r"
"$FT" --robot "$tmp/p.robot" measure -m ekfm 0 90 90 | grep '^# robot' >"$tmp/h"
check "the header's robot line gives the probabilities" grep -q '; failure-probability 0.10000000000000001 0.20000000000000001 0.29999999999999999$' "$tmp/h"

# errors: file and line, exit 1 for the file, 2 for the option
bad() {   # bad LINE4 MESSAGE DESC
	printf 'length 1 1 1\nmass 1 1 1\n\n%s\n' "$1" >"$tmp/b.robot"
	fails 1 "ftanalyze: $tmp/b.robot:4: $2" "$3" "$FT" --robot "$tmp/b.robot" robot
}
bad 'failure-probability 0.1 0.2 1.5' "joint 3: failure probability 1.5 is not in [0, 1]" "a probability above 1 is refused"
bad 'failure-probability -0.1 0.2 0.5' "joint 1: failure probability -0.1 is not in [0, 1]" "a negative probability is refused"
bad 'failure-probability 0.1 0.2' "'failure-probability' has 2 values but 'length' has 3" "too few probabilities are refused"
bad 'failure-probability 0.1 nan 0.2' "'failure-probability' value 2: 'nan' is not a finite number" "nan is refused"
bad 'failure-probability 1/0 0 0' "'failure-probability' value 1: '1/0' is not a finite number" "a division by zero is refused"
bad 'failure-probability' "'failure-probability' needs a value" "an empty key is refused"
printf 'length 1 1 1\nfailure-probability 0 0 0\nmass 1 1 1\nfailure-probability 0 0 0\n' >"$tmp/b.robot"
fails 1 "ftanalyze: $tmp/b.robot:4: 'failure-probability' given twice (first on line 2)" "a key given twice is refused" \
	"$FT" --robot "$tmp/b.robot" robot
echo keep >"$tmp/old"
"$FT" --robot "$tmp/b.robot" measure -m ekfm -o "$tmp/old" 0 90 90 2>/dev/null
check "a refused robot leaves -o as it was" sh -c 'test $0 -eq 1 && test "$(cat "$1")" = keep' $? "$tmp/old"
fails 2 "ftanalyze: --failure-probability: 2 values but the robot has 3 joints" "--failure-probability: the count must be n" \
	"$FT" --failure-probability 0.1,0.2 robot
fails 2 "ftanalyze: --failure-probability: joint 2: 2 is not a probability in [0, 1]" "--failure-probability: each in [0, 1]" \
	"$FT" --failure-probability 0.1,2,0.3 robot
fails 2 "ftanalyze: --lengths: 4 links but the robot has failure probabilities for 3 joints: give --failure-probability too" \
	"--lengths changing n needs the probabilities again" "$FT" --robot "$tmp/p.robot" --lengths 1,1,1,1 --masses 1,1,1,1 robot
fails 1 "ftanalyze: paper+lengths+masses+pfail: no 2 joints can fail together with these failure probabilities (fewer than 2 with p > 0, or more than 2 with p = 1), so ekfm is undefined" \
	"two failures with one joint that can fail: ekfm refused" "$FT" --lengths 1,1,1,1 --masses 1,1,1,1 --failure-probability 0,0.5,0,0 measure -k 2 -m ekfm 0 90 90 90
fails 2 "ftanalyze: ekfm needs a redundant arm of 3 or more joints; this robot has 2 (--measures km,dm,manip,dmanip,cond,dcond work)" \
	"a 2-link arm: ekfm refused as kfm is" "$FT" --lengths 1,1 --masses 1,1 measure -m ekfm 0 90
fails 1 "ftanalyze: paper+pfail: every failure probability is 0: no joint can fail" \
	"survival refuses probabilities with which no joint can fail" "$FT" --failure-probability 0,0,0 survival --path "$SRC/data/paths/spiral.path"
fails 1 "ftanalyze: paper+pfail: every failure probability is 0: no joint can fail, so esfm is undefined" \
	"one failure, every probability 0: esfm refused" "$FT" --failure-probability 0,0,0 measure -m km,esfm 0 90 90
check "the same probabilities leave kfm defined" "$FT" --lengths 1,1,1,1 --masses 1,1,1,1 --failure-probability 0,0.5,0,0 measure -k 2 -m kfm 0 90 90 90
check "the gradient method takes ekfm (simulate.sh checks what it does)" "$FT" --failure-probability 0.1,0.3,0.05 \
	simulate --path "$SRC/data/paths/spiral.path" --method gradient --measure ekfm

# ekfm against the closed form: per-set kfm_f of the unit arm, weighed
cat >"$tmp/ekfm.awk" <<'EOF'
function sv2(T, D,   d) { d = T * T - 4 * D; if (d < 0) d = 0; return sqrt(2 * D / (T + sqrt(d) + 1e-300)) }
function cross(i, j) { return X[i] * Y[j] - Y[i] * X[j] }
BEGIN { split(P, p, ","); w[1] = p[1] * (1 - p[2]) * (1 - p[3]); w[2] = (1 - p[1]) * p[2] * (1 - p[3])
	w[3] = (1 - p[1]) * (1 - p[2]) * p[3]; z = w[1] + w[2] + w[3] }
/^#/ || NF == 0 { next }
{
	pi = atan2(0, -1); t2 = $(C2) * pi / 180; t3 = $(C2 + 1) * pi / 180
	X[3] = cos(t2 + t3); Y[3] = sin(t2 + t3)
	X[2] = cos(t2) + X[3]; Y[2] = sin(t2) + Y[3]
	X[1] = 1 + X[2]; Y[1] = Y[2]
	for (i = 1; i <= 3; i++) N[i] = X[i] * X[i] + Y[i] * Y[i]
	k[1] = sv2(N[2] + N[3], cross(2, 3)^2); k[2] = sv2(N[1] + N[3], cross(1, 3)^2); k[3] = sv2(N[1] + N[2], cross(1, 2)^2)
	e = (w[1] * k[1] + w[2] * k[2] + w[3] * k[3]) / z
	if ((e - $(C))^2 > 1e-18) { printf "line %d: ekfm %s, closed form %.12g\n", NR, $(C), e; bad = 1 }
	n++
}
END { if (n != WANT) { print "lines: " n; exit 1 } exit bad }
EOF
printf '0 30 40\n0 90 90\n10 -120 45\n0 0 180\n0 170 -20\n' >"$tmp/q"
"$FT" --robot "$tmp/p.robot" measure -m ekfm <"$tmp/q" >"$tmp/m"
check "measure ekfm: the weighted closed-form kfm_f (p = 1/10, 1/5, 3/10)" \
	awk -v P=0.1,0.2,0.3 -v C=4 -v C2=2 -v WANT=5 -f "$tmp/ekfm.awk" "$tmp/m"
"$FT" measure -m ekfm <"$tmp/q" >"$tmp/m"
check "measure ekfm without probabilities: the mean of kfm_f" \
	awk -v P=0.5,0.5,0.5 -v C=4 -v C2=2 -v WANT=5 -f "$tmp/ekfm.awk" "$tmp/m"
"$FT" --failure-probability 0,1/2,1/2 measure -m ekfm <"$tmp/q" >"$tmp/m"
check "measure ekfm: a joint of probability 0 drops its set" \
	awk -v P=0,0.5,0.5 -v C=4 -v C2=2 -v WANT=5 -f "$tmp/ekfm.awk" "$tmp/m"
"$FT" --failure-probability 1,1/2,1/2 measure -m ekfm <"$tmp/q" >"$tmp/m"
check "measure ekfm: a joint of probability 1 leaves only its set" \
	awk -v P=1,0.5,0.5 -v C=4 -v C2=2 -v WANT=5 -f "$tmp/ekfm.awk" "$tmp/m"
"$FT" --robot "$tmp/p.robot" sweep -m ekfm -R -180:180 -n 7 >"$tmp/s"
check "sweep ekfm: the weighted closed form on a 7 x 7 grid" \
	awk -v P=0.1,0.2,0.3 -v C=3 -v C2=1 -v WANT=49 -f "$tmp/ekfm.awk" "$tmp/s"
"$FT" --robot "$tmp/p.robot" sweep -m ekfm -R -180:180 -n 7 -f csv | grep -v '^theta' | tr , ' ' >"$tmp/c"
check "sweep ekfm, csv: the same" awk -v P=0.1,0.2,0.3 -v C=3 -v C2=1 -v WANT=49 -f "$tmp/ekfm.awk" "$tmp/c"

# optimum: its maximum of ekfm is ekfm at its configuration, and no point of a grid beats it
"$FT" --robot "$tmp/p.robot" optimum -m ekfm --no-header >"$tmp/o"
read -r _ best t1 t2 t3 _ <"$tmp/o"
"$FT" --robot "$tmp/p.robot" measure -P 17 -m ekfm "$t1" "$t2" "$t3" | awk -v b="$best" '!/^#/ { exit !(($4 - b)^2 < 1e-20) }'
check "optimum ekfm: the value at its configuration" test $? -eq 0
"$FT" --robot "$tmp/p.robot" sweep -m ekfm -n 37 --no-header | awk -v b="$best" 'NF { if ($3 > b + 1e-12) bad = 1 } END { exit bad }'
check "optimum ekfm: no point of a 10-degree grid is higher" test $? -eq 0

# survival: the expected row is the weighted fraction, recomputed from the events
SPIRAL=$SRC/data/paths/spiral.path
"$FT" --robot "$tmp/p.robot" survival --path "$SPIRAL" --every 20 -P 17 >"$tmp/ev"
check "survival with probabilities runs" test $? -eq 0
awk 'BEGIN { w[1] = 0.1 * 0.8 * 0.7; w[2] = 0.9 * 0.2 * 0.7; w[3] = 0.9 * 0.8 * 0.3; z = w[1] + w[2] + w[3] }
	!/^#/ && NF { n[$2]++; s[$2] += $3 == "survived" }
	/^# expected / { got = $5 }
	END { e = 0; for (j = 1; j <= 3; j++) e += w[j] / z * s[j] / n[j]
	      if (n[1] < 2 || n[1] != n[2] || n[2] != n[3] || got == "" || (got - e)^2 > 1e-28) { print got, e; exit 1 } }' "$tmp/ev"
check "survival: the expected fraction is sum_F w_F survived_F / events_F" test $? -eq 0
"$FT" --robot "$tmp/p.robot" survival --path "$SPIRAL" --every 20 -P 17 --summary --no-header >"$tmp/sum"
awk '$1 == "expected" { n++; if ($2 != "-" || $3 != "-" || NF != 8) bad = 1 } END { exit bad || n != 1 }' "$tmp/sum"
check "survival --summary: one expected row, its counts '-'" test $? -eq 0
"$FT" survival --path "$SPIRAL" --every 20 --summary >"$tmp/sum"
check "survival without probabilities: no expected row" sh -c '! grep -q expected "$0"' "$tmp/sum"

done_testing
