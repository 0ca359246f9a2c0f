# Print columns X and Y of a table (comments dropped), with a blank line
# where either jumps by more than 180 (an angle wrapping at +-180), so that
# gnuplot does not draw across the plot.
#   awk -v x=2 -v y=3 -f wrap.awk table
/^#/ || NF == 0 { next }
{
	if (n && (($x - px)^2 > 180^2 || ($y - py)^2 > 180^2))
		print ""
	print $x, $y
	px = $x; py = $y; n++
}
