# Fig. 5 of Lewis & Maciejewski (1994): self-motion curves (dotted) over the
# kfm map of the paper's arm, with the optimal kfm point of each marked.
#   gnuplot -e "data='sweep-paper.bin'; zero='zero-paper.bin'; curves='..'; optima='..'; out='fig5'" fig5.gp
# curves: 'ftanalyze selfmotion --radii ..'; optima: 'ftanalyze inverse --radii ..' (the same radii).
dir = ARG0[1:strstrt(ARG0, "fig5.gp") - 1]
tmp = out
do for [term in "png pdf"] {
	load dir . "style.gp"
	if (term eq "png") {
		set terminal pngcairo size 1000,960 font "Sans,17" linewidth 1.6 enhanced
	} else {
		set terminal pdfcairo size 10cm,9.6cm font "Sans,8" linewidth 1 enhanced
	}
	set output out . "." . term
	extra = sprintf("'< awk -v x=3 -v y=4 -f %swrap.awk %s' using 1:2 with lines lc rgb 'black' lw 1.2 dt (1, 3) title 'self-motion, r = 0.25 .. 2.75', ", dir, curves) . \
	        "optima using 2:3 with points pt 7 ps 1.3 lc rgb '#1a5276' title 'optimal kfm'"
	call dir . "panel.gp" data 6 5 "Fig. 5: self-motion curves on kfm, 1 m links of 1/3 kg" "incremental 0.1, 0.1, 0.7" zero
	extra = ""
	unset output
}
