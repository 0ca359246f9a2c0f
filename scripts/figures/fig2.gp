# Fig. 2 of Lewis & Maciejewski (1994): kfm and dfm of the equal-mass arm,
# with the singular lines of the failure Jacobians.
#   gnuplot -e "data='sweep-paper.bin'; zero='zero-paper.bin'; out='fig2'" fig2.gp
# writes fig2.png and fig2.pdf; zero is 'ftanalyze sweep -R -182:182 -s 1
# -m kdet -p -f binary'.
dir = ARG0[1:strstrt(ARG0, "fig2.gp") - 1]
tmp = out
do for [term in "png pdf"] {
	load dir . "style.gp"
	set output out . "." . term
	set multiplot layout 1, 2 title "Fig. 2: fault tolerance of the 3-link arm, 1 m links of 1/3 kg"
	call dir . "panel.gp" data 6 5 "kfm = min_f σ_2(^fJ)" "incremental 0.1, 0.1, 0.7" zero
	call dir . "panel.gp" data 6 6 "dfm = min_f σ_2(^fJ ^fM^{-1})" "incremental 0.25, 0.25, 1.25" zero
	unset multiplot
	unset output
}
