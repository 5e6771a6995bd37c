"""A picture of one state (the paper's fig. 2), from `breccia snapshot --json`."""
import json
import sys

import numpy as np
import matplotlib.pyplot as plt
from matplotlib.collections import LineCollection, PolyCollection
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

import plot_style

MODE_NAME = {1: "tension", 2: "compression", 3: "shear"}
MODE_COLOUR = {1: "#d62728", 2: "#1f3fbf", 3: "#e08a00"}
# A qualitative palette; ids are scrambled over it so neighbours differ.
_PALETTE = np.vstack([plt.cm.tab20(np.linspace(0, 1, 20)), plt.cm.Pastel1(np.linspace(0, 1, 9)),
                      plt.cm.Set3(np.linspace(0, 1, 12))])


def kilo(v):
    """A force per metre of thickness in kN/m, without an exponent."""
    return f"{v / 1e3:.0f}" if v >= 1e5 else f"{v / 1e3:.3g}"


def load_state(path):
    with open(path) as f:
        return json.load(f)


def id_colours(ids):
    ids = np.asarray(ids, dtype=np.int64)
    c = _PALETTE[(ids * 7919 + 13) % len(_PALETTE)].copy()
    c[:, 3] = 0.9
    return c


def snapshot_axes():
    """A figure of the standard size: the picture, and a narrow column for its legend."""
    fig, axes = plot_style.figure(1, 2, gridspec_kw={"width_ratios": [4.2, 1.0]})
    axes[0][1].axis("off")
    return fig, axes[0][0], axes[0][1]


def draw_state(ax, st, color="base", forces=True, legend_ax=None):
    """Polygons, cracks (broken bonds) and force chains on `ax` (the legend on
    `legend_ax`, when given); returns a summary line."""
    b = st["bodies"]
    vx, vy = np.asarray(b["vx"]), np.asarray(b["vy"])
    polys = [np.column_stack((vx[s:s + n], vy[s:s + n])) for s, n in zip(b["vbegin"], b["vcount"])]
    ids = b["fragment"] if color == "fragment" else b["base"]
    ax.add_collection(PolyCollection(polys, facecolors=id_colours(ids), edgecolors="#505050", linewidths=0.25,
                                     zorder=1))
    handles = []
    # Force chains: a line between the centroids of two bodies in contact,
    # width proportional to the normal force.
    c = st["contacts"]
    fn = np.nan_to_num(np.asarray(c["fn"], dtype=float))
    # Only contacts between fragments: two sub-particles of one fragment that
    # touch without a bond are inside a grain, not part of a chain.
    on = (fn > 0) & (np.asarray(c["between_fragments"], dtype=int) == 1)
    fmax = float(fn[on].max()) if on.any() else 0.0
    if forces and fmax > 0:
        x, y = np.asarray(b["x"]), np.asarray(b["y"])
        i, j = np.asarray(c["i"], dtype=int), np.asarray(c["j"], dtype=int)
        segs = np.stack([np.column_stack((x[i[on]], y[i[on]])), np.column_stack((x[j[on]], y[j[on]]))], axis=1)
        ax.add_collection(LineCollection(segs, linewidths=0.2 + 4.0 * fn[on] / fmax, colors="black", alpha=0.85,
                                         capstyle="round", zorder=3))
        handles.append(Line2D([], [], color="black", lw=2.0,
                              label=f"force chain: centroid to\ncentroid, width ∝ normal\nforce (widest {kilo(fmax)} kN/m)"))
    # Broken bonds: the shared edge the bond sat on, coloured by failure mode.
    d = st["bonds"]
    mode = np.asarray(d["mode"], dtype=int)
    for m in (1, 2, 3):
        sel = mode == m
        if not sel.any():
            continue
        segs = np.stack([np.column_stack((np.asarray(d["x0"])[sel], np.asarray(d["y0"])[sel])),
                         np.column_stack((np.asarray(d["x1"])[sel], np.asarray(d["y1"])[sel]))], axis=1)
        ax.add_collection(LineCollection(segs, linewidths=2.2, colors=MODE_COLOUR[m], zorder=4))
        handles.append(Line2D([], [], color=MODE_COLOUR[m], lw=2.2,
                              label=f"broken bond, {MODE_NAME[m]}:\n{int(sel.sum())}, drawn on its edge"))
    allv = np.column_stack((vx, vy)) if vx.size else np.zeros((1, 2))
    lo, hi = allv.min(axis=0), allv.max(axis=0)
    pad = 0.03 * max(hi - lo) if vx.size else 1.0
    ax.set_xlim(lo[0] - pad, hi[0] + pad)
    ax.set_ylim(lo[1] - pad, hi[1] + pad)
    ax.set_autoscale_on(False)  # the walls are drawn across the view, not into it
    # Walls: the lines n.p = offset inside the view.
    w = st.get("walls", {})
    for nx, ny, off in zip(w.get("nx", []), w.get("ny", []), w.get("offset", [])):
        if abs(ny) > abs(nx):
            xs = np.array(ax.get_xlim())
            ax.plot(xs, (off - nx * xs) / ny, color="#404040", lw=2.5, zorder=2)
        else:
            ys = np.array(ax.get_ylim())
            ax.plot((off - ny * ys) / nx, ys, color="#404040", lw=2.5, zorder=2)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    n = st["counts"]
    broken = n["bonds"] - n["bonds_intact"]
    kind = "fragment" if color == "fragment" else "base particle"
    handles.insert(0, Patch(facecolor=_PALETTE[3], edgecolor="#505050",
                            label=f"sub-particles,\none colour per {kind}"))
    if w.get("nx"):
        handles.append(Line2D([], [], color="#404040", lw=2.5, label="wall"))
    if legend_ax is not None:
        legend_ax.legend(handles=handles, loc="upper left", frameon=False, fontsize=10)
    return (f"{n['bodies']} sub-particles, {n['base_particles']} base particles, {n['fragments']} fragments; "
            f"bonds broken {broken} of {n['bonds']}; {n['contacts']} contacts")


def run(json_path, out, color, title="", forces=True):
    try:
        st = load_state(json_path)
    except (OSError, ValueError) as e:
        print(f"breccia snapshot: cannot read {json_path}: {e}", file=sys.stderr)
        return 2
    fig, ax, lax = snapshot_axes()
    summary = draw_state(ax, st, color, forces, lax)
    head = title or f"{st.get('file', '')}: step {st['step']:.0f}, t = {st['time_s']:.4g} s"
    ax.set_title(f"{head}\n{summary}", fontsize=11)
    plot_style.save(fig, out)
    print(f"wrote {out}")
    return 0
