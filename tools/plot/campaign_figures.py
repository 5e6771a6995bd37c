"""The figures of a campaign folder (docs/figures.md), mapped to the paper's."""
import csv
import json
import math
import os
import re
import subprocess
import sys
import tempfile

import numpy as np
import matplotlib.pyplot as plt
from matplotlib.lines import Line2D
from matplotlib.ticker import LogLocator, MaxNLocator, NullFormatter, ScalarFormatter

import plot_style as ps
import snapshot_figure

# <series>_<sigma3>MPa, with _s<k> when a campaign ran several samples (seeds);
# the curves drawn are the first sample's, Table 3 takes the mean of all.
TEST_DIR = re.compile(r"^(A|B|B-inf)_([0-9]+(?:\.[0-9]+)?)MPa(?:_s([0-9]+))?$")


class NotACampaign(Exception):
    pass


class Test:
    """One biaxial test of the campaign: its curves and, if readable, its final state."""

    def __init__(self, series, sigma3, path):
        self.series, self.sigma3, self.path = series, sigma3, path
        self.curves = {}
        self.failed = False
        self.table = {}
        self.summary = {}
        self.state = None         # the JSON dump of the state the roses are drawn from
        self.state_kind = ""      # "peak" or "final"
        self.final_state = None   # final.brc's dump (grading after shearing)

    @property
    def name(self):
        return f"{self.series}_{self.sigma3:g}MPa"

    def label(self):
        return ps.sigma3_label(self.sigma3) + (" (run failed, clipped)" if self.failed else "")

    def shear(self, col):
        """(axial strain in %, column) over the shearing stage."""
        c = self.curves
        if not c or col not in c:
            return np.array([]), np.array([])
        sel = c["stage"] >= 1
        x, y = 100.0 * c["axial_strain"][sel], c[col][sel]
        # A diverged run ends in rows of huge or non-finite numbers: draw it
        # only up to its last sane row, so that it does not wreck the axes.
        e = c["axial_strain"][sel]
        v = c["volumetric_strain"][sel] if "volumetric_strain" in c else np.zeros_like(e)
        bad = ~(np.isfinite(e) & np.isfinite(v) & np.isfinite(y) & (np.abs(e) < 1.0) & (np.abs(v) < 1.0))
        if bad.any():
            k = int(np.argmax(bad))
            x, y = x[:k], y[:k]
        return x, y


def read_curves(path):
    """curves.csv as {column: float array}; rows that do not parse are skipped."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return {}
    head = rows[0]
    data = []
    for r in rows[1:]:
        if len(r) != len(head):
            continue
        try:
            data.append([float(v) for v in r])
        except ValueError:
            continue
    arr = np.array(data, dtype=float).reshape(-1, len(head))
    return {h: arr[:, k] for k, h in enumerate(head)}


def read_table3(path):
    out = {}
    # One row per test and sample: the first sample's row stands for the test,
    # with phi_peak_deg replaced by the mean over the samples, and
    # "still_rising" the samples whose peak was not reached (peak_reached 0:
    # their phi, and so the mean, is a lower bound; None: a table without the
    # column).
    phis, rising = {}, {}
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            try:
                key = (r["series"], float(r["sigma3_mpa"]))
                phis.setdefault(key, []).append(float(r["phi_peak_deg"]))
                if "peak_reached" in r:
                    rising[key] = rising.get(key, 0) + (r["peak_reached"] == "0")
                if key not in out:
                    out[key] = dict(r)
            except (KeyError, ValueError):
                continue
    for key, v in phis.items():
        out[key]["phi_peak_deg"] = f"{sum(v) / len(v):.3f}"
        out[key]["samples"] = len(v)
        out[key]["still_rising"] = rising.get(key)
    return out


def still_rising(t, x):
    """Whether test t's phi is a lower bound (no peak before the end of shearing):
    table3.csv's peak_reached, or, for a table without it, the strain at the
    peak within one row (0.1 %) of the last sample's (x, in %)."""
    known = t.table.get("still_rising")
    if known is not None:
        return known > 0
    return x.size > 0 and 100.0 * float(t.table.get("axial_strain_at_peak", 0) or 0) >= x.max() - 0.11


