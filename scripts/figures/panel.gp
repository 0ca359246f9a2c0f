# One c-space panel: the colour map of a measure, its labelled contours and,
# for fault-tolerance measures, the singular lines of the failure Jacobians.
#   call 'panel.gp' DATA NCOLS COLUMN TITLE LEVELS ZERO [REGIONS]
# DATA: a binary sweep (ftanalyze(1)), its grid and columns read from its own
# header (NCOLS is not needed and kept for the callers); COLUMN: the
# measure's column; LEVELS: gnuplot 'cntrparam levels' words; ZERO: a binary
# sweep of kdet per failure ('sweep -m kdet -p -f binary', a range a little
# wider than [-180, 180]) whose zero contours are the singular lines, one per
# failure set whatever the number of links and of locked joints, or "" for
# none.  The contour table of the labels is a temporary file (mktemp),
# removed after the plot; nothing else is written.

panel_dir = ARG0[1:strlen(ARG0) - strlen("panel.gp")]
panel_data = ARG1
panel_fmt = ft_binary(panel_data)
if (strlen(panel_fmt) == 0) {
	print sprintf("panel.gp: %s: not a binary sweep of ftanalyze (no '# gnuplot:' header line)", panel_data)
	exit status 1
}
panel_col = int(ARG3)
panel_cont = system("mktemp")
has_zero = strlen(ARG6) > 0

set contour base
unset surface
set view map
eval "set cntrparam levels " . ARG5
set table panel_cont
eval "splot panel_data " . panel_fmt . " using 1:2:panel_col"
unset table
panel_zero = ""
if (has_zero) {
	zfmt = ft_binary(ARG6)
	zcols = ft_header(ARG6, "^# [a-z]")
	set cntrparam levels discrete 0
	# words: '#', theta_i, theta_j, kdet, one kdet_SET per failure set, kdet_worst
	do for [w = 5:words(zcols) - 1] {
		eval sprintf("set table $PZ%d", w)
		eval "splot ARG6 " . zfmt . sprintf(" using 1:2:%d", w - 1)
		unset table
		zset = word(zcols, w)[6:]
		zname = ""
		do for [c = 1:strlen(zset)] { zname = zname . (zset[c:c] eq "_" ? "+" : zset[c:c]) }
		# a set with no zero on the grid: named in the key, no line
		eval sprintf("panel_n = 0; do for [i = 1:|$PZ%d|] { l = $PZ%d[i]; " . \
			"if (words(l) > 0 && l[1:1] ne '#') { panel_n = panel_n + 1 } }", w, w)
		panel_style = w <= 7 ? sprintf("ls %d", w + 6) : sprintf("lc rgb '#c0392b' lw 1.6 dt %d", w - 4)
		panel_title = (strstrt(zset, "_") ? "joints " : "joint ") . zname
		panel_zero = panel_zero . (panel_n > 0 ? \
			sprintf(", $PZ%d using 1:2 with lines %s title '%s'", w, panel_style, panel_title) : \
			sprintf(", keyentry with lines %s title '%s: none'", panel_style, panel_title))
	}
}
unset contour
set surface

# contour labels spread out over the panel (labels.awk)
set title ARG4
panel_labels = sprintf("< awk -v same=%g -v any=%g -f '%slabels.awk' '%s'", \
                       label_same, label_any, panel_dir, panel_cont)
plots = "panel_data " . panel_fmt . " using 1:2:panel_col with image notitle, " . \
        "panel_cont using 1:2 with lines ls 20 notitle, " . \
        "panel_labels using 1:2:(sprintf('%.2g', $3)) with labels boxed font small notitle" . panel_zero
if (ARGC >= 7 && strlen(ARG7) > 0) {
	plots = plots . ", ARG7 using 6:7:(sprintf('%d', $1)) with labels boxed font ',' . " . \
	        "'bold' tc rgb '#1a5276' notitle"
}
# overlays a figure script may add: a plot list in 'extra'
if (exists("extra") && strlen(extra) > 0) {
	plots = plots . ", " . extra
}
# the style's key is one row, room for three sets: more take up to three
# columns in a smaller font, the bottom margin grown to hold their rows
panel_sets = has_zero ? words(zcols) - 5 : 0
if (panel_sets > 3) {
	panel_rows = (panel_sets + 2) / 3
	set key maxrows panel_rows maxcols 3 font small samplen 2
	eval sprintf("set bmargin %d", 7 + (panel_rows * 3 + 3) / 4)
}
if (has_zero) { set key } else { unset key }
eval "plot " . plots
if (panel_sets > 3) {
	set key maxrows 1 maxcols auto font "" samplen 3
	set bmargin 7
}
system(sprintf("rm -f '%s'", panel_cont))
