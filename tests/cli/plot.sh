# ftanalyze plot: every kind of input gives an image of the requested size,
# not one flat colour (tests/cli/png.py decodes the PNG itself), silently,
# leaving nothing but the image; bad input of each kind a message and its
# status; gnuplot missing a message and status 1.
. "$(dirname "$0")/lib.sh"
no_input
if ! command -v gnuplot >/dev/null 2>&1; then
	ok "plot # SKIP gnuplot is not installed"
	done_testing
	exit
fi
P=ftanalyze:
PNG="python3 $SRC/tests/cli/png.py"
SPIRAL=$SRC/data/paths/spiral.path
# plot's temporary directories go here, and nothing may stay
export TMPDIR=$tmp/tmpdir
mkdir "$TMPDIR" "$tmp/inputs" "$tmp/img"
empty() { [ -z "$(ls -A "$1")" ]; }

# the checker itself: a flat image, a wrong size and a non-PNG are refused
gnuplot -e "set terminal pngcairo size 64,48; set output '$tmp/flat.png'; unset border; unset tics; unset key; set yrange [0:1]; plot [0:1] 2 lc rgb 'white'"
cp "$tmp/flat.png" "$tmp/flat2.png"
printf 'x' | dd of="$tmp/flat2.png" bs=1 seek=19 conv=notrunc 2>/dev/null     # width 64 -> 120

# one input of each kind, small
I=$tmp/inputs
"$FT" sweep -s 15 -m kfm,kdet -p -o "$I/sweep.txt"
"$FT" --lengths 1,1,1,1 --masses 1,1,1,1 sweep -s 20 -m kfm,kdet -k 2 -p -t 4=45 -o "$I/sweep4.txt"
# theta4 = 0: links 3 and 4 aligned, joints 1+2 locked singular everywhere (no line drawn)
"$FT" --lengths 1,1,1,1 --masses 1,1,1,1 sweep -s 20 -m kfm,kdet -k 2 -p -o "$I/sweep4z.txt"
"$FT" selfmotion --radii 0.5,2.5 -n 30 -o "$I/selfmotion.txt"
"$FT" inverse --radii 0:3:0.5 --scan 18 -o "$I/inverse.txt"
printf 'speed 0.5\npoint 1.5 0\npoint 1.5 1\npoint 0.5 1\n' >"$tmp/short.path"
"$FT" simulate --path "$tmp/short.path" --dt 0.5 -o "$I/simulate.txt"
"$FT" failure --path "$tmp/short.path" --at 1 -o "$I/failure.txt"
"$FT" survival --path "$tmp/short.path" --every 1 -o "$I/survival.txt"
# a path that some locked arms lose: cells of both kinds in the map
printf 'speed 1\npoint 2.5 0\npoint 0 2.5\npoint -1 1\n' >"$tmp/far.path"
"$FT" survival --path "$tmp/far.path" --every 0.5 --map "$I/survmap.txt" -o "$tmp/far.events"
"$FT" failure --path "$tmp/short.path" --at 1 --failure-mode free -o "$I/freefail.txt"
"$FT" workspace -o "$I/workspace.txt"
"$FT" design --divisions 5 --figure mean-kfm -o "$I/design.txt"
"$FT" optimum --scan 18 -o "$I/optimum.txt"
"$FT" regions -s 30 -o "$I/regions.txt"
"$FT" measure -o "$I/measure.txt" 0,60,120 0,30,90 0,-60,-120
kinds=
for kind in sweep sweep4 sweep4z selfmotion inverse simulate failure freefail survival survmap workspace design optimum regions \
	measure; do
	case $kind in
	simulate|failure|workspace) arm="--arm 0,60,120;30,-40,50" ;;
	sweep|selfmotion|optimum|regions|measure) arm="--arm 60,60,120" ;;
	sweep4) arm="--arm 0,30,60,45" ;;
	*) arm= ;;
	esac
	"$FT" plot -S 320x240 $arm -o "$tmp/img/$kind.png" "$I/$kind.txt" >"$tmp/out-$kind" 2>"$tmp/err-$kind"
	echo "exit status $?" >"$tmp/rc-$kind"
	kinds="$kinds $kind"
