# Numbers right for every robot and every angle: extreme scales against
# --lapack and the scaling laws, huge angles against their reduced values.
. "$(dirname "$0")/lib.sh"
no_input

# close A B COL TOL FLOOR: the files have the same number of lines, and from
# column COL on every number of A is within TOL * max(|a|, |b|, FLOOR) of B's
# (FLOOR 0: relative to the numbers themselves); nan and inf never pass
# (mawk's comparisons with NaN are true).
close() {
	[ -s "$1" ] && [ "$(wc -l <"$1")" -eq "$(wc -l <"$2")" ] &&
	paste -d' ' "$1" "$2" | awk -v OFMT=%.17g -v CONVFMT=%.17g -v col="$3" -v tol="$4" -v floor="$5" '
		function abs(x) { return x < 0 ? -x : x }
		{ h = NF / 2
		  for (i = col; i <= h; i++) {
			a = $i + 0; b = $(i + h) + 0
			s = abs(a) > abs(b) ? abs(a) : abs(b); if (s < floor) s = floor
			if ($i ~ /nan|inf/ || $(i + h) ~ /nan|inf/ || !(abs(a - b) <= tol * s)) { print "line " NR " column " i ": " a " vs " b; bad = 1 }
		  } }
		END { exit bad }'
}
# scaled A B KF DF: km, kfm (columns 4, 6) of A times KF and dm, dfm (5, 7)
# times DF are B's, to 2e-15
scaled() {
	[ -s "$1" ] && [ "$(wc -l <"$1")" -eq "$(wc -l <"$2")" ] &&
	paste -d' ' "$1" "$2" | awk -v OFMT=%.17g -v CONVFMT=%.17g -v kf="$3" -v df="$4" '
		function abs(x) { return x < 0 ? -x : x }
		{ h = NF / 2
		  for (i = 4; i <= h; i++) {
			a = $i * (i % 2 ? df : kf); b = $(i + h) + 0
			if ($i ~ /nan|inf/ || $(i + h) ~ /nan|inf/ || !(abs(a - b) <= 2e-15 * abs(b))) { print "column " i ": " a " vs " b; bad = 1 }
		  } }
		END { exit bad }'
}
m() { "$FT" "$@" >"$tmp/$out" 2>"$tmp/err.$out"; }

# --- units: the paper's arm at 0 60 120 with lengths l and masses m:
# km, kfm ~ l and dm, dfm ~ 1 / (m l), against the arm of unit lengths and masses
P="measure --no-header -P 17"
C="0 60 120"
out=unit m --masses 1,1,1 $P $C
for s in 1e-300 1e-200 1e-160 1e160 1e200 1e300; do
	out=m$s m --masses $s,$s,$s $P $C
	out=ml$s m --masses $s,$s,$s $P --lapack $C
	check "masses $s: the fast path agrees with --lapack" close "$tmp/m$s" "$tmp/ml$s" 4 2e-15 0
	awk -v OFMT=%.17g '{ print $1, $2, $3, $4, 1 / $5, $6, 1 / $7 }' "$tmp/m$s" >"$tmp/inv"
	awk -v OFMT=%.17g -v s="$s" '{ print $1, $2, $3, $4, s / $5, $6, s / $7 }' "$tmp/unit" >"$tmp/want"
	check "masses $s: dm and dfm scale as 1 / m, km and kfm do not change" close "$tmp/inv" "$tmp/want" 4 2e-15 0
done
# lengths l, masses 1 / l^2 or 1 / l (so that the thin-rod inertia
# m l^2 / 12 fits): km, kfm ~ l, dm, dfm ~ 1 / (m l)
for l in 1e-300 1e-150 1e-100 1e100 1e150 1e300; do
	case $l in 1e-300|1e300) p=1 ;; *) p=2 ;; esac
	mm=$(awk -v l="$l" -v p="$p" 'BEGIN { printf "%.17g", p == 1 ? 1 / l : 1 / l / l }')
	df=$(awk -v l="$l" -v p="$p" 'BEGIN { printf "%.17g", p == 1 ? 1 : l }')
	out=l$l m --lengths $l,$l,$l --masses $mm,$mm,$mm $P $C
	out=ll$l m --lengths $l,$l,$l --masses $mm,$mm,$mm $P --lapack $C
	check "lengths $l, masses $mm: the fast path agrees with --lapack" close "$tmp/l$l" "$tmp/ll$l" 4 2e-15 0
	check "lengths $l, masses $mm: km and kfm scale as l, dm and dfm as 1 / (m l)" \
		scaled "$tmp/unit" "$tmp/l$l" "$l" "$df"
done
printf 'name huge\nlength 1e308 1e308 1e308\nmass 1 1 1\ncom 0.5e308 0.5e308 0.5e308\ninertia 0 0 0\n' >"$tmp/huge.robot"
out=big m --robot "$tmp/huge.robot" measure --no-header -P 17 -m km,kfm 0 60 120
check "lengths 1e308: km = sqrt(3/2) l and kfm = sqrt(1/2) l, beyond 1e308" \
	awk '{ n++; if (!($4 > 1.2247448713915e308 && $4 < 1.2247448713916e308 && $5 > 7.071067811865e307 && $5 < 7.071067811866e307)) bad = 1 }
		END { exit bad || n != 1 }' "$tmp/big"
fails 1 'ftanalyze: arguments: a measure is beyond the range of a double for this robot: give its lengths and masses in other units' \
	'dm of 1e320 (lengths and masses 1e-160) is refused' \
	"$FT" --lengths 1e-160,1e-160,1e-160 --masses 1e-160,1e-160,1e-160 measure 0 60 120
