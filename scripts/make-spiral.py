#!/usr/bin/env python3
"""The test trajectory of Fig. 8 of Lewis & Maciejewski (1994), whose drawing
is lost, reconstructed from the clues of section VI: a family of paths, the
statements of section VI that each one meets, and a search over the family.

usage:
  make-spiral.py [write] [NAME=VALUE ...] > data/paths/spiral.path
      the path of the given parameters (default: the best the search found)
  make-spiral.py score [--ftanalyze FT] [NAME=VALUE ...]
      every checkable statement of section VI on that path, with its number
  make-spiral.py search [--shard K/N] [--ftanalyze FT] > shard-K.tsv
      the systematic search (two grids, then a coordinate search): shard K
      of N takes every Nth candidate of the first grid, so N shards can run
      in parallel
  make-spiral.py merge shard-*.tsv
      the best candidate over the shards' results, as NAME=VALUE arguments

The family.  The speed and every time are fixed by the clues; what the paper
does not give are the parameters below (angles in degrees):
  R0      the start radius (near the reach of 3 m)
  SHRINK  chord 1 ends at SHRINK R0; with R0 it fixes the speed (chord 1
          takes 20 s)
  PHI0    the start's polar angle, turning the whole first part
  ALPHA   the chords of t = 0-20, 20-40, 40-55 start ALPHA inward of pure
          phi motion (45: equal r-dot and r phi-dot, the paper's words)
  BEND    t = 55-75 is two legs of 20 s together ending at x = [0, 1]; the
          first leaves at 45 + BEND degrees inward
  RP      after t = 75, a polygon of 12 chords around the base, 20 s long;
  KLO KHI its corners number KLO to KHI (from 1) lie at r = RP, the others
          at r = 1 but the last (by number, not angle: the length is then
          continuous in the corners' spacing, which it solves for)
  R95     the last, at t = 95, at r = R95; from it straight in to r = 0.1
The verdicts' thresholds, a reading of the paper's words: a U is both ends
of the segment 1.2 times its lowest |theta-dot| or more; no jump at a corner
is a relative change of |theta-dot| below 0.2 for both inverses, a
pronounced one above 0.3 for both; the first half similar is a mean ratio
within 0.8-1.25.
The start configuration is the kfm inverse's at the start point (what simulate
and failure take from an inverse table), the natural reading of the paper.
"""
import math
import os
import signal
import subprocess
import sys
import tempfile

# the best path of the search (see 'search' and the README)
BEST = dict(R0=2.9, SHRINK=0.96, PHI0=270.0, ALPHA=45.0, BEND=45.0, RP=1.25, KLO=11.0, KHI=11.0, R95=0.7)
GRID_A = dict(PHI0=list(range(0, 360, 15)), SHRINK=[0.92, 0.95, 0.98], ALPHA=[45],
              BEND=[-45, -30, -15, 0, 15, 30, 45])
GRID_B = dict(RP=[1.15, 1.25, 1.35], KLO=[10, 11], KHI=[11], R95=[0.7, 1.0, 1.3])
TOP = 4
STEPS = dict(SHRINK=0.01, PHI0=5, BEND=5, RP=0.05, R95=0.05)


def polar(p):
    return math.hypot(*p), math.atan2(p[1], p[0])


def chord(p, length, alpha):
    """From p, alpha inward of counter-clockwise tangential motion."""
    r, a = polar(p)
    er = (math.cos(a), math.sin(a))
    et = (-er[1], er[0])
    c, s = math.cos(math.radians(alpha)), math.sin(math.radians(alpha))
    u = (c * et[0] - s * er[0], c * et[1] - s * er[1])
    return (p[0] + length * u[0], p[1] + length * u[1]), u


def bisect(f, lo, hi, n=200):
    """The root of an increasing f between lo and hi."""
    for _ in range(n):
        mid = (lo + hi) / 2
        if f(mid) < 0:
            lo = mid
        else:
            hi = mid
    return (lo + hi) / 2


