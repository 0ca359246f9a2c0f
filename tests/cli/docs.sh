# The man pages: clean under mandoc -T lint, and documenting every option
# that the help texts list.
. "$(dirname "$0")/lib.sh"
MAN1=$SRC/man/ftanalyze.1
MAN5=$SRC/man/ftanalyze-robot.5

if command -v mandoc >/dev/null 2>&1; then
	for page in "$MAN1" "$MAN5"; do
		mandoc -T lint -W warning "$page" >"$tmp/lint" 2>&1
		rc=$?
		check "$(basename "$page") is clean under mandoc -T lint" sh -c '[ $0 -eq 0 ] && [ ! -s "$1" ]' $rc "$tmp/lint"
		[ -s "$tmp/lint" ] && sed 's/^/# /' "$tmp/lint"
	done
else
	ok "mandoc -T lint # SKIP mandoc is not installed"
fi

for cmd in "" measure sweep optimum regions selfmotion inverse simulate failure survival robot; do
	"$FT" help $cmd | grep -o -- '--[a-z][a-z-]*' | sort -u >"$tmp/opts"
	missing=
	while read -r opt; do
		grep -q -- "Fl -${opt#--}\\b" "$MAN1" || missing="$missing $opt"
	done <"$tmp/opts"
	check "every option of 'ftanalyze help $cmd' is in ftanalyze(1)${missing:+ (missing:$missing)}" test -z "$missing"
done
for m in km dm kfm dfm manip dmanip cond dcond kdet; do
	grep -q "^\\.It Cm $m\$" "$MAN1" || missing="$missing $m"
done
for m in ekfm edfm erfm esfm esdfm; do
	grep "^\\.It Cm ekfm " "$MAN1" | grep -qw "$m" || missing="$missing $m"
done
check "every measure is in ftanalyze(1)${missing:+ (missing:$missing)}" test -z "$missing"
for key in name length mass com inertia limits failure-probability; do
	grep -q "^\\.It Ic $key" "$MAN5" || missing="$missing $key"
done
check "every robot key is in ftanalyze-robot(5)${missing:+ (missing:$missing)}" test -z "$missing"
for p in paper paper-heavy; do
	[ -f "$SRC/data/robots/$p.robot" ] && grep -q "^\\.It Cm $p\$" "$MAN1" || missing="$missing $p"
done
check "every preset is in data/robots/ and ftanalyze(1)${missing:+ (missing:$missing)}" test -z "$missing"

done_testing