def load_campaign(folder):
    if not os.path.isdir(folder):
        raise NotACampaign(f"{folder} is not a folder")
    table_path = os.path.join(folder, "table3.csv")
    tests = []
    for entry in sorted(os.listdir(folder)):
        m = TEST_DIR.match(entry)
        p = os.path.join(folder, entry)
        if m and (m.group(3) in (None, "1")) and os.path.isfile(os.path.join(p, "curves.csv")):
            tests.append(Test(m.group(1), float(m.group(2)), p))
    if not tests:
        raise NotACampaign(
            f"{folder} is not the output folder of a campaign: it has no <series>_<sigma3>MPa/curves.csv "
            f"(such as A_0.5MPa/curves.csv){'' if os.path.isfile(table_path) else ' and no table3.csv'}; "
            f"make one with `breccia run --out {folder}`")
    table = read_table3(table_path) if os.path.isfile(table_path) else {}
    for t in tests:
        t.curves = read_curves(os.path.join(t.path, "curves.csv"))
        t.table = table.get((t.series, t.sigma3), {})
        sj = os.path.join(t.path, "summary.json")
        if os.path.isfile(sj):
            try:
                with open(sj) as f:
                    t.summary = json.load(f)
            except ValueError:
                pass
        # A failed test has no final checkpoint and an empty state hash in table3.csv.
        t.failed = (not os.path.isfile(os.path.join(t.path, "final.brc"))
                    or (t.table and not t.table.get("state_hash")) or bool(t.summary.get("error")))
    tests.sort(key=lambda t: (t.series, t.sigma3))
    return tests, table


def dump_state(breccia, brc, tmp):
    """`breccia snapshot BRC --json`: the state as a dict, or None (with a warning)."""
    out = os.path.join(tmp, f"state{len(os.listdir(tmp))}.json")
    try:
        r = subprocess.run([breccia, "snapshot", brc, "--json", out], capture_output=True, text=True, errors="replace", timeout=300)
    except OSError as e:
        print(f"breccia plot: warning: cannot run {breccia}: {e}", file=sys.stderr)
        return None
    if r.returncode != 0:
        print(f"breccia plot: warning: cannot read {brc}: {r.stderr.strip()}", file=sys.stderr)
        return None
    with open(out) as f:
        return json.load(f)


# ---- curves against axial strain ------------------------------------------------

def series_of(tests):
    return [s for s in ("A", "B", "B-inf") if any(t.series == s for t in tests)]


def curves_by_series(tests, col, ylabel, title, path, transform=None, extra=None, note=None):
    """One panel per series, one curve per sigma3 (figs 3, 4, 6, 7)."""
    all_s3 = sorted({t.sigma3 for t in tests})
    ser = series_of(tests)
    fig, axes = ps.figure(1, len(ser), sharey=True)
    for ax, s in zip(axes[0], ser):
        for t in (t for t in tests if t.series == s):
            x, y = t.shear(col)
            if transform is not None:
                y = transform(y)
            ps.line(ax, t.failed, x, y, color=ps.sigma3_colour(t.sigma3, all_s3), lw=1.8,
                    ls=":" if t.failed else "-", label=t.label())
            if extra:
                extra(ax, t, all_s3)
        ax.set_title(ps.SERIES_NAME[s])
        ax.set_xlabel(ps.STRAIN_LABEL)
        ax.grid(alpha=0.3)
        ax.legend(loc="best", fontsize=10)
    axes[0][0].set_ylabel(ylabel)
    fig.suptitle(title, fontsize=13)
    if note:
        ps.note(fig, note)
    return ps.save(fig, path)


