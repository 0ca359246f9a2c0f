# Fig. 8 of Lewis & Maciejewski (1994): the test trajectory (reconstructed,
# data/paths/spiral.path) with the times of its corners and of x = [0, 1].
#   gnuplot -e "path='spiral.path'; sim='simulate-inverse.txt'; out='fig8'" fig8.gp
# sim: any 'ftanalyze simulate' of the path (its corner rows give the times).
dir = ARG0[1:strstrt(ARG0, "fig8.gp") - 1]
do for [term in "png pdf"] {
	load dir . "style.gp"
	if (term eq "png") {
		set terminal pngcairo size 1000,1000 font "Sans,17" linewidth 1.6 enhanced
	} else {
		set terminal pdfcairo size 10cm,10cm font "Sans,8" linewidth 1 enhanced
	}
	set output out . "." . term
	unset colorbox
	unset key
	set xrange [-3.2:3.2]
	set yrange [-3.2:3.2]
	set xtics -3, 1, 3
	set ytics -3, 1, 3
	set xlabel "x (m)"
	set ylabel "y (m)" offset 1,0
	set title "Fig. 8: the test trajectory, constant speed, t in s (reconstructed)"
	set object 1 circle at 0,0 size 3 fs empty border lc rgb "#909090" dt 2
	# corner rows come twice in the simulation: label each corner once (awk's
	# unset t equals 0, so the start is labelled too)
	plot path using (strcol(1) eq "point" ? $2 : 1/0):3 with lines lw 3 lc rgb "#1a5276", \
	     sim using 3:4 every ::0::0 with points pt 7 ps 1.5 lc rgb "#c0392b", \
	     sprintf("< awk '!/^#/ { if ($1 == t && $2 != s && ($1 < 60 || ($1 - 75)^2 < 1e-12 || ($1 - 95)^2 < 1e-12)) printf \"%%s %%s t=%%.0f\\n\", $3, $4, $1; t = $1; s = $2 }' '%s'", sim) \
	         using 1:2:3 with labels left offset 0.7,0.4 point pt 7 ps 1.2 lc rgb "#c0392b"
	unset object 1
	unset output
}
