#!/usr/bin/python3
"""Checks of `breccia plot`, `breccia snapshot` and `breccia export --vtk`
(registered by tests/plot.cmake; one campaign run is shared by the checks).

    test_plot_outputs.py CHECK --breccia EXE --work DIR

CHECK: run (the quick campaign, the fixture), figures, not_campaign,
missing_package, snapshot, vtk, captions, lower_bounds. Exit 0 pass, 1 fail.
"""
import argparse
import json
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

WIDTH, HEIGHT = 1800, 1200
CAMPAIGN_FIGURES = ["fig3_sin_phi.png", "fig4_volumetric_strain.png", "fig5_breakage.png",
                    "fig6_coordination.png", "fig7_fabric_a.png", "fig8_force_anisotropy.png",
                    "eq7_vs_measured.png", "rose_contact_normals.png", "rose_normal_force.png",
                    "rose_tangential_force.png", "grading_B.png", "table3_friction_angle.png"]
failures = []


def check(cond, what):
    print(("ok:   " if cond else "FAIL: ") + what)
    if not cond:
        failures.append(what)
    return cond


def run(cmd, **kw):
    print("$ " + " ".join(cmd))
    r = subprocess.run(cmd, capture_output=True, text=True, errors="replace", timeout=600, **kw)
    if r.stdout.strip():
        print(r.stdout.strip()[-3000:])
    if r.stderr.strip():
        print("[stderr] " + r.stderr.strip()[-3000:])
    return r


def check_png(path, width=WIDTH, height=HEIGHT):
    """A PNG (signature, IHDR) of the given size whose pixels are not all alike."""
    name = os.path.basename(path)
    if not check(os.path.isfile(path), f"{name} exists"):
        return
    with open(path, "rb") as f:
        head = f.read(33)
    ok = check(head[:8] == b"\x89PNG\r\n\x1a\n" and head[12:16] == b"IHDR", f"{name} is a PNG")
    if not ok:
        return
    w, h = struct.unpack(">II", head[16:24])
    check((w, h) == (width, height), f"{name} is {width}x{height} (is {w}x{h})")
    import numpy as np
    import matplotlib.image as mpimg
    px = mpimg.imread(path)[::3, ::3, :3]            # every 9th pixel is plenty
    ink = float((px.min(axis=2) < 0.9).mean())      # share of pixels that are not (near) white
    rgb = (px.reshape(-1, 3) * 255).astype(np.uint32)
    colours = len(np.unique((rgb[:, 0] << 16) | (rgb[:, 1] << 8) | rgb[:, 2]))
    check(ink > 0.01 and colours > 8, f"{name} is not blank ({100 * ink:.1f} % inked, {colours} colours)")


def campaign_dir(work):
    return os.path.join(work, "campaign")


def final_checkpoints(work):
    d = campaign_dir(work)
    return sorted(os.path.join(d, t, "final.brc") for t in os.listdir(d)
                  if os.path.isfile(os.path.join(d, t, "final.brc")))


def do_run(a):
    d = campaign_dir(a.work)
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(a.work, exist_ok=True)
    r = run([a.breccia, "run", "--quick", "--literal", "--force", "--out", d, "--jobs", "2"])
    # A test that fails (diverges) is the physics tests' business; what the
    # figures need is the campaign's files. Exit 1 means "some test failed".
    check(r.returncode in (0, 1), f"breccia run --quick exits 0 or 1 (got {r.returncode})")
    if r.returncode == 1:
        print("note: some tests of the quick campaign failed; the figures are checked with what it wrote")
    check(os.path.isfile(os.path.join(d, "table3.csv")), "table3.csv written")
    check(len(final_checkpoints(a.work)) > 0, "at least one test wrote final.brc")


