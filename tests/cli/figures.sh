# The figure scripts: each draws its PNG and PDF from sweep data without a
# word from gnuplot (small grids here; the figures target uses 0.5 degrees).
. "$(dirname "$0")/lib.sh"
if ! command -v gnuplot >/dev/null 2>&1; then
	ok "figures # SKIP gnuplot is not installed"
	done_testing
	exit
fi
FIG=$SRC/scripts/figures
for arm in paper paper-heavy; do
	"$FT" --preset $arm sweep -s 4 -m km,dm,kfm,dfm -f binary -o "$tmp/sweep-$arm.bin"
	"$FT" --preset $arm sweep -R -182:182 -s 4 -m kdet -p -f binary -o "$tmp/zero-$arm.bin"
done
for spec in fig1:paper fig2:paper fig3:paper-heavy; do
	name=${spec%%:*} arm=${spec#*:}
	gnuplot -e "data='$tmp/sweep-$arm.bin'; zero='$tmp/zero-$arm.bin'; out='$tmp/$name'" \
		"$FIG/$name.gp" >"$tmp/gp.out" 2>&1
	check "$name.gp runs without a word from gnuplot" test $? -eq 0 -a ! -s "$tmp/gp.out"
	[ -s "$tmp/gp.out" ] && sed 's/^/# /' "$tmp/gp.out"
	check "$name.png is a PNG image" sh -c 'head -c 8 "$0" | od -A n -t x1 | grep -q "89 50 4e 47 0d 0a 1a 0a"' "$tmp/$name.png"
	check "$name.pdf is a PDF document" sh -c 'head -c 5 "$0" | grep -q "%PDF-"' "$tmp/$name.pdf"
done
# Figs. 4 to 7 and the region map, from small data
"$FT" sweep -s 10 -e -m kfm,dfm -f binary -o "$tmp/ws.bin"
"$FT" selfmotion --radii 0.5,1.5,2.5 -n 60 -o "$tmp/curves"
"$FT" inverse --radii 0.5,1.5,2.5 -o "$tmp/optima"
"$FT" inverse --radii 0:3:0.1 --scan 90 -o "$tmp/ik"
"$FT" inverse -m dfm --region 2 --radii 0:3:0.1 --scan 90 -o "$tmp/ia"
"$FT" inverse -m dfm --region 3,8 --radii 0:3:0.1 --scan 90 -o "$tmp/ibc"
for t in ik ia ibc; do sh "$FIG/map-inverse.sh" "$FT" -- "$tmp/$t" "$tmp/$t.ws"; done
"$FT" regions -s 10 -m kfm -o "$tmp/rk"
"$FT" regions -s 10 -m dfm -o "$tmp/rd"
draws=
for spec in paper:km paper:kfm paper:dm paper:dfm paper-heavy:dm paper-heavy:dfm; do
	f=$tmp/draw-${spec%%:*}-${spec#*:}
	"$FT" --preset "${spec%%:*}" optimum -m "${spec#*:}" --scan 36 >/dev/null --draw "$f"
	draws="$draws $f"
done
set -- $draws
S="data='$tmp/sweep-paper.bin'; zero='$tmp/zero-paper.bin'; ws='$tmp/ws.bin'"
for spec in \
	"fig4:a='$1'; b='$2'; c='$3'; d='$4'; e='$5'; f='$6'" \
	"fig5:curves='$tmp/curves'; optima='$tmp/optima'" \
	"fig6:inv='$tmp/ik'; invws='$tmp/ik.ws'" \
	"fig7:ia='$tmp/ia'; iaws='$tmp/ia.ws'; ibc='$tmp/ibc'; ibcws='$tmp/ibc.ws'; regions='$tmp/rd'; A=2; B=3; C=8" \
	"figregions:rk='$tmp/rk'; rd='$tmp/rd'"; do
	name=${spec%%:*}
	gnuplot -e "$S; ${spec#*:}; out='$tmp/$name'" "$FIG/$name.gp" >"$tmp/gp.out" 2>&1
	check "$name.gp runs without a word from gnuplot" test $? -eq 0 -a ! -s "$tmp/gp.out"
	[ -s "$tmp/gp.out" ] && sed 's/^/# /' "$tmp/gp.out"
	check "$name draws a PNG and a PDF" sh -c 'head -c 4 "$0.png" | grep -q PNG && head -c 5 "$0.pdf" | grep -q "%PDF-"' "$tmp/$name"
done

# Figs. 8 and 9 from a short simulation of the spiral
"$FT" simulate --path "$SRC/data/paths/spiral.path" --table "$tmp/ik" --dt 1 -o "$tmp/sp"
"$FT" simulate --path "$SRC/data/paths/spiral.path" --table "$tmp/ik" --method inverse --dt 1 -o "$tmp/si"
"$FT" failure --path "$SRC/data/paths/spiral.path" --table "$tmp/ik" >/dev/null --draw "$tmp/fd" --grid "$tmp/fg"
for m in pinv gradient inverse; do
	"$FT" simulate --path "$SRC/data/paths/spiral.path" --table "$tmp/ik" --method $m --dt 1 -m kfm -p -o "$tmp/k$m"
done
for spec in "fig8:path='$SRC/data/paths/spiral.path'; sim='$tmp/si'" "fig9:pinv='$tmp/sp'; inv='$tmp/si'" \
	"fig10:draw='$tmp/fd'; grid='$tmp/fg'" "figspiral:pinv='$tmp/kpinv'; grad='$tmp/kgradient'; inv='$tmp/kinverse'"; do
	name=${spec%%:*}
	gnuplot -e "${spec#*:}; out='$tmp/$name'" "$FIG/$name.gp" >"$tmp/gp.out" 2>&1
	check "$name.gp runs without a word from gnuplot" test $? -eq 0 -a ! -s "$tmp/gp.out"
	[ -s "$tmp/gp.out" ] && sed 's/^/# /' "$tmp/gp.out"
	check "$name draws a PNG and a PDF" sh -c 'head -c 4 "$0.png" | grep -q PNG && head -c 5 "$0.pdf" | grep -q "%PDF-"' "$tmp/$name"
done

# map-inverse.sh: the workspace positions by forward kinematics of the unit arm
awk '{ pi = atan2(0, -1); a = $2 * pi / 180; b = $3 * pi / 180
	if ((1 + cos(a) + cos(a + b) - $4)^2 + (sin(a) + sin(a + b) - $5)^2 > 1e-24) bad = 1; n++ }
	END { exit bad || n != 31 }' "$tmp/ik.ws"
check "map-inverse.sh: x = 1 + cos t2 + cos(t2 + t3), y = sin t2 + sin(t2 + t3)" test $? -eq 0

# the labels of contour lines are spread out: no two closer than 'any'
printf '# Contour 0, label: 0.1\n0 0 0.1\n1 1 0.1\n100 0 0.1\n\n# Contour 1, label: 0.2\n5 5 0.2\n0 60 0.2\n0 150 0.2\n' >"$tmp/t.dat"
awk -v same=70 -v any=16 -v margin=0 -f "$FIG/labels.awk" "$tmp/t.dat" >"$tmp/l"
check "labels.awk keeps labels apart by level and across levels" \
	test "$(tr '\n' ';' <"$tmp/l")" = "0 0 0.1;100 0 0.1;0 60 0.2;0 150 0.2;"
# the 4-link example: its data script and figarm.gp
ARM_STEP=10 sh "$FIG/arm-example.sh" "$FT" kfm 0.5,0.3 "$tmp/arm.draw" "$tmp/arm.map" --lengths 0.4,0.3,0.2,0.1 --masses 4,3,2,1 \
	>"$tmp/gp.out" 2>&1
check "arm-example.sh runs silently" test $? -eq 0 -a ! -s "$tmp/gp.out"
gnuplot -e "draw='$tmp/arm.draw'; map='$tmp/arm.map'; pt='0.5,0.3'; m='kfm'; out='$tmp/arm4'" "$FIG/figarm.gp" >"$tmp/gp.out" 2>&1
check "figarm.gp runs without a word from gnuplot" test $? -eq 0 -a ! -s "$tmp/gp.out"
[ -s "$tmp/gp.out" ] && sed 's/^/# /' "$tmp/gp.out"
check "figarm draws a PNG and a PDF" sh -c 'head -c 4 "$0.png" | grep -q PNG && head -c 5 "$0.pdf" | grep -q "%PDF-"' "$tmp/arm4"
ls "$tmp" | grep -q '\.tmp$\|\.opt$'
check "arm-example.sh leaves no temporary file" test $? -ne 0

done_testing
