# The singularity-bounded regions of the paper's arm on the kfm and dfm maps,
# each labelled with its id (ftanalyze regions) at the region's maximum.
#   gnuplot -e "data='sweep-paper.bin'; zero='zero-paper.bin'; rk='regions-kfm.txt'; rd='regions-dfm.txt'; out='regions'" figregions.gp
dir = ARG0[1:strstrt(ARG0, "figregions.gp") - 1]
tmp = out
do for [term in "png pdf"] {
	load dir . "style.gp"
	set output out . "." . term
	set multiplot layout 1, 2 title "Singularity-bounded regions of the 3-link arm (ids of ftanalyze regions, at each region's maximum)"
	call dir . "panel.gp" data 6 5 "kfm, regions 1-12" "incremental 0.1, 0.1, 0.7" zero rk
	call dir . "panel.gp" data 6 6 "dfm, the same regions" "incremental 0.25, 0.25, 1.25" zero rd
	unset multiplot
	unset output
}