done
check "nothing left in TMPDIR" empty "$TMPDIR"
check "nothing in the output directory but the images" \
	test "$(ls -A "$tmp/img" | tr '\n' ' ')" = "design.png failure.png freefail.png inverse.png measure.png optimum.png regions.png selfmotion.png simulate.png survival.png survmap.png sweep.png sweep4.png sweep4z.png workspace.png "

# standard input, --measure, --levels, --title; the format from the suffix
mkdir "$tmp/more"
"$FT" plot -m kdet_2 -l 0 -t 'joint 2 locked' -S 400x300 -o "$tmp/more/in.png" <"$I/sweep.txt" 2>"$tmp/err"
check "standard input, --measure kdet_2 --levels 0 --title, --size 400x300: silently" test $? -eq 0 -a ! -s "$tmp/err"
for lv in 0.1,0.3,0.5 0.1:0.7:0.2; do
	"$FT" plot -l "$lv" -S 400x300 -o "$tmp/more/lv-$lv.png" "$I/sweep.txt" 2>"$tmp/err"
	check "--levels $lv: silently" test $? -eq 0 -a ! -s "$tmp/err"
done
"$FT" plot -o "$tmp/img/sweep.pdf" "$I/sweep.txt" 2>"$tmp/err"
check "-o x.pdf: a PDF, silently" sh -c '[ $0 -eq 0 ] && [ ! -s "$1" ] && head -c 5 "$2" | grep -q "^%PDF-"' $? "$tmp/err" "$tmp/img/sweep.pdf"
"$FT" plot -S 6x4.5 -f pdf -o "$tmp/img/size.pdf" "$I/sweep.txt" 2>"$tmp/err"
# 6 x 4.5 inches: the MediaBox of 432 x 324 points
check "--size 6x4.5 for pdf: a page of 432 x 324 points" \
	sh -c '[ $0 -eq 0 ] && [ ! -s "$1" ] && grep -a -q "MediaBox *\[ *0 0 432 324 *\]" "$2"' $? "$tmp/err" "$tmp/img/size.pdf"
"$FT" plot -S 16cmx12cm -f pdf -o "$tmp/img/cm.pdf" "$I/sweep.txt" 2>"$tmp/err"
# 16 cm = 16 / 2.54 * 72 = 453.5 points, 12 cm 340.2, whole points in cairo's MediaBox
check "--size 16cmx12cm for pdf: a page of 453 x 340 points" \
	sh -c '[ $0 -eq 0 ] && grep -a -q "MediaBox *\[ *0 0 45[34] 340 *\]" "$1"' $? "$tmp/img/cm.pdf"
"$FT" plot -S 300x200 -f svg -o "$tmp/img/sweep.svg" "$I/sweep.txt" 2>"$tmp/err"
check "--format svg: an SVG of 300 x 200, silently" \
	sh -c '[ $0 -eq 0 ] && [ ! -s "$1" ] && head -c 200 "$2" | grep -q "<svg" && grep -q "width=\"300\" height=\"200\"" "$2"' \
	$? "$tmp/err" "$tmp/img/sweep.svg"
cp "$I/workspace.txt" "$tmp/inputs/ws.data"
"$FT" plot -S 400x300 "$tmp/inputs/ws.data" 2>"$tmp/err"
check "no -o: the image beside the input, its suffix replaced (ws.png), silently" test $? -eq 0 -a ! -s "$tmp/err"
mv "$tmp/inputs/ws.png" "$tmp/more/"
"$FT" plot -S 400x300 -f png -o - "$I/regions.txt" >"$tmp/more/stdout.png" 2>"$tmp/err"
check "-o -: the PNG on standard output, silently" test $? -eq 0 -a ! -s "$tmp/err"

