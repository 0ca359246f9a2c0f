#!/usr/bin/python3
"""The four measures of the paper's arm (km, dm, kfm, dfm) over a grid, in
vectorized numpy: what a researcher would otherwise write.  Prints the time
and, given an ftanalyze sweep of the same grid, the largest difference.

usage: bench_numpy.py [--svd] [--repeat N] STEP_DEGREES [FTANALYZE_SWEEP]

The sweep is text or binary (-f binary: read exactly, and fast).

With --svd, the computation is the first script one would write, batched
numpy.linalg.svd and numpy.linalg.solve over the grid (LAPACK per matrix),
and nothing is written.  Otherwise it is batched over the whole grid in float64, the smallest
singular value of each 2 x k matrix A in closed form (the fastest fair numpy:
no per-matrix LAPACK call): sigma_min^2 = det(A A^T) / lambda_max(A A^T),
with det(A A^T) the sum of the squared 2 x 2 minors (Cauchy-Binet) and
lambda_max from hypot(g00 - g11, 2 g01), so that nothing cancels near the
singular or the isotropic configurations.  Each timing is the median of N
runs (default 5, or 3 when the first run takes over 2 s).

Also times writing the same columns as text with numpy.savetxt ("%.10g") to
standard output when it is not a terminal (scripts/bench pipes it to cat, as
it does ftanalyze's text sweep); the figures then go to standard error.
"""
import re
import statistics
import sys
import time

import numpy as np


def smin(rows):
    """Smallest singular value of the 2 x k matrices whose rows are the two
    lists of k arrays `rows` (each of the batch's shape)."""
    a, b = rows
    k = len(a)
    g00 = sum(x * x for x in a)
    g11 = sum(y * y for y in b)
    g01 = sum(x * y for x, y in zip(a, b))
    det = sum((a[i] * b[j] - a[j] * b[i]) ** 2 for i in range(k) for j in range(i + 1, k))
    lmax = 0.5 * (g00 + g11 + np.hypot(g00 - g11, 2 * g01))
    return np.sqrt(det / lmax)


def measures(t2, t3):
    lengths = np.ones(3)
    masses = np.full(3, 1 / 3)
    com = lengths / 2
    inertia = masses * lengths**2 / 12
    zero = np.zeros_like(t2)
    phi = [zero, t2, t2 + t3]                                   # absolute link angles
    dx = [np.cos(p) for p in phi]
    dy = [np.sin(p) for p in phi]
    px, py = [zero], [zero]                                     # joint positions, then the end
    for i in range(3):
        px.append(px[-1] + lengths[i] * dx[i])
        py.append(py[-1] + lengths[i] * dy[i])
    # J's column j: the rotation of joint j -> end effector by 90 degrees
    Jx = [-(py[3] - py[j]) for j in range(3)]
    Jy = [px[3] - px[j] for j in range(3)]
    cx = [px[i] + com[i] * dx[i] for i in range(3)]             # centres of mass
    cy = [py[i] + com[i] * dy[i] for i in range(3)]
    M = [[None] * 3 for _ in range(3)]                          # joint-space inertia, symmetric
    for j in range(3):
        for k in range(j, 3):
            M[j][k] = M[k][j] = sum(
                masses[i] * ((cx[i] - px[j]) * (cx[i] - px[k]) + (cy[i] - py[j]) * (cy[i] - py[k]))
                + inertia[i] for i in range(k, 3))

    # J M^-1 through the adjugate of M (the 1 / det M scales both rows alike)
    adj = [[M[(k + 1) % 3][(j + 1) % 3] * M[(k + 2) % 3][(j + 2) % 3]
            - M[(k + 1) % 3][(j + 2) % 3] * M[(k + 2) % 3][(j + 1) % 3] for k in range(3)]
           for j in range(3)]
    detM = M[0][0] * adj[0][0] + M[0][1] * adj[1][0] + M[0][2] * adj[2][0]
    JMx = [sum(Jx[j] * adj[j][k] for j in range(3)) / detM for k in range(3)]
    JMy = [sum(Jy[j] * adj[j][k] for j in range(3)) / detM for k in range(3)]

    km = smin((Jx, Jy))
    dm = smin((JMx, JMy))
    kf, df = [], []
    for f in range(3):                                          # joint f locked
        u, v = [j for j in range(3) if j != f]
        kf.append(smin(([Jx[u], Jx[v]], [Jy[u], Jy[v]])))
        d = M[u][u] * M[v][v] - M[u][v] ** 2                    # FJ FM^-1, FM^-1 = adj / d
        ax = [(Jx[u] * M[v][v] - Jx[v] * M[u][v]) / d, (Jx[v] * M[u][u] - Jx[u] * M[u][v]) / d]
        ay = [(Jy[u] * M[v][v] - Jy[v] * M[u][v]) / d, (Jy[v] * M[u][u] - Jy[u] * M[u][v]) / d]
        df.append(smin((ax, ay)))
    return km, dm, np.minimum.reduce(kf), np.minimum.reduce(df)


