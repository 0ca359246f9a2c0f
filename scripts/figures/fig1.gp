# Fig. 1 of Lewis & Maciejewski (1994): km and dm of the equal-mass arm.
#   gnuplot -e "data='sweep-paper.bin'; out='fig1'" fig1.gp
# writes fig1.png and fig1.pdf; data is 'ftanalyze sweep -s 0.5 -f binary'
# with the columns theta2 theta3 km dm kfm dfm.
dir = ARG0[1:strstrt(ARG0, "fig1.gp") - 1]
tmp = out
do for [term in "png pdf"] {
	load dir . "style.gp"
	set output out . "." . term
	set multiplot layout 1, 2 title "Fig. 1: worst-case dexterity of the 3-link arm, 1 m links of 1/3 kg"
	call dir . "panel.gp" data 6 3 "km = σ_2(J)" "incremental 0.1, 0.1, 1.2" ""
	call dir . "panel.gp" data 6 4 "dm = σ_2(J M^{-1})" "incremental 0.5, 0.5, 5" ""
	unset multiplot
	unset output
}
