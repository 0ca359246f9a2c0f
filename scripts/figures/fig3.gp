# Fig. 3 of Lewis & Maciejewski (1994): dm and dfm of the arm with its mass
# toward the base (0.8, 0.1, 0.1 kg), with the singular lines on dfm.
#   gnuplot -e "data='sweep-paper-heavy.bin'; zero='zero-paper-heavy.bin'; out='fig3'" fig3.gp
dir = ARG0[1:strstrt(ARG0, "fig3.gp") - 1]
tmp = out
do for [term in "png pdf"] {
	load dir . "style.gp"
	set output out . "." . term
	set multiplot layout 1, 2 title "Fig. 3: dynamic dexterity and fault tolerance, 1 m links of 0.8, 0.1, 0.1 kg"
	call dir . "panel.gp" data 6 4 "dm = σ_2(J M^{-1})" "incremental 1, 1, 12" ""
	call dir . "panel.gp" data 6 6 "dfm = min_f σ_2(^fJ ^fM^{-1})" "incremental 0.5, 0.5, 4" zero
	unset multiplot
	unset output
}
