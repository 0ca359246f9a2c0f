# ftanalyze survival: the events of the spiral (grid, order, columns derived
# here from the path's end), the summary recomputed from the events, the
# same bytes for 1 and 2 threads, csv, the map, the kfm inverse against
# section VI at t = 75, k = 2 on a 4-link arm, outputs that nothing harms,
# and bad input of every kind.
. "$(dirname "$0")/lib.sh"
P="ftanalyze:"
SPIRAL=$SRC/tests/cli/spiral-v1.path  # the first reconstruction, on which these were calibrated
no_input
"$FT" inverse --radii 0:3:0.01 -o "$tmp/inv"

# the pseudoinverse, every 10 s: 9 failure times x 3 joints
"$FT" survival --path "$SPIRAL" --every 10 -P 17 -T 2 --map "$tmp/map" >"$tmp/s"
check "survival runs on the spiral" test $? -eq 0
T1=$(sed -n 's/^# path .*, t = 0 to \([0-9.]*\) s$/\1/p' "$tmp/s")
check "the header gives the path's times (0 to $T1)" test -n "$T1"
awk -v T1="$T1" '!/^#/ { n++; t = 10 * int((n - 1) / 3 + 1); j = (n - 1) % 3 + 1
	if (NF != 6 || ($1 - t)^2 > 1e-16 || $2 != j) bad = 1
	if (($6 - (T1 - t) / T1)^2 > 1e-24) bad = 1
	if ($3 == "survived") { if ($4 != "-" || $5 != 0) bad = 1 }
	else if ($3 ~ /^(unreachable|off-path|singular)$/) { if (($5 - (T1 - $4))^2 > 1e-20 || $4 < t || $4 > T1) bad = 1 }
	else bad = 1 }
	END { exit bad || n != 27 }' "$tmp/s"
check "27 events, t = 10..90 (a corner within 1e-9 s taking the place of 80 and 90) by joint; remaining = (end - t) / end; lost = end - lost_at; a verdict each" test $? -eq 0
awk '!/^#/ && $3 == "survived" { s++ } !/^#/ && $3 != "survived" { f++ } END { exit !(s > 0 && f > 0) }' "$tmp/s"
check "both verdicts occur (the checks above can fail)" test $? -eq 0

# the summary, recomputed from the events: per joint and all, the worst
# (most time lost, the earliest of equals), the longest stretch of times
# every joint survives
summary_of() {
	awk '!/^#/ { n++; j = $2; ev[j]++; all++; if ($3 == "survived") { sv[j]++; sa++ } else if (!(j in w) || $5 > wl[j]) { w[j] = $1; wl[j] = $5; wa[j] = $4 }
		if ($3 != "survived" && (wt == "" || $5 > wlost)) { wt = $1; wj = $2; wlost = $5; wat = $4 }
		if (j == 1) { ok = 1 } if ($3 != "survived") bad[$1] = 1; times[$1] = 1 }
	END { for (j = 1; j <= 3; j++) printf "%s %d %d %.6f %s\n", j, ev[j], sv[j], sv[j] / ev[j], (j in w) ? w[j] " " j " " wa[j] " " wl[j] : "- - - -"
		printf "all %d %d %.6f %s\n", all, sa, sa / all, wt == "" ? "- - - -" : wt " " wj " " wat " " wlost }' "$1"
}
summary_of "$tmp/s" >"$tmp/want"
awk '/^# (1|2|3|all) / { printf "%s %d %d %.6f %s %s %s %s\n", $2, $3, $4, $5, $6, $7, $8, $9 }' "$tmp/s" >"$tmp/got"
check "the trailing '#' summary: counts, fractions and worst events as recomputed from the events" diff -u "$tmp/want" "$tmp/got"
"$FT" survival --path "$SPIRAL" --every 10 -P 17 --summary --no-header >"$tmp/sum"
sed -n 's/^# \(1\|2\|3\|all\) /\1 /p' "$tmp/s" >"$tmp/trail"
check "--summary --no-header: the summary rows alone, as the trailing ones" diff -u "$tmp/trail" "$tmp/sum"
awk '!/^#/ { t = $1; if ($3 != "survived") bad[t] = 1; if (!(t in seen)) { seen[t] = 1; order[++n] = t } }
	END { best = -1; for (i = 1; i <= n; i++) { if (bad[order[i]]) { run = 0; continue } if (!run) { run = 1; s = order[i] }
		if (order[i] - s > best) { best = order[i] - s; bs = s; be = order[i] } }
		if (best < 0) print "none"; else print bs, be, best }' "$tmp/s" >"$tmp/want"
