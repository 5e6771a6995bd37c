#!/usr/bin/env python3
"""B beside B-inf in a biaxial campaign folder: per test and per (series,
sigma3) over seeds, the numbers of docs/validation.md section 8.

    compare.py RESULTS_DIR [RESULTS_DIR ...] OUT_DIR

Reads each RESULTS_DIR/<test>/curves.csv or curves.csv.gz (shear rows, stage 1)
and summary.json.
phi peak and residual are summary.json's (table3.csv's: from the boundary
stresses, residual = the mean over the last 10 % of the axial strain).
Volumetric strain compression +; the dilatancy rate is -d eps_v / d eps_a,
a least-squares slope over a 2 % strain window, its largest value reported
(200 grains slip in bursts: over 1 % windows one burst dominates).
Writes compare.csv, compare.md and compare.png (sin phi and eps_v against
eps_a).
"""
import csv
import gzip
import json
import math
import sys
from pathlib import Path

import numpy as np


def shear_rows(d):
    gz = d / "curves.csv.gz"
    with (gzip.open(gz, "rt") if gz.exists() else open(d / "curves.csv")) as f:
        rows = [r for r in csv.DictReader(f) if r["stage"] == "1"]
    col = lambda k: np.array([float(r[k]) for r in rows])
    return {k: col(k) for k in ("axial_strain", "volumetric_strain", "sin_phi_boundary", "bonds_broken_pct",
                                "particles_broken_pct", "fragments", "max_overlap_rel", "area_m2")}


def dilatancy_max(ea, ev, window=0.02):
    best = -math.inf
    for i in range(len(ea)):
        m = (ea >= ea[i]) & (ea <= ea[i] + window)
        if m.sum() < 4 or ea[m][-1] - ea[m][0] < 0.8 * window:
            continue
        best = max(best, -np.polyfit(ea[m], ev[m], 1)[0])
    return best


def one_test(d):
    c = shear_rows(d)
    s = json.load(open(d / "summary.json"))
    ea, ev, sp = c["axial_strain"], c["volumetric_strain"], c["sin_phi_boundary"]
    return {
        "test": d.name, "series": s.get("series"), "sigma3_mpa": s.get("sigma3_mpa"), "seed": s.get("seed"),
        "phi_peak_deg": s["phi_peak_deg"], "strain_at_peak": s["axial_strain_at_peak"],
        "peak_reached": s.get("peak_reached"), "phi_residual_deg": s["phi_residual_deg"],
        "eps_v_final": ev[-1], "dilatancy_max": dilatancy_max(ea, ev),
        "bonds_broken_pct": c["bonds_broken_pct"][-1],
        "bonds_broken_in_shear_pct": c["bonds_broken_pct"][-1] - c["bonds_broken_pct"][0],
        "bonds_broken_in_compaction_pct": c["bonds_broken_pct"][0], "area_at_shear_start_m2": c["area_m2"][0],
        "z_initial": s.get("z_initial"), "compaction_converged": s.get("compaction_converged"),
        "fragments": int(c["fragments"][-1]), "max_overlap_rel": float(c["max_overlap_rel"].max()),
        "dt_s": s["calibration"]["dt_s"], "damping_stress_over_sigma3": s["calibration"]["damping_stress_over_sigma3"],
        "steps": s.get("steps"), "compaction_steps": s.get("compaction_steps"), "wall_seconds": s.get("wall_seconds"),
        "state_hash": s.get("state_hash", ""), "curves": (ea, ev, sp),
    }


KEYS = ["phi_peak_deg", "strain_at_peak", "phi_residual_deg", "eps_v_final", "dilatancy_max", "bonds_broken_pct",
        "bonds_broken_in_shear_pct"]
EXTRA = ["peak_reached", "bonds_broken_in_compaction_pct", "area_at_shear_start_m2", "z_initial", "compaction_converged", "fragments",
         "max_overlap_rel", "dt_s", "damping_stress_over_sigma3", "steps", "compaction_steps", "wall_seconds",
         "state_hash"]