# one decoder run for every PNG (python starts slowly), the checker's own
# test cases first
(cd "$tmp" && $PNG 64x48 flat.png flat2.png "$SPIRAL" 320x240 img/*.png 400x300 more/*.png) >"$tmp/why"
grep -v '^img/\|^more/' "$tmp/why" | cut -d: -f2- | tr '\n' ';' >"$tmp/self"
check "png.py refuses one flat colour, another size, a file that is not a PNG" test "$(cat "$tmp/self")" = \
	" one flat colour (1 distinct); size 120x48, not 64x48; not a PNG (signature);"
# --bottom: a plot drawn to the last row refused, the flat image's blank rows not
gnuplot -e "set terminal pngcairo size 64,48; set output '$tmp/low.png'; unset border; unset tics; unset key; set margins 0,0,0,0; set yrange [0:1]; plot [0:1] 0 lw 8 lc rgb 'black'"
(cd "$tmp" && $PNG --bottom 3 flat.png low.png) >"$tmp/self"
check "png.py --bottom 3: refuses a line along the bottom, takes a blank image" test "$(cat "$tmp/self")" = \
	"low.png: drawn in the last 3 rows"
for kind in $kinds; do
	grep "^img/$kind.png:" "$tmp/why" >"$tmp/why-$kind"
	if grep -q '^exit status 0$' "$tmp/rc-$kind" && [ ! -s "$tmp/out-$kind" ] && [ ! -s "$tmp/err-$kind" ] &&
	   [ ! -s "$tmp/why-$kind" ]; then
		ok "plot $kind: a 320x240 PNG, not flat, silently"
	else
		not_ok "plot $kind: a 320x240 PNG, not flat, silently" "$tmp/rc-$kind" "$tmp/err-$kind" "$tmp/why-$kind"
	fi
done
grep '^more/' "$tmp/why" >"$tmp/why-more"
check "stdin, levels, no -o, -o -: each a 400x300 PNG, not flat" test ! -s "$tmp/why-more"
[ -s "$tmp/why-more" ] && sed 's/^/# /' "$tmp/why-more"
check "still nothing left in TMPDIR" empty "$TMPDIR"

# the arm where forward kinematics puts it: an SVG of a 0.5, 1, 1.5 m arm at
# (0,0,0), (90,0,0) and (30,60,-45); the first two fix the scale and origin
# of the page, the third's joints must be at the closed form
# sum_i l_i (cos, sin)(theta_1 + .. + theta_i) within 0.05 pixels
"$FT" --lengths 0.5,1,1.5 --masses 1,1,1 workspace -o "$I/ws3.txt"
"$FT" plot -f svg -S 600x500 --arm '0,0,0;90,0,0;30,60,-45' -o "$tmp/arm.svg" "$I/ws3.txt" 2>"$tmp/err"
awk '/<title>arm<\/title>/ { on = 1 } on && /d=\047/ { d = 1 } on && d { p = p " " $0 } on && d && /\047\/>/ { exit }
	END {
		sub(/.*d=\047/, "", p); sub(/\047.*/, "", p); gsub(/[ML]/, " & ", p); gsub(/,/, " ", p)
		n = split(p, w, " ")
		for (i = 1; i <= n; i++) {      # subpaths: the key sample, then one per arm
			if (w[i] == "M") k++
			if (w[i] == "M" || w[i] == "L") { m[k]++; X[k, m[k]] = w[i + 1]; Y[k, m[k]] = w[i + 2]; i += 2 }
		}
		if (k != 4 || m[2] != 4 || m[3] != 4 || m[4] != 4) { print "subpaths:", k, m[2], m[3], m[4]; exit 1 }
		x0 = X[2, 1]; y0 = Y[2, 1]; sx = (X[2, 4] - x0) / 3; sy = (Y[3, 4] - y0) / 3
		pi = atan2(0, -1); split("0.5 1 1.5", l, " "); split("30 60 -45", t, " ")
		x = 0; y = 0; a = 0; bad = 0
		for (j = 1; j <= 3; j++) {
			a += t[j] * pi / 180; x += l[j] * cos(a); y += l[j] * sin(a)
			ex = x0 + sx * x; ey = y0 + sy * y
			if ((X[4, j + 1] - ex)^2 + (Y[4, j + 1] - ey)^2 > 0.05^2) { print "joint", j + 1, X[4, j + 1], Y[4, j + 1], "not", ex, ey; bad = 1 }
		}
		if (sx <= 0 || sy >= 0 || (sx + sy)^2 > 0.02^2) { print "scale", sx, sy; bad = 1 }
		exit bad
	}' "$tmp/arm.svg" >"$tmp/why"
