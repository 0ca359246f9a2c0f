# The binary format as ftanalyze(1) describes it: the man page's numpy
# example (between its 'numpy example' comments), run as it is on small
# sweeps, reads what the text output of the same sweep prints.
. "$(dirname "$0")/lib.sh"
PY=
for p in /usr/bin/python3 python3; do
	if command -v "$p" >/dev/null 2>&1 && "$p" -c 'import numpy' 2>/dev/null; then PY=$p; break; fi
done
[ -n "$PY" ] || { echo "1..0 # SKIP no python3 with numpy (Debian: python3-numpy)"; exit 0; }

# the example: the lines of its .Bd -literal, roff's escapes undone
awk '/^\.\\" numpy example: begin/ { on = 1; next } /^\.\\" numpy example: end/ { on = 0 }
	on && !/^\.(Bd|Ed)/ { gsub(/\\e/, "\\"); gsub(/\\&/, ""); print }' "$SRC/man/ftanalyze.1" >"$tmp/example.py"
check "the man page has the numpy example" grep -q '^def read_sweep(path):' "$tmp/example.py"

# compare.py NAME...: for each sweep NAME, read_sweep($tmp/NAME.bin) against
# the text rows of $tmp/NAME.txt (its grid N1 x N2 in $tmp/NAME.grid), every
# number exactly (-P 17), nan for nan and for a worst subset '-'; a line
# 'ok NAME SHAPE NANS' or 'not ok NAME WHY' each (one python for all:
# numpy takes a while to import)
cat "$tmp/example.py" - >"$tmp/compare.py" <<'PY'

import math
import sys


def compare(name):
    a, names = read_sweep(name + '.bin')
    with open(name + '.txt') as f:
        lines = f.read().split('\n')
    with open(name + '.grid') as f:
        n1, n2 = map(int, f.read().split())
    header = [l for l in lines if l.startswith('#')][-1][1:].split()
    rows = [l.split() for l in lines if l.strip() and not l.startswith('#')]
    assert names == header, (names, header)
    assert a.shape == (n1, n2, len(header)), a.shape
    assert len(rows) == n1 * n2, len(rows)

    def number(col, t):
        # a worst subset '2+3' is the index of column kfm_2_3 among kfm's subsets
        if t in ('-', 'nan'):
            return math.nan
        if not col.endswith('_worst'):
            return float(t)
        m = col[:-len('_worst')]
        subsets = [h for h in header if h.startswith(m + '_') and h != col]
        return subsets.index(m + '_' + t.replace('+', '_')) + 1.0

    for r, row in enumerate(rows):
        for c, t in enumerate(row):
            v, want = a[r // n2, r % n2, c], number(header[c], t)
            assert v == want or (math.isnan(v) and math.isnan(want)), (r, c, v, t)
    return '%s %d' % (str(a.shape).replace(' ', ''), sum(math.isnan(x) for x in a.ravel()))


for name in sys.argv[1:]:
    try:
        print('ok', name, compare(name))
    except Exception as e:
        print('not ok', name, repr(e).replace('\n', ' '))
PY

# sweep NAME N1 N2 SWEEP-ARGS...: the sweep as binary and as text
names=
sweep() {
	name=$1; echo "$2 $3" >"$tmp/$1.grid"; shift 3
	"$FT" "$@" -f binary -o "$tmp/$name.bin" && "$FT" "$@" -P 17 >"$tmp/$name.txt" || echo "not ok $name: sweep failed" >>"$tmp/failed"
	names="$names $name"
}
sweep plain 5 7 sweep -m km,kfm -n 5,7
# joint limits: NaN measures and worst subsets outside them; k = 2 on 4 links
sweep limits 3 4 --limits -,-90:90,- sweep -m km,kfm -p -e -n 3,4
sweep k2 4 3 --lengths 1,1,1,1 --masses 1,1,1,1 sweep -k 2 -p -m kfm,kdet -a 2,4 -n 4,3
# many columns: a header beyond 4096 bytes (32 links, 2 locked, per-failure)
L=$(printf '1,%.0s' $(seq 31))1
sweep long 2 2 --lengths "$L" --masses "$L" sweep -k 2 -p -m kfm -n 2
(cd "$tmp" && "$PY" compare.py $names) >"$tmp/results" 2>&1
for name in $names; do
	if grep -q "^ok $name " "$tmp/results"; then
		ok "numpy example, $name: $(sed -n "s/^ok $name //p" "$tmp/results") (shape, NaNs) as the text output"
	else
		not_ok "numpy example, $name: as the text output" "$tmp/results" "$tmp/failed"
	fi
done
check "... the long one's header 8192 bytes" grep -aq '^# layout: binary: .* after a header of 8192 bytes$' "$tmp/long.bin"

done_testing
