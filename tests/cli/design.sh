# ftanalyze design: the candidates (compositions of N, lexicographic, the
# reach kept), the paper's arm's figures against closed forms, shards that
# merge into the single run's bytes in any order, and bad input.
. "$(dirname "$0")/lib.sh"
P="ftanalyze:"
no_input

"$FT" design --divisions 6 --starts 2 -P 17 >"$tmp/d"
check "design runs" test $? -eq 0
awk '!/^#/ { n++; if ($1 != n - 1 || NF != 5) bad = 1; if (($2 + $3 + $4 - 3)^2 > 1e-28) bad = 1
		for (i = 2; i <= 4; i++) if ((6 * $i / 3 - int(6 * $i / 3 + 0.5))^2 > 1e-20 || $i <= 0) bad = 1
		key = sprintf("%02d%02d%02d", 2 * $2, 2 * $3, 2 * $4); if (key <= prev) bad = 1; prev = key }
	END { exit bad || n != 10 }' "$tmp/d"
check "C(5, 2) = 10 candidates, lengths multiples of 3/6 summing to 3, in lexicographic order" test $? -eq 0
# unit links: 2 pi (sqrt 2 - 1); 0.5, 1, 1.5: joint 1 locked leaves [0.5, 2.5]
# about a point 0.5 from the base, so r in [1, 2], and nothing binds more: 3 pi
awk '$1 == 5 { pi = atan2(0, -1); if (($5 - 2 * pi * (sqrt(2) - 1))^2 > 1e-16) bad = 1; a++ }
	$1 == 1 { pi = atan2(0, -1); if (($5 - 3 * pi)^2 > 1e-16) bad = 1; b++ }
	END { exit bad || a != 1 || b != 1 }' "$tmp/d"
check "area: unit links 2 pi (sqrt 2 - 1), (0.5, 1, 1.5) 3 pi" test $? -eq 0
grep -q '^# best: candidate 1, lengths 0.5 1 1.5, area 9.42477796' "$tmp/d"
check "the best line names the (0.5, 1, 1.5) arm" test $? -eq 0

"$FT" design --figure kfm --divisions 3 -P 17 >"$tmp/k"
awk '!/^#/ { if (($5 - sqrt(0.5))^2 > 1e-24) bad = 1; n++ } END { exit bad || n != 1 }' "$tmp/k"
check "kfm of the unit arm: sqrt(1/2), the paper's global optimum" test $? -eq 0
"$FT" design --figure mean-kfm --divisions 3 -P 17 >"$tmp/mk"

# mean-kfm of the unit arm against the mean over a 1-degree sweep (the
# grid's own rule: theta = -180 .. 179, each point once on the torus)
m=$("$FT" sweep -m kfm --step 1 | awk '!/^#/ && NF == 3 && $1 < 180 && $2 < 180 { s += $3; n++ } END { printf "%.12g", s / n }')
awk -v m="$m" '$1 == 0 { if (($5 - m)^2 > 1e-6) bad = 1; n++ } END { exit bad || n != 1 }' "$tmp/mk"
check "mean-kfm of the unit arm: the 1-degree grid's mean ($m) to 1e-3" test $? -eq 0

# shards (of the cheap figure: the merge does not depend on it)
"$FT" design --figure mean-kfm --divisions 6 -P 17 >"$tmp/d"
for s in 1 2 3; do "$FT" design --figure mean-kfm --divisions 6 -P 17 --shard $s/3 >"$tmp/s$s" || echo fail; done
"$FT" design --merge "$tmp/s3" "$tmp/s1" "$tmp/s2" >"$tmp/m"
check "three shards merged, in any order, give the single run's bytes" cmp "$tmp/d" "$tmp/m"
"$FT" design --merge "$tmp/s2" "$tmp/s1" "$tmp/s3" -o "$tmp/m2"
check "and with -o" cmp "$tmp/d" "$tmp/m2"

# area where joint 1 is limited: the cells' certified lower bound (coarse:
# --depth 6, one start), the header says so, each value is what workspace
# --optimize finds for those lengths with the same depth and start, and the
# shards merge into the single run's bytes
"$FT" --limits -60:60,-,- design --divisions 4 --starts 1 --depth 6 -P 17 >"$tmp/dc"
check "design --figure area with joint 1 limited runs" test $? -eq 0
grep -q '^# area: a physical limit on joint 1 or on joint 2 (the base after joint 1 locks), so the certified lower bound area(IN) of the failure-tolerant cells at depth 6, ' "$tmp/dc"
check "design on the cells: the header says what the area is" test $? -eq 0
w=$("$FT" --limits -60:60,-,- --lengths 0.75,1.5,0.75 workspace --optimize --starts 1 --depth 6 -T 1 -P 17 | awk '$1 == "tolerant" { print $4 }')
awk -v w="$w" '$1 == 1 { if ($5 != w) bad = 1; n++ } END { exit bad || n != 1 }' "$tmp/dc"
check "design on the cells: candidate 1's area is workspace --optimize's lower bound ($w)" test $? -eq 0
for s in 1 2 3; do "$FT" --limits -60:60,-,- design --divisions 4 --starts 1 --depth 6 -P 17 --shard $s/3 >"$tmp/c$s" || echo fail; done
"$FT" design --merge "$tmp/c2" "$tmp/c3" "$tmp/c1" >"$tmp/cm"
check "design on the cells: three shards merged give the single run's bytes" cmp "$tmp/dc" "$tmp/cm"
fails 2 "$P --depth: 2 is out of range [3, 14]" "design --depth: too coarse" "$FT" design --depth 2

fails 1 "$P --merge: 7 of 10 candidates (candidate 3 is missing): give every shard" "a shard missing" \
	"$FT" design --merge "$tmp/s1" "$tmp/s3"
fails 1 "$P $tmp/s1:6: candidate 0 given twice" "a shard twice" "$FT" design --merge "$tmp/s1" "$tmp/s1"
fails 1 "$P $tmp/d:15: a whole run (it has its best line), not a shard" "a whole run is not a shard" \
	"$FT" design --merge "$tmp/d"
"$FT" design --figure mean-kfm --divisions 7 -P 17 --shard 1/2 >"$tmp/other"
fails 1 "$P $tmp/other: its header differs from $tmp/s1's: not a part of the same design" "shards of two designs" \
	"$FT" design --merge "$tmp/s1" "$tmp/other"
fails 2 "$P --divisions: 2 parts cannot give each of 3 links one (at least 3)" "too few divisions" \
	"$FT" design --divisions 2
fails 2 "$P --figure: 'x' is not area, kfm, dfm or mean-kfm" "an unknown figure" "$FT" design --figure x
fails 2 "$P --merge joins shards: give it the files, without --shard" "--merge with --shard" \
	"$FT" design --merge --shard 1/2 "$tmp/s1"
fails 2 "$P --shard: 11 shards for 10 candidates" "more shards than candidates" \
	"$FT" design --divisions 6 --shard 1/11
fails 2 "$P -o: '$tmp/s1' is also a shard to merge: write the merge elsewhere" "-o onto a shard" \
	"$FT" design --merge "$tmp/s1" "$tmp/s2" "$tmp/s3" -o "$tmp/s1"
awk '/^# shard 1\/3/ { s = 1 } !/^#/ { n++ } END { exit !(s && n == 3) }' "$tmp/s1"
check "the shard is untouched" test $? -eq 0
done_testing