check "--arm in the plane: the joints at the closed form, equal scales on x and y" test $? -eq 0 -a ! -s "$tmp/err"
[ -s "$tmp/why" ] && sed 's/^/# /' "$tmp/why"

# a sweep without kdet columns: the core's kdet per failure set, computed by
# plot.  Locking joint 1 leaves det FJ = l2 l3 sin theta3: its line is
# theta3 = 0 across the map (the grid's +-2 degrees about it symmetric, so
# that the contour is there exactly), in the SVG's axes (the border: left,
# top, bottom, right) within 0.05 degrees
"$FT" sweep -R -178:178 -s 4 -m kfm -o "$I/kfm-only.txt"
"$FT" plot -f svg -S 600x500 -o "$tmp/k.svg" "$I/kfm-only.txt" 2>"$tmp/err"
awk -v lo=-178 -v hi=178 '
	function points(d, X, Y,   n, w, i, k) {     # the subpaths after the first (the key sample)
		gsub(/[ML]/, " & ", d); gsub(/,/, " ", d); n = split(d, w, " "); k = 0
		for (i = 1; i <= n; i++) if (w[i] == "M" || w[i] == "L") { if (w[i] == "M") m++; if (m > 1) { X[++k] = w[i + 1]; Y[k] = w[i + 2] } i += 2 }
		return k
	}
	!box && match($0, /d=\047M[0-9.]+,[0-9.]+ L[0-9.]+,[0-9.]+ L[0-9.]+,[0-9.]+ M/) {
		bs = substr($0, RSTART + 3, RLENGTH - 4); gsub(/[ML,]/, " ", bs); split(bs, b, " ")
		left = b[1]; top = b[2]; bottom = b[4]; right = b[5]; box = 1
	}
	/<title>joint 1<\/title>/ { on = 1 } on && /d=\047/ { d = 1 } on && d { p = p " " $0 } on && d && /\047\/>/ { on = 0 }
	END {
		sub(/.*d=\047/, "", p); sub(/\047.*/, "", p); m = 0; n = points(p, X, Y)
		if (!box || n < 10) { print "border", box, "points", n; exit 1 }
		min = 1e9; max = -1e9; bad = 0
		for (i = 1; i <= n; i++) {
			t2 = lo + (hi - lo) * (X[i] - left) / (right - left); t3 = lo + (hi - lo) * (bottom - Y[i]) / (bottom - top)
			if (t3^2 > 0.05^2) { print "point", X[i], Y[i], "at theta3 =", t3; bad = 1 }
			if (t2 < min) min = t2; if (t2 > max) max = t2
		}
		if (min > lo + 1 || max < hi - 1) { print "spans", min, max; bad = 1 }
		exit bad
	}' "$tmp/k.svg" >"$tmp/why"
check "no kdet columns: joint 1's singular line, computed by the core, at theta3 = 0 across the map" test $? -eq 0 -a ! -s "$tmp/err"
[ -s "$tmp/why" ] && sed 's/^/# /' "$tmp/why"
grep -q "<title>joint 3</title>" "$tmp/k.svg"
check "... and one line for each of the 3 failures (joint 3 in the key)" test $? -eq 0

# survival --map: a cell per (failure time, locked set), green where the
# locked arm survived; in the SVG, per row of cells (top to bottom, joint 1
# first), as many green cells and cells of the palette as the map's rows
# of that set with survived 1 and 0 (the colour box's polygons after the
# plots not counted)
"$FT" plot -f svg -S 400x300 -o "$tmp/map.svg" "$I/survmap.txt" 2>"$tmp/err"
awk '!/^#/ && NF { n[$2, $4]++; if ($2 > rows) rows = $2 } END { for (r = 1; r <= rows; r++) print n[r, 1] + 0, n[r, 0] + 0 }' \
	"$I/survmap.txt" >"$tmp/want"
