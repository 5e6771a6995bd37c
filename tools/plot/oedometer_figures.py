"""The figures of an oedometer campaign's folder (docs/figures.md, "Oedometer
compression"): e against log sigma_v with the series side by side, each test's
grading curves by stage, and breakage (B_r, B_r*, bonds broken) against sigma_v."""
import csv
import math
import os
import sys

import numpy as np

import plot_style as ps

SERIES_COLOURS = {"A": "#1f77b4", "B": "#d62728", "B-inf": "#2ca02c"}


class NotAnOedometerCampaign(Exception):
    pass


def is_oedometer_folder(folder):
    return os.path.isfile(os.path.join(folder, "oedometer.csv"))


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def fnum(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return math.nan


def load(folder):
    if not is_oedometer_folder(folder):
        raise NotAnOedometerCampaign(
            f"{folder} is not an oedometer campaign's folder: it has no oedometer.csv (made by `breccia run` or "
            f"`breccia merge` of a scenario with test = \"oedometer\")")
    tests = read_rows(os.path.join(folder, "oedometer.csv"))
    stages = read_rows(os.path.join(folder, "oedometer_stages.csv"))
    by_test = {t["name"]: [s for s in stages if s["name"] == t["name"]] for t in tests}
    return tests, by_test


def colour(series):
    return SERIES_COLOURS.get(series, "#7f7f7f")


def fig_e_log_sigma(tests, by_test, out):
    """e against sigma_v (log axis), one panel per series, loading and unloading, the yield and the fitted NCL."""
    series = sorted({t["series"] for t in tests}, key=lambda s: ("A", "B", "B-inf").index(s) if s in
                    ("A", "B", "B-inf") else 9)
    fig, axes = ps.figure(1, max(1, len(series)), sharey=True)
    for ax, se in zip(axes[0], series):
        for t in (t for t in tests if t["series"] == se):
            st = by_test[t["name"]]
            for kind, mk, ls in (("load", "o", "-"), ("unload", "s", "--")):
                rows = [s for s in st if s["kind"] in ((kind, "compaction") if kind == "load" else (kind,))]
                if kind == "unload" and rows:
                    rows = [s for s in st if s["kind"] != "unload"][-1:] + rows
                x = [fnum(s["sigma_v_pa"]) / 1e6 for s in rows]
                y = [fnum(s["void_ratio"]) for s in rows]
                ax.plot(x, y, marker=mk, ls=ls, ms=4, color=colour(se),
                        label=f"{t['name']} {'loading' if kind == 'load' else 'unloading'}")
            sy, cc = fnum(t["yield_stress_pa"]), fnum(t["cc"])
            if math.isfinite(sy):
                ey = np.interp(math.log10(sy), [math.log10(fnum(s["sigma_v_pa"])) for s in st if s["kind"] != "unload"],
                               [fnum(s["void_ratio"]) for s in st if s["kind"] != "unload"])
                ax.plot([sy / 1e6], [ey], marker="*", ms=14, color="k", ls="none",
                        label=f"yield {sy / 1e6:.3g} MPa")
                if math.isfinite(cc):
                    a, b = fnum(t["cc_from_pa"]), fnum(t["cc_to_pa"])
                    xs = np.array([a, b])
                    ax.plot(xs / 1e6, ey - cc * np.log10(xs / sy), color="k", lw=1, ls=":",
                            label=f"C_c = {cc:.3g} (R^2 {fnum(t['cc_r2']):.3f})")
        ax.set_xscale("log")
        ax.set_xlabel("sigma_v (MPa)")
        ax.set_title(f"series {se}")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    axes[0][0].set_ylabel("void ratio e = A_box / A_cells - 1")
    ps.note(fig, "Each point is a stage's end, held until balanced. Yield: the stage of largest curvature of e against "
                 "log10 sigma_v; the dotted line is the normal compression line fitted from it on.")
    return ps.save(fig, os.path.join(out, "oedometer_e_log_sigma.png"))


def fig_grading(folder, tests, out):
    """Each test's grading curves: passing fraction against size, one curve per loading stage."""
    fig, axes = ps.figure(1, max(1, len(tests)), sharey=True)
    import matplotlib.pyplot as plt
    for ax, t in zip(axes[0], tests):
        path = os.path.join(folder, t["name"], "grading.csv")
        if not os.path.isfile(path):
            ax.set_title(f"{t['name']}: no grading.csv")
            continue
        rows = read_rows(path)
        stages = []
        for r in rows:
            if r["stage"] not in stages:
                stages.append(r["stage"])
        cmap = plt.get_cmap("viridis")
        for k, s in enumerate(stages):
            rr = [r for r in rows if r["stage"] == s]
            label = "initial" if s == "initial" else f"stage {s}: {fnum(rr[0]['sigma_v_pa']) / 1e6:.3g} MPa"
            ax.plot([fnum(r["size_m"]) for r in rr], [100.0 * fnum(r["passing_fraction"]) for r in rr],
                    color="k" if s == "initial" else cmap(k / max(1, len(stages) - 1)), lw=2 if s == "initial" else 1,
                    label=label if (s == "initial" or k % 4 == 0 or k == len(stages) - 1) else None)
        ax.set_xscale("log")
        ax.set_xlabel("size (equivalent diameter, m)")
        ax.set_title(t["name"])
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    axes[0][0].set_ylabel("passing by area (%)")
    ps.note(fig, "Area fraction of fragments finer than each size, at the end of each stage (unloading stages "
                 "included: breakage only grows). The smallest sieve is the smallest cell, the grading's cut-off.")
    return ps.save(fig, os.path.join(out, "oedometer_grading.png"))


def fig_breakage(tests, by_test, out):
    """B_r, B_r* and the bonds broken against sigma_v over the loading stages."""
    fig, axes = ps.figure(1, 2)
    for t in tests:
        st = [s for s in by_test[t["name"]] if s["kind"] != "unload"]
        x = [fnum(s["sigma_v_pa"]) / 1e6 for s in st]
        c = colour(t["series"])
        axes[0][0].plot(x, [fnum(s["hardin_br"]) for s in st], marker="o", ms=4, color=c,
                label=f"{t['name']}: Hardin B_r")
        axes[0][0].plot(x, [fnum(s["einav_br"]) for s in st], marker="^", ms=4, ls="--", color=c,
                label=f"{t['name']}: Einav B_r*")
        bonds = max(1.0, fnum(t["bonds"]))
        axes[0][1].plot(x, [100.0 * fnum(s["bonds_broken"]) / bonds for s in st], marker="o", ms=4,
                color=c, label=t["name"])
    for ax in axes[0]:
        ax.set_xscale("log")
        ax.set_xlabel("sigma_v (MPa)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    axes[0][0].set_ylabel("relative breakage")
    axes[0][1].set_ylabel("bonds broken (% of all bonds)")
    ps.note(fig, "Loading stages. B_r: Hardin's, the potential counted from the smallest cell; B_r*: Einav's, "
                 "towards the fractal grading of exponent 0.5 (docs/model.md section 10).")
    return ps.save(fig, os.path.join(out, "oedometer_breakage.png"))


def run(folder, out):
    try:
        tests, by_test = load(folder)
    except NotAnOedometerCampaign as e:
        print(f"breccia plot: {e}", file=sys.stderr)
        return 2
    except (OSError, ValueError, KeyError) as e:
        print(f"breccia plot: cannot read the oedometer tables of {folder}: {e}", file=sys.stderr)
        return 2
    if not tests:
        print(f"breccia plot: {folder}/oedometer.csv lists no test", file=sys.stderr)
        return 2
    out = out or os.path.join(folder, "figures")
    os.makedirs(out, exist_ok=True)
    written = [fig_e_log_sigma(tests, by_test, out), fig_grading(folder, tests, out),
               fig_breakage(tests, by_test, out)]
    for p in written:
        print(f"wrote {p}")
    print(f"figures: {out} ({len(written)} PNG files; docs/figures.md says what each shows)")
    return 0
