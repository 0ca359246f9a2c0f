# Fig. 10 of Lewis & Maciejewski (1994): the arm at t = 75 with the
# pseudoinverse and with the optimal kfm inverse, the boundaries of the
# workspace left when each joint locks (joint 1 dotted, 2 dashed, 3 solid),
# the rest of the path in bold and the guaranteed workspace shaded.
#   gnuplot -e "draw='failure.draw'; grid='failure.grid'; out='fig10'" fig10.gp
# draw and grid: 'ftanalyze failure --draw FILE --grid FILE'.
dir = ARG0[1:strstrt(ARG0, "fig10.gp") - 1]
do for [term in "png pdf"] {
	load dir . "style.gp"
	set output out . "." . term
	unset colorbox
	set xrange [-3.2:3.2]
	set yrange [-3.2:3.2]
	set xtics -3, 1, 3
	set ytics -3, 1, 3
	set xlabel "x (m)"
	set ylabel "y (m)" offset 1,0
	set palette positive defined (0 "white", 1 "#aed6f1")
	set key at graph 0.5, graph -0.17 center top vertical maxrows 2 samplen 3 width 1 title ""
	set bmargin 8
	set cbrange [0:1]
	set multiplot layout 1, 2 title "Fig. 10: joint failures at t = 75, x = [0, 1]; shaded: reachable whichever joint locks"
	do for [m = 0:1] {
		set title (m == 0 ? "pseudoinverse" : "optimal kfm inverse")
		sel(kind, j) = (strcol(1) eq kind && $2 == m && (j < 0 || $3 == j)) ? $4 : NaN
		plot grid using 1:2:(column(3 + m)) with image notitle, \
		     draw using (sel("circle", 1)):5 with lines lw 1.5 dt (1, 3) lc rgb "#2c3e50" title "joint 1 locked", \
		     draw using (sel("circle", 2)):5 with lines lw 1.5 dt (6, 3) lc rgb "#2c3e50" title "joint 2", \
		     draw using (sel("circle", 3)):5 with lines lw 1.5 lc rgb "#2c3e50" title "joint 3", \
		     draw using (strcol(1) eq "path" ? $4 : NaN):5 with lines lw 4 lc rgb "#c0392b" title "rest of the path", \
		     draw using (sel("arm", -1)):5 with linespoints lw 4 pt 7 ps 1.2 lc rgb "black" notitle
	}
	unset multiplot
	unset output
}