def main():
    srcs, out = [Path(a) for a in sys.argv[1:-1]], Path(sys.argv[-1])
    out.mkdir(parents=True, exist_ok=True)
    tests = [one_test(d) for src in srcs for d in sorted(src.iterdir()) if (d / "summary.json").exists()]
    with open(out / "compare.csv", "w", newline="") as f:
        w = csv.writer(f)
        cols = ["test", "series", "sigma3_mpa", "seed"] + KEYS + EXTRA
        w.writerow(cols)
        for t in tests:
            w.writerow([f"{t[c]:.5g}" if isinstance(t[c], float) else t[c] for c in cols])
    groups = {}
    for t in tests:
        groups.setdefault((t["sigma3_mpa"], t["series"]), []).append(t)
    md_keys = KEYS + ["bonds_broken_in_compaction_pct", "z_initial", "area_at_shear_start_m2"]
    lines = ["| sigma3 (MPa) | series | seeds | phi peak (deg) | strain at peak | phi residual (deg) | "
             "eps_v end | max dilatancy rate | bonds broken (%) | in shear | in compaction | z at shear start | "
             "area at shear start (m^2) |", "|" + "---|" * 13]
    fmt = {"phi_peak_deg": "%.1f", "strain_at_peak": "%.3f", "phi_residual_deg": "%.1f", "eps_v_final": "%.4f",
           "dilatancy_max": "%.3f", "bonds_broken_pct": "%.1f", "bonds_broken_in_shear_pct": "%.1f",
           "bonds_broken_in_compaction_pct": "%.1f", "z_initial": "%.2f", "area_at_shear_start_m2": "%.2f"}
    for (s3, ser), ts in sorted(groups.items()):
        cells = []
        for k in md_keys:
            v = np.array([t[k] for t in ts])
            sd = v.std(ddof=1) if len(v) > 1 else float("nan")
            cells.append((fmt[k] % v.mean()) + (" +- " + fmt[k] % sd if len(v) > 1 else ""))
        lines.append(f"| {s3:g} | {ser} | {len(ts)} | " + " | ".join(cells) + " |")
    # Paired: B minus B-inf on the same seed (the same grains before any bond breaks).
    pair_keys = ["phi_peak_deg", "phi_residual_deg", "eps_v_final", "dilatancy_max"]
    lines += ["", "B minus B-inf, seed by seed (the same grains), then the mean +- sd of the differences:", "",
              "| sigma3 (MPa) | seed | d phi peak (deg) | d phi residual (deg) | d eps_v end | d max dilatancy rate |",
              "|" + "---|" * 6]
    for s3 in sorted({t["sigma3_mpa"] for t in tests}):
        b = {t["seed"]: t for t in tests if t["sigma3_mpa"] == s3 and t["series"] == "B"}
        binf = {t["seed"]: t for t in tests if t["sigma3_mpa"] == s3 and t["series"] == "B-inf"}
        diffs = []
        for seed in sorted(set(b) & set(binf)):
            d = [b[seed][k] - binf[seed][k] for k in pair_keys]
            diffs.append(d)
            lines.append(f"| {s3:g} | {seed} | {d[0]:+.1f} | {d[1]:+.1f} | {d[2]:+.4f} | {d[3]:+.3f} |")
        if len(diffs) > 1:
            a = np.array(diffs)
            m, sd = a.mean(axis=0), a.std(axis=0, ddof=1)
            lines.append(f"| {s3:g} | mean of {len(diffs)} | {m[0]:+.1f} +- {sd[0]:.1f} | {m[1]:+.1f} +- {sd[1]:.1f} | "
                         f"{m[2]:+.4f} +- {sd[2]:.4f} | {m[3]:+.3f} +- {sd[3]:.3f} |")
    (out / "compare.md").write_text(
        "B beside B-inf: mean +- sd over seeds (eps_v compression +; dilatancy rate -d eps_v / d eps_a over 2 % "
        "strain; phi from the boundary stresses as in table3.csv, residual over the last 10 % of the strain)\n\n" +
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
