# ftanalyze failure: each joint locked at t = 75 of the spiral (the paper's
# outcomes, the annuli derived by hand, Monte Carlo areas), the grid's span
# for any reach, and bad input.
. "$(dirname "$0")/lib.sh"
P="ftanalyze:"
SPIRAL=$SRC/data/paths/spiral.path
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
	if ($10 ~ /^fails/) { split($10, f, ":"); if ($8 == "-" || f[2] < $8 - 0.1) bad = 1 } n++ } END { exit bad || n != 6 }' "$tmp/f"
check "a locked arm completes exactly when the rest of the path stays in its annulus, else fails where it leaves" test $? -eq 0
# the guaranteed workspace's area against an independent Monte Carlo estimate
area=$(awk '/^# inverse at t = 75/ { for (i = 1; i <= NF; i++) if ($i == "workspace") print $(i + 1) }' "$tmp/f")
awk -v A="$area" 'BEGIN { srand(3); n = 400000; c1 = sqrt(3) / 2; s1 = 0.5
	for (i = 0; i < n; i++) { x = 6 * rand() - 3; y = 6 * rand() - 3; r = sqrt(x * x + y * y)
		if ((x - c1)^2 + (y - s1)^2 <= 4 && r >= sqrt(3) - 1 && r <= sqrt(3) + 1 && r <= 2) hit++ }
	est = 36 * hit / n; exit !((A - est)^2 < (0.02 * est)^2) }'
check "the guaranteed workspace of the kfm inverse ($area m^2) matches Monte Carlo on its derived annuli (2%)" test $? -eq 0
awk '$1 == "arm" && $2 == 1 { x = $4; y = $5 } END { exit !(x^2 + (y - 1)^2 < 1e-18) }' "$tmp/draw"
check "--draw: the kfm inverse's arm ends at x = [0, 1]" test $? -eq 0
fails 2 "$P --at: 120 is not inside the path's time 0 to 99.5269" "a failure time after the path" \
	"$FT" failure --path "$SPIRAL" --table "$tmp/inv" --at 120
fails 2 "$P failure: give the path (--path FILE) and the inverse table (--table FILE)" "failure without a table" \
	"$FT" failure --path "$SPIRAL"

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

done_testing
