"""Shared look of breccia's figures: one fixed size, colours by confining pressure."""
import os

import numpy as np
import matplotlib.pyplot as plt

DPI = 150
FIGSIZE = (12.0, 8.0)  # inches: 1800 x 1200 px at DPI
PIXELS = (int(FIGSIZE[0] * DPI), int(FIGSIZE[1] * DPI))

SERIES_NAME = {"A": "Series A: breakage disabled", "B": "Series B: breakage enabled",
               "B-inf": "Control B-inf: bonds never break"}
# The paper's four pressures get fixed colours, so a pressure looks the same
# in every figure; others take colours from a sequential map.
_FIXED = {0.5: "#1f77b4", 1.0: "#2ca02c", 2.0: "#ff7f0e", 4.0: "#d62728"}
STRAIN_LABEL = r"axial strain $\varepsilon_a$ (%), compression +"


def sigma3_colour(s3, all_s3=()):
    for k, c in _FIXED.items():
        if abs(s3 - k) < 1e-9:
            return c
    others = sorted(x for x in all_s3 if all(abs(x - k) > 1e-9 for k in _FIXED)) or [s3]
    i = min(range(len(others)), key=lambda n: abs(others[n] - s3))
    return plt.cm.viridis(0.15 + 0.7 * i / max(1, len(others) - 1))


def sigma3_label(s3):
    return rf"$\sigma_3$ = {s3:g} MPa"


def figure(nrows=1, ncols=1, **kw):
    fig, axes = plt.subplots(nrows, ncols, figsize=FIGSIZE, dpi=DPI, layout="constrained", squeeze=False, **kw)
    return fig, axes


def line(ax, failed, x, y, **kw):
    """ax.plot, remembering the data of tests that finished: the axes limits
    are set from those (clip_to_finished), so a diverged run cannot squash them."""
    ax.plot(x, y, **kw)
    if not failed and len(x):
        ax.__dict__.setdefault("_breccia_finished", []).append((np.asarray(x), np.asarray(y)))


def clip_to_finished(fig):
    groups = {}
    for ax in fig.axes:
        data = ax.__dict__.get("_breccia_finished")
        if not data:
            continue
        x = np.concatenate([d[0] for d in data])
        y = np.concatenate([d[1] for d in data])
        ok = np.isfinite(x) & np.isfinite(y)
        if not ok.any():
            continue
        for axis, v in (("x", x[ok]), ("y", y[ok])):
            sib = ax.get_shared_x_axes() if axis == "x" else ax.get_shared_y_axes()
            key = (axis, frozenset(id(a) for a in sib.get_siblings(ax)))
            lo, hi = groups.get(key, (np.inf, -np.inf, []))[:2]
            axs = groups.get(key, (0, 0, []))[2]
            groups[key] = (min(lo, v.min()), max(hi, v.max()), axs + [ax])
    for (axis, _), (lo, hi, axs) in groups.items():
        if not hi > lo:
            continue  # flat data: keep the limits the figure chose
        pad = 0.05 * (hi - lo)
        # Data that starts at exactly zero (percentages, counts) keeps zero as its floor.
        bottom = lo if axis == "y" and lo == 0.0 else lo - pad
        for ax in axs:
            (ax.set_xlim if axis == "x" else ax.set_ylim)(bottom, hi + pad)


def write_target(path):
    """Where a write to path lands: through symlinks to a regular file; a
    device, fifo or directory is refused (the rules of lib/format/safe_write.hpp)."""
    real = os.path.realpath(path)
    if os.path.lexists(real) and not os.path.isfile(real):
        raise SystemExit(f"breccia plot: {path}: not a regular file: refusing to write over it")
    return real


def save(fig, path):
    clip_to_finished(fig)
    real = write_target(path)
    # Whole or not at all: a temporary beside the target, then a rename.
    tmp = f"{real}.tmp.{os.getpid()}"
    try:
        # No bbox_inches="tight": every figure keeps the same pixel size.
        with open(tmp, "wb") as f:
            fig.savefig(f, dpi=DPI, format=os.path.splitext(real)[1][1:] or "png")
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, real)
    except OSError as e:
        raise SystemExit(f"breccia plot: cannot write {path}: {e.strerror or e}")
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    plt.close(fig)
    return path


def note(fig, text, fontsize=9):
    """Explanatory lines under the panels (room for them is made by the layout),
    wrapped to the figure's width: one long line is cut off at both edges."""
    import textwrap
    # A 9 pt character of DejaVu Sans is about 0.55 em wide on average; keep a margin.
    per_line = int(0.9 * fig.get_figwidth() * 72 / (0.55 * fontsize))
    fig.supxlabel(textwrap.fill(text, per_line), fontsize=fontsize, color="#444444")