def fig_sin_phi(tests, out):
    def end_marks(ax, t, all_s3):
        # A test whose largest value is its end row's: no peak, still rising.
        x, y = t.shear("sin_phi_boundary")
        if t.summary.get("peak_reached") is False and x.size:
            ax.plot(x[-1], y[-1], marker="^", ms=11, mfc="white", mew=2.0, color=ps.sigma3_colour(t.sigma3, all_s3))
    return curves_by_series(
        tests, "sin_phi_boundary", r"$\sin\phi_{mob} = (\sigma_1 - \sigma_3) / (\sigma_1 + \sigma_3)$",
        r"Mobilised friction $\sin\phi_{mob}$ against axial strain (paper fig. 3)",
        os.path.join(out, "fig3_sin_phi.png"), extra=end_marks,
        note="Stresses from the boundary forces (curves.csv: sin_phi_boundary); shearing stage only. "
             "An open triangle at a curve's end: its largest value is the last one (summary.json: "
             "peak_reached false), still rising when shearing stopped, so no peak was reached.")


def fig_volumetric(tests, out):
    def marks(ax, t, all_s3):
        ax.axhline(0.0, color="#888888", lw=0.8)
    return curves_by_series(
        tests, "volumetric_strain", r"volumetric strain $-\varepsilon_v$ (%): dilation +, contraction −",
        "Volumetric strain against axial strain (paper fig. 4)",
        os.path.join(out, "fig4_volumetric_strain.png"), transform=lambda v: -100.0 * v, extra=marks,
        note="Area change of the assembly from the start of shearing. curves.csv stores compression + "
             "(dilation −); plotted here with the sign flipped so that dilation goes up.")


def fig_coordination(tests, out):
    def dashed(ax, t, all_s3):
        x, y = t.shear("z_no_rattlers")
        ps.line(ax, t.failed, x, y, color=ps.sigma3_colour(t.sigma3, all_s3), lw=1.4, ls="--")
    path = os.path.join(out, "fig6_coordination.png")
    all_s3 = sorted({t.sigma3 for t in tests})
    ser = series_of(tests)
    fig, axes = ps.figure(1, len(ser), sharey=True)
    for ax, s in zip(axes[0], ser):
        handles = []
        for t in (t for t in tests if t.series == s):
            c = ps.sigma3_colour(t.sigma3, all_s3)
            x, z = t.shear("z")
            ps.line(ax, t.failed, x, z, color=c, lw=1.8, ls=":" if t.failed else "-")
            x, zr = t.shear("z_no_rattlers")
            ps.line(ax, t.failed, x, zr, color=c, lw=1.3, ls="--")
            handles.append(Line2D([], [], color=c, lw=2, ls=":" if t.failed else "-", label=t.label()))
        handles += [Line2D([], [], color="k", lw=1.8, label="Z, all fragments"),
                    Line2D([], [], color="k", lw=1.3, ls="--", label="Z without rattlers")]
        ax.legend(handles=handles, fontsize=10, loc="best")
        ax.set_title(ps.SERIES_NAME[s])
        ax.set_xlabel(ps.STRAIN_LABEL)
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel(r"average coordination number $Z = 2 N_c / N_p$")
    fig.suptitle("Coordination number against axial strain (paper fig. 6)", fontsize=13)
    ps.note(fig, "Over fragments, counting the unbonded sub-particle contacts that carry force (two fragments "
             "touching at two points count twice); dashed: rattlers (fewer than 2 contacts, removed until none is "
             "left) dropped.")
    return ps.save(fig, path)


def fig_fabric(tests, out):
    return curves_by_series(
        tests, "fabric_a", r"contact-normal anisotropy $a$ (eq. 3)",
        r"Fabric anisotropy $a$ against axial strain (paper fig. 7)", os.path.join(out, "fig7_fabric_a.png"),
        note=r"$E(\theta) = [1 + a\cos 2(\theta - \theta_0)] / 2\pi$ fitted to the contact normals between "
             "fragments, 18 orientation bins.")


