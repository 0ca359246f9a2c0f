# meson install into a DESTDIR of our own: the installed binary runs, and the
# man pages, presets and shell completions are where Debian's man, bash and
# zsh look for them.  Needs the build directory (BUILDDIR, default the
# binary's directory) and meson (MESON); skipped without them, as under
# scripts/valgrind.
. "$(dirname "$0")/lib.sh"
BUILD=${BUILDDIR:-$(dirname "$FT")}
MESON=${MESON:-meson}
if [ ! -f "$BUILD/meson-info/intro-buildoptions.json" ] || ! command -v "$MESON" >/dev/null 2>&1 ||
	! command -v python3 >/dev/null 2>&1; then
	echo "1..0 # SKIP no meson build directory with $FT (or no meson, python3)"
	exit 0
fi

# the directories meson was configured with, absolute
eval "$(python3 - "$BUILD/meson-info/intro-buildoptions.json" <<'EOF'
import json, os, shlex, sys
o = {x['name']: x['value'] for x in json.load(open(sys.argv[1]))}
for k in ('prefix', 'bindir', 'datadir', 'mandir'):
    print(k + '=' + shlex.quote(os.path.join(o['prefix'], o[k])))
EOF
)"
dest=$tmp/dest

# an install is a copy: --no-rebuild, since meson test has built everything
if "$MESON" install --no-rebuild --quiet --destdir "$dest" -C "$BUILD" >"$tmp/log" 2>&1; then
	ok "meson install --destdir"
else
	not_ok "meson install --destdir" "$tmp/log"
	done_testing
	exit
fi
# nothing outside DESTDIR: every file the install log names is under it
outside=$(grep -v -e '^#' -e "^$dest\$" -e "^$dest/" "$BUILD/meson-logs/install-log.txt" | head -3)
check "every installed file is under DESTDIR${outside:+ (not: $outside)}" test -z "$outside"

# the binary: the same output as the build's, run away from the source tree
ft=$dest$bindir/ftanalyze
check "the binary is installed executable in bindir ($bindir)" test -x "$ft"
(cd "$tmp" && "$ft" measure --no-header -p 0 60 120) >"$tmp/inst" 2>&1
"$FT" measure --no-header -p 0 60 120 >"$tmp/built" 2>&1
check "the installed binary's measure is the build's" cmp "$tmp/built" "$tmp/inst"
# the isotropic configuration (tests/unit/test_measure.c): km = sqrt(3/2), kfm = sqrt(1/2)
check "the installed binary gives km = sqrt(3/2), kfm = sqrt(1/2) at (0, 60, 120)" awk '
	function near(a, b) { return a - b < 1e-9 && b - a < 1e-9 }
	{ exit !(near($4, sqrt(1.5)) && near($6, sqrt(0.5))) }' "$tmp/inst"
(cd "$tmp" && "$ft" sweep --step 45 -m km,kfm) >"$tmp/inst" 2>&1
"$FT" sweep --step 45 -m km,kfm >"$tmp/built" 2>&1
check "the installed binary's sweep is the build's" cmp "$tmp/built" "$tmp/inst"
check "the sweep has 9 x 9 rows (-180:180 by 45)" test "$(grep -c '^[-0-9]' "$tmp/inst")" -eq 81

