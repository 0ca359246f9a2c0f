# Sourced by the CLI tests: TAP output and assertions, in POSIX sh.
#   FTANALYZE  the binary under test      SRCDIR  the source tree
FT=${FTANALYZE:?FTANALYZE must name the binary}
SRC=${SRCDIR:?SRCDIR must name the source tree}
GOLDEN=$SRC/tests/cli/golden
tmp=$(mktemp -d) || exit 1
trap 'rm -rf "$tmp"' EXIT
# a test interrupted still cleans up: the EXIT trap runs on these too
trap 'exit 129' HUP
trap 'exit 130' INT
trap 'exit 143' TERM
ntest=0
nfail=0

ok() { ntest=$((ntest + 1)); echo "ok $ntest - $1"; }
not_ok() {
	ntest=$((ntest + 1)); nfail=$((nfail + 1))
	echo "not ok $ntest - $1"
	shift
	for f in "$@"; do [ -f "$f" ] && sed 's/^/# /' "$f"; done
}

# Version-independent output: the version in headers becomes VERSION.
normalize() { sed 's/^# ftanalyze [0-9][0-9.]* /# ftanalyze VERSION /' "$1"; }

# golden NAME DESC CMD...: stdout of CMD (stdin: $tmp/in if present) equals
# tests/cli/golden/NAME, stderr is empty and the exit status 0.
golden() {
	name=$1 desc=$2; shift 2
	if [ -f "$tmp/in" ]; then "$@" <"$tmp/in" >"$tmp/out" 2>"$tmp/err"; else "$@" </dev/null >"$tmp/out" 2>"$tmp/err"; fi
	rc=$?
	normalize "$tmp/out" >"$tmp/norm"
	if [ $rc -eq 0 ] && [ ! -s "$tmp/err" ] && diff -u "$GOLDEN/$name" "$tmp/norm" >"$tmp/diff"; then
		ok "$desc"
	else
		echo "exit status $rc" >"$tmp/rc"
		not_ok "$desc" "$tmp/rc" "$tmp/err" "$tmp/diff"
	fi
}

# fails CODE 'MESSAGE' DESC CMD...: CMD exits with CODE and prints exactly
# MESSAGE on stderr (stdin: $tmp/in if present, else empty).
fails() {
	code=$1 msg=$2 desc=$3; shift 3
	if [ -f "$tmp/in" ]; then "$@" <"$tmp/in" >"$tmp/out" 2>"$tmp/err"; else "$@" </dev/null >"$tmp/out" 2>"$tmp/err"; fi
	rc=$?
	printf '%s\n' "$msg" >"$tmp/want"
	if [ $rc -eq "$code" ] && diff -u "$tmp/want" "$tmp/err" >"$tmp/diff"; then
		ok "$desc"
	else
		echo "exit status $rc, expected $code" >"$tmp/rc"
		not_ok "$desc" "$tmp/rc" "$tmp/diff"
	fi
}

# input TEXT: the next commands read TEXT (printf format) on stdin.
input() { printf "$1" >"$tmp/in"; }
no_input() { rm -f "$tmp/in"; }

check() {   # check DESC COMMAND...: passes when COMMAND succeeds
	desc=$1; shift
	if "$@" >"$tmp/chk" 2>&1; then ok "$desc"; else not_ok "$desc" "$tmp/chk"; fi
}

done_testing() { echo "1..$ntest"; [ $nfail -eq 0 ]; }
