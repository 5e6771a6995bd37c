#!/usr/bin/python3
"""Halo sizes and cross-boundary work of a domain decomposition, measured on
a real assembly (docs/scaling-out.md): `breccia export STATE.brc --csv DIR`,
then `bench/halo_estimate.py DIR`. Cuts the assembly's bounding box into
px x py equal rectangles and counts, per subdomain, the bodies it owns, the
ghosts it needs (bodies of other subdomains whose centre lies within the
halo width h of it) and the contacts and bonds that cross its boundary.
h = the largest centre distance of any contact or bond + the broad-phase
skin (0.2 x the mean bounding radius, estimated as 1.25 x the equivalent
radius), so that every pair a subdomain's bodies can touch before the next
rebuild is in its halo."""
import csv
import math
import os
import sys

import numpy as np


def load(path, cols):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {c: np.array([float(r[c]) for r in rows]) for c in cols}, len(rows)


def main(d):
    b, n = load(os.path.join(d, "bodies.csv"), ["x_m", "y_m", "area_m2"])
    c, nc = load(os.path.join(d, "contacts.csv"), ["i", "j"])
    bo, nb = load(os.path.join(d, "bonds.csv"), ["i", "j", "intact"])
    x, y = b["x_m"], b["y_m"]
    ci, cj = c["i"].astype(int), c["j"].astype(int)
    intact = bo["intact"] > 0
    bi, bj = bo["i"][intact].astype(int), bo["j"][intact].astype(int)
    dist = lambda i, j: np.hypot(x[i] - x[j], y[i] - y[j])
    r_eq = np.sqrt(b["area_m2"] / math.pi)
    skin = 0.2 * 1.25 * r_eq.mean()
    reach = max(dist(ci, cj).max(), dist(bi, bj).max() if len(bi) else 0.0)
    h = reach + skin
    x0, x1, y0, y1 = x.min(), x.max(), y.min(), y.max()
    area = (x1 - x0) * (y1 - y0)
    print(f"bodies {n}, contacts {nc} ({nc / n:.2f} per body), intact bonds {len(bi)} ({len(bi) / n:.2f} per body)")
    print(f"mean equivalent diameter {2 * r_eq.mean():.4f} m, largest centre distance in contact or bonded "
          f"{reach:.4f} m, skin {skin:.4f} m: halo width h = {h:.4f} m = {h / (2 * r_eq.mean()):.2f} mean diameters")
    print(f"number density {n / area:.1f} bodies/m^2 over the {x1 - x0:.3f} x {y1 - y0:.3f} m box")
    print("px x py | owned/sub | ghosts/sub (mean, max) | ghosts/owned | crossing contacts | crossing bonds | "
          "ghosts per m of boundary | crossing contacts per m of cut")
    for px, py in ((2, 1), (2, 2), (3, 3), (4, 4)):
        cx = np.minimum(((x - x0) / (x1 - x0) * px).astype(int), px - 1)
        cy = np.minimum(((y - y0) / (y1 - y0) * py).astype(int), py - 1)
        cell = cx * py + cy
        ghosts = []
        for k in range(px * py):
            ix, iy = divmod(k, py)
            lo_x, hi_x = x0 + ix * (x1 - x0) / px, x0 + (ix + 1) * (x1 - x0) / px
            lo_y, hi_y = y0 + iy * (y1 - y0) / py, y0 + (iy + 1) * (y1 - y0) / py
            dx = np.maximum(np.maximum(lo_x - x, x - hi_x), 0.0)
            dy = np.maximum(np.maximum(lo_y - y, y - hi_y), 0.0)
            ghosts.append(int(np.sum((cell != k) & (np.hypot(dx, dy) <= h))))
        cross_c = int(np.sum(cell[ci] != cell[cj]))
        cross_b = int(np.sum(cell[bi] != cell[bj]))
        cut_len = (px - 1) * (y1 - y0) + (py - 1) * (x1 - x0)
        inner_boundary = 2 * cut_len  # each cut is a boundary of the subdomains on both sides
        g = np.array(ghosts)
        print(f"{px} x {py} | {n / (px * py):.0f} | {g.mean():.0f}, {g.max()} | {g.mean() / (n / (px * py)):.2f} | "
              f"{cross_c} ({cross_c / nc:.1%}) | {cross_b} | {g.sum() / inner_boundary:.1f} | {cross_c / cut_len:.1f}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else ".")
