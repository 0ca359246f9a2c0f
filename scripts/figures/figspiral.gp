# kfm along the spiral of section VI for the three ways of following it:
# the pseudoinverse, the gradient method (kfm raised in the null space) and
# the optimal kfm inverse; below, each method's kfm per locked joint.
#   gnuplot -e "pinv='a.txt'; grad='b.txt'; inv='c.txt'; out='spiral-kfm'" figspiral.gp
# Each file: 'ftanalyze simulate -m kfm --per-failure' on the 3-link arm
# (columns t .. qdot, then kfm, kfm_1, kfm_2, kfm_3, kfm_worst, err).
dir = ARG0[1:strstrt(ARG0, "figspiral.gp") - 1]
file(i) = i == 1 ? pinv : i == 2 ? grad : inv
name(i) = i == 1 ? "pseudoinverse" : i == 2 ? "gradient method (kfm)" : "optimal kfm inverse"
colour(i) = i == 1 ? "#c0392b" : i == 2 ? "#117a65" : "#1a5276"
do for [term in "png pdf"] {
	load dir . "style.gp"
	if (term eq "png") {
		set terminal pngcairo size 1600,1100 font "Sans,17" linewidth 1.6 enhanced
	} else {
		set terminal pdfcairo size 16cm,11cm font "Sans,8" linewidth 1 enhanced
	}
	set output out . "." . term
	set size noratio
	set autoscale
	set xrange [0:100]
	set yrange [0:0.75]
	set xtics 0, 20 out nomirror
	set ytics 0, 0.25 out nomirror
	set mxtics 2
	unset colorbox
	set multiplot title "kfm along the test trajectory (section VI): three ways to follow it"
	set origin 0, 0.42
	set size 1, 0.53
	set lmargin 10
	set xlabel "t (s)"
	set ylabel "kfm (m)" offset 1,0
	set key bottom left inside horizontal samplen 3 title ""
	plot for [i = 1:3] file(i) using 1:11 with lines lw 2 lc rgb colour(i) title name(i)
	set key top left inside horizontal samplen 2 font small title ""
	set yrange [0:2]
	set ytics 0, 0.5
	do for [i = 1:3] {
		set origin (i - 1) / 3.0, 0
		set size 1 / 3.0, 0.42
		set lmargin (i == 1 ? 10 : 6)
		set title name(i) font small
		set ylabel (i == 1 ? "σ_2(^iJ) (m)" : "") offset 1,0
		plot file(i) using 1:12 with lines lw 1.2 lc rgb "#d35400" title "joint 1 locked", \
		     file(i) using 1:13 with lines lw 1.2 lc rgb "#7d3c98" title "2", \
		     file(i) using 1:14 with lines lw 1.2 lc rgb "#2c3e50" title "3"
	}
	unset multiplot
	unset output
}