def do_figures(a):
    d = campaign_dir(a.work)
    out = os.path.join(a.work, "figures")
    shutil.rmtree(out, ignore_errors=True)
    r = run([a.breccia, "plot", d, "--out", out])
    check(r.returncode == 0, "breccia plot exits 0")
    check(f"figures: {out}" in r.stdout, "breccia plot says where the figures are")
    for name in CAMPAIGN_FIGURES:
        check_png(os.path.join(out, name))
    for brc in final_checkpoints(a.work):
        test = os.path.basename(os.path.dirname(brc))
        check_png(os.path.join(out, f"snapshot_{test}_final.png"))


def do_not_campaign(a):
    with tempfile.TemporaryDirectory() as empty:
        open(os.path.join(empty, "notes.txt"), "w").write("not a campaign\n")
        r = run([a.breccia, "plot", empty])
        check(r.returncode != 0, "breccia plot on a folder that is not a campaign's fails")
        check("is not the output folder of a campaign" in r.stderr and "breccia run" in r.stderr,
              "and says so, and how to make one")
        check(not os.path.exists(os.path.join(empty, "figures")), "and writes nothing")
        r = run([a.breccia, "plot", os.path.join(empty, "missing")])
        check(r.returncode != 0 and "is not a folder" in r.stderr, "breccia plot on a missing folder fails clearly")


def do_missing_package(a):
    # A numpy that cannot be imported, first on the path: the message must name
    # the Debian package to install.
    with tempfile.TemporaryDirectory() as fake:
        os.makedirs(os.path.join(fake, "numpy"))
        with open(os.path.join(fake, "numpy", "__init__.py"), "w") as f:
            f.write("raise ImportError('No module named numpy (test stand-in)')\n")
        env = dict(os.environ, PYTHONPATH=fake)
        r = run([a.breccia, "plot", campaign_dir(a.work)], env=env)
        check(r.returncode == 3, f"a missing numpy: exit 3 (got {r.returncode})")
        check("python3-numpy" in r.stderr and "apt-get install" in r.stderr, "the message names python3-numpy")


def do_snapshot(a):
    cks = final_checkpoints(a.work)
    if not check(len(cks) > 0, "a final.brc to draw"):
        return
    brc = next((c for c in cks if "/B_" in c), cks[0])
    out = os.path.join(a.work, "snapshot")
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)
    for colour in ("base", "fragment"):
        png = os.path.join(out, f"snap_{colour}.png")
        r = run([a.breccia, "snapshot", brc, "-o", png, "--color", colour])
        check(r.returncode == 0, f"breccia snapshot --color {colour} exits 0")
        check_png(png)
    js, rose = os.path.join(out, "state.json"), os.path.join(out, "rose.csv")
    r = run([a.breccia, "snapshot", brc, "--json", js, "--rose-csv", rose, "--bins", "24"])
    check(r.returncode == 0, "breccia snapshot --json --rose-csv exits 0")
    st = json.load(open(js))
    counts = inspect_counts(a, brc)
    check(st["counts"]["bodies"] == counts["bodies"] == len(st["bodies"]["x"]), "JSON: bodies as inspect says")
    check(st["counts"]["contacts"] == counts["contacts"] == len(st["contacts"]["fn"]), "JSON: contacts")
    check(st["counts"]["bonds"] == counts["bonds"] == len(st["bonds"]["mode"]), "JSON: bonds")
    rows = open(rose).read().strip().split("\n")
    check(rows[0].startswith("theta_lo_rad,") and len(rows) == 25, "rose CSV: header and 24 sectors")
    total = sum(float(r.split(",")[2]) for r in rows[1:])
    check(abs(total - 1.0) < 1e-9 or total == 0.0, f"rose CSV: fractions sum to 1 (got {total})")
    r = run([a.breccia, "snapshot", brc])
    check(r.returncode != 0 and "nothing to write" in r.stderr, "breccia snapshot without an output fails clearly")


def inspect_counts(a, brc):
    r = run([a.breccia, "inspect", "--json", brc])
    return json.loads(r.stdout)["counts"]