def fig_force_anisotropy(tests, out):
    all_s3 = sorted({t.sigma3 for t in tests})
    ser = series_of(tests)
    fig, axes = ps.figure(2, len(ser), sharex=True)
    rows = (("a_n", r"normal-force anisotropy $a_n$ (eq. 4)", "(a) contact normal force"),
            ("a_t", r"tangential-force anisotropy $a_t$ (eq. 5)", "(b) contact tangential force"))
    for r, (col, ylabel, what) in enumerate(rows):
        for k, s in enumerate(ser):
            ax = axes[r][k]
            for t in (t for t in tests if t.series == s):
                x, y = t.shear(col)
                ps.line(ax, t.failed, x, y, color=ps.sigma3_colour(t.sigma3, all_s3), lw=1.8,
                        ls=":" if t.failed else "-",
                        label=t.label())
            ax.set_title(f"{what}: {ps.SERIES_NAME[s]}", fontsize=11)
            ax.grid(alpha=0.3)
            if k == 0:
                ax.set_ylabel(ylabel)
            if r == 1:
                ax.set_xlabel(ps.STRAIN_LABEL)
            if r == 0:
                ax.legend(fontsize=9, loc="best")
    # Same scale within a row, so the series compare at a glance.
    for r in range(2):
        for a in axes[r][1:]:
            a.sharey(axes[r][0])
    fig.suptitle(r"Force anisotropies $a_n$, $a_t$ against axial strain (paper fig. 8)", fontsize=13)
    return ps.save(fig, os.path.join(out, "fig8_force_anisotropy.png"))


def fig_eq7(tests, out):
    all_s3 = sorted({t.sigma3 for t in tests})
    ser = series_of(tests)
    fig, axes = ps.figure(1, len(ser), sharey=True)
    for ax, s in zip(axes[0], ser):
        handles = []
        for t in (t for t in tests if t.series == s):
            c = ps.sigma3_colour(t.sigma3, all_s3)
            x, y = t.shear("sin_phi_boundary")
            ps.line(ax, t.failed, x, y, color=c, lw=1.8, ls=":" if t.failed else "-")
            x, e = t.shear("eq7")
            ps.line(ax, t.failed, x, e, color=c, lw=1.4, ls="--")
            handles.append(Line2D([], [], color=c, lw=2, ls=":" if t.failed else "-", label=t.label()))
        handles += [Line2D([], [], color="k", lw=1.8, label=r"measured $\sin\phi_{mob}$ (boundary)"),
                    Line2D([], [], color="k", lw=1.4, ls="--", label=r"eq. 7: $(a + a_n + a_t) / (2 + a\,a_n)$")]
        ax.legend(handles=handles, fontsize=10, loc="best")
        ax.set_title(ps.SERIES_NAME[s])
        ax.set_xlabel(ps.STRAIN_LABEL)
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel(r"$\sin\phi_{mob}$")
    fig.suptitle("Stress-force-fabric relation (eq. 7) against the measured mobilised friction", fontsize=13)
    ps.note(fig, r"Eq. 7 with $a$, $a_n$, $a_t$ projected on the major principal stress direction; "
             r"the paper prints $a_n \times a_t$ in the denominator, the derivation gives $a\,a_n$ "
             "(lib/measure/fabric.hpp).")
    return ps.save(fig, os.path.join(out, "eq7_vs_measured.png"))