def build(P):
    """The path's speed and waypoints (the corners) for the parameters P."""
    R0, alpha = P["R0"], P["ALPHA"]
    phi0 = math.radians(P["PHI0"])
    # chord 1 from R0 at alpha inward to SHRINK R0, in 20 s: its length from
    # the closest approach d = R0 cos(alpha) and the law of the chord
    d = R0 * math.cos(math.radians(alpha))
    r1 = P["SHRINK"] * R0
    v = (R0 * math.sin(math.radians(alpha)) + math.sqrt(r1 * r1 - d * d)) / 20
    pts = [(R0 * math.cos(phi0), R0 * math.sin(phi0))]
    for T in (20, 20, 15):
        q, _ = chord(pts[-1], v * T, alpha)
        pts.append(q)
    p3, target = pts[-1], (0.0, 1.0)
    _, u = chord(p3, 1, 45 + P["BEND"])
    budget = 20 * v
    if math.dist(p3, target) >= budget:
        raise ValueError("t = 55 is more than 20 s from x = [0, 1]")
    a = bisect(lambda a: a + math.dist((p3[0] + a * u[0], p3[1] + a * u[1]), target) - budget, 0, budget)
    pts.append((p3[0] + a * u[0], p3[1] + a * u[1]))
    pts.append(target)

    # t = 75-95: 12 chords from (0, 1) counter-clockwise, 20 s long; the
    # corner angles 90 + k delta, delta such that the length is 20 v
    def corners(delta):
        out = []
        for k in range(1, 13):
            ang = 90 + k * delta
            rho = P["RP"] if P["KLO"] <= k <= P["KHI"] and k < 12 else 1.0
            rho = P["R95"] if k == 12 else rho
            out.append((rho * math.cos(math.radians(ang)), rho * math.sin(math.radians(ang))))
        return out

    def excess(delta):
        q, s = target, 0.0
        for c in corners(delta):
            s += math.dist(q, c)
            q = c
        return s - budget
    delta = bisect(excess, 1e-6, 30)
    pts += corners(delta)
    # t = 95 on: straight in toward the base, pure r motion, to r = 0.1
    e = pts[-1]
    pts.append((0.1 * e[0] / P["R95"], 0.1 * e[1] / P["R95"]))
    return v, pts


def times(v, pts):
    t = [0.0]
    for i in range(1, len(pts)):
        t.append(t[-1] + math.dist(pts[i], pts[i - 1]) / v)
    return t


def params(args):
    P = dict(BEST)
    for a in args:
        k, _, x = a.partition("=")
        if k not in P:
            sys.exit(f"make-spiral.py: unknown parameter '{k}' ({', '.join(P)})")
        P[k] = float(x)
    return P


def fmt(P):
    return " ".join(f"{k}={P[k]:g}" for k in BEST)


def write(P, out=sys.stdout, comments=True):
    v, pts = build(P)
    t = times(v, pts)
    if comments:
        print(HEADER.format(params=fmt(P)), file=out, end="")
    print(f"speed {v!r}", file=out)
    for ti, p in zip(t, pts):
        print(f"point {p[0]!r} {p[1]!r}    # t = {ti:.6f}, r = {math.hypot(*p):.4f}", file=out)


# ---------------------------------------------------------------- scoring

def run(ft, args):
    r = subprocess.run(["nice", "-n", "10", ft, "--preset", "paper"] + args, capture_output=True, text=True)
    return r.returncode, r.stdout, r.stderr


def rows(text):
    return [[float(x) if i != 1 else int(x) for i, x in enumerate(l.split()[:13])]
            for l in text.splitlines() if l and not l.startswith("#")]


def at(R, t):
    """The rows at time t (two at a corner: incoming, outgoing)."""
    return [r for r in R if abs(r[0] - t) < 1e-9]


def u_shape(R, seg):
    """(ok, number): the segment's |theta-dot| higher at both ends than at its
    lowest, inside; the number is the smaller end over the lowest."""
    s = [r for r in R if r[1] == seg]
    q = [r[9] for r in s]
    i = min(range(len(q)), key=q.__getitem__)
    ratio = min(q[0], q[-1]) / q[i]
    return 0 < i < len(q) - 1 and ratio > 1.2, ratio


def jump(R, t):
    """The relative jump of |theta-dot| at the corner at t."""
    a = at(R, t)
    return abs(a[1][9] - a[0][9]) / max(a[0][9], a[1][9])