awk '/<g id="gnuplot_plot_/ { g = "" } /<title>survived<\/title>/ { g = 1 } /<title>lost the path<\/title>/ { g = 0 }
	/<polygon fill/ && g != "" { split($0, a, "\047"); split(a[4], p, "[ ,]"); y = (p[2] + p[6]) / 2
		if (seen[g]++) { c[g, y]++; ys[y] = 1 } }     # the first of each: the key sample
	/<\/svg>/ { n = 0; for (y in ys) Y[++n] = y + 0
		for (i = 1; i <= n; i++) for (j = i + 1; j <= n; j++) if (Y[j] < Y[i]) { t = Y[i]; Y[i] = Y[j]; Y[j] = t }
		for (i = 1; i <= n; i++) print c[1, Y[i]] + 0, c[0, Y[i]] + 0 }' "$tmp/map.svg" >"$tmp/got"
check "survival --map: per locked joint, the green and the shaded cells of the map's rows, silently" \
	sh -c '[ ! -s "$0" ] && grep -q " 0$" "$1" && grep -q "[1-9]$" "$1" && cmp -s "$1" "$2"' "$tmp/err" "$tmp/want" "$tmp/got"
# failure --failure-mode free: a first column of words (the method), a line
# per method against the joint; its points where (joint, error) maps them
# linearly (the scale of x from joints 1 and 3, of y from two errors)
"$FT" plot -f svg -S 400x300 -o "$tmp/free.svg" "$I/freefail.txt" 2>"$tmp/err"
awk '!/^#/ && NF && $1 == "pinv" { print $2, $NF }' "$I/freefail.txt" >"$tmp/want"
awk '/<title>pinv<\/title>/ { on = 1 } on && /<path stroke/ { d = $0; sub(/.* d=\047/, "", d); sub(/\047.*/, "", d)
		gsub(/[ML]/, " ", d); gsub(/,/, " ", d); n = split(d, w, " "); for (i = 5; i < n; i += 2) print w[i], w[i + 1]; exit }' \
	"$tmp/free.svg" >"$tmp/got"
paste -d' ' "$tmp/want" "$tmp/got" | awk '{ j[NR] = $1; e[NR] = $2; X[NR] = $3; Y[NR] = $4 }
	END { if (NR != 3 || e[1] == e[2]) { print "points", NR; exit 1 }
		sx = (X[3] - X[1]) / (j[3] - j[1]); sy = (Y[2] - Y[1]) / (e[2] - e[1])
		for (i = 1; i <= NR; i++)
			if ((X[1] + sx * (j[i] - j[1]) - X[i])^2 + (Y[1] + sy * (e[i] - e[1]) - Y[i])^2 > 0.02^2) { print "point", i; exit 1 }
		exit !(sx > 0 && sy < 0) }' >"$tmp/why"
check "failure --failure-mode free: pinv's line at (joint, error) of each row, silently" \
	sh -c '[ $0 -eq 0 ] && [ ! -s "$1" ]' $? "$tmp/err"
[ -s "$tmp/why" ] && sed 's/^/# /' "$tmp/why"
# survival --summary: a point per joint (its fraction survived), the rows
# over all sets (all, expected) left out
"$FT" --failure-probability 0.1,0.2,0.3 survival --path "$tmp/short.path" --every 1 --summary -o "$I/summary.txt"
"$FT" plot -f svg -S 400x300 -o "$tmp/sum.svg" "$I/summary.txt" 2>"$tmp/err"
rc=$?
n=$(awk '/gnuplot_plot_1/ { on = 1 } on && /d=\047/ { d = $0; sub(/.*d=\047/, "", d); sub(/\047.*/, "", d); print gsub(/[ML]/, "", d); exit }' "$tmp/sum.svg")
check "survival --summary: 3 points, one per joint, without the all and expected rows, silently" \
	sh -c '[ $0 -eq 0 ] && [ ! -s "$1" ] && [ "$2" = 3 ]' $rc "$tmp/err" "$n"
# simulate: the end effector coloured by the measure (-m km), its name on
# the colour box; without a measure column one colour
"$FT" plot -f svg -S 400x300 -m km -o "$tmp/sim.svg" "$I/simulate.txt" 2>"$tmp/err"
colours() { awk '/<title>end effector<\/title>/ { on = 1 } on && /<\/g>$/ && ++closed == 4 { exit }
	on { while (match($0, /<path stroke=\047[^\047]*\047/)) { print substr($0, RSTART, RLENGTH); $0 = substr($0, RSTART + RLENGTH) } }' "$1" |
	sort -u | wc -l; }
