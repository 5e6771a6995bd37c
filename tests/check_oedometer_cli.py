#!/usr/bin/python3
"""End-to-end checks of an oedometer campaign (test = "oedometer") through the
CLI, registered by tests/oedometer.cmake, one ctest per check.

    check_oedometer_cli.py CHECK --breccia EXE --work DIR --source SRC

quick:   `breccia run examples/oedometer.toml --quick` in under a minute: every
         table and figure, every CSV and JSON file parsed, docs/outputs.md
         naming every column and key.
units:   the same campaign as plan units: `breccia plan`, `run --test` for
         each, `merge` (a missing unit named, exit 3, then the quick run's
         tables); a test resumed from its checkpoint by `breccia resume`; a
         run record replayed bit for bit.
refuse:  bad oedometer scenarios and options are refused naming the key, and
         nothing is written.
Exit 0 pass, 1 fail.
"""
import argparse
import glob
import os
import re
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import check_cli  # noqa: E402
from check_cli import check, check_csv_file, check_json_file, fresh, run, strict_json  # noqa: E402

check_cli.TEXT_COLUMNS.update({"name", "kind", "series", "stage", "state_hash"})


def oedometer(a):
    return os.path.join(a.source, "examples", "oedometer.toml")


def do_quick(a):
    d = fresh(a.work, "oedometer-quick")
    out = os.path.join(d, "out")
    t0 = time.monotonic()
    r = run([a.breccia, "run", oedometer(a), "--quick", "--out", out])
    wall = time.monotonic() - t0
    check(r.returncode == 0, f"breccia run examples/oedometer.toml --quick exits 0 ({r.stderr[-400:]})")
    check(wall < 60.0, f"the quick oedometer campaign takes under a minute ({wall:.1f} s)")
    lines = [l for l in r.stdout.splitlines() if "stages (" in l]
    check(len(lines) == 2, f"one line per test: A and B ({len(lines)})")
    for f in ["oedometer.csv", "oedometer_stages.csv", "oedometer.md", "manifest.json", "plan.json", "breccia.log"]:
        check(os.path.isfile(os.path.join(out, f)), f"{f} written")
    jsons, csvs = [], []
    for root, _, files in os.walk(out):
        for f in files:
            p = os.path.join(root, f)
            (jsons if f.endswith(".json") else csvs if f.endswith(".csv") else []).append(p)
    check(len(csvs) == 2 * 4 + 2, f"stages, grading, curve and breaks CSV per test and the two tables ({len(csvs)})")
    for p in sorted(csvs):
        check_csv_file(p)
    docs = {p: check_json_file(p) for p in sorted(jsons)}
    tests = check_csv_file(os.path.join(out, "oedometer.csv"))
    check([t["name"] for t in tests] == ["A_oedometer", "B_oedometer"], "oedometer.csv: A and B")
    stages = check_csv_file(os.path.join(out, "oedometer_stages.csv"))
    # --quick: 0.25 to 4 MPa, one stage per doubling, back down: 9 stages per test.
    check(len(stages) == 18, f"oedometer_stages.csv: 9 stages per test ({len(stages)})")
    for s in stages:
        e, n = float(s["void_ratio"]), float(s["porosity"])
        check(abs(n - e / (1 + e)) < 1e-6, f"{s['name']} stage {s['stage']}: porosity = e / (1 + e)")
        if s["balanced"] == "1":
            check(abs(float(s["sigma_v_pa"]) / float(s["target_pa"]) - 1) <= 0.03,
                  f"{s['name']} stage {s['stage']}: balanced within the quick run's tolerance of its target")
    a_rows = [s for s in stages if s["series"] == "A"]
    check(all(int(s["bonds_broken"]) == 0 and float(s["hardin_br"]) == 0 for s in a_rows),
          "series A: no bond, B_r = 0 at every stage")
    b_rows = [s for s in stages if s["series"] == "B"]
    check(int(b_rows[-1]["bonds_broken"]) > 0 and float(b_rows[-1]["hardin_br"]) > 0, "series B breaks: B_r > 0")
    summ = docs.get(os.path.join(out, "B_oedometer", "summary.json")) or {}
    check(summ.get("test") == "oedometer" and len(summ.get("stages", [])) == 9, "a test's summary.json says what it is")
    grading = check_csv_file(os.path.join(out, "B_oedometer", "grading.csv"))
    sieves = len(summ.get("sieves_m", []))
    check(sieves == 24 and len(grading) == 10 * sieves, "grading.csv: the initial grading and each stage's")
    figs = sorted(os.path.basename(p) for p in glob.glob(os.path.join(out, "figures", "*.png")))
    for f in ["oedometer_e_log_sigma.png", "oedometer_grading.png", "oedometer_breakage.png"]:
        check(f in figs, f"figure {f}")
    fig2 = os.path.join(d, "fig2")
    r = run([a.breccia, "plot", out, "--out", fig2])
    check(r.returncode == 0 and len(glob.glob(os.path.join(fig2, "oedometer_*.png"))) == 3,
          "breccia plot of an oedometer folder draws its three figures")
    doc = open(os.path.join(a.source, "docs", "outputs.md")).read()
    named = set(re.findall(r"`([a-z0-9_]+)`", doc))
    for f in ["oedometer.csv", "oedometer_stages.csv", "B_oedometer/stages.csv", "B_oedometer/grading.csv",
              "B_oedometer/curve.csv"]:
        cols = open(os.path.join(out, f)).readline().strip().split(",")
        missing = [c for c in cols if c not in named]
        check(not missing, f"docs/outputs.md names every column of {f} (missing {missing})")
    keys = list(strict_json(open(os.path.join(out, "B_oedometer", "summary.json")).read()))
    missing = [k for k in keys if k not in named]
    check(not missing, f"docs/outputs.md names every key of B_oedometer/summary.json (missing {missing})")
    r = run([a.breccia, "inspect", "--json", os.path.join(out, "B_oedometer", "final.brc")])
    try:
        check(strict_json(r.stdout)["stage"].startswith("oedometer done"), "inspect: an oedometer checkpoint says so")
    except (ValueError, KeyError) as e:
        check(False, f"inspect --json of an oedometer test is JSON with its stage ({e})")


