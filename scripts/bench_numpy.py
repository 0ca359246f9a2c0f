#!/usr/bin/python3
"""The four measures of the paper's arm (km, dm, kfm, dfm) over a grid, in
vectorized numpy: what a researcher would otherwise write.  Prints the time
and, given an ftanalyze text sweep of the same grid, the largest difference.

usage: bench_numpy.py STEP_DEGREES [FTANALYZE_SWEEP.txt]

Also times writing the same columns as text with numpy.savetxt ("%.10g",
to /dev/null), for comparison with ftanalyze's text sweep.
"""
import sys
import time

import numpy as np


def measures(t2, t3):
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


def main():
    step = float(sys.argv[1])
    axis = np.radians(np.arange(-180, 180 + step / 2, step))
    t2, t3 = np.meshgrid(axis, axis, indexing="ij")
    t0 = time.perf_counter()
    km, dm, kfm, dfm = measures(t2.ravel(), t3.ravel())
    elapsed = time.perf_counter() - t0
    print(f"numpy {np.__version__}: {t2.size} configurations in {elapsed:.3f} s "
          f"({t2.size / elapsed:.0f} configurations/s)")
    cols = np.stack([np.degrees(t2.ravel()), np.degrees(t3.ravel()), km, dm, kfm, dfm], axis=1)
    t0 = time.perf_counter()
    with open("/dev/null", "w") as null:
        np.savetxt(null, cols, fmt="%.10g")
    written = time.perf_counter() - t0
    print(f"numpy.savetxt of the same columns: {written:.3f} s")
    print(f"numpy total with text output: {elapsed + written:.3f} s")
    if len(sys.argv) > 2:
        data = np.loadtxt(sys.argv[2], comments="#")
        ours = np.stack([km, dm, kfm, dfm], axis=1)
        diff = np.max(np.abs(data[:, 2:6] - ours))
        print(f"largest difference from ftanalyze's sweep: {diff:.2e}")
    return elapsed


if __name__ == "__main__":
    main()