def fig_breakage(tests, out):
    """Bonds broken and breaks by mode (paper fig. 5): series B, and A when it broke anything."""
    all_s3 = sorted({t.sigma3 for t in tests})
    broke = [t for t in tests if t.series == "B" or (t.curves and t.curves.get("bonds_broken_pct", np.zeros(1)).max() > 0)]
    fig, axes = ps.figure(2, 2, sharex=True, sharey=True)  # one scale: (b) + (c) + (d) = (a)
    panels = (("bonds_broken_pct", "(a) bonds broken (% of all bonds)"),
              ("breaks_tension", "(b) broken in tension (% of all bonds)"),
              ("breaks_compression", "(c) broken in compression (% of all bonds)"),
              ("breaks_shear", "(d) broken in shear (% of all bonds)"))
    for ax, (col, title) in zip(axes.flat, panels):
        for t in broke:
            x, y = t.shear(col)
            if col != "bonds_broken_pct":
                y = mode_percent(t, y)
            ls = ":" if t.failed else ("-" if t.series == "B" else "-.")
            ps.line(ax, t.failed, x, y, color=ps.sigma3_colour(t.sigma3, all_s3), lw=1.8, ls=ls,
                    label=(t.label() if t.series == "B" else f"A, {t.label()}"))
            if col == "bonds_broken_pct":
                x2, p = t.shear("particles_broken_pct")
                ps.line(ax, t.failed, x2, p, color=ps.sigma3_colour(t.sigma3, all_s3), lw=1.2, ls="--")
        ax.set_title(title, fontsize=11)
        ax.grid(alpha=0.3)
        ax.set_ylabel("%")
    axes[1][0].set_xlabel(ps.STRAIN_LABEL)
    axes[1][1].set_xlabel(ps.STRAIN_LABEL)
    h, lab = axes[0][0].get_legend_handles_labels()
    h += [Line2D([], [], color="k", lw=1.8, label="bonds broken"),
          Line2D([], [], color="k", lw=1.2, ls="--", label="base particles with a broken bond (%)")]
    axes[0][0].legend(handles=h, fontsize=9, loc="best")
    if not any(t.curves and np.nanmax(t.curves.get("bonds_broken_pct", np.zeros(1))) > 0 for t in broke):
        for ax in axes.flat:
            ax.set_ylim(-0.05, 1.0)
            ax.text(0.5, 0.5, "no bond broke", transform=ax.transAxes, ha="center", color="#888888", fontsize=14)
    fig.suptitle("Particle breakage against axial strain (paper fig. 5), " + ps.SERIES_NAME["B"]
                 + (": no test of series B" if not broke else ""), fontsize=13)
    ps.note(fig, "Counted from the start of the test: bonds broken during isotropic compaction show "
             "as the value at zero axial strain. (b) + (c) + (d) = (a).")
    return ps.save(fig, os.path.join(out, "fig5_breakage.png"))


def mode_percent(t, counts):
    """Break counts as % of all bonds, from the bond count of the state dump or from the curves."""
    n = (t.final_state or t.state or {}).get("counts", {}).get("bonds") or t.summary.get("bonds")
    if not n:
        c = t.curves
        total = c["breaks_tension"] + c["breaks_compression"] + c["breaks_shear"]
        k = np.flatnonzero(c["bonds_broken_pct"] > 0)
        n = total[k[-1]] * 100.0 / c["bonds_broken_pct"][k[-1]] if k.size else 0
    return 100.0 * counts / n if n else counts * 0.0


# ---- roses, grading, table 3 --------------------------------------------------------