def statements(ft, table, path, dt=0.5):
    """Each checkable statement of section VI: (name, ok, number)."""
    rc1, sp, e1 = run(ft, ["simulate", "--path", path, "--table", table, "--dt", str(dt), "-P", "12"])
    rc2, si, e2 = run(ft, ["simulate", "--path", path, "--table", table, "--method", "inverse", "--dt", str(dt), "-P", "12"])
    if rc1 or rc2:
        raise RuntimeError((e1 + e2).strip())
    P, I = rows(sp), rows(si)
    S = []
    for seg, span in ((1, "0-20"), (2, "20-40"), (3, "40-55")):
        okp, np_ = u_shape(P, seg)
        oki, ni = u_shape(I, seg)
        S.append((f"U {span}", okp and oki, min(np_, ni)))
    for t in (20, 40):
        j = max(jump(P, t), jump(I, t))
        S.append((f"no jump at {t}", j < 0.2, j))
    j = min(jump(P, 95), jump(I, 95))
    S.append(("jump at 95", j > 0.3, j))
    # mean |theta-dot| ratios over the rows, as the main job takes them
    def ratio(lo, hi):
        a = sum(p[9] for p, i in zip(P, I) if lo <= p[0] < hi)
        b = sum(i[9] for p, i in zip(P, I) if lo <= p[0] < hi)
        return b / a
    r1, r2 = ratio(0, 47.5), ratio(47.5, 1e9)
    S.append(("first half similar", 0.8 < r1 < 1.25, r1))
    S.append(("second half lower", r2 < 1, r2))
    i75 = at(I, 75)[0]
    S.append(("kfm optimum at (0, 1)", abs(i75[2]) < 1e-9 and abs(i75[3] - 1) < 1e-9
              and abs(i75[7] - 60) < 1e-6 and abs(i75[8] - 120) < 1e-6, i75[8]))
    rc3, fo, e3 = run(ft, ["failure", "--path", path, "--table", table, "--at", "75", "-P", "12"])
    if rc3:
        raise RuntimeError(e3.strip())
    F = {}
    t3 = None
    for l in fo.splitlines():
        w = l.split()
        if l.startswith("# pinv at t = 75"):
            t3 = float(w[10])
        elif w and not l.startswith("#"):
            F[w[0], w[1]] = (w[7], float(w[8]), w[9])
    S.append(("pinv folded", abs(t3) > 150, abs(t3)))
    done = lambda k: F[k][2] == "completes"
    # the paper's reason: part of the rest outside the pinv arm's circle
    S.append(("joint 1: only the kfm inverse completes", done(("inverse", "1")) and not done(("pinv", "1"))
              and F["pinv", "1"][1] > 0, F["pinv", "1"][1]))
    S.append(("joint 2: neither, the kfm inverse's segment longer",
              not done(("pinv", "2")) and not done(("inverse", "2")) and F["inverse", "2"][1] > F["pinv", "2"][1]
              and float(F["pinv", "2"][0]) > 95,
              F["inverse", "2"][1] - F["pinv", "2"][1]))
    lost = F["pinv", "3"][0]
    S.append(("joint 3: only the kfm inverse completes, pinv at once",
              done(("inverse", "3")) and not done(("pinv", "3")) and lost != "-" and float(lost) - 75 < 0.5,
              float(lost) - 75 if lost != "-" else 99))
    return S


def score(S):
    """Statements met, then a margin: |theta3| near 180 and the second-half
    ratio low are what the search has to find."""
    d = dict((n, x) for n, _, x in S)
    return sum(ok for _, ok, _ in S), d["pinv folded"] / 180 - d["second half lower"]


def evaluate(ft, table, P, tmp):
    path = os.path.join(tmp, "c.path")
    with open(path, "w") as f:
        write(P, f, comments=False)
    return statements(ft, table, path)


