# ftanalyze selfmotion: curves at their radius and of the right length,
# evenly spaced, and bad input.
. "$(dirname "$0")/lib.sh"
P="ftanalyze:"
no_input

# every point of a self-motion curve is at its radius (forward kinematics by measure -e)
"$FT" selfmotion --radii 0.3,1.5,2.7 -n 200 -P 17 --no-header >"$tmp/sm"
awk '!/^#/ && NF { print $2, $3, $4 }' "$tmp/sm" | "$FT" measure -e -m km -P 17 --no-header >"$tmp/smr"
awk '!/^#/ && NF { print $1 }' "$tmp/sm" | paste -d' ' "$tmp/smr" - >"$tmp/both"
awk '{ if (($6 - $8)^2 > 1e-24 || ($5)^2 > 1e-24) bad = 1; n++ } END { exit bad || n != 800 }' "$tmp/both"
check "every point of the four self-motion curves of three radii is at its radius to 1e-12, the end effector at (r, 0)" test $? -eq 0

# the length against an independent integration: the implicit curve
# F = 3 + 2 cos a + 2 cos b + 2 cos(a + b) - r^2 = 0 of the unit arm traced by
# steps of 1e-4 along its tangent, each projected back onto F = 0 by Newton
"$FT" selfmotion --radius 2 -n 2001 -P 17 >"$tmp/s2"
len=$(awk '/^# r = 2: curve 1 of 1, length/ { print $10 }' "$tmp/s2")
awk -v L="$len" 'function F(a, b) { return 3 + 2 * cos(a) + 2 * cos(b) + 2 * cos(a + b) - 4 }
	BEGIN { a0 = atan2(sqrt(15), -1); a = a0; b = 0; h = 1e-4; total = 0
	for (i = 0; i < 1000000; i++) {
		ga = -2 * sin(a) - 2 * sin(a + b); gb = -2 * sin(b) - 2 * sin(a + b); g = sqrt(ga * ga + gb * gb)
		na = a - h * gb / g; nb = b + h * ga / g          # along the tangent
		for (k = 0; k < 3; k++) {                          # back onto the curve
			ga = -2 * sin(na) - 2 * sin(na + nb); gb = -2 * sin(nb) - 2 * sin(na + nb)
			f = F(na, nb) / (ga * ga + gb * gb); na -= f * ga; nb -= f * gb
		}
		total += sqrt((na - a)^2 + (nb - b)^2); a = na; b = nb
		if (i > 100 && (a - a0)^2 + b^2 < h * h) break
	}
	total += sqrt((a - a0)^2 + b^2)
	exit !((total - L)^2 < (1e-6 * L)^2) }'
check "r = 2: the curve's length ($len rad) matches an independent tracing of the implicit curve to 1e-6" test $? -eq 0
awk '!/^#/ && NF { if (n) { d = sqrt(($3 - a)^2 + ($4 - b)^2); if (d < 50) { s[n] = d; if (d > mx) mx = d; if (!mn || d < mn) mn = d } } a = $3; b = $4; n++ }
	END { exit !(mx / mn < 1.01) }' "$tmp/s2"
check "the points are evenly spaced along the curve (to 1%)" test $? -eq 0

# bad input
fails 2 "$P selfmotion: give --radius R or --radii LIST" "selfmotion without a radius" "$FT" selfmotion
fails 2 "$P radius 3.5 is out of the workspace of this arm (out of reach)" "a radius out of reach" "$FT" selfmotion --radius 3.5
fails 2 "$P radius -1 is out of the workspace of this arm (radii are distances, at least 0)" "a negative radius" \
	"$FT" selfmotion --radius -1
fails 2 "$P radius 3.0000001 is out of the workspace of this arm (out of reach)" \
	"a radius just beyond the reach, printed in full" "$FT" selfmotion -R 3.0000001
fails 2 "$P radius 1 is inside the workspace's inner hole (radii 2 to 8)" "a radius in the hole of an annulus" \
	"$FT" --lengths 1,2,5 --masses 1,1,1 selfmotion -R 1
fails 2 "$P radius 1.9999999999999998 is inside the workspace's inner hole (radii 2 to 8)" \
	"a radius one ulp inside the hole" "$FT" --lengths 1,2,5 --masses 1,1,1 selfmotion -R 1.9999999999999998
fails 2 "$P selfmotion: self-motion curves in the theta2-theta3 plane need a 3-link arm; this robot has 4" \
	"selfmotion of a 4-link arm" "$FT" --lengths 1,1,1,1 --masses 1,1,1,1 selfmotion --radius 1

done_testing
