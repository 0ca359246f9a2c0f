# A 4-link example: the c-space map of a measure over theta2, theta3 (theta1
# and theta4 at the constrained optimum's angles) with the optimum marked,
# and the arm drawn at the optimum with the point it reaches (the optimum's
# table row is the draw file's "# optimum: " line).
#   gnuplot -e "map='..'; draw='..'; pt='X,Y'; m='kfm'; out='arm4'" figarm.gp
# map: 'ftanalyze sweep' text; draw: arm-example.sh's draw file (the
# 'optimum --draw' blocks, then the optimum's table row).  Writes out.png
# and out.pdf.
dir = ARG0[1:strstrt(ARG0, "figarm.gp") - 1]
row = system(sprintf("awk '/^# optimum: / { sub(/^# optimum: /, \"\"); print; exit }' '%s'", draw))
val = real(word(row, 2))
t2 = real(word(row, 4))
t3 = real(word(row, 5))
px = real(pt[1:strstrt(pt, ",") - 1])
py = real(pt[strstrt(pt, ",") + 1:])
do for [term in "png pdf"] {
	load dir . "style.gp"
	if (term eq "png") {
		set terminal pngcairo size 1600,700 font "Sans,16" linewidth 1.5 enhanced
	} else {
		set terminal pdfcairo size 16cm,7cm font "Sans,8" linewidth 1 enhanced
	}
	set output out . "." . term
	set multiplot layout 1, 2 title sprintf("4-link arm (0.4, 0.3, 0.2, 0.1 m; 4, 3, 2, 1 kg): the best %s = %.4f with the end effector at (%g, %g)", m, val, px, py)
	# c-space map
	set title sprintf("%s over θ_2, θ_3 (θ_1, θ_4 at the optimum's)", m)
	set xrange [-180:180]
	set yrange [-180:180]
	set xtics -180, 90, 180
	set ytics -180, 90, 180
	set xlabel "θ_2 (deg)"
	set ylabel "θ_3 (deg)"
	set size ratio -1
	set palette cubehelix negative
	set cblabel m
	unset key
	plot map using 1:2:3 with image, \
	     "+" using (t2):(t3) every ::0::0 with points pt 7 ps 2 lc rgb "red"
	# the arm
	unset colorbox
	set title "the arm at the optimum"
	set xrange [-0.3:1.0]
	set yrange [-0.5:0.8]
	set xtics -0.2, 0.2, 1.0
	set ytics -0.4, 0.2, 0.8
	set xlabel "x (m)"
	set ylabel "y (m)"
	plot draw index 0 using 1:2 with linespoints lw 3 pt 7 ps 1.2 lc rgb "black", \
	     "+" using (px):(py) every ::0::0 with points pt 6 ps 3 lw 2 lc rgb "red"
	unset multiplot
}
