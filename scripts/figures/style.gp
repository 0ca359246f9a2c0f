# The shared style of every figure, and of 'ftanalyze plot': fonts, palette,
# axes, keys.  Loaded by fig*.gp after they set 'term' to "png" or "pdf"
# (default png); plot sets its own terminal and size after it.  The grids of
# binary sweeps are read from their headers (panel.gp), never assumed.

if (!exists("term")) { term = "png" }

# A binary output of ftanalyze describes itself: its '# gnuplot:' header line
# gives the words of gnuplot's binary keyword (skip, record, format), its
# last '# ' line the column names.  "" if the file has none.
ft_header(f, pat) = system(sprintf("head -c 4096 '%s' | tr -d '\\000' | grep '%s' | tail -n 1", f, pat))
ft_binary(f) = (ft_h = ft_header(f, "^# gnuplot: "), \
	strstrt(ft_h, "binary ") ? ft_h[strstrt(ft_h, "binary "):strstrt(ft_h, " using ") - 1] : "")

set encoding utf8
if (term eq "png") {
	set terminal pngcairo size 1800,900 font "Sans,17" linewidth 1.6 enhanced
	small = ",12"
} else {
	set terminal pdfcairo size 18cm,9cm font "Sans,8" linewidth 1 enhanced
	small = ",6"
}

# c-space panels: degrees, equal axes, the torus [-180, 180]^2
set size ratio -1
set xrange [-180:180]
set yrange [-180:180]
set xtics -180, 60, 180 out nomirror
set ytics -180, 60, 180 out nomirror
set mxtics 2
set mytics 2
set xlabel "θ_2 (degrees)"
set ylabel "θ_3 (degrees)" offset 1,0
set border 3 lw 1
set grid front lc rgb "#80808080" lw 0.5 dt 3

# perceptually ordered, white at 0, printable in grey
set palette cubehelix start 0.5 cycles -1.0 saturation 1 negative
set cbtics out nomirror
set colorbox vertical

# contour labels: boxed so that they interrupt their lines
set style textbox opaque noborder margins 0.5, 0.2
label_same = 75
label_any = 20

# the same margins on every panel, room below for the key of singular lines
set lmargin 9
set rmargin 11
set tmargin 3.5
set bmargin 7
set key at graph 0.5, graph -0.2 center top horizontal maxrows 1 samplen 3 width 1 \
	title "singular if locked:"

# the singular lines: one dash pattern per locked joint (panel.gp: further
# failure sets take gnuplot's dash types 4, 5, ...)
set style line 11 lc rgb "#c0392b" lw 1.6 dt 1
set style line 12 lc rgb "#c0392b" lw 1.6 dt (8, 4)
set style line 13 lc rgb "#c0392b" lw 1.6 dt (2, 3)
set style line 20 lc rgb "black" lw 0.7
