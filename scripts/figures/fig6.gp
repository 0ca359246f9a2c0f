# Fig. 6 of Lewis & Maciejewski (1994): the optimal kfm inverse (bold) on
# the kfm map, and both mapped into the workspace with theta1 = 0.
#   gnuplot -e "data='..'; zero='..'; ws='ws-paper.bin'; inv='inverse-kfm.txt'; invws='inverse-kfm.ws'; out='fig6'" fig6.gp
# invws: the inverse's end-effector positions (map-inverse.sh).
dir = ARG0[1:strstrt(ARG0, "fig6.gp") - 1]
tmp = out
do for [term in "png pdf"] {
	load dir . "style.gp"
	set output out . "." . term
	set multiplot layout 1, 2 title "Fig. 6: the optimal kfm inverse f_{23}^{-1}(r), 1 m links of 1/3 kg"
	extra = sprintf("'< awk -v x=2 -v y=3 -f %swrap.awk %s' using 1:2 with lines lw 4 lc rgb '#1a5276' title 'inverse'", dir, inv)
	call dir . "panel.gp" data 6 5 "kfm and the inverse" "incremental 0.1, 0.1, 0.7" zero
	extra = ""
	wsextra = "invws using 4:5 with lines lw 4 lc rgb '#1a5276' title 'inverse, θ_1 = 0'"
	call dir . "workspace.gp" ws 6 "kfm contours in the workspace, θ_1 = 0" "incremental 0.1, 0.1, 0.7"
	wsextra = ""
	unset multiplot
	unset output
}