def do_vtk(a):
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy
    cks = final_checkpoints(a.work)
    if not check(len(cks) > 0, "a final.brc to export"):
        return
    brc = next((c for c in cks if "/B_" in c), cks[0])
    out = os.path.join(a.work, "vtk")
    shutil.rmtree(out, ignore_errors=True)
    r = run([a.breccia, "export", brc, "--vtk", out])
    check(r.returncode == 0, "breccia export --vtk exits 0")
    counts = inspect_counts(a, brc)
    st_json = os.path.join(a.work, "vtk-state.json")
    run([a.breccia, "snapshot", brc, "--json", st_json])
    vertices = json.load(open(st_json))["counts"]["vertices"]

    def read(name):
        rd = vtk.vtkXMLPolyDataReader()
        rd.SetFileName(os.path.join(out, name))
        rd.Update()
        check(rd.GetErrorCode() == 0, f"{name} reads back with vtkXMLPolyDataReader")
        return rd.GetOutput()

    def arrays(pd):
        cd = pd.GetCellData()
        return {cd.GetArrayName(k): cd.GetArray(k) for k in range(cd.GetNumberOfArrays())}

    nb, nc, nw, nd = counts["bodies"], counts["contacts"], counts["wall_contacts"], counts["bonds"]
    b = read("final_bodies.vtp")
    check(b.GetNumberOfPolys() == nb == b.GetNumberOfCells(), f"bodies: {nb} polygons")
    check(b.GetNumberOfPoints() == vertices, f"bodies: {vertices} points (every vertex)")
    arr = arrays(b)
    want = {"body_id": 1, "base": 1, "fragment": 1, "material": 1, "base_broken": 1, "area": 1, "velocity": 3,
            "angular_velocity": 1, "stress": 9, "mean_stress": 1, "shear_stress": 1}
    for name, comps in want.items():
        ok = name in arr and arr[name].GetNumberOfTuples() == nb and arr[name].GetNumberOfComponents() == comps
        check(ok, f"bodies: cell array {name} ({nb} x {comps})")
    check(len(arr) == len(want), f"bodies: {len(want)} cell arrays (got {len(arr)})")
    if "body_id" in arr:
        check((vtk_to_numpy(arr["body_id"]) == range(nb)).all(), "bodies: body_id is 0..n-1")
    t = b.GetFieldData().GetArray("TimeValue")
    check(t is not None and t.GetNumberOfTuples() == 1, "bodies: TimeValue field")
    c = read("final_contacts.vtp")
    check(c.GetNumberOfLines() == nc + nw and c.GetNumberOfPoints() == 2 * (nc + nw),
          f"contacts: {nc} + {nw} wall contacts as lines of 2 points")
    arr = arrays(c)
    for name, comps in {"body_i": 1, "body_j": 1, "kind": 1, "between_fragments": 1, "fn": 1, "ft": 1,
                        "normal": 3, "force": 3, "contact_point": 3, "depth": 1}.items():
        check(name in arr and arr[name].GetNumberOfTuples() == nc + nw and arr[name].GetNumberOfComponents() == comps,
              f"contacts: cell array {name}")
    if "fn" in arr and nc:
        check((vtk_to_numpy(arr["fn"]) >= 0).all(), "contacts: fn >= 0")
    d = read("final_bonds.vtp")
    check(d.GetNumberOfLines() == nd and d.GetNumberOfPoints() == 2 * nd, f"bonds: {nd} lines")
    arr = arrays(d)
    for name in ("bond_id", "body_i", "body_j", "base", "intact", "mode", "fn", "fs", "moment", "length"):
        check(name in arr and arr[name].GetNumberOfTuples() == nd, f"bonds: cell array {name}")
    if "intact" in arr:
        check(int(vtk_to_numpy(arr["intact"]).sum()) == counts["bonds_intact"], "bonds: intact flags as inspect says")
    # The walls, as segments that span the bodies (a wall is dot(p, n) = offset).
    nwalls = counts["walls"]
    wl = read("final_walls.vtp")
    check(wl.GetNumberOfLines() == nwalls == 4 and wl.GetNumberOfPoints() == 2 * nwalls, f"walls: {nwalls} lines")
    arr = arrays(wl)
    for name, comps in {"wall_id": 1, "mode": 1, "normal": 3, "offset": 1, "velocity": 1, "force_n": 1,
                        "force_t": 1, "stress": 1, "target_stress": 1, "contacts": 1}.items():
        check(name in arr and arr[name].GetNumberOfTuples() == nwalls and arr[name].GetNumberOfComponents() == comps,
              f"walls: cell array {name}")
    if "normal" in arr and "offset" in arr:
        import numpy as np
        pts = vtk_to_numpy(wl.GetPoints().GetData())
        nrm, off = vtk_to_numpy(arr["normal"]), vtk_to_numpy(arr["offset"])
        on_line = all(abs(float(np.dot(pts[2 * k + e], nrm[k])) - off[k]) < 1e-9 * max(1.0, abs(off[k]))
                      for k in range(nwalls) for e in (0, 1))
        check(on_line, "walls: both ends on the wall's line")
        bpts = vtk_to_numpy(b.GetPoints().GetData())
        covers = all(
            min(float(np.dot(pts[2 * k], [-nrm[k][1], nrm[k][0], 0])), float(np.dot(pts[2 * k + 1], [-nrm[k][1], nrm[k][0], 0])))
            <= float((bpts @ np.array([-nrm[k][1], nrm[k][0], 0])).min()) for k in range(nwalls))
        check(covers, "walls: each segment spans the bodies")
    # Point data for glyphs: one vertex per body at its centroid.
    ce = read("final_centroids.vtp")
    check(ce.GetNumberOfVerts() == nb and ce.GetNumberOfPoints() == nb, f"centroids: {nb} vertices")
    pd = ce.GetPointData()
    parr = {pd.GetArrayName(k): pd.GetArray(k) for k in range(pd.GetNumberOfArrays())}
    for name, comps in {"body_id": 1, "base": 1, "fragment": 1, "velocity": 3, "angular_velocity": 1,
                        "radius": 1, "mean_stress": 1}.items():
        check(name in parr and parr[name].GetNumberOfTuples() == nb and parr[name].GetNumberOfComponents() == comps,
              f"centroids: point array {name}")
    check(pd.GetVectors() is not None and pd.GetVectors().GetName() == "velocity",
          "centroids: velocity is the active vector (for Glyph)")
    pvd = ET.parse(os.path.join(out, "series.pvd")).getroot()
    sets = pvd.findall("./Collection/DataSet")
    check(pvd.get("type") == "Collection" and len(sets) == 5 and sorted(int(x.get("part")) for x in sets) == list(range(5)),
          "series.pvd: a collection of the 5 parts")
    check(all(os.path.isfile(os.path.join(out, s.get("file"))) for s in sets), "series.pvd: its files exist")