# the man pages: every one of man/, in its section, rendering with no warning
for page in "$SRC"/man/*.[1-9]; do
	name=$(basename "$page") sec=${page##*.}
	inst=$dest$mandir/man$sec/$name
	if [ ! -f "$inst" ]; then
		not_ok "man page $name installed in $mandir/man$sec"
		continue
	fi
	ok "man page $name installed in $mandir/man$sec"
	if command -v man >/dev/null 2>&1; then
		MANPAGER=cat MANWIDTH=80 man --warnings -l -Tutf8 "$inst" >"$tmp/man" 2>"$tmp/manerr"
		rc=$?
		check "man -l $name renders with no warning" sh -c '[ $0 -eq 0 ] && [ -s "$1" ] && [ ! -s "$2" ]' \
			$rc "$tmp/man" "$tmp/manerr"
		[ -s "$tmp/manerr" ] && sed 's/^/# /' "$tmp/manerr"
	else
		ok "man -l $name # SKIP man is not installed"
	fi
	check "installed $name is man/$name (which cli-docs lints)" cmp "$page" "$inst"
done
if command -v man >/dev/null 2>&1; then
	check "man -M finds ftanalyze(1) and ftanalyze-robot(5) in the installed tree" sh -c \
		'man -M "$0" -w ftanalyze && man -M "$0" -w 5 ftanalyze-robot' "$dest$mandir"
fi

# the presets: each of data/robots/, and the same robot as the compiled-in preset
for robot in "$SRC"/data/robots/*.robot; do
	name=$(basename "$robot" .robot)
	inst=$dest$datadir/ftanalyze/robots/$name.robot
	check "preset $name installed in $datadir/ftanalyze/robots" cmp "$robot" "$inst"
	"$ft" --robot "$inst" robot >"$tmp/a" 2>&1
	"$ft" --preset "$name" robot >"$tmp/b" 2>&1
	check "the installed $name.robot is the robot of --preset $name" cmp "$tmp/a" "$tmp/b"
done

# plot, where the build has it: its gnuplot style and scripts found from the
# installed tree (beside the binary, under DESTDIR), not the source tree
if "$FT" help plot >/dev/null 2>&1; then
	if command -v gnuplot >/dev/null 2>&1; then
		(cd "$tmp" && "$ft" sweep --step 30 -m km -o "$tmp/plot.dat" &&
			env -u FTANALYZE_DATADIR "$ft" plot -o "$tmp/plot.png" "$tmp/plot.dat") >"$tmp/log" 2>&1
		rc=$?
		check "the installed plot finds its data in the DESTDIR install" sh -c \
			'[ $0 -eq 0 ] && [ -s "$1" ] && ! grep -q "data directory" "$2"' $rc "$tmp/plot.png" "$tmp/log"
		[ $rc -ne 0 ] && sed 's/^/# /' "$tmp/log"
	else
		ok "the installed plot finds its data # SKIP gnuplot is not installed"
	fi
fi

# the completions: bash's in bash-completion's directory (under the prefix),
# zsh's in Debian's vendor-completions
bashc=$dest$datadir/bash-completion/completions/ftanalyze
zshc=$dest$datadir/zsh/vendor-completions/_ftanalyze
check "bash completion installed in $datadir/bash-completion/completions" test -f "$bashc"
check "bash -n parses the bash completion" bash -n "$bashc"
check "zsh completion installed in $datadir/zsh/vendor-completions" test -f "$zshc"
if command -v zsh >/dev/null 2>&1; then
	check "zsh -n parses the zsh completion" zsh -n "$zshc"
else
	ok "zsh -n # SKIP zsh is not installed"
fi

# What the completions offer, against the help texts read here: the commands,
# each command's options (the option lines of 'help CMD') with the robot options.
"$FT" help | awk '/^Commands:/ { on = 1; next } on && !NF { exit } on { print $1 }' >"$tmp/cmds"
options() {   # options [CMD]: the long options of the option lines of 'ftanalyze help CMD'
	"$FT" help "$@" | sed -n 's/^  \(-[A-Za-z0-9], \|    \)\{0,1\}\(--[a-z][a-z0-9-]*\).*/\2/p'
}
options | grep -v -e '^--help$' -e '^--version$' >"$tmp/robotopts"
missing=
for c in $(cat "$tmp/cmds"); do
	for o in $(options "$c"); do
		grep -q -- "'$o[=[]" "$zshc" || missing="$missing $c:$o"
	done
done
check "the zsh completion has every option of every command${missing:+ (missing:$missing)}" test -z "$missing"

comp=/usr/share/bash-completion/bash_completion
if [ ! -f "$comp" ]; then
	ok "bash completions offered # SKIP bash-completion is not installed"
	done_testing
	exit