sed -n 's/^# longest stretch survived by every set: t = \([^ ]*\) to \([^,]*\), \([^ ]*\) s.*/\1 \2 \3/p;
	s/^# longest stretch survived by every set: none.*/none/p' "$tmp/s" >"$tmp/got"
check "the longest stretch every joint survives, as recomputed ($(cat "$tmp/want"))" diff -u "$tmp/want" "$tmp/got"

# the map drawn by scripts/figures/survival.gp
if command -v gnuplot >/dev/null 2>&1; then
	gnuplot -e "map='$tmp/map'; out='$tmp/surv'" "$SRC/scripts/figures/survival.gp" >"$tmp/gp.out" 2>&1
	check "survival.gp runs without a word from gnuplot" test $? -eq 0 -a ! -s "$tmp/gp.out"
	check "survival.png is a PNG image" sh -c 'head -c 8 "$0" | od -A n -t x1 | grep -q "89 50 4e 47 0d 0a 1a 0a"' "$tmp/surv.png"
	check "survival.pdf is a PDF document" sh -c 'head -c 5 "$0" | grep -q "%PDF-"' "$tmp/surv.pdf"
else
	ok "survival.gp # SKIP gnuplot is not installed"
fi

# threads, csv, the map
"$FT" survival --path "$SPIRAL" --every 10 -P 17 -T 1 --map "$tmp/map1" >"$tmp/s1"
check "the same bytes for 1 and 2 threads" cmp "$tmp/s" "$tmp/s1"
check "the same map for 1 and 2 threads" cmp "$tmp/map" "$tmp/map1"
"$FT" survival --path "$SPIRAL" --every 10 -P 17 -f csv >"$tmp/csv"
grep -q '^t,joints,verdict,lost_at,lost,remaining$' "$tmp/csv"
check "csv: the column names without '#'" test $? -eq 0
awk -F, '!/^#/ && !/^t,/ { print $1, $2, $3, $4, $5, $6 }' "$tmp/csv" >"$tmp/a"
awk '!/^#/ { print $1, $2, $3, $4, $5, $6 }' "$tmp/s" >"$tmp/b"
check "csv: the rows of the text table" diff -u "$tmp/b" "$tmp/a"
awk -v T1="$T1" 'NR == FNR { if (!/^#/) { k = sprintf("%.6f %s", $1, $2); v[k] = $3; l[k] = $5 } next }
	/^#/ { next } NF == 0 { blocks++; next }
	{ k = sprintf("%.6f %s", $1, $3); m++; if ($2 != $3 || $4 != (v[k] == "survived") || ($6 - l[k] / T1)^2 > 1e-18 || $7 != 5) bad = 1 }
	END { exit bad || m != 27 || blocks != 3 }' "$tmp/s" "$tmp/map"
check "--map: a block per joint, survived and the unfinished part (lost / duration) as the table says" test $? -eq 0

# the kfm inverse at t = 75: joints 1 and 3 complete the path, joint 2 does
# not (section VI, as failure finds)
"$FT" survival --path "$SPIRAL" --method inverse --table "$tmp/inv" --every 15 >"$tmp/i"
awk '$1 == 75 { v[$2] = $3 } END { exit !(v[1] == "survived" && v[2] != "survived" && v[3] == "survived") }' "$tmp/i"
check "--method inverse, t = 75: joints 1 and 3 survive, joint 2 does not (section VI)" test $? -eq 0
check "--method inverse: the header names the table" grep -q "^# method inverse: the inverse function of the table $tmp/inv\$" "$tmp/i"

# the gradient method: with --null-gain 0 it is the pseudoinverse, event for
# event; with gain 1 it runs other configurations, the same columns
"$FT" survival --path "$SPIRAL" --method gradient --null-gain 0 --every 10 -P 17 >"$tmp/g0"
grep -v '^#' "$tmp/g0" >"$tmp/g0.rows"
grep -v '^#' "$tmp/s" >"$tmp/s.rows"
check "--method gradient --null-gain 0: the events of pinv" cmp "$tmp/g0.rows" "$tmp/s.rows"
"$FT" survival --path "$SPIRAL" --method gradient --measure kfm --every 10 -P 17 >"$tmp/g1"
grep -q '^# method gradient: the pseudoinverse plus 1 d, d the steepest ascent of kfm on the null space of J' "$tmp/g1"
check "--method gradient: the header names the measure and the gain" test $? -eq 0
awk -v T1="$T1" '!/^#/ { n++; if (($6 - (T1 - $1) / T1)^2 > 1e-24) bad = 1; if ($3 != "survived" && ($5 - (T1 - $4))^2 > 1e-20) bad = 1 }
	END { exit bad || n != 27 }' "$tmp/g1"