def do_units(a):
    d = fresh(a.work, "oedometer-units")
    ref = os.path.join(d, "ref")
    r = run([a.breccia, "run", oedometer(a), "--quick", "--out", ref])
    check(r.returncode == 0, "the reference quick run exits 0")
    plan = os.path.join(d, "plan")
    r = run([a.breccia, "plan", oedometer(a), "--quick", "--out", plan, "--checkpoint-every", "7000"])
    check(r.returncode == 0 and "2 tests" in r.stdout, f"breccia plan: 2 units ({r.stdout}{r.stderr})")
    specs = open(os.path.join(plan, "tests.txt")).read().split()
    check(len(specs) == 2, "tests.txt lists 2 spec files")
    rec = os.path.join(d, "A.brr")
    r = run([a.breccia, "run", "--test", os.path.join(plan, specs[0]), "--record", rec])
    check(r.returncode == 0 and "state_hash=" in r.stdout, "run --test of A with a run record")
    r = run([a.breccia, "merge", plan])
    check(r.returncode == 3 and "missing B_oedometer" in r.stderr, "merge with a unit missing: exit 3, named")
    check("incomplete campaign" in open(os.path.join(plan, "oedometer.md")).read(),
          "oedometer.md says the campaign is incomplete")
    r = run([a.breccia, "run", "--test", os.path.join(plan, specs[1])])
    check(r.returncode == 0, "run --test of B")
    r = run([a.breccia, "merge", plan])
    check(r.returncode == 0 and "oedometer.csv" in r.stdout, "merge of the complete plan exits 0")
    for f in ["oedometer.csv", "oedometer_stages.csv"]:
        check(open(os.path.join(plan, f)).read() == open(os.path.join(ref, f)).read(),
              f"the units' {f} is the campaign's, byte for byte")
    r = run([a.breccia, "replay", rec])
    check(r.returncode == 0, f"replay of A's run record: bit-identical ({r.stdout[-300:]}{r.stderr[-300:]})")
    # B cut after a checkpoint: `breccia resume` finishes it in its folder with
    # the uninterrupted run's hash and tables.
    g = os.path.join(plan, "B_oedometer")
    want = strict_json(open(os.path.join(g, "summary.json")).read())["state_hash"]
    stages = open(os.path.join(g, "stages.csv")).read()
    curve = open(os.path.join(g, "curve.csv")).read()
    check(os.path.isfile(os.path.join(g, "checkpoint.brc")), "a periodic checkpoint of the test")
    for f in [os.path.join(g, "summary.json"), os.path.join(g, "final.brc"), os.path.join(plan, "oedometer.csv")]:
        os.remove(f)
    r = run([a.breccia, "resume", os.path.join(g, "checkpoint.brc")])
    check(r.returncode == 0 and f"state_hash={want}" in r.stdout, "resume finishes the test with its hash")
    check(open(os.path.join(g, "stages.csv")).read() == stages, "the resumed test's stages.csv is the same")
    check(open(os.path.join(g, "curve.csv")).read() == curve, "the resumed test's curve.csv is the same")
    check(os.path.isfile(os.path.join(plan, "oedometer.csv")) and
          open(os.path.join(plan, "oedometer.csv")).read() == open(os.path.join(ref, "oedometer.csv")).read(),
          "the last test resumed to its end writes the campaign's oedometer.csv again")
    r = run([a.breccia, "resume", os.path.join(g, "final.brc")])
    check(r.returncode != 0 and "finished" in r.stderr, "resuming a finished oedometer test is refused, saying why")