fi
# every query in one bash: each line of $tmp/q a command line to complete at
# its end, split into words as readline does (blanks, and = as a word)
mkdir "$tmp/cwd" && : >"$tmp/cwd/arm.robot" && : >"$tmp/cwd/part1"
for c in $(cat "$tmp/cmds"); do echo "ftanalyze $c --"; done >"$tmp/q"
cat >>"$tmp/q" <<'EOF'
ftanalyze 
ftanalyze --preset 
ftanalyze --robot a
ftanalyze sweep --measures kfm,d
ftanalyze sweep --measures=k
ftanalyze sweep --format 
ftanalyze measure -f 
ftanalyze regions --measure 
ftanalyze design --merge part1 p
ftanalyze help 
ftanalyze --preset paper measure --lengths 1,1,1 -
ftanalyze plot -f 
ftanalyze plot --size 640x480 p
ftanalyze failure --failure-mode 
ftanalyze survival --failure-mode=f
ftanalyze failure --trace p
EOF
(cd "$tmp/cwd" && bash --norc --noprofile -c '
	. "$1"; . "$2"
	while IFS= read -r line; do
		COMP_WORDS=() w=
		for ((j = 0; j < ${#line}; j++)); do
			ch=${line:j:1}
			case $ch in
			" ") [[ -n $w ]] && COMP_WORDS+=("$w"); w= ;;
			=) [[ -n $w ]] && COMP_WORDS+=("$w"); COMP_WORDS+=("="); w= ;;
			*) w+=$ch ;;
			esac
		done
		COMP_WORDS+=("$w")
		COMP_CWORD=$((${#COMP_WORDS[@]} - 1)) COMP_LINE=$line COMP_POINT=${#line}
		COMPREPLY=()
		_ftanalyze ftanalyze "${COMP_WORDS[COMP_CWORD]}" "${COMP_WORDS[COMP_CWORD - 1]}"
		printf "%s\n" "${COMPREPLY[@]}" | sort | tr "\n" " "; echo
	done' _ "$comp" "$bashc" <"$tmp/q" >"$tmp/a" 2>"$tmp/err")
check "bash runs the completion with no error" test ! -s "$tmp/err"
[ -s "$tmp/err" ] && sed 's/^/# /' "$tmp/err"

n=0
answer() {   # answer N: what the bash completion offered for query N
	sed -n "${1}p" "$tmp/a"
}
words() { printf '%s\n' "$@" | sort | tr '\n' ' '; }
for c in $(cat "$tmp/cmds"); do
	n=$((n + 1))
	# the robot options where the usage line takes them (not plot's)
	robot=
	"$FT" help "$c" | head -1 | grep -q '\[ROBOT OPTIONS\]' && robot=$(cat "$tmp/robotopts")
	want=$(words $(options "$c") $robot)
	check "bash completes the options of $c as its help lists them" test "$(answer $n)" = "$want"
done
presets=$(for r in "$SRC"/data/robots/*.robot; do basename "$r" .robot; done)
measures=$("$FT" help measure | awk '/--measures/ { on = 1; next } on && /^  +-/ { exit }
	on && /^                    +[a-z]+  / { print $1 }')
for want in \
	"$(words $(cat "$tmp/cmds") help):the commands" \
	"$(words $presets):--preset: the presets of data/robots/" \
	"arm.robot :--robot: files" \
	"$(words $(printf '%s\n' $measures | sed -n 's/^d/kfm,d/p')):--measures kfm,d: the measures starting with d, after kfm," \
	"$(words $(printf '%s\n' $measures | grep '^k')):--measures=k: the measures starting with k" \
	"binary csv text :sweep --format: text, csv and binary" \
	"csv text :measure -f: text and csv" \
	"dfm kdet kfm :regions --measure: the measures of its help" \
	"part1 :design --merge: files after the first" \
	"$(words $(cat "$tmp/cmds")):help: the commands" \
	"$(words $(options measure) $(cat "$tmp/robotopts")):measure's options after robot options and their arguments" \
	"pdf png svg :plot -f: png, pdf and svg" \
	"part1 :plot's input: files, after an option and its argument" \
	"free locked :--failure-mode: locked and free" \
	"free :--failure-mode=f: free" \
	"part1 :failure --trace: files"; do
	n=$((n + 1))
	desc=${want#*:} want=${want%%:*}
	check "bash completes $desc" test "$(answer $n)" = "$want"
done

done_testing
