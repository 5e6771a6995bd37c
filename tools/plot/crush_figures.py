"""The figures of a crush campaign's folder (docs/figures.md, "Single-grain crushing"):
the Weibull plot of each size with its fit, sigma_0 against d, the force-displacement
curves and a snapshot of crushed grains."""
import csv
import json
import math
import os
import sys
import tempfile

import numpy as np
from matplotlib.ticker import NullFormatter, ScalarFormatter

import plot_style as ps
import snapshot_figure
from campaign_figures import dump_state, read_curves

SIZE_COLOURS = ("#1f77b4", "#2ca02c", "#ff7f0e", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f")


class NotACrushCampaign(Exception):
    pass


def is_crush_folder(folder):
    return os.path.isfile(os.path.join(folder, "crush.csv"))


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def fnum(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return math.nan


def load(folder):
    if not is_crush_folder(folder):
        raise NotACrushCampaign(f"{folder} is not a crush campaign's folder: it has no crush.csv (made by "
                                f"`breccia run` or `breccia merge` of a scenario with test = \"crush\")")
    grains = read_rows(os.path.join(folder, "crush.csv"))
    sizes = read_rows(os.path.join(folder, "crush_sizes.csv"))
    with open(os.path.join(folder, "crush_fit.json")) as f:
        fit = json.load(f)
    return grains, sizes, fit


def colour(k):
    return SIZE_COLOURS[k % len(SIZE_COLOURS)]


def fig_weibull(grains, sizes, out):
    """ln ln(1/P_s) against ln sigma, one panel per size, with the fitted line."""
    fig, axes = ps.figure(1, max(1, len(sizes)), sharey=True)
    for ax, z in zip(axes[0], sizes):
        k = int(z["size_index"])
        rows = [g for g in grains if int(g["size_index"]) == k]
        s = np.array([fnum(g["sigma_pa"]) for g in rows]) / 1e6
        p = np.array([fnum(g["survival_probability"]) for g in rows])
        ok = (s > 0) & (p > 0) & (p < 1)
        ax.plot(np.log(s[ok]), np.log(np.log(1.0 / p[ok])), "o", color=colour(k), ms=5,
                label=f"{ok.sum()} grains, P_s = 1 - (i - 0.5)/n")
        m, s0 = fnum(z["weibull_m"]), fnum(z["sigma0_pa"]) / 1e6
        if math.isfinite(m) and s0 > 0 and ok.any():
            x = np.linspace(np.log(s[ok]).min() - 0.1, np.log(s[ok]).max() + 0.1, 50)
            ax.plot(x, m * (x - math.log(s0)), "-", color="black", lw=1.5,
                    label=f"MLE: m = {m:.2f} [{fnum(z['weibull_m_lo']):.2f}, {fnum(z['weibull_m_hi']):.2f}],\n"
                          rf"$\sigma_0$ = {s0:.3g} MPa")
        ax.set_title(f"d = {fnum(z['diameter_m']):g} m")
        ax.set_xlabel(r"ln $\sigma$ ($\sigma = F/d$ in MPa)")
        ax.grid(alpha=0.3)
        ax.legend(loc="upper left", fontsize=9)
    axes[0][0].set_ylabel(r"ln ln (1 / $P_s$)")
    fig.suptitle("Weibull plot of the grains' strengths, each size with its maximum-likelihood fit", fontsize=13)
    ps.note(fig, "sigma = peak platen force per metre of thickness over the equivalent diameter (crush.csv); "
                 "the line is ln ln(1/P_s) = m (ln sigma - ln sigma_0), 95 % intervals from the Fisher information.")
    return ps.save(fig, os.path.join(out, "crush_weibull.png"))


def fig_size_effect(sizes, fit, out):
    fig, axes = ps.figure()
    ax = axes[0][0]
    d = np.array([fnum(z["diameter_m"]) for z in sizes])
    s0 = np.array([fnum(z["sigma0_pa"]) for z in sizes]) / 1e6
    lo = np.array([fnum(z["sigma0_lo_pa"]) for z in sizes]) / 1e6
    hi = np.array([fnum(z["sigma0_hi_pa"]) for z in sizes]) / 1e6
    ok = np.isfinite(s0) & (s0 > 0)
    ax.errorbar(d[ok], s0[ok], yerr=[s0[ok] - lo[ok], hi[ok] - s0[ok]], fmt="o", color="black", capsize=4,
                label=r"$\sigma_0$ with its 95 % interval")
    se = fit.get("size_effect", {})
    slope, mm = se.get("slope_ln_sigma0_ln_d"), se.get("m_mean")
    if slope is not None and ok.sum() >= 2:
        x = np.geomspace(d[ok].min(), d[ok].max(), 20)
        c = np.exp(np.mean(np.log(s0[ok]) - slope * np.log(d[ok])))
        ax.plot(x, c * x ** slope, "-", color="#1f77b4", label=f"fit: slope {slope:.3f}")
        if mm:
            ref = math.exp(np.mean(np.log(s0[ok]))) * (x / math.exp(np.mean(np.log(d[ok])))) ** (-2.0 / mm)
            ax.plot(x, ref, "--", color="#d62728", label=f"weakest link in 2D: slope -2/m = {-2.0 / mm:.3f}")
    law = se.get("strength_law_slope")
    if law is not None and ok.sum() >= 2:
        x = np.geomspace(d[ok].min(), d[ok].max(), 20)
        ref = math.exp(np.mean(np.log(s0[ok]))) * (x / math.exp(np.mean(np.log(d[ok])))) ** law
        ax.plot(x, ref, ":", color="#2ca02c", lw=2, label=f"the bonds' strength law: slope -k = {law:.3f}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    # Plain numbers at the sizes, not powers of ten.
    ax.set_xticks(d[ok])
    ax.xaxis.set_major_formatter(ScalarFormatter())
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.yaxis.set_major_formatter(ScalarFormatter())
    ax.yaxis.set_minor_formatter(ScalarFormatter())
    ax.set_xlabel("grain diameter d (m)")
    ax.set_ylabel(r"$\sigma_0$ (MPa)")
    ax.grid(alpha=0.3, which="both")
    ax.legend(loc="best")
    ax.set_title(r"Size effect: Weibull scale $\sigma_0$ against the grain's diameter", fontsize=13)
    ps.note(fig, "crush_sizes.csv, crush_fit.json. Uniform bond strengths make the model scale-free (every "
                 "stiffness and strength per unit thickness), so only a size-dependent strength law gives a slope.")
    return ps.save(fig, os.path.join(out, "crush_size_effect.png"))


def fig_curves(folder, grains, sizes, out, per_size=12):
    """Force against platen displacement / d, the first grains of each size."""
    fig, axes = ps.figure(1, max(1, len(sizes)), sharey=False)
    for ax, z in zip(axes[0], sizes):
        k = int(z["size_index"])
        rows = sorted((g for g in grains if int(g["size_index"]) == k), key=lambda g: int(g["grain_index"]))
        for g in rows[:per_size]:
            path = os.path.join(folder, g["name"], "curve.csv")
            if not os.path.isfile(path):
                continue
            c = read_curves(path)
            if not c:
                continue
            ax.plot(100.0 * c["strain"], c["force_n_per_m"] / 1e3, lw=1.0, color=colour(k), alpha=0.75)
        ax.set_title(f"d = {fnum(z['diameter_m']):g} m ({min(per_size, len(rows))} of {len(rows)} grains)")
        ax.set_xlabel("platen displacement / d (%)")
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("platen force F per m of thickness (kN/m)")
    fig.suptitle("Force against platen displacement of single grains", fontsize=13)
    ps.note(fig, "curve.csv of each grain: the mean force of the two platens; each curve ends at the major "
                 "split (the force fallen by crush.force_drop from its peak, or no piece left with "
                 "crush.split_fraction of the grain) or at crush.max_displacement.")
    return ps.save(fig, os.path.join(out, "crush_force_displacement.png"))


def fig_snapshots(folder, grains, sizes, out, breccia):
    """The grain of median strength of each size, at the end of its crush."""
    written = []
    if not breccia:
        print("breccia plot: warning: no breccia program given (--breccia or BRECCIA_EXE): no snapshots",
              file=sys.stderr)
        return written
    with tempfile.TemporaryDirectory(prefix="breccia-crush-") as tmp:
        for z in sizes:
            k = int(z["size_index"])
            rows = sorted((g for g in grains if int(g["size_index"]) == k), key=lambda g: fnum(g["sigma_pa"]))
            if not rows:
                continue
            g = rows[len(rows) // 2]
            st = dump_state(breccia, os.path.join(folder, g["name"], "final.brc"), tmp)
            if not st:
                continue
            fig, ax, lax = snapshot_figure.snapshot_axes()
            summary = snapshot_figure.draw_state(ax, st, "fragment", True, lax)
            ax.set_title(f"{g['name']}: the median-strength grain of d = {fnum(z['diameter_m']):g} m, "
                         f"sigma = {fnum(g['sigma_pa']) / 1e6:.3g} MPa, at its end ({g['end']})\n{summary}",
                         fontsize=11)
            written.append(ps.save(fig, os.path.join(out, f"crush_snapshot_d{fnum(z['diameter_m']):g}m.png")))
    return written


def run(folder, out, breccia, snapshots=True):
    try:
        grains, sizes, fit = load(folder)
    except NotACrushCampaign as e:
        print(f"breccia plot: {e}", file=sys.stderr)
        return 2
    except (OSError, ValueError, KeyError) as e:
        print(f"breccia plot: cannot read the crush tables of {folder}: {e}", file=sys.stderr)
        return 2
    out = out or os.path.join(folder, "figures")
    os.makedirs(out, exist_ok=True)
    written = [fig_weibull(grains, sizes, out), fig_size_effect(sizes, fit, out),
               fig_curves(folder, grains, sizes, out)]
    if snapshots:
        written += fig_snapshots(folder, grains, sizes, out, breccia)
    for p in written:
        print(f"wrote {p}")
    print(f"figures: {out} ({len(written)} PNG files; docs/figures.md says what each shows)")
    return 0
