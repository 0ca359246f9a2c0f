# Fig. 4 of Lewis & Maciejewski (1994): the six optimal configurations, to
# scale, each labelled with its measure and value.
#   gnuplot -e "a='..'; b='..'; c='..'; d='..'; e='..'; f='..'; out='fig4'" fig4.gp
# a..f: 'ftanalyze optimum --draw' files (joint positions, first block the
# global maximum) for km, kfm, dm, dfm of the paper's arm and dm, dfm of the
# Fig. 3 arm.  Writes fig4.png and fig4.pdf.
dir = ARG0[1:strstrt(ARG0, "fig4.gp") - 1]
files = a . " " . b . " " . c . " " . d . " " . e . " " . f
names = "(a) (b) (c) (d) (e) (f)"
arms = "paper paper paper paper paper-heavy paper-heavy"
# "km = 1.22474487139159 at 0 60 120" from the first block's comment
caption(file) = system(sprintf("awk '/^# rank 1:/ { printf \"%%s = %%.4f at (%%.1f, %%.1f)\", $4, $6, $9, $10; exit }' '%s'", file))
do for [term in "png pdf"] {
	load dir . "style.gp"
	if (term eq "png") {
		set terminal pngcairo size 1800,1150 font "Sans,17" linewidth 1.6 enhanced
	} else {
		set terminal pdfcairo size 18cm,11.5cm font "Sans,8" linewidth 1 enhanced
	}
	set output out . "." . term
	unset key
	unset colorbox
	unset grid
	set xrange [-1.3:2.3]
	set yrange [-1.3:1.6]
	set xtics -1, 1, 2 out nomirror
	set ytics -1, 1, 1 out nomirror
	unset mxtics
	unset mytics
	set xlabel "x (m)"
	set ylabel "y (m)" offset 1,0
	set lmargin 7
	set rmargin 2
	set tmargin 3
	set bmargin 3.5
	set multiplot layout 2, 3 title "Fig. 4: optimal configurations (θ_1 = 0); (a)-(d) 1/3 kg links, (e), (f) 0.8, 0.1, 0.1 kg"
	do for [i = 1:6] {
		file = word(files, i)
		set title word(names, i) . " " . caption(file)
		# the base: a filled triangle under joint 1
		set object 1 polygon from -0.12,-0.2 to 0.12,-0.2 to 0,0 to -0.12,-0.2 fc rgb "#606060" fs solid noborder
		plot file index 0 using 1:2 with lines lw 5 lc rgb "#2c3e50", \
		     file index 0 using 1:2 with points pt 7 ps 1.6 lc rgb "#c0392b", \
		     file index 0 every ::3::3 using 1:2 with points pt 6 ps 2.2 lw 2 lc rgb "#2c3e50"
		unset object 1
	}
	unset multiplot
	unset output
}