def do_refuse(a):
    d = fresh(a.work, "oedometer-refuse")
    base = open(oedometer(a)).read()
    listed = base.replace("stress_start_mpa = 0.25\nstress_end_mpa = 64.0\nstages_per_doubling = 2\n", "")
    cases = [
        ("a list that does not rise", listed.replace("[oedometer]\n", "[oedometer]\nstresses_mpa = [1.0, 4.0, 2.0]\n"),
         "oedometer.stresses_mpa"),
        ("a repeated stress", listed.replace("[oedometer]\n", "[oedometer]\nstresses_mpa = [1.0, 1.0]\n"),
         "oedometer.stresses_mpa"),
        ("a stress <= 0", listed.replace("[oedometer]\n", "[oedometer]\nstresses_mpa = [0.0, 1.0]\n"),
         "oedometer.stresses_mpa[0]"),
        ("end below start", base.replace("stress_end_mpa = 64.0", "stress_end_mpa = 0.1"), "oedometer.stress_end_mpa"),
        ("list and start", base.replace("[oedometer]\n", "[oedometer]\nstresses_mpa = [1.0, 2.0]\n"),
         "oedometer.stress_start_mpa"),
        ("tolerance 0", base.replace("tolerance = 0.01              #", "tolerance = 0.0 #"), "oedometer.tolerance"),
        ("tolerance 0.9", base.replace("tolerance = 0.01              #", "tolerance = 0.9 #"), "oedometer.tolerance"),
        ("unload above the last", base.replace("# unload_to_mpa = 0.25", "unload_to_mpa = 100.0"),
         "oedometer.unload_to_mpa"),
        ("an unknown key", base.replace("[oedometer]\n", "[oedometer]\nstages_per_decade = 3\n"),
         "oedometer.stages_per_decade"),
        ("gravity", base.replace("[boundary]\n", "[simulation]\ngravity = [0.0, -9.81]\n\n[boundary]\n"),
         "simulation.gravity"),
        ("flexible", base.replace('kind = "walls"', 'kind = "flexible"'), "boundary.kind"),
        ("sigma3", base.replace('series = ["A", "B"]', 'series = ["A", "B"]\nsigma3_mpa = [1.0]'),
         "campaign.sigma3_mpa"),
        ("shear", base + "\n[shear]\nfinal_strain = 0.1\n", "shear"),
        ("oedometer keys for a biaxial test", base.replace('test = "oedometer"', 'test = "biaxial"'), "oedometer"),
    ]
    for what, text, key in cases:
        p = os.path.join(d, "bad.toml")
        with open(p, "w") as f:
            f.write(text)
        out = os.path.join(d, "out")
        r = run([a.breccia, "run", p, "--out", out])
        check(r.returncode != 0 and key in r.stderr and not os.path.exists(out),
              f"{what}: refused naming {key}, nothing written ({r.stderr.strip()[:200]})")
    out = os.path.join(d, "out")
    for opt in (["--sigma3", "1"], ["--dump-every", "100"]):
        r = run([a.breccia, "run", oedometer(a)] + opt + ["--out", out])
        check(r.returncode != 0 and opt[0] in r.stderr and not os.path.exists(out),
              f"{opt[0]} is refused for an oedometer campaign, nothing written")


CHECKS = {"quick": do_quick, "units": do_units, "refuse": do_refuse}


def main():
    p = argparse.ArgumentParser()
    p.add_argument("check", choices=sorted(CHECKS))
    p.add_argument("--breccia", required=True)
    p.add_argument("--work", required=True)
    p.add_argument("--source", required=True)
    a = p.parse_args()
    os.makedirs(a.work, exist_ok=True)
    CHECKS[a.check](a)
    print(f"{len(check_cli.failures)} failure(s)")
    return 1 if check_cli.failures else 0


if __name__ == "__main__":
    sys.exit(main())