def rose_figure(tests, out, kind):
    """Polar diagrams per test at the peak (peak.brc) or else at the end of the test."""
    with_state = [t for t in tests if t.state]
    ser = series_of(tests)
    s3s = sorted({t.sigma3 for t in tests})
    # A fixed layout: the constrained one costs seconds on polar axes.
    fig = plt.figure(figsize=ps.FIGSIZE, dpi=ps.DPI)
    grid = fig.subplots(len(ser), len(s3s), subplot_kw={"projection": "polar"}, squeeze=False)
    fig.subplots_adjust(left=0.04, right=0.96, bottom=0.07, top=0.82, wspace=0.35, hspace=0.45)
    fit_drawn = False
    for r, s in enumerate(ser):
        for k, s3 in enumerate(s3s):
            ax = grid[r][k]
            t = next((t for t in with_state if t.series == s and abs(t.sigma3 - s3) < 1e-9), None)
            ax.set_xticks(np.radians([0, 90, 180, 270]))
            ax.set_xticklabels(["0°", "90°\n(axial)", "180°", "270°"], fontsize=8)
            ax.tick_params(axis="y", labelsize=7)
            ax.yaxis.set_major_locator(MaxNLocator(4))
            ax.set_rlabel_position(67.5)
            if t is None:
                ax.set_title(f"{s}, {ps.sigma3_label(s3)}\nno final state (run failed?)", fontsize=9)
                ax.set_yticks([])
                continue
            ro, an = t.state["rose"], t.state["anisotropy"]
            lo, hi = np.asarray(ro["theta_lo"]), np.asarray(ro["theta_hi"])
            mid, width = 0.5 * (lo + hi), hi - lo
            th = np.linspace(0, 2 * np.pi, 361)
            if kind == "normals":
                val = np.asarray(ro["fraction"]) / width            # density E(theta), 1/rad
                fit = (1 + an["a"] * np.cos(2 * (th - an["theta_a"]))) / (2 * np.pi)
                colours = ps.sigma3_colour(s3)
            elif kind == "fn":
                val = np.asarray(ro["mean_fn"]) / 1e3
                fit = an["f0"] * (1 + an["a_n"] * np.cos(2 * (th - an["theta_n"]))) / 1e3
                colours = ps.sigma3_colour(s3)
            else:
                ft = np.asarray(ro["mean_ft"]) / 1e3
                val = np.abs(ft)
                fit = np.abs(-an["f0"] * an["a_t"] * np.sin(2 * (th - an["theta_t"]))) / 1e3
                colours = np.where(ft >= 0, "#1f77b4", "#d62728")
            ax.bar(mid, val, width=width, color=colours, alpha=0.75, edgecolor="white", linewidth=0.4)
            if an["contacts"] > 0:
                ax.plot(th, fit, color="black", lw=1.2)
                fit_drawn = True
            ax.set_title(f"{s}, {ps.sigma3_label(s3)}\n{t.state_kind}, {an['contacts']:.0f} contacts", fontsize=9)
    when = {"peak": "at the peak", "final": "at the end of shearing"}
    kinds = sorted({t.state_kind for t in with_state})
    at = " / ".join(when.get(k, k) for k in kinds) or "no state"
    titles = {"normals": "Contact normals: density E(θ) per sector (1/rad)",
              "fn": "Mean normal contact force per sector (kN/m: per metre of thickness)",
              "ft": "Mean tangential contact force per sector, |f_t| (kN/m: per metre of thickness)"}
    fits = {"normals": r"line: eq. 3, $[1 + a\cos 2(\theta-\theta_a)]/2\pi$",
            "fn": r"line: eq. 4, $f_0[1 + a_n\cos 2(\theta-\theta_n)]$",
            "ft": r"bars: blue $f_t > 0$, red $f_t < 0$; line: eq. 5, $|f_0 a_t \sin 2(\theta-\theta_t)|$"}
    fig.suptitle(f"{titles[kind]}, {at}\nrows: series A (no breakage), B (breakage); "
                 + (f"{fits[kind]}, fitted over 18 bins" if fit_drawn else "no contacts"), fontsize=12)
    if "final" in kinds:
        ps.note(fig, "The campaign saves no checkpoint at the peak yet: these are drawn from final.brc "
                 "(a peak.brc in the test folder is used when present).")
    name = {"normals": "rose_contact_normals.png", "fn": "rose_normal_force.png", "ft": "rose_tangential_force.png"}
    return ps.save(fig, os.path.join(out, name[kind]))


def grading_curve(diameters, areas):
    """Percent finer by area against diameter, as step points (d in mm)."""
    d = np.asarray(diameters, dtype=float)
    a = np.asarray(areas, dtype=float)
    ok = (d > 0) & (a > 0)
    d, a = d[ok], a[ok]
    if d.size == 0:
        return np.array([]), np.array([])
    order = np.argsort(d)
    d, a = d[order], a[order]
    finer = 100.0 * np.cumsum(a) / a.sum()
    return 1e3 * np.concatenate(([d[0]], d)), np.concatenate(([0.0], finer))