fails 2 'ftanalyze: --lengths/--masses: link 1: inertia m l^2 / 12 overflows a double: give the lengths and masses in other units' \
	'a thin-rod inertia beyond DBL_MAX is refused, clearly' \
	"$FT" --lengths 1e160,1e160,1e160 measure 0 60 120
printf 'name big\nlength 1e200 1e200 1e200\nmass 1 1 1\n' >"$tmp/big.robot"
fails 1 "ftanalyze: $tmp/big.robot: link 1: inertia m l^2 / 12 overflows a double: give the lengths and masses in other units" \
	'and in a robot file' "$FT" --robot "$tmp/big.robot" measure 0 60 120
# point masses (inertia 0) on links of 1e200: M ~ 1e400 inside, dm ~ 1e-200
printf 'name point\nlength 1 1 1\nmass 1 1 1\ncom 0.5 0.5 0.5\ninertia 0 0 0\n' >"$tmp/p1.robot"
printf 'name point\nlength 1e200 1e200 1e200\nmass 1 1 1\ncom 0.5e200 0.5e200 0.5e200\ninertia 0 0 0\n' >"$tmp/p2.robot"
out=p1 m --robot "$tmp/p1.robot" $P $C
out=p2 m --robot "$tmp/p2.robot" $P $C
awk -v OFMT=%.17g '{ print $1, $2, $3, $4 / 1e200, $5 * 1e200, $6 / 1e200, $7 * 1e200 }' "$tmp/p2" >"$tmp/p2u"
check "links of 1e200 whose m l^2 overflows inside M: dm, dfm ~ 1 / l" close "$tmp/p2u" "$tmp/p1" 4 2e-15 0
printf 'name point\nlength 1e200 1e200 1e200\nmass 1e200 1e200 1e200\ncom 0.5e200 0.5e200 0.5e200\ninertia 0 0 0\n' >"$tmp/p3.robot"
fails 1 'ftanalyze: arguments: a measure is beyond the range of a double for this robot: give its lengths and masses in other units' \
	'dm of 1e-400 (point masses of 1e200 on links of 1e200) is refused, not printed as 0' \
	"$FT" --robot "$tmp/p3.robot" measure 0 60 120

# --- angles: a huge angle gives the measures of its reduction
A="measure --no-header -P 17 -m all"
ang() { "$FT" $A "$@" | cut -d' ' -f4- >"$tmp/$out"; }
out=a1 ang 0 1e17 4; out=a2 ang 0 -80 4; out=a3 ang 0 280 4
check "1e17 degrees = -80 degrees (1e17 = 360 * 277777777777777 + 280), bit for bit" cmp "$tmp/a1" "$tmp/a2"
cut -d' ' -f1-4 "$tmp/a1" >"$tmp/b1"; cut -d' ' -f1-4 "$tmp/a3" >"$tmp/b3"
check "1e17 degrees as 280 degrees, to 2e-15 of the norm (no false singularity)" close "$tmp/b1" "$tmp/b3" 1 2e-15 1
check "and manip, dmanip, cond, dcond to 1e-13" close "$tmp/a1" "$tmp/a3" 1 1e-13 1
out=a1 ang 1e9 60 120; out=a2 ang 0 60 120
check "theta1 independence at 1e9 degrees" close "$tmp/a1" "$tmp/a2" 1 1e-14 1
out=a1 ang 1e300 60 -1e300; out=a2 ang 0 60 0
check "+-1e300 degrees reduce to 0, bit for bit" cmp "$tmp/a1" "$tmp/a2"
out=a1 ang 3600000000000030 -3600000000000045 3960; out=a2 ang 30 -45 0
check "360 k + x degrees give what x gives, bit for bit" cmp "$tmp/a1" "$tmp/a2"
out=a1 ang --radians 0 1e17 4; out=a2 ang --radians 0 -2.6584887370946804251 4
check "1e17 radians as its reduction (700-digit pi)" close "$tmp/a1" "$tmp/a2" 1 1e-14 1
out=a1 ang --radians 1e300 1 2; out=a2 ang --radians 0 1 2
check "theta1 = 1e300 radians changes nothing" close "$tmp/a1" "$tmp/a2" 1 1e-14 1
"$FT" measure --no-header 0 60 120 >"$tmp/a1"
check "ordinary angles print as before" test "$(cat "$tmp/a1")" = "0 60 120 1.224744871 2.956081724 0.7071067812 0.6803295994"

S="sweep --no-header -P 17 --step 45"
sw() { "$FT" $S "$@" | cut -d' ' -f3- >"$tmp/$out"; }
out=s1 sw --range 3599999999999820:3600000000000180; out=s2 sw
check "sweep --range at 360 k + [-180, 180] is the sweep of [-180, 180], bit for bit" cmp "$tmp/s1" "$tmp/s2"
out=s1 sw --at 1=1e9; out=s2 sw
check "sweep --at 1=1e9: theta1 independence" close "$tmp/s1" "$tmp/s2" 1 1e-14 1
out=s1 sw --at 1=-1e300; out=s2 sw
check "sweep --at 1=-1e300 is --at 1=0, bit for bit" cmp "$tmp/s1" "$tmp/s2"
out=s1 sw --axes 1,3 --at 2=1e17; out=s2 sw --axes 1,3 --at 2=-80
check "sweep --at 2=1e17 is --at 2=-80, bit for bit" cmp "$tmp/s1" "$tmp/s2"
S="sweep --no-header -P 17 --radians --points 9"
out=s1 sw --axes 1,3 --at 2=1e17; out=s2 sw --axes 1,3 --at 2=-2.6584887370946804251
check "sweep --radians --at 2=1e17 as its 700-digit reduction" close "$tmp/s1" "$tmp/s2" 1 1e-14 1
done_testing
