#!/usr/bin/env python3
"""B beside B-inf in a biaxial campaign folder: per test and per (series,
sigma3) over seeds, the numbers of docs/validation.md section 7.

    compare.py RESULTS_DIR OUT_DIR

Reads RESULTS_DIR/<test>/curves.csv (shear rows, stage 1) and summary.json.
phi from the boundary stresses (sin_phi_boundary), as table3: peak = the
largest, residual = the mean over the last 10 % of the axial strain.
Volumetric strain compression +; the dilatancy rate is -d eps_v / d eps_a,
a least-squares slope over a 1 % strain window, its largest value reported.
Writes compare.csv, compare.md and compare.png (sin phi and eps_v against
eps_a).
"""
import csv
import json
import math
import sys
from pathlib import Path

import numpy as np


def shear_rows(path):
    with open(path) as f:
        rows = [r for r in csv.DictReader(f) if r["stage"] == "1"]
    col = lambda k: np.array([float(r[k]) for r in rows])
    return {k: col(k) for k in ("axial_strain", "volumetric_strain", "sin_phi_boundary", "bonds_broken_pct",
                                "particles_broken_pct", "fragments", "max_overlap_rel")}


def dilatancy_max(ea, ev, window=0.01):
    best = -math.inf
    for i in range(len(ea)):
        m = (ea >= ea[i]) & (ea <= ea[i] + window)
        if m.sum() < 4 or ea[m][-1] - ea[m][0] < 0.8 * window:
            continue
        best = max(best, -np.polyfit(ea[m], ev[m], 1)[0])
    return best


def one_test(d):
    c = shear_rows(d / "curves.csv")
    s = json.load(open(d / "summary.json"))
    ea, ev, sp = c["axial_strain"], c["volumetric_strain"], c["sin_phi_boundary"]
    phi = np.degrees(np.arcsin(np.clip(sp, -1, 1)))
    k = int(np.argmax(phi))
    last = ea >= ea[-1] - 0.1 * ea[-1]
    return {
        "test": d.name, "series": s.get("series"), "sigma3_mpa": s.get("sigma3_mpa"), "seed": s.get("seed"),
        "phi_peak_deg": phi[k], "strain_at_peak": ea[k], "phi_residual_deg": float(phi[last].mean()),
        "eps_v_final": ev[-1], "dilatancy_max": dilatancy_max(ea, ev),
        "bonds_broken_pct": c["bonds_broken_pct"][-1],
        "bonds_broken_in_shear_pct": c["bonds_broken_pct"][-1] - c["bonds_broken_pct"][0],
        "fragments": int(c["fragments"][-1]), "max_overlap_rel": float(c["max_overlap_rel"].max()),
        "state_hash": s.get("state_hash", ""), "curves": (ea, ev, sp),
    }


KEYS = ["phi_peak_deg", "strain_at_peak", "phi_residual_deg", "eps_v_final", "dilatancy_max", "bonds_broken_pct",
        "bonds_broken_in_shear_pct"]


def main():
    src, out = Path(sys.argv[1]), Path(sys.argv[2])
    out.mkdir(parents=True, exist_ok=True)
    tests = [one_test(d) for d in sorted(src.iterdir()) if (d / "summary.json").exists()]
    with open(out / "compare.csv", "w", newline="") as f:
        w = csv.writer(f)
        cols = ["test", "series", "sigma3_mpa", "seed"] + KEYS + ["fragments", "max_overlap_rel", "state_hash"]
        w.writerow(cols)
        for t in tests:
            w.writerow([f"{t[c]:.5g}" if isinstance(t[c], float) else t[c] for c in cols])
    groups = {}
    for t in tests:
        groups.setdefault((t["sigma3_mpa"], t["series"]), []).append(t)
    lines = ["| sigma3 (MPa) | series | seeds | phi peak (deg) | strain at peak | phi residual (deg) | "
             "eps_v end | max dilatancy rate | bonds broken (%) | of which in shear |", "|" + "---|" * 10]
    fmt = {"phi_peak_deg": "%.1f", "strain_at_peak": "%.3f", "phi_residual_deg": "%.1f", "eps_v_final": "%.4f",
           "dilatancy_max": "%.3f", "bonds_broken_pct": "%.1f", "bonds_broken_in_shear_pct": "%.1f"}
    for (s3, ser), ts in sorted(groups.items()):
        cells = []
        for k in KEYS:
            v = np.array([t[k] for t in ts])
            sd = v.std(ddof=1) if len(v) > 1 else float("nan")
            cells.append((fmt[k] % v.mean()) + (" +- " + fmt[k] % sd if len(v) > 1 else ""))
        lines.append(f"| {s3:g} | {ser} | {len(ts)} | " + " | ".join(cells) + " |")
    (out / "compare.md").write_text(
        "B beside B-inf: mean +- sd over seeds (eps_v compression +; dilatancy rate -d eps_v / d eps_a over 1 % "
        "strain; phi from the boundary stresses, residual over the last 10 % of the strain)\n\n" +
        "\n".join(lines) + "\n")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(2, 2, figsize=(10, 7), sharex=True)
    colours = {"B": "tab:red", "B-inf": "tab:blue"}
    for j, s3 in enumerate(sorted({t["sigma3_mpa"] for t in tests})):
        for t in tests:
            if t["sigma3_mpa"] != s3:
                continue
            ea, ev, sp = t["curves"]
            lab = f"{t['series']} seed {t['seed']}"
            ax[0, j].plot(ea * 100, sp, color=colours.get(t["series"], "k"), lw=1, label=lab)
            ax[1, j].plot(ea * 100, ev * 100, color=colours.get(t["series"], "k"), lw=1, label=lab)
        ax[0, j].set_title(f"sigma3 = {s3:g} MPa")
        ax[0, j].set_ylabel("sin phi (boundary)")
        ax[1, j].set_ylabel("volumetric strain (%, compression +)")
        ax[1, j].set_xlabel("axial strain (%)")
        ax[0, j].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "compare.png", dpi=110)
    print((out / "compare.md").read_text())


if __name__ == "__main__":
    main()