def fig_grading(tests, out):
    all_s3 = sorted({t.sigma3 for t in tests})
    fig, axes = ps.figure(1, 1)
    ax = axes[0][0]
    drawn = split = 0
    for t in (t for t in tests if t.series == "B" and t.final_state):
        g = t.final_state["grading"]
        c = ps.sigma3_colour(t.sigma3, all_s3)
        d0, p0 = grading_curve(g["initial_diameter"], g["initial_area"])
        d1, p1 = grading_curve(g["fragment_diameter"], g["fragment_area"])
        lab = t.label()
        if t.summary.get("marsal_bg_pct") is not None:
            lab += f": $B_g$ = {t.summary['marsal_bg_pct']:.2g} %, $B_r$ = {t.summary.get('hardin_br', 0):.2g}"
        # "Before" wide and pale underneath, "after" on top: where nothing
        # broke the two coincide and both stay visible.
        ax.step(d0, p0, where="post", color=c, lw=5.0, alpha=0.3)
        ax.step(d1, p1, where="post", color=c, lw=1.6, label=lab)
        drawn += 1
        n = t.final_state["counts"]
        split += n["fragments"] > n["base_particles"]
    if drawn and not split:
        ax.text(0.98, 0.04, "no base particle has split into fragments: each curve after = before",
                transform=ax.transAxes, ha="right", color="#666666", fontsize=12)
    ax.set_xscale("log")
    ax.xaxis.set_major_locator(LogLocator(base=10, subs=(1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 7.0)))
    ax.xaxis.set_major_formatter(ScalarFormatter())
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.set_xlabel("equivalent diameter of fragment (mm), circle of the same area")
    ax.set_ylabel("percent finer by area (= by mass in 2D) (%)")
    ax.set_ylim(0, 101)
    ax.grid(alpha=0.3, which="both")
    h, _ = ax.get_legend_handles_labels()
    h += [Line2D([], [], color="k", lw=5.0, alpha=0.3, label="before: each base particle whole"),
          Line2D([], [], color="k", lw=1.6, label="after the test: fragments (sub-particles joined by intact bonds)")]
    ax.legend(handles=h, fontsize=10, loc="upper left")
    fig.suptitle("Grading curves before and after the test, " + ps.SERIES_NAME["B"]
                 + ("" if drawn else ": no final state of series B to read"), fontsize=13)
    return ps.save(fig, os.path.join(out, "grading_B.png"))


