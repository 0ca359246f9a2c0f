# The survival map of a path: a failure time across, the locked joint (or
# set of joints) down; a cell green where the locked arm completes the rest
# of the path, else shaded by the part of the path it leaves unfinished.
#   gnuplot -e "map='survival.map'; title='...'; out='survival'" survival.gp
# map: 'ftanalyze survival --map FILE' (t row joints survived remaining
# unfinished half, a block per set).
dir = ARG0[1:strstrt(ARG0, "survival.gp") - 1]
if (!exists("title")) { title = "survival map" }
do for [term in "png pdf"] {
	load dir . "style.gp"
	set output out . "." . term
	set size noratio
	stats map using 1:2 nooutput
	set xrange [0:STATS_max_x + STATS_min_x]
	set yrange [STATS_max_y + 0.5:0.5]
	set xtics autofreq
	set ytics out nomirror
	unset mxtics
	unset mytics
	set xlabel "failure time t (s)"
	set ylabel "locked joint(s)" offset -1,0
	set palette positive defined (0 "#fdebd0", 0.5 "#e67e22", 1 "#922b21")
	set cbrange [0:1]
	set cblabel "part of the path left unfinished"
	set key at graph 0.5, graph -0.2 center top horizontal maxrows 1 samplen 2 width 1 title ""
	set title title
	plot map using 1:($4 > 0.5 ? $2 : NaN):7:(0.5) with boxxyerror fs solid 1.0 noborder lc rgb "#27ae60" title "survived", \
	     map using 1:($4 > 0.5 ? NaN : $2):7:(0.5):6 with boxxyerror fs solid 1.0 noborder lc palette title "lost the path", \
	     map every ::0::0 using 1:2:ytic(3) with dots lc rgb "#ff000000" notitle
	unset output
}
