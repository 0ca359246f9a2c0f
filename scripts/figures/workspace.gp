# One workspace panel: the contours of a measure mapped into the workspace
# with theta1 = 0, and inverse curves mapped there.
#   call 'workspace.gp' WS COLUMN TITLE LEVELS
# WS: 'ftanalyze sweep -s 1 -e -m kfm,dfm -f binary' (its grid read from its
# header; the columns theta2 theta3 x y r kfm dfm): gnuplot contours the
# measure on the mesh of end-effector positions.  Curves to add come in
# 'wsextra'.  The contour table is a temporary file, removed after the plot.
ws_fmt = ft_binary(ARG1)
if (strlen(ws_fmt) == 0) {
	print sprintf("workspace.gp: %s: not a binary sweep of ftanalyze (no '# gnuplot:' header line)", ARG1)
	exit status 1
}
ws_cont = system("mktemp")
set contour base
unset surface
set view map
eval "set cntrparam levels " . ARG4
set table ws_cont
eval "splot ARG1 " . ws_fmt . " using 3:4:" . ARG2
unset table
unset contour
set surface
set title ARG3
set xrange [-3.2:3.2]
set yrange [-3.2:3.2]
set xtics -3, 1, 3
set ytics -3, 1, 3
set xlabel "x (m)"
set ylabel "y (m)" offset 1,0
unset colorbox
set cbrange [*:*]
plots = "ws_cont using 1:2:3 with lines lw 0.8 lc palette notitle"
if (exists("wsextra") && strlen(wsextra) > 0) {
	plots = plots . ", " . wsextra
}
set key at graph 0.5, graph -0.2 center top horizontal maxrows 1 samplen 3 width 1 title ""
eval "plot " . plots
system(sprintf("rm -f '%s'", ws_cont))
set colorbox