def fig_table3(tests, table, out):
    fig, axes = ps.figure(1, 2, gridspec_kw={"width_ratios": [3, 2]})
    ax, tx = axes[0]
    colour = {"A": "#1f4fa0", "B": "#c03020", "B-inf": "#808080"}
    marker = {"A": "o", "B": "s", "B-inf": "^"}
    rows = []
    for s in series_of(tests):
        ok = [t for t in tests if t.series == s and not t.failed and t.table]
        s3 = [t.sigma3 for t in ok]
        phi = [float(t.table["phi_peak_deg"]) for t in ok]
        if ok:
            ax.plot(s3, phi, color=colour[s], marker=marker[s], ms=8, lw=2, label=f"breccia, {ps.SERIES_NAME[s]}")
        paper = sorted((k[1], float(r["paper_phi_deg"])) for k, r in table.items()
                       if k[0] == s and r.get("paper_phi_deg") not in (None, "", "nan"))
        paper = [(x, y) for x, y in paper if math.isfinite(y)]
        if paper:
            ax.plot([p[0] for p in paper], [p[1] for p in paper], color=colour[s], marker=marker[s], ms=8,
                    mfc="white", lw=1.5, ls="--", label=f"paper, {ps.SERIES_NAME[s]}")
    open_ended = 0
    bounds = []
    for t in tests:
        r = t.table
        fail = t.failed or not r
        # The maximum at the last sample: shearing stopped before a peak, phi is a lower bound.
        x, _ = t.shear("sin_phi_boundary")
        at_end = not fail and still_rising(t, x)
        open_ended += at_end
        if at_end:
            bounds.append((t.sigma3, float(r["phi_peak_deg"])))
        rows.append([t.series, f"{t.sigma3:g}",
                     "failed" if fail else ("≥ " if at_end else "") + f"{float(r['phi_peak_deg']):.1f}",
                     r.get("paper_phi_deg", "") if r else "",
                     "" if fail else f"{float(r['phi_peak_deg']) - float(r['paper_phi_deg']):+.1f}"
                     if r.get("paper_phi_deg") not in (None, "", "nan") else ""])
    if bounds:
        # Lower bounds: an open triangle pointing up over the point.
        ax.plot([b[0] for b in bounds], [b[1] for b in bounds], ls="none", marker="^", ms=15, mfc="none",
                mec="black", mew=1.6, label="still rising at the end: a lower bound")
    ax.set_xscale("log", base=2)
    s3_all = sorted({t.sigma3 for t in tests} | {k[1] for k in table})
    ax.set_xticks(s3_all)
    ax.set_xticklabels([f"{v:g}" for v in s3_all])
    ax.set_xlabel(r"confining pressure $\sigma_3$ (MPa)")
    ax.set_ylabel(r"peak friction angle $\phi = \arcsin(\max\ \sin\phi_{mob})$ (deg)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=10, loc="best")
    ax.set_title("Friction angle against confining pressure")
    tx.axis("off")
    if rows:
        tb = tx.table(cellText=rows, colLabels=["series", "σ₃ (MPa)", "breccia (°)", "paper (°)", "diff. (°)"],
                      loc="center", cellLoc="center")
        tb.auto_set_font_size(False)
        tb.set_fontsize(11)
        tb.scale(1.0, 1.6)
    tx.set_title("Table 3: breccia beside the paper")
    if open_ended:
        ps.note(fig, "≥ and an open triangle: the largest sin φ_mob came at the end of shearing (no peak before the "
                "test stopped; table3.csv: peak_reached 0, in any sample of the mean), so φ is a lower bound, not a "
                "peak. Failed tests are left out.")
    fig.suptitle("breccia's Table 3 beside the paper's: internal friction angle", fontsize=13)
    return ps.save(fig, os.path.join(out, "table3_friction_angle.png"))


# ---- the whole campaign ----------------------------------------------------------------

def run(folder, out, breccia, snapshots=True):
    try:
        tests, table = load_campaign(folder)
    except NotACampaign as e:
        print(f"breccia plot: {e}", file=sys.stderr)
        return 2
    out = out or os.path.join(folder, "figures")
    os.makedirs(out, exist_ok=True)
    for t in tests:
        if t.failed:
            print(f"breccia plot: warning: test {t.name} did not finish; its curves are drawn dotted as far as "
                  "they go and it is left out of Table 3", file=sys.stderr)
    written = []
    with tempfile.TemporaryDirectory(prefix="breccia-plot-") as tmp:
        if breccia:
            for t in tests:
                final = os.path.join(t.path, "final.brc")
                peak = os.path.join(t.path, "peak.brc")
                if os.path.isfile(final):
                    t.final_state = dump_state(breccia, final, tmp)
                if os.path.isfile(peak):
                    t.state, t.state_kind = dump_state(breccia, peak, tmp), "peak"
                if not t.state and t.final_state:
                    t.state, t.state_kind = t.final_state, "final"
        else:
            print("breccia plot: warning: no breccia program given (--breccia or BRECCIA_EXE): the roses, the "
                  "grading curves and the snapshots need it to read the checkpoints", file=sys.stderr)
        written += [fig_sin_phi(tests, out), fig_volumetric(tests, out), fig_breakage(tests, out),
                    fig_coordination(tests, out), fig_fabric(tests, out), fig_force_anisotropy(tests, out),
                    fig_eq7(tests, out), rose_figure(tests, out, "normals"), rose_figure(tests, out, "fn"),
                    rose_figure(tests, out, "ft"), fig_grading(tests, out), fig_table3(tests, table, out)]
        if snapshots:
            for t in tests:
                for st, kind in ((t.final_state, "final"), (t.state if t.state_kind == "peak" else None, "peak")):
                    if not st:
                        continue
                    fig, ax, lax = snapshot_figure.snapshot_axes()
                    colour = "fragment" if t.series == "B" else "base"
                    summary = snapshot_figure.draw_state(ax, st, colour, True, lax)
                    when = "at the peak" if kind == "peak" else "at the end of the test"
                    ax.set_title(f"{ps.SERIES_NAME[t.series]}, {ps.sigma3_label(t.sigma3)}, {when} "
                                       f"(step {st['step']:.0f})\n{summary}", fontsize=11)
                    written.append(ps.save(fig, os.path.join(out, f"snapshot_{t.name}_{kind}.png")))
    for p in written:
        print(f"wrote {p}")
    print(f"figures: {out} ({len(written)} PNG files; docs/figures.md says what each shows)")
    return 0
