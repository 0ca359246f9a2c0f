#!/bin/sh
# The reachable radius range of each contour of a measure, region by region:
# the end-effector radii r over the configurations of a region where the
# measure is at least the level (section V: the range of r spanned by a
# contour is what the arm reaches while working on it).
#   radius-ranges.sh FTANALYZE MEASURE LEVELS OUT [ROBOT OPTIONS..]
# LEVELS: space-separated.  1-degree grids of ftanalyze regions and sweep.
set -eu
ft=$1 m=$2 levels=$3 out=$4; shift 4
"$ft" "$@" regions -m "$m" --grid "$out.ids" >/dev/null
"$ft" "$@" sweep -s 1 -e -m "$m" -P 12 --no-header | awk 'NF' >"$out.sw"
awk '!/^#/ && NF { print $3 }' "$out.ids" | paste -d' ' "$out.sw" - |
	awk -v levels="$levels" -v m="$m" '
	BEGIN { nl = split(levels, L, " ") }
	{ reg = $7; if (!reg) next
	  for (i = 1; i <= nl; i++) if ($6 >= L[i]) {
		k = reg SUBSEP i
		if (!(k in lo) || $5 < lo[k]) lo[k] = $5
		if (!(k in hi) || $5 > hi[k]) hi[k] = $5
		seen[reg] = 1 } }
	END {
		print "# the end-effector radii reachable while the measure stays at or above each level, per region"
		print "# region " m " r_min r_max"
		for (reg = 1; reg <= 64; reg++) if (reg in seen)
			for (i = 1; i <= nl; i++) if ((reg SUBSEP i) in lo)
				printf "%d %g %.4f %.4f\n", reg, L[i], lo[reg SUBSEP i], hi[reg SUBSEP i] }' >"$out.tmp"
rm -f "$out.ids" "$out.sw"
mv "$out.tmp" "$out"
