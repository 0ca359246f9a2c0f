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

# compare.py BIN TEXT N1 N2: read_sweep(BIN) against the text rows, every
# number exactly (-P 17), nan for nan and for a worst subset '-'
cat "$tmp/example.py" - >"$tmp/compare.py" <<'PY'

import math
import sys

a, names = read_sweep(sys.argv[1])
with open(sys.argv[2]) as f:
    lines = f.read().split('\n')
header = [l for l in lines if l.startswith('#')][-1][1:].split()
rows = [l.split() for l in lines if l.strip() and not l.startswith('#')]
n1, n2 = int(sys.argv[3]), int(sys.argv[4])
assert names == header, (names, header)
assert a.shape == (n1, n2, len(header)), a.shape
assert len(rows) == n1 * n2, len(rows)


def number(name, t):
    # a worst subset '2+3' is the index of column kfm_2_3 among kfm's subsets
    if t in ('-', 'nan'):
        return math.nan
    if not name.endswith('_worst'):
        return float(t)
    m = name[:-len('_worst')]
    subsets = [h for h in header if h.startswith(m + '_') and h != name]
    return subsets.index(m + '_' + t.replace('+', '_')) + 1.0


for r, row in enumerate(rows):
    for c, t in enumerate(row):
        v, want = a[r // n2, r % n2, c], number(header[c], t)
        assert v == want or (math.isnan(v) and math.isnan(want)), (r, c, v, t)
print(a.shape, int(sum(math.isnan(x) for x in a.ravel())))
PY

# run NAME N1 N2 SWEEP-ARGS...: the sweep as binary and as text
run() {
	name=$1 n1=$2 n2=$3; shift 3
	"$FT" "$@" -f binary -o "$tmp/$name.bin" && "$FT" "$@" -P 17 >"$tmp/$name.txt" &&
		"$PY" "$tmp/compare.py" "$tmp/$name.bin" "$tmp/$name.txt" "$n1" "$n2" >"$tmp/$name.out" 2>&1
	rc=$?
	if [ $rc -eq 0 ]; then ok "numpy example, $name: $(cat "$tmp/$name.out") (shape, NaNs) as the text output"
	else not_ok "numpy example, $name: the text output's numbers" "$tmp/$name.out"; fi
}
run plain 5 7 sweep -m km,kfm -n 5,7
# joint limits: NaN measures and worst subsets outside them; k = 2 on 4 links
run limits 3 4 --limits -,-90:90,- sweep -m km,kfm -p -e -n 3,4
run k2 4 3 --lengths 1,1,1,1 --masses 1,1,1,1 sweep -k 2 -p -m kfm,kdet -a 2,4 -n 4,3
# many columns: a header beyond 4096 bytes (32 links, 2 locked, per-failure)
L=$(printf '1,%.0s' $(seq 31))1
run long 2 2 --lengths "$L" --masses "$L" sweep -k 2 -p -m kfm -n 2
check "... whose header is 8192 bytes" grep -aq '^# layout: binary: .* after a header of 8192 bytes$' "$tmp/long.bin"

done_testing