check "--method gradient: 27 events, remaining and lost as derived" test $? -eq 0
grep -v '^#' "$tmp/g1" | cmp -s - "$tmp/s.rows"
check "--method gradient (gain 1): events other than pinv's" test $? -ne 0

# k = 2 on a 4-link arm: the six pairs in lexicographic order at each time
A4="--lengths 1,1,1,1 --masses 1,1,1,1"
printf 'speed 0.2\npoint -0.6339745962155614 2.366025403784439\npoint 1.5 0.5\n' >"$tmp/p4"
"$FT" $A4 survival --path "$tmp/p4" --initial 30,60,90,-60 -k 2 --every 2 >"$tmp/k2"
check "k = 2 on 4 links runs" test $? -eq 0
awk 'BEGIN { split("1+2 1+3 1+4 2+3 2+4 3+4", want, " ") } !/^#/ { n++; if ($2 != want[(n - 1) % 6 + 1] || $1 != 2 * int((n - 1) / 6 + 1)) bad = 1 }
	END { exit bad || n % 6 || n < 6 }' "$tmp/k2"
check "k = 2: the six pairs 1+2 .. 3+4 at each time" test $? -eq 0

# outputs: a failed run harms nothing; a symbolic link is written through,
# a FIFO written directly
echo keep >"$tmp/old"
cp "$tmp/old" "$tmp/oldmap"
"$FT" survival --path "$SPIRAL" --table "$tmp/nonexistent" -o "$tmp/old" --map "$tmp/oldmap" 2>/dev/null
check "a failed run leaves -o and --map as they were" sh -c 'test $0 -eq 1 && cmp "$1" "$2" && cmp "$1" "$3"' $? "$tmp/old" "$tmp/oldmap" "$tmp/old"
ln -s "$tmp/target" "$tmp/link"
"$FT" survival --path "$SPIRAL" --every 10 -P 17 -T 2 -o "$tmp/link"
check "-o through a symbolic link: the target holds the table, the link stays" sh -c 'test -L "$0" && cmp "$1" "$2"' "$tmp/link" "$tmp/target" "$tmp/s"
mkfifo "$tmp/fifo"
cat "$tmp/fifo" >"$tmp/fromfifo" &
"$FT" survival --path "$SPIRAL" --every 10 -P 17 -o "$tmp/fifo"
wait
check "-o to a FIFO: the table through it" cmp "$tmp/fromfifo" "$tmp/s"

# bad input
fails 2 "$P survival: give the path (--path FILE)" "no path" "$FT" survival
fails 2 "$P --method: unknown method 'foo' (pinv, gradient or inverse)" "an unknown method" "$FT" survival --path "$SPIRAL" --method foo
fails 2 "$P --method inverse needs an inverse table (--table FILE, from ftanalyze inverse)" "inverse without a table" \
	"$FT" survival --path "$SPIRAL" --method inverse
fails 2 "$P --null-gain goes with --method gradient" "--null-gain with pinv" "$FT" survival --path "$SPIRAL" --null-gain 2
fails 2 "$P --measure goes with --method gradient" "--measure with inverse" \
	"$FT" survival --path "$SPIRAL" --method inverse --table "$tmp/inv" --measure km
fails 2 "$P --measure: 'cond' is not km, dm, kfm, dfm, rfm, sfm, sdfm, ekfm, edfm, erfm, esfm or esdfm" "--measure cond" "$FT" survival --path "$SPIRAL" --method gradient --measure cond
fails 2 "$P --null-gain: '-1' is not a finite number at least 0" "--null-gain negative" \
	"$FT" survival --path "$SPIRAL" --method gradient --null-gain -1
fails 2 "$P --measure: kfm with 2 locked joints needs 1 to 1 for this 3-link robot (--failures)" "gradient kfm with k = 2 on 3 links" \
	"$FT" survival --path "$SPIRAL" --method gradient -k 2
fails 2 "$P --initial goes with --method pinv or gradient: the inverse function fixes every configuration" "--initial with inverse" \
	"$FT" survival --path "$SPIRAL" --method inverse --table "$tmp/inv" --initial 1,2,3
fails 2 "$P --every: '0' is not a positive number" "--every 0" "$FT" survival --path "$SPIRAL" --every 0
fails 2 "$P --every: 'abc' is not a positive number" "--every not a number" "$FT" survival --path "$SPIRAL" --every abc
fails 2 "$P --every: 200 s leaves no failure time inside the path's 0 to 99.5269" "--every longer than the path" \
	"$FT" survival --path "$SPIRAL" --every 200