def do_captions(a):
    """Every caption fits its figure (the layout wraps it) and every force is
    labelled per metre of thickness (kN/m)."""
    import re
    import matplotlib
    matplotlib.use("Agg")
    here = os.path.dirname(os.path.abspath(__file__))
    sys.path.insert(0, here)
    import plot_style as ps
    long = ("Over fragments, counting the unbonded sub-particle contacts that carry force (two fragments touching at "
            "two points count twice); dashed: rattlers (fewer than 2 contacts, removed until none is left) dropped.")
    for ncols in (1, 3):
        fig, axes = ps.figure(1, ncols)
        for ax in axes[0]:
            ax.plot([0, 1], [0, 1])
        ps.note(fig, long)
        fig.canvas.draw()
        box = fig._supxlabel.get_window_extent(fig.canvas.get_renderer())
        W, H = fig.canvas.get_width_height()
        check(box.x0 >= 0 and box.x1 <= W and box.y0 >= 0, f"a long caption fits a figure of {ncols} panel(s) "
              f"({box.x0:.0f}..{box.x1:.0f} of {W} px)")
    bad = []
    for f in sorted(os.listdir(here)):
        if f.endswith(".py") and f != os.path.basename(__file__):
            for n, line in enumerate(open(os.path.join(here, f)), 1):
                if re.search(r"\bk?N\b(?!/m)(?! m\b)", line) and ("label" in line or "title" in line or '"' in line):
                    if re.search(r"[(\s]k?N[)\s,]", line):
                        bad.append(f"{f}:{n}: {line.strip()}")
    check(not bad, "forces in figures are per metre of thickness (kN/m): " + "; ".join(bad))


