# The man pages: clean under mandoc -T lint, and documenting every option
# that the help texts list.
. "$(dirname "$0")/lib.sh"
MAN1=$SRC/man/ftanalyze.1
MAN5=$SRC/man/ftanalyze-robot.5

if command -v mandoc >/dev/null 2>&1; then
	for page in "$SRC"/man/*.[1-9]; do
		mandoc -T lint -W warning "$page" >"$tmp/lint" 2>&1
		rc=$?
		check "$(basename "$page") is clean under mandoc -T lint" sh -c '[ $0 -eq 0 ] && [ ! -s "$1" ]' $rc "$tmp/lint"
		[ -s "$tmp/lint" ] && sed 's/^/# /' "$tmp/lint"
	done
else
	ok "mandoc -T lint # SKIP mandoc is not installed"
fi

# the page as mandoc and groff render it (overstrikes removed): the glitches
# of issue 18 stay away ("silenta closed pipe", "(`2; `1+3'')",
# "fails:t`:reason''", the citation's "3, 20"), and every example header
# of a measure has today's '; fast path'
for r in "mandoc -T ascii" "groff -mdoc -Tascii -P-c"; do
	if ! command -v "${r%% *}" >/dev/null 2>&1; then
		ok "rendered by ${r%% *} # SKIP ${r%% *} is not installed"
		continue
	fi
	$r "$MAN1" 2>/dev/null | sed 's/.\x08//g' >"$tmp/render"
	bad=
	grep -q 'SIGPIPE (141), silent   *a closed pipe' "$tmp/render" || bad="$bad silent"
	grep -q "[\`']fails:T:REASON'" "$tmp/render" || bad="$bad fails"
	grep -q "such as [\`']2', or [\`']1+3' for two" "$tmp/render" || bad="$bad worst-set"
	grep -q 'Engineering, 20(3), 273' "$tmp/render" || bad="$bad citation"
	! grep -q '# angles in .*fault-tolerance measures$' "$tmp/render" || bad="$bad fast-path"
	check "rendered by ${r%% *}: none of the glitches${bad:+ (found:$bad)}" test -z "$bad"
done

"$FT" help | grep -o -- '--[a-z][a-z-]*' | sort -u >"$tmp/opts"
missing=
while read -r opt; do
	grep -q -- "Fl -${opt#--}\\b" "$MAN1" || missing="$missing $opt"
done <"$tmp/opts"
check "every option of 'ftanalyze help' is in ftanalyze(1)${missing:+ (missing:$missing)}" test -z "$missing"

# each command of 'ftanalyze help': the options of its help in its SYNOPSIS and section of
# ftanalyze(1), and the options that section documents in its help
# (tests/cli/mancheck.py)
"$FT" help | awk '/^Commands:/ { on = 1; next } on && /^  [a-z]/ { print $1 } on && /^$/ { exit }' >"$tmp/cmds"
check "'ftanalyze help' lists the commands" test -s "$tmp/cmds"
PY=$(command -v /usr/bin/python3 || command -v python3)
while read -r cmd; do
	if [ -z "$PY" ]; then
		ok "$cmd: its options and its section of ftanalyze(1) # SKIP no python3"
	elif "$PY" "$SRC/tests/cli/mancheck.py" "$FT" "$MAN1" "$cmd" >"$tmp/mc" 2>&1; then
		ok "$cmd: every option of 'ftanalyze help $cmd' is in its SYNOPSIS and section of ftanalyze(1), and every option documented there in the help"
	else
		not_ok "$cmd: every option of 'ftanalyze help $cmd' is in its SYNOPSIS and section of ftanalyze(1), and every option documented there in the help" "$tmp/mc"
	fi
done <"$tmp/cmds"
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
# the keys src/path.c reads
missing=
keys=$(grep -o 'strcmp([a-z0-9]*\(\[0\]\)*, "[a-z]*")' "$SRC/src/path.c" | sed 's/.*"\([a-z]*\)")/\1/' | sort -u)
check "src/path.c reads 4 keys ($(echo $keys))" test "$(echo $keys | wc -w)" -eq 4
for key in $keys; do
	grep -q "^\\.It Ic $key" "$SRC/man/ftanalyze-path.5" || missing="$missing $key"
done
check "every path key of src/path.c is in ftanalyze-path(5)${missing:+ (missing:$missing)}" test -z "$missing"
missing=
for page in path inverse robot; do
	grep -q "^\\.Xr ftanalyze-$page 5" "$MAN1" || missing="$missing $page"
done
check "ftanalyze(1) refers to each section-5 page${missing:+ (missing:$missing)}" test -z "$missing"
for p in paper paper-heavy; do
	[ -f "$SRC/data/robots/$p.robot" ] && grep -q "^\\.It Cm $p\$" "$MAN1" || missing="$missing $p"
done
check "every preset is in data/robots/ and ftanalyze(1)${missing:+ (missing:$missing)}" test -z "$missing"

done_testing
