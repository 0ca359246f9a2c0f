# Progress on a terminal (a pseudo-terminal made by script(1)), nothing when
# stderr is not one, and --quiet and --progress overriding.
. "$(dirname "$0")/lib.sh"
no_input
if ! command -v script >/dev/null 2>&1; then
	ok "progress # SKIP script(1) is not installed"
	done_testing
	exit
fi
script -qfec "'$FT' sweep -s 0.2 -f binary >/dev/null" /dev/null | tr '\r' '\n' >"$tmp/tty"
check "on a terminal, a sweep shows a progress bar with its rate and time left" \
	grep -q '^sweep \[[#.]*\] *[0-9]*%  [0-9.e+]* rows/s  [0-9]* s left' "$tmp/tty"
# --quiet on a terminal is not tested through script(1), whose sessions
# here sometimes leak one into the next; --quiet overrides --progress
"$FT" --progress sweep -s 0.2 -f binary >/dev/null --quiet 2>"$tmp/q"
check "--quiet: no progress, even after --progress" test ! -s "$tmp/q"
"$FT" sweep -s 0.2 -f binary >/dev/null 2>"$tmp/e"
check "stderr not a terminal: nothing" test ! -s "$tmp/e"
"$FT" sweep -s 0.2 -f binary >/dev/null --progress 2>"$tmp/e"
check "--progress: shown even when stderr is a file" grep -q 'rows/s' "$tmp/e"
"$FT" inverse --radii 0:3:0.01 >/dev/null --progress 2>"$tmp/e"
check "inverse shows its progress in radii" grep -q 'radii/s' "$tmp/e"
done_testing