def folded(ft, table, P, tmp):
    """Stage 1's cheap score: the pseudoinverse's |theta3| at t = 75, from
    a coarse simulate of the path (the failure's configuration to 1e-3)."""
    path = os.path.join(tmp, "c.path")
    with open(path, "w") as f:
        write(P, f, comments=False)
    rc, out, err = run(ft, ["simulate", "--path", path, "--table", table, "--dt", "1", "-P", "12"])
    if rc:
        raise RuntimeError(err.strip())
    r = at(rows(out), 75)[0]
    wrap = lambda a: (a + 180) % 360 - 180
    # joint 2 locked leaves the pseudoinverse the annulus |c - 1| to c + 1,
    # c = 2 |cos(theta2 / 2)|: inside the kfm inverse's (0.732) and holding
    # the corners out at r = RP wants 60 < |theta2| < 160
    return abs(wrap(r[8])), 60 < abs(wrap(r[7])) < 160


def rmin75(P):
    """The path's smallest radius before t = 75."""
    _, pts = build(P)
    m = math.inf
    for a, b in zip(pts[:5], pts[1:6]):
        dx, dy = b[0] - a[0], b[1] - a[1]
        u = max(0.0, min(1.0, -(a[0] * dx + a[1] * dy) / (dx * dx + dy * dy)))
        m = min(m, math.hypot(a[0] + u * dx, a[1] + u * dy))
    return m


def candidates(grid, base):
    keys = list(grid)
    def rec(i, P):
        if i == len(keys):
            yield dict(P)
            return
        for x in grid[keys[i]]:
            P[keys[i]] = x
            yield from rec(i + 1, P)
    yield from rec(0, dict(base))


def main(argv):
    ft = "build/ftanalyze"
    shard = (1, 1)
    args = []
    it = iter(argv)
    for a in it:
        if a == "--ftanalyze":
            ft = next(it)
        elif a == "--shard":
            k, n = next(it).split("/")
            shard = (int(k), int(n))
        else:
            args.append(a)
    cmd = args.pop(0) if args and "=" not in args[0] else "write"
    if cmd == "write":
        write(params(args))
        return
    if cmd == "merge":
        best = None
        for fn in args:
            for l in open(fn):
                if l.startswith("#") or not l.strip():
                    continue
                w = l.split("\t")
                key = (int(w[0]), float(w[1]))
                if best is None or key > best[0]:
                    best = (key, w[2].strip())
        print(best[1])
        return
    with tempfile.TemporaryDirectory(prefix="make-spiral.") as tmp:
        table = os.path.join(tmp, "kfm.inv")
        subprocess.run(["nice", "-n", "10", ft, "--preset", "paper", "inverse", "--radii", "0:3:0.01", "-o", table], check=True)
        if cmd == "score":
            for n, ok, x in evaluate(ft, table, params(args), tmp):
                print(f"{'yes' if ok else 'NO ':3}  {x:10.4f}  {n}")
            return
        if cmd != "search":
            sys.exit(f"make-spiral.py: unknown command '{cmd}'")
        search(ft, table, tmp, shard, params(args))


