#!/usr/bin/python3
"""End-to-end checks of a crush campaign (test = "crush") through the CLI,
registered by tests/crush.cmake, one ctest per check.

    check_crush_cli.py CHECK --breccia EXE --work DIR --source SRC

quick:   `breccia run examples/crushing.toml --quick` in under a minute: every
         table and figure, every CSV and JSON file parsed, docs/outputs.md
         naming every column and key.
units:   the same campaign as plan units: `breccia plan`, `run --test` for
         each, `merge` (missing units named, exit 3, then the quick run's
         tables); a grain resumed from its checkpoint by `breccia resume`.
refuse:  bad crush scenarios and options are refused naming the key, and
         nothing is written.
files:   a crush's checkpoints: `breccia diff` compares their crush state
         and names the first field that differs; `inspect` shows the crush
         state and the Weibull strength factors, `export` each bond's factor.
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

check_cli.TEXT_COLUMNS.update({"name", "end"})


def crushing(a):
    return os.path.join(a.source, "examples", "crushing.toml")


def do_quick(a):
    d = fresh(a.work, "crush-quick")
    out = os.path.join(d, "out")
    t0 = time.monotonic()
    r = run([a.breccia, "run", crushing(a), "--quick", "--out", out])
    wall = time.monotonic() - t0
    check(r.returncode == 0, "breccia run examples/crushing.toml --quick exits 0")
    check(wall < 60.0, f"the quick crush campaign takes under a minute ({wall:.1f} s)")
    lines = [l for l in r.stdout.splitlines() if "F_peak=" in l]
    check(len(lines) == 24, f"one line per grain: 3 sizes x 8 grains ({len(lines)})")
    for f in ["crush.csv", "crush_sizes.csv", "crush_fit.json", "crush.md", "manifest.json", "plan.json",
              "breccia.log"]:
        check(os.path.isfile(os.path.join(out, f)), f"{f} written")
    jsons, csvs = [], []
    for root, _, files in os.walk(out):
        for f in files:
            p = os.path.join(root, f)
            (jsons if f.endswith(".json") else csvs if f.endswith(".csv") else []).append(p)
    check(len(csvs) == 2 * 24 + 2, f"curve.csv and breaks.csv per grain, crush.csv, crush_sizes.csv ({len(csvs)})")
    for p in sorted(csvs):
        check_csv_file(p)
    docs = {}
    for p in sorted(jsons):
        docs[p] = check_json_file(p)
    grains = check_csv_file(os.path.join(out, "crush.csv"))
    check(len(grains) == 24, "crush.csv: 24 grains")
    check(all(float(g["sigma_pa"]) > 0 and 0 < float(g["survival_probability"]) < 1 for g in grains),
          "crush.csv: every sigma > 0 and P_s in (0, 1)")
    sizes = check_csv_file(os.path.join(out, "crush_sizes.csv"))
    check(len(sizes) == 3 and all(float(z["weibull_m"]) > 0 and float(z["weibull_m_lo"]) < float(z["weibull_m"])
                                  < float(z["weibull_m_hi"]) for z in sizes),
          "crush_sizes.csv: three sizes, each with m inside its interval")
    fit = docs.get(os.path.join(out, "crush_fit.json")) or {}
    check(fit.get("size_effect", {}).get("sizes") == 3 and
          fit["size_effect"].get("slope_ln_sigma0_ln_d") is not None, "crush_fit.json: the size effect over 3 sizes")
    summ = docs.get(os.path.join(out, "B_d0.2m_g1", "summary.json")) or {}
    check(summ.get("test") == "crush" and summ.get("diameter_m") == 0.2 and summ.get("fragments", 0) >= 1,
          "a grain's summary.json says what it is")
    figs = sorted(os.path.basename(p) for p in glob.glob(os.path.join(out, "figures", "*.png")))
    for f in ["crush_weibull.png", "crush_size_effect.png", "crush_force_displacement.png",
              "crush_snapshot_d0.1m.png"]:
        check(f in figs, f"figure {f}")
    fig2 = os.path.join(d, "fig2")
    r = run([a.breccia, "plot", out, "--out", fig2, "--no-snapshots"])
    check(r.returncode == 0 and len(glob.glob(os.path.join(fig2, "crush_*.png"))) == 3,
          "breccia plot of a crush folder draws its three figures")
    # docs/outputs.md names every column and key of the crush files.
    doc = open(os.path.join(a.source, "docs", "outputs.md")).read()
    named = set(re.findall(r"`([a-z0-9_]+)`", doc))
    for f in ["crush.csv", "crush_sizes.csv", "B_d0.2m_g1/curve.csv"]:
        cols = open(os.path.join(out, f)).readline().strip().split(",")
        missing = [c for c in cols if c not in named]
        check(not missing, f"docs/outputs.md names every column of {f} (missing {missing})")
    for f in ["B_d0.2m_g1/summary.json", "crush_fit.json"]:
        keys = list(strict_json(open(os.path.join(out, f)).read()))
        missing = [k for k in keys if k not in named]
        check(not missing, f"docs/outputs.md names every key of {f} (missing {missing})")
    r = run([a.breccia, "inspect", "--json", os.path.join(out, "B_d0.2m_g1", "final.brc")])
    try:
        check(strict_json(r.stdout)["stage"].startswith("crush done"), "inspect: a crush's checkpoint says so")
    except (ValueError, KeyError) as e:
        check(False, f"inspect --json of a crush is JSON with its stage ({e})")


def do_units(a):
    d = fresh(a.work, "crush-units")
    ref = os.path.join(d, "ref")
    r = run([a.breccia, "run", crushing(a), "--quick", "--out", ref])
    check(r.returncode == 0, "the reference quick run exits 0")
    plan = os.path.join(d, "plan")
    r = run([a.breccia, "plan", crushing(a), "--quick", "--out", plan, "--checkpoint-every", "3000"])
    check(r.returncode == 0 and "24 tests" in r.stdout, "breccia plan: 24 units")
    specs = open(os.path.join(plan, "tests.txt")).read().split()
    check(len(specs) == 24, "tests.txt lists 24 spec files")
    for s in specs[:-1]:
        r = run([a.breccia, "run", "--test", os.path.join(plan, s)])
        if not check(r.returncode == 0 and "state_hash=" in r.stdout, f"run --test {s}"):
            break
    r = run([a.breccia, "merge", plan])
    check(r.returncode == 3 and "missing B_d0.4m_g8" in r.stderr, "merge with a unit missing: exit 3, named")
    md = open(os.path.join(plan, "crush.md")).read()
    check("incomplete campaign" in md and "B_d0.4m_g8" in md, "crush.md says the campaign is incomplete")
    r = run([a.breccia, "run", "--test", os.path.join(plan, specs[-1])])
    check(r.returncode == 0, "run --test of the last unit")
    r = run([a.breccia, "merge", plan])
    check(r.returncode == 0 and "crush.csv" in r.stdout, "merge of the complete plan exits 0")
    same = open(os.path.join(plan, "crush.csv")).read() == open(os.path.join(ref, "crush.csv")).read()
    check(same, "the units' crush.csv is the campaign's, byte for byte (same hashes, same strengths)")
    # A grain whose run was cut after a checkpoint: `breccia resume` finishes it
    # in its folder with the uninterrupted run's hash and rows.
    g = os.path.join(plan, "B_d0.2m_g3")
    want = strict_json(open(os.path.join(g, "summary.json")).read())["state_hash"]
    curve = open(os.path.join(g, "curve.csv")).read()
    check(os.path.isfile(os.path.join(g, "checkpoint.brc")), "a periodic checkpoint of the grain")
    for f in [os.path.join(g, "summary.json"), os.path.join(g, "final.brc"), os.path.join(plan, "crush.csv")]:
        os.remove(f)
    r = run([a.breccia, "resume", os.path.join(g, "checkpoint.brc")])
    check(r.returncode == 0 and f"state_hash={want}" in r.stdout, "resume finishes the grain with its hash")
    check(open(os.path.join(g, "curve.csv")).read() == curve, "the resumed grain's curve.csv is the same")
    check("every grain" in r.stdout and os.path.isfile(os.path.join(plan, "crush.csv")) and
          open(os.path.join(plan, "crush.csv")).read() == open(os.path.join(ref, "crush.csv")).read(),
          "the last grain resumed to its end writes the campaign's crush.csv again")
    r = run([a.breccia, "resume", os.path.join(g, "final.brc")])
    check(r.returncode != 0 and "finished" in r.stderr, "resuming a finished crush is refused, saying why")


def do_refuse(a):
    d = fresh(a.work, "crush-refuse")
    base = open(crushing(a)).read()
    cases = [
        ("breakage = false", base.replace("[series.B]\n", "[series.B]\nbreakage = false\n"), "series.B.breakage"),
        ("B-inf", base.replace('series = "B"', 'series = "B-inf"'), "crush.series"),
        ("diameter 0", base.replace("diameters_m = [0.1, 0.2, 0.4]", "diameters_m = [0.0, 0.2]"),
         "crush.diameters_m"),
        ("decreasing sizes", base.replace("diameters_m = [0.1, 0.2, 0.4]", "diameters_m = [0.4, 0.2]"),
         "crush.diameters_m"),
        ("one cell", base.replace("subparticles = [12, 12]", "subparticles = [1, 1]"), "series.B.subparticles"),
        ("sigma3", base.replace("[crush]\n", "[campaign]\nsigma3_mpa = [1.0]\n\n[crush]\n"), "campaign.sigma3_mpa"),
    ]
    for what, text, key in cases:
        p = os.path.join(d, "bad.toml")
        with open(p, "w") as f:
            f.write(text)
        out = os.path.join(d, "out")
        r = run([a.breccia, "run", p, "--out", out])
        check(r.returncode != 0 and key in r.stderr and not os.path.exists(out),
              f"{what}: refused naming {key}, nothing written")
    out = os.path.join(d, "out")
    for opt in (["--sigma3", "1"], ["--dump-every", "100"]):
        r = run([a.breccia, "run", crushing(a)] + opt + ["--out", out])
        check(r.returncode != 0 and opt[0] in r.stderr and not os.path.exists(out),
              f"{opt[0]} is refused for a crush, nothing written")


# Two small grains of each of two sizes, Weibull bonds of modulus 5.
WEIBULL_TINY = """name = "tiny-weibull"
test = "crush"
[crush]
diameters_m = [0.05, 0.1]
grains = 2
[material]
kn = 2.0e8
ks = 2.0e8
[series.B]
subparticles = [6, 6]
lambda = 1.0
sigma_t_mpa = 3.5
sigma_c_mpa = 35.0
cohesion_mpa = 7.5
weibull_modulus = 5.0
weibull_reference_diameter_m = 0.05
"""


def do_files(a):
    d = fresh(a.work, "crush-files")
    p = os.path.join(d, "tiny.toml")
    with open(p, "w") as f:
        f.write(WEIBULL_TINY)
    out = os.path.join(d, "out")
    r = run([a.breccia, "run", p, "--checkpoint-every", "200", "--out", out])
    check(r.returncode == 0, "a small Weibull crush campaign runs")
    g1, g2 = os.path.join(out, "B_d0.1m_g1"), os.path.join(out, "B_d0.1m_g2")
    mid, final = os.path.join(g1, "checkpoint.brc"), os.path.join(g1, "final.brc")
    check(os.path.isfile(mid) and os.path.isfile(final), "a grain's periodic and final checkpoints")
    # diff: the crush state compared, its first differing field named.
    r = run([a.breccia, "diff", final, final])
    check(r.returncode == 0 and "identical" in r.stdout and "protocol differs" not in r.stdout,
          "diff of a crush checkpoint with itself: identical, exit 0")
    r = run([a.breccia, "diff", mid, final])
    check(r.returncode == 1 and "protocol differs" in r.stdout and
          "crush: first differing field state.stage (loading -> done)" in r.stdout,
          "diff of a crush mid-way and at its end names the first differing crush field")
    r = run([a.breccia, "diff", final, os.path.join(g2, "final.brc")])
    check(r.returncode == 1 and "crush: first differing field state.steps (" in r.stdout and " more" in r.stdout,
          "diff of two grains' crushes names the first differing field and counts the rest")
    # inspect: the crush state and the strength factors, beside summary.json.
    summary = strict_json(open(os.path.join(g1, "summary.json")).read())
    r = run([a.breccia, "inspect", "--json", final])
    bonds = -1
    try:
        j = strict_json(r.stdout)
        bonds = j["counts"]["bonds"]
        c, bs = j["crush"], j["bond_strengths"]
        check(c["peak_force_n_per_m"] == summary["peak_force_n_per_m"] and c["sigma_pa"] == summary["sigma_pa"] and
              c["end"] == summary["end"] and c["diameter_m"] == 0.1 and c["done"] is True,
              "inspect --json: the crush's peak, sigma, end and size, as its summary.json")
        check(c["strength_law"]["weibull_modulus"] == 5.0 and abs(c["strength_law"]["size_exponent"] - 0.4) < 1e-12,
              "inspect --json: the strength law")
        f = bs["factor"]
        check(bs["per_bond"] and bs["entries"] == j["counts"]["bonds"] + 1 and f["min"] < f["median"] < f["max"],
              "inspect --json: one strength per bond, their Weibull factors' spread")
    except (ValueError, KeyError, TypeError) as e:
        check(False, f"inspect --json of a crush checkpoint has its crush state ({e})")
    r = run([a.breccia, "inspect", final])
    check(r.returncode == 0 and "crush:           grain of d = 0.1 m (size 1, grain 0), done" in r.stdout and
          "sigma = F / d" in r.stdout and "strength law:    Weibull m = 5" in r.stdout and
          "one per bond (a strength law), factor min" in r.stdout,
          "inspect: the crush state, the law and the factors in words")
    # export: each bond's factor, its strengths the series' times it.
    csv = os.path.join(d, "csv")
    r = run([a.breccia, "export", final, "--csv", csv])
    rows = check_csv_file(os.path.join(csv, "bonds.csv")) if r.returncode == 0 else []
    factors = [float(x["strength_factor"]) for x in rows]
    check(len(factors) == bonds and len(set(factors)) == len(factors) and
          all(abs(float(x["sigma_t_pa"]) - float(x["strength_factor"]) * 3.5e6) <= 1e-6 * 3.5e6 for x in rows),
          "export: bonds.csv gives each bond its own factor, sigma_t = factor x 3.5 MPa")


CHECKS = {"quick": do_quick, "units": do_units, "refuse": do_refuse, "files": do_files}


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