fails 2 "$P --every: 298580742945 failure events (1e-09 s apart, 3 sets of joints); the limit is 10000000 (use a larger --every)" \
	"too many events" "$FT" survival --path "$SPIRAL" --every 1e-9
fails 2 "$P --dt: '-1' is not a positive number" "--dt negative" "$FT" survival --path "$SPIRAL" --dt -1
fails 2 "$P --tol: '1' is not a tolerance between 1e-14 and 1e-2" "--tol too large" "$FT" survival --path "$SPIRAL" --tol 1
fails 2 "$P --threads: 0 is out of range [1, 256]" "--threads 0" "$FT" survival --path "$SPIRAL" -T 0
fails 2 "$P --failures: 3 locked joints leave no free joint of the 3 (at most 2 for this robot)" "-k 3 on 3 links" \
	"$FT" survival --path "$SPIRAL" -k 3
fails 2 "$P --initial: 2 angles for a robot of 3 joints" "--initial: too few angles" "$FT" survival --path "$SPIRAL" --initial 1,2
fails 2 "$P --initial: the end effector is at (3, 0), 2.49509 m from the start of the path (1.864084068, 2.221528885)" \
	"--initial off the start of the path" "$FT" survival --path "$SPIRAL" --initial 0,0,0
fails 2 "$P survival: --initial is required for a robot of 4 joints unless an inverse table gives the start" \
	"4 links without --initial" "$FT" $A4 survival --path "$tmp/p4"
fails 1 "$P $tmp/none.path: cannot open: No such file or directory" "a missing path file" "$FT" survival --path "$tmp/none.path"
printf 'speed 1\npoint 0 0\npoint 2 x\n' >"$tmp/bad.path"
fails 1 "$P $tmp/bad.path:3: 'point' value 2: 'x' is not a finite number" "a bad path line, by file and line" \
	"$FT" survival --path "$tmp/bad.path"
printf 'bad table\n' >"$tmp/bad.inv"
"$FT" survival --path "$SPIRAL" --method inverse --table "$tmp/bad.inv" >/dev/null 2>"$tmp/err"
check "a bad table: status 1, its name and line" sh -c 'test $0 -eq 1 && grep -q "^ftanalyze: $1:1: " "$2"' $? "$tmp/bad.inv" "$tmp/err"
"$FT" inverse --radii 1:3:0.01 -o "$tmp/inv13"
# the first whole second where the spiral is inside r = 1, from its waypoints and speed
first=$(awk '/^speed/ { v = $2 } /^point/ { n++; x[n] = $2; y[n] = $3 }
	END { t[1] = 0; for (i = 2; i <= n; i++) t[i] = t[i - 1] + sqrt((x[i] - x[i - 1])^2 + (y[i] - y[i - 1])^2) / v
		for (s = 1; s < t[n]; s++) { for (i = 1; t[i + 1] < s; i++) ; u = (s - t[i]) / (t[i + 1] - t[i])
			if ((x[i] + u * (x[i + 1] - x[i]))^2 + (y[i] + u * (y[i + 1] - y[i]))^2 < 1 - 1e-9) { print s; exit } } }' "$SPIRAL")
fails 1 "$P $tmp/inv13: the path leaves the inverse table's radii at t = $first (--method inverse)" \
	"the path leaving the table's radii" "$FT" survival --path "$SPIRAL" --method inverse --table "$tmp/inv13"
printf 'speed 1\npoint 2.9 0\npoint 3.5 0\n' >"$tmp/far.path"
fails 1 "$P survival: --method pinv fails at t = 0.1: a singular configuration" "a path beyond the reach" \
	"$FT" survival --path "$tmp/far.path" --every 0.1
mkdir "$tmp/dir"
"$FT" survival --path "$SPIRAL" --every 30 -o "$tmp/dir" >/dev/null 2>"$tmp/err"
check "-o a directory: status 1, a message naming it" sh -c 'test $0 -eq 1 && grep -q "$1" "$2"' $? "$tmp/dir" "$tmp/err"

# run sizes refused before any row is made, and one file for two outputs
fails 2 "ftanalyze: --dt: the locked arms' rows every 1e-09 s over the rest of the path come to about 298580742948 in all (up to 9.95e+10 an event); the limit is 1e+07 an event and 1e+09 in all (use a larger --dt or --every)" \
	"survival --dt 1e-9" "$FT" survival --path "$SRC/tests/cli/spiral-v1.path" --every 50 --dt 1e-9
printf 'keep\n' >"$tmp/same"
fails 2 "ftanalyze: --map: '$tmp/same' is also -o's file: each output needs its own" \
	"-o and --map one file" "$FT" survival --path "$SRC/tests/cli/spiral-v1.path" -o "$tmp/same" --map "$tmp/same"
check "... and the file is untouched" test "$(cat "$tmp/same")" = keep
ln -s "$tmp/same" "$tmp/alias"
fails 2 "ftanalyze: --map: '$tmp/alias' is also -o's file: each output needs its own" \
	"-o and --map one file by a symlink" "$FT" survival --path "$SRC/tests/cli/spiral-v1.path" -o "$tmp/same" --map "$tmp/alias"

# --failure-mode free (swing.h): the path moves to (1.2, 1) by t = 2 and holds
# still there; events every 0.5 s.  From t = 2 on the arm is at rest (at the
# corner, the outgoing segment's rates), so nothing moves and every event
# survives.  Before, the healthy joints' error obeys e'' + Kd e' + Kp e = 0
# exactly, and at the corner x'_d drops by the path's speed v: e = v s
# exp(-w s) a time s after it (w = 10), which first exceeds 0.01 m on the
# row at 2.07 s, derived here; the events not singular before lose it there.
printf 'sample 0 1.5 0.5\nsample 2 1.2 1\nsample 4 1.2 1\n' >"$tmp/still"
"$FT" survival --path "$tmp/still" --every 0.5 --failure-mode free -P 17 -T 2 >"$tmp/sf"
check "free mode: the header says how the failed joints swing" grep -q '^# failure mode free: the failed joints swing free' "$tmp/sf"
lose=$(awk 'BEGIN { v = sqrt(0.3^2 + 0.5^2) / 2; for (k = 1; v * k / 100 * exp(-k / 10) <= 0.01; k++); printf "%.17g", 2 + k / 100 }')
awk -v lose="$lose" '!/^#/ { n++; if ($1 >= 2) { if ($3 != "survived") bad = 1 }
	else if ($3 == "off-path") { o++; if (($4 - lose)^2 > 1e-18) bad = 1 } else if ($3 != "singular" || $4 >= lose) bad = 1 }
	END { exit bad || n != 21 || o < 3 }' "$tmp/sf"