def measures_svd(t2, t3):
    """The same measures as a researcher's first numpy script computes them:
    batched numpy.linalg.svd and solve (LAPACK per matrix)."""
    n = t2.size
    lengths = np.ones(3)
    masses = np.full(3, 1 / 3)
    com = lengths / 2
    inertia = masses * lengths**2 / 12
    phi = np.stack([np.zeros(n), t2, t2 + t3], axis=1)          # absolute link angles
    d = np.stack([np.cos(phi), np.sin(phi)], axis=2)            # (n, 3, 2) link directions
    p = np.concatenate([np.zeros((n, 1, 2)), np.cumsum(lengths[None, :, None] * d, axis=1)], axis=1)
    end = p[:, 3, :]
    r = end[:, None, :] - p[:, :3, :]                           # joint -> end effector
    J = np.stack([-r[:, :, 1], r[:, :, 0]], axis=1)             # (n, 2, 3)
    c = p[:, :3, :] + com[None, :, None] * d                    # centres of mass
    M = np.zeros((n, 3, 3))
    for j in range(3):
        for k in range(3):
            for i in range(max(j, k), 3):
                M[:, j, k] += masses[i] * np.einsum("nx,nx->n", c[:, i] - p[:, j], c[:, i] - p[:, k]) + inertia[i]

    def smin_dyn(Jr, Mr):
        X = np.linalg.solve(Mr, np.transpose(Jr, (0, 2, 1)))    # Mr^-1 Jr^T
        return np.linalg.svd(X, compute_uv=False)[:, 1]

    km = np.linalg.svd(J, compute_uv=False)[:, 1]
    dm = smin_dyn(J, M)
    kf, df = [], []
    for f in range(3):
        keep = [j for j in range(3) if j != f]
        Jr = J[:, :, keep]
        kf.append(np.linalg.svd(Jr, compute_uv=False)[:, 1])
        df.append(smin_dyn(Jr, M[:, keep][:, :, keep]))
    return km, dm, np.min(kf, axis=0), np.min(df, axis=0)


def read_sweep(path):
    """An ftanalyze sweep, text or binary (the float64 records after the
    header, whose layout line says how long it is), as rows of columns."""
    with open(path, "rb") as f:
        head = f.read(65536)
    m = re.search(rb"layout: binary: .* records of (\d+) float64 .* after a header of (\d+) bytes", head)
    if m:
        return np.fromfile(path, dtype="<f8", offset=int(m[2])).reshape(-1, int(m[1]))
    return np.loadtxt(path, comments="#")


def timed(fn, repeat):
    """fn's last result and the median of its wall times over `repeat` runs
    (3 in all when repeat is None and the first takes over 2 s, else 5)."""
    times = []
    while True:
        t0 = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t0)
        n = repeat or (3 if times[0] > 2 else 5)
        if len(times) >= n:
            return result, statistics.median(times), len(times)


def main():
    args = sys.argv[1:]
    repeat, fn = None, measures
    if args[:1] == ["--svd"]:
        fn = measures_svd
        args = args[1:]
    if args[:1] == ["--repeat"]:
        repeat = int(args[1])
        args = args[2:]
    step = float(args[0])
    axis = np.radians(np.arange(-180, 180 + step / 2, step))
    t2, t3 = np.meshgrid(axis, axis, indexing="ij")
    t2, t3 = t2.ravel(), t3.ravel()
    text = not sys.stdout.isatty() and fn is measures
    report = sys.stderr if text else sys.stdout

    (km, dm, kfm, dfm), elapsed, runs = timed(lambda: fn(t2, t3), repeat)
    print(f"numpy {np.__version__}{' (svd)' if fn is measures_svd else ''}: {t2.size} configurations in {elapsed:.3f} s, median of {runs} "
          f"({t2.size / elapsed:.0f} configurations/s)", file=report)
    cols = np.stack([np.degrees(t2), np.degrees(t3), km, dm, kfm, dfm], axis=1)
    if text:
        def write():
            np.savetxt(sys.stdout, cols, fmt="%.10g")
            sys.stdout.flush()
        _, written, runs = timed(write, repeat)
        print(f"numpy.savetxt of the same columns to standard output: {written:.3f} s, "
              f"median of {runs}", file=report)
        print(f"numpy total with text output: {elapsed + written:.3f} s", file=report)
    if len(args) > 1:
        data = read_sweep(args[1])
        ours = np.stack([km, dm, kfm, dfm], axis=1)
        diff = np.max(np.abs(data[:, 2:6] - ours))
        print(f"largest difference from ftanalyze's sweep: {diff:.2e}", file=report)
    return elapsed


if __name__ == "__main__":
    main()
