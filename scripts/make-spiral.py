#!/usr/bin/env python3
"""Write data/paths/spiral.path: a reconstruction of the test trajectory of
Fig. 8 of Lewis & Maciejewski (1994), whose drawing is lost, from the clues
of section VI (each met as the comments in the file say).

usage: make-spiral.py > data/paths/spiral.path
"""
import math

R0 = 2.9                    # the first chord starts near the reach of 3 m
SHRINK = 0.97               # chord 1 ends at 0.97 R0
PHI0 = math.radians(50)     # turned so that the path meets (0, 1) at t = 75


def chord(p, length):
    """From p, at 45 degrees inward (counter-clockwise): equal r-dot and
    r phi-dot components, turning to pure phi-dot at the closest approach."""
    r = math.hypot(*p)
    er = (p[0] / r, p[1] / r)
    et = (-er[1], er[0])
    u = ((-er[0] + et[0]) / math.sqrt(2), (-er[1] + et[1]) / math.sqrt(2))
    return (p[0] + length * u[0], p[1] + length * u[1]), u


def main():
    d = R0 / math.sqrt(2)
    r1 = SHRINK * R0
    v = (d + math.sqrt(r1 * r1 - d * d)) / 20          # chord 1 takes 20 s
    pts = [(R0 * math.cos(PHI0), R0 * math.sin(PHI0))]
    for T in (20, 20, 15):                               # t = 0-20, 20-40, 40-55
        q, _ = chord(pts[-1], v * T)
        pts.append(q)
    # t = 55-75: on inward at 45 degrees for a, then straight to (0, 1), the
    # two legs 20 v long together
    p3 = pts[-1]
    target = (0.0, 1.0)
    _, u = chord(p3, 1)

    def excess(a):
        q = (p3[0] + a * u[0], p3[1] + a * u[1])
        return a + math.hypot(target[0] - q[0], target[1] - q[1]) - 20 * v

    lo, hi = 0.0, 20 * v
    for _ in range(200):
        mid = (lo + hi) / 2
        if excess(mid) < 0:
            lo = mid
        else:
            hi = mid
    pts.append((p3[0] + lo * u[0], p3[1] + lo * u[1]))
    pts.append(target)
    # t = 75-95: around the circle r = 1, 12 equal chords: mostly phi motion
    c = 20 * v / 12
    delta = 2 * math.asin(c / 2)
    for k in range(1, 13):
        a = math.pi / 2 + k * delta
        pts.append((math.cos(a), math.sin(a)))
    # t = 95 on: straight in toward the base, pure r motion, to r = 0.1
    a = math.pi / 2 + 12 * delta
    pts.append((0.1 * math.cos(a), 0.1 * math.sin(a)))

    print("# The test trajectory of Fig. 8 of Lewis & Maciejewski (1994), reconstructed:")
    print("# the figure is lost; this path meets every clue that section VI gives.")
    print("# Written by scripts/make-spiral.py; format: ftanalyze(1), PATH FILES.")
    print("#")
    print("# - constant end-effector speed (the 'speed' line), corners where the direction")
    print("#   jumps (each 'point' after the first and before the last);")
    print("# - it spirals toward the origin, from r = 2.9 near the reach of 3 m down to")
    print("#   r = 0.1, over every polar angle: virtually the whole workspace, with phi-dot")
    print("#   to r-dot ratios from pure phi motion to pure r motion;")
    print("# - t = 0-20, 20-40 and 40-55: three straight chords that start at 45 degrees")
    print("#   inward (equal r-dot and r phi-dot) near the boundary and turn toward pure")
    print("#   phi-dot at their closest approach to the base, the U-shaped segments; the")
    print("#   corners at t = 20 and t = 40 join chords that end and start with about the")
    print("#   same ratio of r-dot to phi-dot (1 after, 0.94 and 1.00 before);")
    print("# - the end effector is at x = [0, 1] at t = 75, where the kfm inverse gives the")
    print("#   globally optimal configuration (r = 1);")
    print("# - t = 75-95: twelve chords around the circle r = 1, mostly phi motion; at")
    print("#   t = 95 a corner to a straight line in toward the base, mostly r motion.")
    print("# The times follow from the lengths and the speed: chord 1 is chosen to take")
    print("# exactly 20 s, which fixes the speed.")
    print(f"speed {v!r}")
    t = 0.0
    for i, p in enumerate(pts):
        if i:
            t += math.hypot(p[0] - pts[i - 1][0], p[1] - pts[i - 1][1]) / v
        print(f"point {p[0]!r} {p[1]!r}    # t = {t:.6f}, r = {math.hypot(*p):.4f}")


if __name__ == "__main__":
    main()