check "simulate -m km: the end effector's trace in the palette's colours, km on the colour box, silently" \
	sh -c '[ ! -s "$0" ] && [ "$1" -ge 3 ] && grep -q "<tspan font-family=\"Sans\" >km</tspan>" "$2"' "$tmp/err" \
	"$(colours "$tmp/sim.svg")" "$tmp/sim.svg"
# the annuli's key: a line in each annulus's colour (the transparent fill
# is too faint a sample)
"$FT" plot -f svg -S 400x300 -o "$tmp/ws.svg" "$I/workspace.txt" 2>"$tmp/err"
awk '/<title>(reachable|prefailure|tolerant) [0-9]+<\/title>/ { on = 1; n++ }
	on && /<path stroke=/ { if ($0 ~ /d=\047M[0-9.]+,[0-9.]+ L[0-9.]+,[0-9.]+ +\047/) good++; on = 0 }
	END { exit !(n == 3 && good == 3) }' "$tmp/ws.svg"
check "workspace: the key's sample of each annulus a line, silently" sh -c '[ $0 -eq 0 ] && [ ! -s "$1" ]' $? "$tmp/err"

# 6 links, 4 locked: the key of the 15 failure sets inside the image, in
# three columns, each set named by its joints (the 4-subsets of 1..6 in
# order)
"$FT" --lengths 1,1,1,1,1,1 --masses 1,1,1,1,1,1 sweep -s 30 -m kfm,kdet -k 4 -p -t 4=45,5=-20,6=60 -o "$I/sweep6.txt"
"$FT" plot -f svg -S 900x700 -o "$tmp/k15.svg" "$I/sweep6.txt" 2>"$tmp/err"
awk 'BEGIN { for (a = 1; a <= 6; a++) for (b = a + 1; b <= 6; b++) for (c = b + 1; c <= 6; c++)
	for (d = c + 1; d <= 6; d++) print a "+" b "+" c "+" d }' >"$tmp/want"
awk '/<g transform="translate\(/ { t = $0; sub(/.*translate\(/, "", t); sub(/\).*/, "", t) }
	/<tspan/ { s = $0; sub(/.*<tspan[^>]*>/, "", s); sub(/<\/tspan>.*/, "", s)
		if (s ~ /^(joints )?[0-9]+(\+[0-9]+)+(: none|: everywhere)?$/) { split(t, xy, ","); sub(/^joints /, "", s); sub(/:.*/, "", s)
			if (xy[2] > 700 - 5) s = s " below the image"; print s; x[xy[1]] = 1 } }
	END { n = 0; for (i in x) n++; if (n != 3) print "columns:", n }' "$tmp/k15.svg" >"$tmp/got"
check "15 failure sets: the key in three columns inside the image, each set by its joints, silently" \
	sh -c '[ ! -s "$0" ] && cmp -s "$1" "$2"' "$tmp/err" "$tmp/want" "$tmp/got"

# bad input: a message with file and line, the documented status, nothing written
printf 'keep\n' >"$tmp/keep.png"
input '0 1 2\n'
fails 1 "$P <stdin>:1: not the text output of an ftanalyze command (it starts with '# ftanalyze VERSION COMMAND')" \
	"plain numbers: status 1" "$FT" plot -o "$tmp/keep.png"
input '# ftanalyze 0.1.0 sweep\n# a b c\n1 2 3\n1 2\n'
fails 1 "$P <stdin>:4: 2 columns, the header names 3" "a short row: status 1" "$FT" plot -o "$tmp/keep.png"
input '# ftanalyze 0.1.0 sweep\n# a b c\n1 2 3\n1 x 3\n'
fails 1 "$P <stdin>:4: column 2 (b): 'x' is not a number" "a word for a number: status 1" "$FT" plot -o "$tmp/keep.png"
input '# ftanalyze 0.1.0 sweep\n1 2 3\n'
fails 1 "$P <stdin>:2: no header line names its 3 columns" "no column names: status 1" "$FT" plot -o "$tmp/keep.png"
input '# ftanalyze 0.1.0 sweep\n# a b c\n'
fails 1 "$P <stdin>:2: no data rows to draw" "no rows: status 1" "$FT" plot -o "$tmp/keep.png"
input ''
fails 1 "$P <stdin>: empty input" "empty input: status 1" "$FT" plot -o "$tmp/keep.png"
no_input
"$FT" sweep -s 30 -f binary -o "$tmp/sweep.bin"
fails 1 "$P $tmp/sweep.bin:5: binary data: plot reads the text format (--format text)" "a binary sweep: status 1" \
	"$FT" plot -o "$tmp/keep.png" "$tmp/sweep.bin"
