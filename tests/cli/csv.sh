# -f csv as other programs read it as it is: for every command with csv,
# the csv read back with Python's csv module (tests/cli/csvcheck.py: the
# header row first, no '#' or blank lines, every row as many fields, the
# same numbers as the text output of the same run), and --provenance: the
# '#' lines to a file of their own, under the rules of -o.
. "$(dirname "$0")/lib.sh"
# Debian's python3 first: the one python3-numpy is for, and it starts fast
PY=$(command -v /usr/bin/python3 || command -v python3) || { echo "1..0 # SKIP python3 is not installed"; exit 0; }
A4="--lengths 1,1,1,1 --masses 1,1,1,1"
printf 'speed 1\npoint 1.5 0\npoint 1.5 0.3\npoint 1.2 0.3\n' >"$tmp/p.path"

# both NAME EXTRA... -- CMD...: CMD as text and as csv (with --provenance),
# and the provenance checked; the csv is compared with the text by
# csvcheck.py below (EXTRA: the csv-only columns)
: >"$tmp/jobs"
both() {
	name=$1; shift
	extra=
	while [ "$1" != -- ]; do extra="$extra $1"; shift; done
	shift
	echo "$name$extra" >>"$tmp/jobs"
	"$@" >"$tmp/$name.txt" 2>"$tmp/$name.err" &&
		"$@" -f csv --provenance "$tmp/$name.prov" >"$tmp/$name.csv" 2>>"$tmp/$name.err"
	rc=$?
	[ $rc -eq 0 ] || echo "$name: exit status $rc" >>"$tmp/$name.err"
	# the provenance: '#' lines only, the text output's own first three
	head -3 "$tmp/$name.txt" >"$tmp/want"
	head -3 "$tmp/$name.prov" >"$tmp/got" 2>/dev/null
	check "$name: --provenance holds the '#' lines, the text header's first" \
		sh -c 'test -s "$0" && ! grep -v "^#" "$0" && cmp -s "$1" "$2"' "$tmp/$name.prov" "$tmp/want" "$tmp/got"
}

both measure -- "$FT" measure -p -e -m km,kfm,kdet 0,60,120 10,20,30
both sweep -- "$FT" sweep -p -e -m kfm -n 4,3
both optimum -- "$FT" optimum -S 24 --local
both regions -- "$FT" regions -s 10
both selfmotion curve -- "$FT" selfmotion --radii 1,2 -n 7
# the curve column: the K of the text's '# r = R: curve K of N' line above the row
awk '/^# r = .*: curve [0-9]+ of/ { k = $6 } !/^#/ && NF { print k }' "$tmp/selfmotion.txt" >"$tmp/want"
awk -F, 'NR > 1 { print $2 }' "$tmp/selfmotion.csv" >"$tmp/got"
check "selfmotion: csv's curve column is the curve of the text's comment line (2 curves at r = 1, 1 at r = 2)" \
	sh -c 'cmp -s "$0" "$1" && [ "$(sort -u "$0" | tr -d "\n")" = 12 ]' "$tmp/want" "$tmp/got"
both selfmotion4 -- "$FT" $A4 selfmotion --radii 2,3 -s 120 -m km
both inverse -- "$FT" inverse --radii 0.5:2.5:0.5 --scan 72
# 4 links: a jump to another branch between r = 0.025 and 0.03 (tests/cli/inverse.sh)
both inverse4 branch -- "$FT" --lengths 0.4,0.3,0.2,0.1 --masses 4,3,2,1 inverse --starts 32 --radii 0.02,0.025,0.03,0.035
awk '/^# jump between/ { b++ } !/^#/ && NF { print b + 1 }' "$tmp/inverse4.txt" >"$tmp/want"
awk -F, 'NR > 1 { print $NF }' "$tmp/inverse4.csv" >"$tmp/got"
check "inverse, 4 links: csv's branch column is 1, then one more after each '# jump' line of the text (1 1 2 2)" \
	sh -c 'cmp -s "$0" "$1" && [ "$(tr -d "\n" <"$0")" = 1122 ]' "$tmp/want" "$tmp/got"
both inverse-point -- "$FT" inverse --point 1,1 --scan 72
both simulate -- "$FT" simulate --path "$tmp/p.path" --dt 0.2 --lock 2@0.3 -m km,kfm
both survival -- "$FT" survival --path "$tmp/p.path" --every 0.2
both survival-summary -- "$FT" survival --path "$tmp/p.path" --every 0.2 --summary
both workspace -- "$FT" workspace --lock 2@30
# the expected measures (weights from --failure-probability), the survival
# summary's expected row, and free-swinging failures
both measure-expected -- "$FT" --failure-probability 0.1,0.2,0.3 measure -p -m ekfm,edfm,erfm,esfm,esdfm,rfm,sfm,sdfm \
	0,60,120 10,20,30
both sweep-expected -- "$FT" --failure-probability 0.1,0.2,0.3 sweep -n 4,3 -m ekfm,esdfm
both survival-expected -- "$FT" --failure-probability 0.1,0.2,0.3 survival --path "$tmp/p.path" --every 0.2 --summary
both survival-free -- "$FT" survival --path "$tmp/p.path" --every 0.2 --failure-mode free