def search(ft, table, tmp, shard, base):
    """Stage 1: the grid GRID_A over the first part (the start, the chords'
    angle, the t = 55-75 legs), which alone sets the pseudoinverse's
    configuration at t = 75, scored by its |theta3| there (folded: 180),
    those with 60 < |theta2| < 160 first (see folded()).
    Stage 2: every statement, on the grid GRID_B over the polygon after
    t = 75, from each of the shard's TOP best of stage 1.  Stage 3: one pass
    of a coordinate search (STEPS) from the shard's best.  Each shard takes
    every Nth candidate of stage 1 (merge the shards' stage-2 lines)."""
    k, n = shard
    print(f"# make-spiral.py search, shard {k}/{n}: statements met, margin, parameters, verdicts")
    stage1 = []
    for i, P in enumerate(candidates(GRID_A, base)):
        if i % n != k - 1:
            continue
        try:
            t3, ok2 = folded(ft, table, P, tmp)
        except (ValueError, RuntimeError, IndexError) as e:
            print(f"# stage 1 {fmt(P)}: {e}", flush=True)
            continue
        print(f"# stage 1 |theta3(75)| = {t3:.4f} theta2 in range {ok2:d}  {fmt(P)}", flush=True)
        stage1.append(((ok2, t3), P))
    # the evidence on "pinv folded": the paths that stay at r >= 1 before
    # t = 75 (an inward spiral) against those that dip inside r = 1
    for inside in (False, True):
        t3s = [t3 for (ok2, t3), P in stage1 if (rmin75(P) < 1 - 1e-9) == inside]
        if t3s:
            print(f"# stage 1: {len(t3s)} paths {'dipping inside' if inside else 'staying at or outside'} r = 1 "
                  f"before t = 75: the largest |theta3(75)| of the pseudoinverse {max(t3s):.4f}", flush=True)
    def scored(P):
        try:
            S = evaluate(ft, table, P, tmp)
        except (ValueError, RuntimeError, KeyError, IndexError, ZeroDivisionError) as e:
            print(f"# {fmt(P)}: {e}", flush=True)
            return None
        s = score(S)
        print(f"{s[0]}\t{s[1]:.6f}\t{fmt(P)}\t" + " ".join("1" if ok else "0" for _, ok, _ in S), flush=True)
        return s

    best = None
    for t3, B in sorted(stage1, key=lambda e: e[0], reverse=True)[:TOP]:
        for P in candidates(GRID_B, B):
            s = scored(P)
            if s and (best is None or s > best[0]):
                best = (s, P)
    # stage 3: one pass of a coordinate search from the shard's best, a step
    # either way along each parameter, kept where it scores higher
    if best is None:
        return
    for key, step in STEPS.items():
        for sign in (1, -1):
            P = dict(best[1])
            P[key] = round(P[key] + sign * step, 10)
            s = scored(P)
            if s and s > best[0]:
                best = (s, P)


HEADER = """\
# The test trajectory of Fig. 8 of Lewis & Maciejewski (1994), reconstructed:
# the figure is lost.  Written by scripts/make-spiral.py, the best path of its
# family for the statements of section VI, found by 'make-spiral.py search'
# (a grid of 504 starts and first parts, then 18 polygons after t = 75 on each
# of the 4 whose pseudoinverse ends most folded, then a pass of a coordinate
# search; some 20 s of CPU):
#   {params}
# It meets 12 of the 13 statements the search scores (the README lists them),
# all but the kfm inverse's lower |theta-dot| in the second half (ratio 1.11
# here, 1.07 at best over the family: the README says why it cannot be low).
# Format: ftanalyze(1), PATH FILES.
#
# - constant end-effector speed (the 'speed' line), corners where the direction
#   jumps (each 'point' after the first and before the last);
# - it starts at r = 2.9 near the reach of 3 m and ends at r = 0.1, over every
#   polar angle, with phi-dot to r-dot ratios from pure phi to pure r motion;
# - t = 0-20, 20-40 and 40-55: three straight chords that start at 45 degrees
#   inward (equal r-dot and r phi-dot) near the boundary and turn toward pure
#   phi-dot at their closest approach to the base, the U-shaped segments; the
#   corners at t = 20 and t = 40 join chords that end and start with about the
#   same ratio of r-dot to phi-dot;
# - t = 55-75: two legs to x = [0, 1], the second straight out from the base
#   (through it: the pseudoinverse arrives with link 3 folded onto link 2, as
#   in the paper, only on the paths of the family that pass inside r = 1
#   here; on those that stay outside its |theta3| at t = 75 is 84 degrees at
#   most); at t = 75 the kfm inverse gives the globally optimal configuration;
# - t = 75-95: twelve chords around the base, mostly phi motion, at r = 1 but
#   corner 11 at r = RP, outside the pseudoinverse's circle of radius 2 about
#   its link 1 tip (0, 1) and inside the kfm inverse's about (cos 30, sin 30);
#   at t = 95 (r = R95) a corner to a straight line in toward the base.
# The times follow from the lengths and the speed: chord 1 is chosen to take
# exactly 20 s, which fixes the speed.
"""

if __name__ == "__main__":
    # a TERM or HUP unwinds like an interrupt, so the scoring's temporary
    # directory is removed then too
    def _exit(signum, frame):
        raise SystemExit(128 + signum)
    signal.signal(signal.SIGTERM, _exit)
    signal.signal(signal.SIGHUP, _exit)
    main(sys.argv[1:])
