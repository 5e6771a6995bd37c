#!/usr/bin/python3
"""Figures of breccia's outputs (docs/figures.md).

    breccia_plot.py campaign DIR [--out FIGDIR] [--breccia EXE] [--no-snapshots]
    breccia_plot.py crush DIR [--out FIGDIR] [--breccia EXE] [--no-snapshots]
    breccia_plot.py oedometer DIR [--out FIGDIR]
    breccia_plot.py snapshot STATE.json -o OUT.png [--color base|fragment]

Normally called by `breccia plot DIR` and `breccia snapshot FILE -o OUT.png`.
Needs Debian's python3-numpy and python3-matplotlib; draws with the Agg backend
(no display). Exit status: 0 done, 1 error, 2 not a campaign folder / bad
input, 3 a Python package is missing.
"""
import argparse
import importlib
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REQUIRED = (("numpy", "python3-numpy"), ("matplotlib", "python3-matplotlib"))


def require_packages(who):
    """Exits 3 naming the Debian packages when numpy or matplotlib is missing."""
    missing = []
    for module, package in REQUIRED:
        try:
            importlib.import_module(module)
        except ImportError as e:
            missing.append((module, package, str(e)))
    if missing:
        mods = ", ".join(m for m, _, _ in missing)
        pkgs = " ".join(p for _, p, _ in missing)
        print(f"breccia {who}: the Python module(s) {mods} cannot be imported by {sys.executable} "
              f"({missing[0][2]}): install the Debian package(s): apt-get install {pkgs}", file=sys.stderr)
        sys.exit(3)
    import matplotlib
    matplotlib.use("Agg")


def main(argv):
    p = argparse.ArgumentParser(prog="breccia_plot.py", description=__doc__.split("\n")[0])
    sub = p.add_subparsers(dest="what", required=True)
    c = sub.add_parser("campaign", help="every figure of a campaign's output folder")
    c.add_argument("dir")
    c.add_argument("--out", help="figure folder (default DIR/figures)")
    c.add_argument("--breccia", default=os.environ.get("BRECCIA_EXE", ""),
                   help="the breccia program (reads the checkpoints for roses, grading and snapshots)")
    c.add_argument("--no-snapshots", action="store_true")
    k = sub.add_parser("crush", help="every figure of a crush campaign's folder (test = \"crush\")")
    k.add_argument("dir")
    k.add_argument("--out", help="figure folder (default DIR/figures)")
    k.add_argument("--breccia", default=os.environ.get("BRECCIA_EXE", ""))
    k.add_argument("--no-snapshots", action="store_true")
    d = sub.add_parser("oedometer", help="every figure of an oedometer campaign's folder (test = \"oedometer\")")
    d.add_argument("dir")
    d.add_argument("--out", help="figure folder (default DIR/figures)")
    d.add_argument("--breccia", default=os.environ.get("BRECCIA_EXE", ""))
    d.add_argument("--no-snapshots", action="store_true")
    s = sub.add_parser("snapshot", help="a picture of one state from `breccia snapshot --json`")
    s.add_argument("json")
    s.add_argument("-o", "--out", required=True)
    s.add_argument("--color", choices=("base", "fragment"), default="base")
    s.add_argument("--title", default="")
    s.add_argument("--no-forces", action="store_true")
    a = p.parse_args(argv)
    who = "snapshot" if a.what == "snapshot" else "plot"
    require_packages(who)
    sys.path.insert(0, HERE)
    if a.what == "crush" or (a.what == "campaign" and os.path.isfile(os.path.join(a.dir, "crush.csv"))):
        import crush_figures
        return crush_figures.run(a.dir, a.out, a.breccia, snapshots=not a.no_snapshots)
    if a.what == "oedometer" or (a.what == "campaign" and os.path.isfile(os.path.join(a.dir, "oedometer.csv"))):
        import oedometer_figures
        return oedometer_figures.run(a.dir, a.out)
    if a.what == "campaign":
        import campaign_figures
        return campaign_figures.run(a.dir, a.out, a.breccia, snapshots=not a.no_snapshots)
    import snapshot_figure
    return snapshot_figure.run(a.json, a.out, a.color, a.title, forces=not a.no_forces)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