"$FT" sweep -s 90 -f csv -o "$tmp/sweep.csv"
fails 1 "$P $tmp/sweep.csv:1: csv: plot reads the text format (--format text)" "a csv sweep: status 1" \
	"$FT" plot -o "$tmp/keep.png" "$tmp/sweep.csv"
fails 1 "$P $tmp/none.txt: cannot open: No such file or directory" "a missing input: status 1" \
	"$FT" plot -o "$tmp/keep.png" "$tmp/none.txt"
fails 2 "$P --measure: no column 'dm' to draw in $I/sweep.txt (its columns: theta2 theta3 kfm kfm_1 kfm_2 kfm_3 kfm_worst kdet kdet_1 kdet_2 kdet_3 kdet_worst)" \
	"--measure not a column: status 2" "$FT" plot -m dm -o "$tmp/keep.png" "$I/sweep.txt"
fails 2 "$P --size: '10' is not WxH (900x700; for pdf 6x4.5 inches or 16cmx12cm)" "--size 10: status 2" \
	"$FT" plot -S 10 -o "$tmp/keep.png" "$I/sweep.txt"
fails 2 "$P --size: png takes whole pixels, at most 20000 (WxH without a unit)" "--size in cm for png: status 2" \
	"$FT" plot -S 10cmx5cm -o "$tmp/keep.png" "$I/sweep.txt"
fails 2 "$P --format: 'gif' is not png, pdf or svg" "--format gif: status 2" \
	"$FT" plot -f gif -o "$tmp/keep.png" "$I/sweep.txt"
fails 2 "$P --levels: '1,,2' is not a count, a list a,b,c or LO:HI:STEP" "--levels 1,,2: status 2" \
	"$FT" plot -l 1,,2 -o "$tmp/keep.png" "$I/sweep.txt"
fails 2 "$P --arm: '0,60' is not configurations of 3 angles each (t1,..,t3;t1,..)" "--arm with 2 angles for 3 links: status 2" \
	"$FT" plot --arm 0,60 -o "$tmp/keep.png" "$I/sweep.txt"
fails 2 "$P plot: -o FILE is needed when the input is standard input" "standard input without -o: status 2" \
	"$FT" plot
fails 2 "$P -o: '$I/sweep.txt' is also the input" "-o the input: status 2" \
	"$FT" plot -o "$I/sweep.txt" "$I/sweep.txt"
# the robot drawn is the input's: robot options are refused, not ignored
fails 2 "$P plot: --lengths is not taken: the robot is the input's (its '# robot' line)" \
	"--lengths to plot: status 2" "$FT" plot --lengths 2,2,2 -o "$tmp/keep.png" "$I/sweep.txt"
fails 2 "$P plot: --preset is not taken: the robot is the input's (its '# robot' line)" \
	"--preset before plot: status 2" "$FT" --preset paper-heavy plot -o "$tmp/keep.png" "$I/sweep.txt"
fails 2 "$P plot: --failure-probability is not taken: the robot is the input's (its '# robot' line)" \
	"--failure-probability to plot: status 2" "$FT" plot --failure-probability 0.1,0.1,0.1 -o "$tmp/keep.png" "$I/sweep.txt"
check "a failed plot leaves the existing output as it was" test "$(cat "$tmp/keep.png")" = keep
check "and nothing in TMPDIR" empty "$TMPDIR"

# gnuplot missing: PATH without it
fails 1 "$P plot: gnuplot not found: install it (Debian: apt-get install gnuplot-nox) or put it on PATH" \
	"gnuplot not on PATH: status 1" env PATH="$tmp/nowhere" "$FT" plot -o "$tmp/img/none.png" "$I/sweep.txt"
check "... no image, nothing in TMPDIR" sh -c '[ ! -e "$0" ] && [ -z "$(ls -A "$1")" ]' "$tmp/img/none.png" "$TMPDIR"

