# One c-space panel: the colour map of a measure, its labelled contours and,
# for fault-tolerance measures, the singular lines of the failure Jacobians.
#   call 'panel.gp' DATA NCOLS COLUMN TITLE LEVELS ZERO [REGIONS]
# DATA: a binary sweep of grid x grid points and NCOLS columns (ftanalyze(1));
# COLUMN: the measure's column; LEVELS: gnuplot 'cntrparam levels' words;
# ZERO: a binary sweep of kdet per failure (zgrid x zgrid points over a range
# a little wider than [-180, 180], 7 columns) whose zero contours are the
# singular lines, or "" for none.  The contour tables are written to
# tmp.'-'.COLUMN.'.dat' and tmp.'-zero.dat'.

panel_data = ARG1
panel_fmt = sprintf("binary skip=4096 record=(%d,%d) format='%%%sfloat64'", grid, grid, ARG2)
panel_col = int(ARG3)
panel_cont = tmp . "-" . ARG3 . ".dat"
has_zero = strlen(ARG6) > 0

set contour base
unset surface
set view map
eval "set cntrparam levels " . ARG5
set table panel_cont
eval "splot panel_data " . panel_fmt . " using 1:2:panel_col"
unset table
if (has_zero) {
	panel_zero = tmp . "-zero.dat"
	set cntrparam levels discrete 0
	zfmt = sprintf("binary skip=4096 record=(%d,%d) format='%%7float64'", zgrid, zgrid)
	set table panel_zero
	eval "splot ARG6 " . zfmt . " using 1:2:4, ARG6 " . zfmt . " using 1:2:5, ARG6 " . zfmt . " using 1:2:6"
	unset table
}
unset contour
set surface

# contour labels spread out over the panel (labels.awk)
set title ARG4
panel_labels = sprintf("< awk -v same=%g -v any=%g -f '%slabels.awk' '%s'", \
                       label_same, label_any, dir, panel_cont)
plots = "panel_data " . panel_fmt . " using 1:2:panel_col with image notitle, " . \
        "panel_cont using 1:2 with lines ls 20 notitle, " . \
        "panel_labels using 1:2:(sprintf('%.2g', $3)) with labels boxed font small notitle"
if (has_zero) {
	plots = plots . ", panel_zero index 0 using 1:2 with lines ls 11 title 'joint 1', " . \
	        "panel_zero index 1 using 1:2 with lines ls 12 title 'joint 2', " . \
	        "panel_zero index 2 using 1:2 with lines ls 13 title 'joint 3'"
}
if (ARGC >= 7 && strlen(ARG7) > 0) {
	plots = plots . ", ARG7 using 6:7:(sprintf('%d', $1)) with labels boxed font ',' . " . \
	        "'bold' tc rgb '#1a5276' notitle"
}
# overlays a figure script may add: a plot list in 'extra'
if (exists("extra") && strlen(extra) > 0) {
	plots = plots . ", " . extra
}
if (has_zero) { set key } else { unset key }
eval "plot " . plots
