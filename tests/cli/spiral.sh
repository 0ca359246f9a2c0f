# The statements of section VI on data/paths/spiral.path, each verdict
# recomputed by spiral-verdicts.awk from the simulated angles, the
# configurations at t = 75 and the path file alone (independent of
# scripts/make-spiral.py's scoring and of simulate's qdot and failure's
# outside columns), against the verdicts the path's comments and the README
# give; and those verdicts against failure's own outcomes.
. "$(dirname "$0")/lib.sh"
SPIRAL=$SRC/data/paths/spiral.path
no_input
"$FT" inverse --radii 0:3:0.01 -o "$tmp/inv"
"$FT" simulate --path "$SPIRAL" --table "$tmp/inv" --dt 0.05 -P 17 >"$tmp/sp"
"$FT" simulate --path "$SPIRAL" --table "$tmp/inv" --method inverse --dt 0.05 -P 17 >"$tmp/si"
"$FT" failure --path "$SPIRAL" --table "$tmp/inv" -P 17 >"$tmp/f"
awk -f "$SRC/tests/cli/spiral-verdicts.awk" "$SPIRAL" "$tmp/sp" "$tmp/si" "$tmp/f" >"$tmp/v"
check "the verdicts are computed (14 lines)" awk 'END { exit NR != 14 }' "$tmp/v"
verdict() {   # verdict NAME yes|no DESC
	awk -v n="$1" -v w="$2" '$1 == n { f = 1; exit !($2 == w) } END { if (!f) exit 1 }' "$tmp/v"
	check "$3: $2 ($(awk -v n="$1" '$1 == n { print $3 }' "$tmp/v"))" test $? -eq 0
}
verdict U-1 yes "U-shaped |theta-dot| on t = 0-20 for both inverses (ends over 1.2 times the lowest)"
verdict U-2 yes "U-shaped on t = 20-40"
verdict U-3 yes "U-shaped on t = 40-55"
verdict no-jump-20 yes "no significant jump at t = 20 (relative change below 0.2 for both)"
verdict no-jump-40 yes "no significant jump at t = 40"
verdict jump-95 yes "a pronounced jump at t = 95 (above 0.3 for both)"
verdict first-half yes "first half similar (mean ratio within 0.8-1.25)"
verdict second-half no "second half lower for the kfm inverse: missed (mean ratio over 1)"
verdict optimum-75 yes "at t = 75 x = (0, 1), the kfm inverse at (60, 120)"
verdict pinv-folded yes "the pseudoinverse folded at t = 75 (|theta3| over 150)"
verdict joint-1 yes "joint 1 locked: the kfm inverse's circle holds the rest, the pseudoinverse's not"
verdict joint-2 yes "joint 2 locked: both lose a final segment after t = 95, the kfm inverse's longer"
verdict joint-3 yes "joint 3 locked: the kfm inverse's disc holds the rest, the pseudoinverse leaves its circle at once"
# the annuli's verdicts against failure's outcomes: completes exactly where
# the recomputed outside fraction is 0
for j in 1 3; do
	awk -v j=$j '!/^#/ && $2 == j { o[$1] = $10 } END { exit !(o["inverse"] == "completes" && o["pinv"] ~ /^fails/) }' "$tmp/f"
	check "failure agrees, joint $j: the kfm inverse completes, the pseudoinverse fails" test $? -eq 0
done
awk '!/^#/ && $2 == 2 && $10 ~ /^fails/ { n++ } END { exit n != 2 }' "$tmp/f"
check "failure agrees, joint 2: neither completes" test $? -eq 0
# the bound behind the second half: on pure phi motion (a circle of samples
# about the base) the kfm inverse turns the arm about the base, |theta-dot| =
# v / r, and the pseudoinverse's least norm is at most that
awk 'BEGIN { pi = atan2(0, -1); for (i = 0; i <= 72; i++) { a = pi / 2 + i * pi / 72; printf "sample %.17g %.17g %.17g\n", i, 1.5 * cos(a), 1.5 * sin(a) } }' >"$tmp/circle.path"
"$FT" simulate --path "$tmp/circle.path" --table "$tmp/inv" --dt 1 -P 17 --no-header >"$tmp/cp"
"$FT" simulate --path "$tmp/circle.path" --table "$tmp/inv" --method inverse --dt 1 -P 17 --no-header >"$tmp/ci"
paste -d ' ' "$tmp/cp" "$tmp/ci" | awk '{ v = sqrt(2 * 1.5^2 * (1 - cos(atan2(0, -1) / 72))) / 1.5
	if ($10 > $23 || ($23 - v)^2 > (0.02 * v)^2) bad = 1; n++ } END { exit bad || n < 70 }'
check "on phi motion (chords of a circle r = 1.5) the kfm inverse's |theta-dot| is v / r (2%) and the pseudoinverse's no larger" test $? -eq 0
