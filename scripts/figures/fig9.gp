# Fig. 9 of Lewis & Maciejewski (1994): the joint-velocity norm along the
# test trajectory, for the pseudoinverse and for the optimal kfm inverse.
#   gnuplot -e "pinv='simulate-pinv.txt'; inv='simulate-inverse.txt'; out='fig9'" fig9.gp
dir = ARG0[1:strstrt(ARG0, "fig9.gp") - 1]
do for [term in "png pdf"] {
	load dir . "style.gp"
	if (term eq "png") {
		set terminal pngcairo size 1600,700 font "Sans,17" linewidth 1.6 enhanced
	} else {
		set terminal pdfcairo size 16cm,7cm font "Sans,8" linewidth 1 enhanced
	}
	set output out . "." . term
	set size noratio
	set autoscale
	set xrange [0:*]
	set yrange [0:*]
	set xtics 0, 10 out nomirror
	set ytics auto out nomirror
	set mxtics 2
	unset colorbox
	set lmargin 10
	set bmargin 4
	set xlabel "t (s)"
	set ylabel "|dθ/dt| (rad/s)" offset 1,0
	set key top right inside horizontal samplen 3 title ""
	set title "Fig. 9: joint-velocity norm along the test trajectory"
	plot pinv using 1:10 with lines lw 2 lc rgb "#c0392b" title "pseudoinverse", \
	     inv using 1:10 with lines lw 2 lc rgb "#1a5276" title "optimal kfm inverse"
	unset output
}
