# Label positions for a gnuplot contour table: walk the points in order and
# keep one as a label where it is at least 'same' (plot units) from every
# label of its own level and 'any' from every other label, and 'margin'
# inside the plot, so that labels are spread out and never crowd.
#   awk -v same=70 -v any=16 -v margin=8 -v lo=-180 -v hi=180 -f labels.awk table.dat
# prints "x y level".
BEGIN {
	if (same == "") same = 70; if (any == "") any = 16; if (margin == "") margin = 8
	if (lo == "") lo = -180; if (hi == "") hi = 180
}
/^#/ || NF < 3 { next }
{
	x = $1; y = $2; z = $3
	if (x < lo + margin || x > hi - margin || y < lo + margin || y > hi - margin)
		next
	for (i = 0; i < n; i++) {
		d = (x - X[i])^2 + (y - Y[i])^2
		if (d < any * any || (Z[i] == z && d < same * same))
			next
	}
	X[n] = x; Y[n] = y; Z[n] = z; n++
	print x, y, z
}