def do_lower_bounds(a):
    """A friction angle that is a lower bound (table3.csv: peak_reached 0;
    summary.json: peak_reached false) is marked as one: an open triangle and
    "≥" in table3_friction_angle.png, an open triangle at the curve's end in
    fig3_sin_phi.png; a peak that was reached is not."""
    import matplotlib
    matplotlib.use("Agg")
    import numpy as np
    here = os.path.dirname(os.path.abspath(__file__))
    sys.path.insert(0, here)
    import campaign_figures as cf
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "table3.csv")
        with open(path, "w") as f:
            f.write("series,sigma3_mpa,seed_index,seed,phi_peak_deg,axial_strain_at_peak,peak_reached,paper_phi_deg,"
                    "state_hash\nA,1,0,1,36.000,0.02500,1,36.2,aa\nB,1,0,1,30.000,0.05000,0,27.4,bb\n")
        table = cf.read_table3(path)
        check(table[("A", 1.0)]["still_rising"] == 0 and table[("B", 1.0)]["still_rising"] == 1,
              "read_table3 counts the samples still rising")
        e = np.linspace(0.0, 0.05, 51)
        tests = []
        for series, reached, sin in (("A", True, 0.59 * np.sin(np.pi * e / 0.05)), ("B", False, 0.5 * e / 0.05)):
            t = cf.Test(series, 1.0, d)
            t.curves = {"stage": np.ones_like(e), "axial_strain": e, "volumetric_strain": np.zeros_like(e),
                        "sin_phi_boundary": sin}
            t.table, t.summary = table[(series, 1.0)], {"peak_reached": reached}
            tests.append(t)
        figs = []
        cf.ps.save = lambda fig, target: figs.append(fig) or target
        cf.fig_table3(tests, table, d)
        ax, tx = figs[-1].axes[0], figs[-1].axes[1]
        marks = [l for l in ax.get_lines() if l.get_label().startswith("still rising")]
        check(len(marks) == 1 and list(marks[0].get_xdata()) == [1.0] and list(marks[0].get_ydata()) == [30.0],
              "table3_friction_angle.png: the one lower bound (B) has its mark")
        cells = [c.get_text().get_text() for c in tx.tables[0].get_celld().values()]
        check("≥ 30.0" in cells and "36.0" in cells and "≥ 36.0" not in cells, f"and '≥' in the table ({cells})")
        cf.fig_sin_phi(tests, d)
        tri = [(ax.get_title(), l.get_xdata()[0]) for ax in figs[-1].axes for l in ax.get_lines()
               if l.get_marker() == "^"]
        check(len(tri) == 1 and tri[0][1] == 5.0, f"fig3_sin_phi.png: a triangle at the end of B's curve only ({tri})")


def main():
    p = argparse.ArgumentParser()
    p.add_argument("check", choices=["run", "figures", "not_campaign", "missing_package", "snapshot", "vtk",
                                     "captions", "lower_bounds"])
    p.add_argument("--breccia", required=True)
    p.add_argument("--work", required=True)
    a = p.parse_args()
    globals()["do_" + a.check](a)
    if failures:
        print(f"{len(failures)} check(s) failed")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
