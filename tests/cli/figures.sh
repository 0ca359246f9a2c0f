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
	gnuplot -e "grid=91; zgrid=92; data='$tmp/sweep-$arm.bin'; zero='$tmp/zero-$arm.bin'; out='$tmp/$name'" \
		"$FIG/$name.gp" >"$tmp/gp.out" 2>&1
	check "$name.gp runs without a word from gnuplot" test $? -eq 0 -a ! -s "$tmp/gp.out"
	[ -s "$tmp/gp.out" ] && sed 's/^/# /' "$tmp/gp.out"
	check "$name.png is a PNG image" sh -c 'head -c 8 "$0" | od -A n -t x1 | grep -q "89 50 4e 47 0d 0a 1a 0a"' "$tmp/$name.png"
	check "$name.pdf is a PDF document" sh -c 'head -c 5 "$0" | grep -q "%PDF-"' "$tmp/$name.pdf"
done
# the labels of contour lines are spread out: no two closer than 'any'
printf '# Contour 0, label: 0.1\n0 0 0.1\n1 1 0.1\n100 0 0.1\n\n# Contour 1, label: 0.2\n5 5 0.2\n0 60 0.2\n0 150 0.2\n' >"$tmp/t.dat"
awk -v same=70 -v any=16 -v margin=0 -f "$FIG/labels.awk" "$tmp/t.dat" >"$tmp/l"
check "labels.awk keeps labels apart by level and across levels" \
	test "$(tr '\n' ';' <"$tmp/l")" = "0 0 0.1;100 0 0.1;0 60 0.2;0 150 0.2;"
done_testing
