# Fig. 7 of Lewis & Maciejewski (1994): two dfm inverses on the dfm map, one
# through region A (solid), one through regions B and C (dashed), and their
# workspace maps with theta1 = 0.
#   gnuplot -e "data='..'; zero='..'; ws='..'; ia='..'; iaws='..'; ibc='..'; ibcws='..'; regions='regions-paper-dfm.txt'; A=2; B=3; C=8; out='fig7'" fig7.gp
dir = ARG0[1:strstrt(ARG0, "fig7.gp") - 1]
tmp = out
do for [term in "png pdf"] {
	load dir . "style.gp"
	set output out . "." . term
	set multiplot layout 1, 2 title "Fig. 7: dynamically fault tolerant inverses, 1 m links of 1/3 kg"
	lab(id, name) = sprintf("'%s' using ($1 == %d ? $6 : 1/0):7:('%s') with labels boxed font ',bold' tc rgb '#1a5276' notitle", regions, id, name)
	extra = sprintf("'< awk -v x=2 -v y=3 -f %swrap.awk %s' using 1:2 with lines lw 4 lc rgb '#1a5276' title 'through A', ", dir, ia) . \
	        sprintf("'< awk -v x=2 -v y=3 -f %swrap.awk %s' using 1:2 with lines lw 4 dt (6, 3) lc rgb '#7d3c98' title 'through B and C', ", dir, ibc) . \
	        lab(A, "A") . ", " . lab(B, "B") . ", " . lab(C, "C")
	call dir . "panel.gp" data 6 6 "dfm and two inverses" "incremental 0.25, 0.25, 1.25" zero
	extra = ""
	wsextra = "iaws using 4:5 with lines lw 4 lc rgb '#1a5276' title 'A', ibcws using 4:5 with lines lw 4 dt (6, 3) lc rgb '#7d3c98' title 'B, C'"
	call dir . "workspace.gp" ws 7 "dfm contours in the workspace, θ_1 = 0" "incremental 0.25, 0.25, 1.25"
	wsextra = ""
	unset multiplot
	unset output
}