check "free mode: at rest from t = 2 every event survives; before, off-path at t = $lose, as derived, or singular earlier" test $? -eq 0
"$FT" survival --path "$tmp/still" --every 0.5 -P 17 -T 2 >"$tmp/sdefault"
"$FT" survival --path "$tmp/still" --every 0.5 -P 17 -T 2 --failure-mode locked >"$tmp/slocked"
check "--failure-mode locked: the bytes of the default" cmp "$tmp/sdefault" "$tmp/slocked"
# a point mass on a massless free last link: sigma_min(SJ_3) = 0, singular at once
printf 'length 1 1 1\nmass 1/3 1/3 0.5\ncom 0.5 0.5 1\ninertia 1/36 1/36 0\n' >"$tmp/pm.robot"
"$FT" --robot "$tmp/pm.robot" survival --path "$tmp/still" --every 0.5 --failure-mode free -P 17 -T 2 >"$tmp/spm"
awk '!/^#/ && $2 == 3 { n++; if ($3 != "singular" || $4 != $1) bad = 1 } END { exit bad || n != 7 }' "$tmp/spm"
check "free mode, a point mass on a massless last link: joint 3 singular at each failure time" test $? -eq 0
fails 2 "$P --failure-mode: unknown mode 'loose' (locked or free)" "--failure-mode loose" \
	"$FT" survival --path "$SPIRAL" --failure-mode loose
fails 2 "$P --gains goes with --failure-mode free" "--gains in locked mode" "$FT" survival --path "$SPIRAL" --gains 1,2
fails 2 "$P --max-error goes with --failure-mode free" "--max-error in locked mode" \
	"$FT" survival --path "$SPIRAL" --max-error 1
printf 'length 1 1 1\nmass 1/3 1/3 0\ninertia 1/36 1/36 0\n' >"$tmp/ml.robot"
fails 1 "$P survival: --failure-mode free: a set of joints cannot swing free: the links beyond it have no mass or inertia (M_ff is singular)" \
	"free mode, a massless free last link" "$FT" --robot "$tmp/ml.robot" survival --path "$tmp/still" --failure-mode free -o "$tmp/no"
check "no output after it" test ! -e "$tmp/no"
done_testing