# every csv read back, in one python
"$PY" "$SRC/tests/cli/csvcheck.py" "$tmp" "$tmp/jobs" >"$tmp/results" 2>&1
while read -r name extra; do
	desc="$name: the csv reads back with Python's csv module, the text output's columns and numbers"
	if grep -qx "ok $name" "$tmp/results" && [ ! -s "$tmp/$name.err" ]; then ok "$desc"
	else grep -E "^(not )?ok $name(:|$)" "$tmp/results" >>"$tmp/$name.err"; not_ok "$desc" "$tmp/$name.err"; fi
done <"$tmp/jobs"

# --provenance follows the rules of -o (ftanalyze(1), OUTPUT FILES)
P=ftanalyze:
fails 2 "$P --provenance: only with --format csv (text keeps its '#' lines)" "--provenance without csv: refused" \
	"$FT" measure --provenance "$tmp/p" 0,0,0
fails 2 "$P --provenance: not with --no-header, which writes no '#' lines" "--provenance with --no-header: refused" \
	"$FT" measure -f csv --no-header --provenance "$tmp/p" 0,0,0
fails 2 "$P --provenance and --output name the same file" "--provenance and -o one file: refused" \
	"$FT" sweep -f csv -n 2 -o "$tmp/same" --provenance "$tmp/same"
fails 2 "$P --provenance and --output name the same file" "--provenance and standard output: refused" \
	"$FT" sweep -f csv -n 2 --provenance -
fails 2 "$P --provenance and --output name the same file" "--provenance and -o one file spelt two ways: refused" \
	"$FT" measure -f csv -o "$tmp/same" --provenance "$tmp/./same" 0,0,0
fails 2 "$P --grid: '$tmp/same' is also --provenance's file: each output needs its own" \
	"--provenance and regions --grid one file: refused" "$FT" regions -s 30 -f csv --provenance "$tmp/same" -g "$tmp/same"
fails 2 "$P --grid: '$tmp/./same' is also -o's file: each output needs its own" \
	"regions -o and --grid one file: refused" "$FT" regions -s 30 -o "$tmp/same" -g "$tmp/./same"
fails 2 "$P --draw: '$tmp/same' is also --provenance's file: each output needs its own" \
	"--provenance and optimum --draw one file: refused" "$FT" optimum -S 24 -f csv --provenance "$tmp/same" -d "$tmp/same"
check "... and nothing written" test ! -e "$tmp/p" -a ! -e "$tmp/same"
fails 1 "$P $tmp/no/p: cannot create: No such file or directory" "--provenance in a missing directory: status 1" \
	"$FT" measure -f csv -o "$tmp/o" --provenance "$tmp/no/p" 0,0,0
check "... and -o's file not created" test ! -e "$tmp/o"
echo old >"$tmp/p"; echo old >"$tmp/o"
input '0 60 120\n1 2\n'
fails 1 "$P <stdin>:2: expected 3 angles, found 2" "a bad input line with -o and --provenance: status 1" \
	"$FT" measure -f csv -o "$tmp/o" --provenance "$tmp/p"
no_input
check "... and both files as they were, no temporary left" \
	sh -c '[ "$(cat "$0" "$1")" = "old
old" ] && [ $(ls "$2" | grep -c tmp) -eq 0 ]' "$tmp/p" "$tmp/o" "$tmp"
input '0 60 120\n1 2\n'
fails 1 "$P <stdin>:2: expected 3 angles, found 2" "a bad input line, csv to standard output: status 1" \
	"$FT" measure -f csv
no_input
check "... after the header row and the row before it" sh -c '[ "$(cut -d, -f1-3 "$0" | tr "\n" " ")" = "theta1,theta2,theta3 0,60,120 " ]' "$tmp/out"
# to standard output, a FIFO and through a symbolic link, the same lines
"$FT" measure -f csv -o "$tmp/o" --provenance - 0,60,120 >"$tmp/s" 2>"$tmp/err"
check "--provenance -: the '#' lines on standard output, the table in -o's file" \
	sh -c 'grep -q "^# ftanalyze" "$0" && ! grep -v "^#" "$0" && ! grep "^#" "$1" && [ ! -s "$2" ]' \
	"$tmp/s" "$tmp/o" "$tmp/err"
mkfifo "$tmp/fifo"
cat "$tmp/fifo" >"$tmp/f" &
"$FT" measure -f csv -o "$tmp/o2" --provenance "$tmp/fifo" 0,60,120
rc=$?
wait
check "--provenance FIFO: written through, the same lines" sh -c '[ $0 -eq 0 ] && cmp -s "$1" "$2"' $rc "$tmp/s" "$tmp/f"
ln -s target "$tmp/link"
"$FT" measure -f csv -o "$tmp/o2" --provenance "$tmp/link" 0,60,120
check "--provenance through a link: the link kept, its target written" \
	sh -c 'test -L "$0" && cmp -s "$1" "$2"' "$tmp/link" "$tmp/s" "$tmp/target"

done_testing
