#!/usr/bin/env python3
"""examples/crushable_sand_*.toml: one material in every test kind (crush,
biaxial, oedometer).

A scenario holds one test kind, so the crushable sand's material is written
out in each of its files. This check fails when they drift apart: the same
[material], generation.vertices and generation.seed, and the same [series.B]
keys, except those only one test kind takes (the biaxial test's time step:
the crush derives its own from crush.dt_fraction). With --breccia it also
plans each file, so that each is a valid scenario of its kind.
"""
import argparse
import subprocess
import sys
import tempfile
import tomllib
from pathlib import Path

FILES = ["crushable_sand_crush.toml", "crushable_sand_biaxial.toml", "crushable_sand_oedometer.toml"]
KIND_ONLY = {"dt", "dt_critical_fraction"}  # series.B keys of one test kind (the crush derives its own step)


def load(path):
    with open(path, "rb") as f:
        return tomllib.load(f)


def material_of(s):
    g = s.get("generation", {})
    b = {k: v for k, v in s.get("series", {}).get("B", {}).items() if k not in KIND_ONLY}
    return {"material": s.get("material"), "vertices": g.get("vertices"), "seed": g.get("seed"), "series.B": b}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--source", required=True)
    ap.add_argument("--breccia")
    a = ap.parse_args()
    ex = Path(a.source) / "examples"
    scen = {f: load(ex / f) for f in FILES}
    ref = material_of(scen[FILES[0]])
    fail = 0
    if not ref["material"] or not ref["series.B"]:
        print(f"{FILES[0]}: no [material] or [series.B]")
        fail = 1
    for f in FILES[1:]:
        m = material_of(scen[f])
        for key in ref:
            if m[key] != ref[key]:
                print(f"{f}: {key} = {m[key]} differs from {FILES[0]}'s {ref[key]}")
                fail = 1
    kinds = {f: scen[f].get("test", "biaxial") for f in FILES}
    if sorted(kinds.values()) != ["biaxial", "crush", "oedometer"]:
        print(f"test kinds {kinds}: expected one crush, one biaxial and one oedometer file")
        fail = 1
    if a.breccia:
        with tempfile.TemporaryDirectory() as tmp:
            for f in FILES:
                r = subprocess.run([a.breccia, "plan", str(ex / f), "--out", str(Path(tmp) / f)],
                                   capture_output=True, text=True)
                if r.returncode != 0:
                    print(f"breccia plan {f} failed ({r.returncode}): {r.stderr.strip()}")
                    fail = 1
    print("crushable sand: the files agree" if not fail else "crushable sand: FAILED")
    return fail


if __name__ == "__main__":
    sys.exit(main())