# the paper's panel.gp, shared style: any grid (read from the binary
# header, no grid= given), the singular lines of 4 links with 2 locked (6
# sets, one without a zero), no temporary file left anywhere
mkdir "$tmp/fig"
"$FT" sweep -s 10 -f binary -o "$tmp/fig/s.bin"
"$FT" --lengths 1,1,1,1 --masses 1,1,1,1 sweep -R -182:182 -s 10 -t 4=45 -m kdet -k 2 -p -f binary -o "$tmp/fig/z.bin"
(cd "$tmp/fig" && gnuplot -e "data='s.bin'; zero='z.bin'; out='f'" "$SRC/scripts/figures/fig2.gp") >"$tmp/err" 2>&1
check "fig2.gp on a 10-degree sweep and 6 failure sets, nothing else given: silently" test $? -eq 0 -a ! -s "$tmp/err"
[ -s "$tmp/err" ] && sed 's/^/# /' "$tmp/err"
check "... writes f.png and f.pdf and nothing else, nothing in TMPDIR" \
	sh -c '[ "$(ls "$0" | tr "\n" " ")" = "f.pdf f.png s.bin z.bin " ] && [ -z "$(ls -A "$1")" ]' "$tmp/fig" "$TMPDIR"
(cd "$tmp/fig" && $PNG --bottom 3 f.png) >"$tmp/why"
check "... the key of the 6 sets inside the image (its last rows blank)" test $? -eq 0
[ -s "$tmp/why" ] && sed 's/^/# /' "$tmp/why"

# the data directory: $FTANALYZE_DATADIR first; an installed copy beside
# the executable (<bin>/../share/ftanalyze/plot) when the executable is not
# the build's
mkdir -p "$tmp/data/plot" "$tmp/prefix/bin" "$tmp/prefix/share/ftanalyze/plot"
fails 1 "$P $tmp/data/plot/style.gp: cannot open: No such file or directory (the data directory is $tmp/data)" \
	"FTANALYZE_DATADIR without plot/style.gp: status 1" env FTANALYZE_DATADIR="$tmp/data" "$FT" plot -o "$tmp/img/d.png" "$I/regions.txt"
cp "$SRC/scripts/figures/style.gp" "$SRC/scripts/figures/labels.awk" "$tmp/data/plot/"
FTANALYZE_DATADIR="$tmp/data" "$FT" plot -o "$tmp/img/d.png" "$I/regions.txt" 2>"$tmp/err"
check "FTANALYZE_DATADIR with plot's files: an image, silently" test $? -eq 0 -a ! -s "$tmp/err" -a -s "$tmp/img/d.png"
cp "$FT" "$tmp/prefix/bin/ftanalyze"
cp "$SRC/scripts/figures/style.gp" "$SRC/scripts/figures/labels.awk" "$tmp/prefix/share/ftanalyze/plot/"
"$tmp/prefix/bin/ftanalyze" plot -o "$tmp/img/i.png" "$I/regions.txt" 2>"$tmp/err"
check "an installed copy finds <bin>/../share/ftanalyze/plot, silently" test $? -eq 0 -a ! -s "$tmp/err" -a -s "$tmp/img/i.png"
rm -f "$tmp/img/d.png" "$tmp/img/i.png"

# a signal while reading removes the temporary directory
mkfifo "$tmp/fifo"
mkdir "$tmp/sig"
env --default-signal "$FT" plot -o "$tmp/sig/x.png" "$tmp/fifo" 2>/dev/null &
pid=$!
exec 3>"$tmp/fifo"
printf '# ftanalyze 0.1.0 sweep\n# a b c\n' >&3
i=0
while [ $i -lt 500 ] && empty "$TMPDIR"; do sleep 0.01; i=$((i + 1)); done
kill -TERM $pid
wait $pid 2>/dev/null
rc=$?
exec 3>&-
check "SIGTERM while reading: status 143, no image, nothing in TMPDIR" \
	sh -c '[ $0 -eq 143 ] && [ -z "$(ls -A "$1")" ] && [ -z "$(ls -A "$2")" ]' $rc "$tmp/sig" "$TMPDIR"

done_testing
