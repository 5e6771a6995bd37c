#!/usr/bin/python3
"""End-to-end checks of the `breccia` CLI as a user meets it (registered by
tests/cli.cmake, one ctest per check).

    check_cli.py CHECK --breccia EXE --work DIR --source SRC

Each check runs examples/small.toml (about a second) or less. Exit 0 pass, 1 fail.
"""
import argparse
import csv
import json
import math
import os
import shutil
import subprocess
import sys

failures = []


def check(cond, what):
    print(("ok:   " if cond else "FAIL: ") + what)
    if not cond:
        failures.append(what)
    return cond


def run(cmd, timeout=300, **kw):
    print("$ " + " ".join(cmd))
    r = subprocess.run(cmd, capture_output=True, text=True, errors="replace", timeout=timeout, **kw)
    if r.stdout.strip():
        print(r.stdout.strip()[-3000:])
    if r.stderr.strip():
        print("[stderr] " + r.stderr.strip()[-3000:])
    return r


def fresh(work, name):
    d = os.path.join(work, name)
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    return d


def strict_json(text):
    """json.loads that refuses NaN and Infinity (Python accepts them; JSON does not)."""
    def bad(c):
        raise ValueError("not JSON: " + c)
    return json.loads(text, parse_constant=bad)


def check_json_file(path):
    try:
        with open(path, encoding="utf-8") as f:
            doc = strict_json(f.read())
    except ValueError as e:
        check(False, f"{path} is JSON ({e})")
        return None
    check(True, f"{path} is JSON")
    return doc


# Columns that hold words, not numbers.
TEXT_COLUMNS = {"mode", "series", "state_hash"}


def check_csv_file(path):
    """A header of unique names, every row as long as it, every cell a finite number
    (or a word in a text column, or empty for no value). Returns the rows as dicts."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not check(len(rows) >= 1, f"{path} has a header"):
        return []
    head = rows[0]
    check(len(set(head)) == len(head), f"{path}: column names are unique")
    ok = True
    for n, r in enumerate(rows[1:], 2):
        if len(r) != len(head):
            ok = check(False, f"{path}:{n} has {len(r)} cells for {len(head)} columns")
            break
        for name, cell in zip(head, r):
            if name in TEXT_COLUMNS or cell == "":  # empty: no value (e.g. no paper value)
                continue
            try:
                v = float(cell)
            except ValueError:
                v = float("nan")
            if not math.isfinite(v):
                ok = check(False, f"{path}:{n} column {name} is not a finite number: {cell!r}")
                break
        if not ok:
            break
    check(ok, f"{path}: {len(rows) - 1} rows of finite numbers")
    return [dict(zip(head, r)) for r in rows[1:]]


def small(a):
    return os.path.join(a.source, "examples", "small.toml")


def do_outputs(a):
    """Every JSON and CSV file a run writes parses; summaries say which test they are."""
    d = fresh(a.work, "run")
    out = os.path.join(d, "run")
    r = run([a.breccia, "run", small(a), "--out", out, "--record", os.path.join(d, "small.brr"),
             "--checkpoint-every", "1000", "--sigma3", "2", "--sigma3", "3"])
    check(r.returncode == 0, "breccia run exits 0")
    jsons, csvs = [], []
    for root, _, files in os.walk(out):
        for f in files:
            (jsons if f.endswith(".json") else csvs if f.endswith(".csv") else []).append(os.path.join(root, f))
    check(len(jsons) == 2, f"one summary.json per test ({len(jsons)})")
    check(len(csvs) == 5, f"curves.csv and breaks.csv per test and table3.csv ({len(csvs)})")
    for p in sorted(csvs):
        check_csv_file(p)
    for p in sorted(jsons):
        j = check_json_file(p)
        if j is None:
            continue
        test = os.path.basename(os.path.dirname(p))
        s3 = float(test.split("_")[1].replace("MPa", ""))
        check(j.get("series") == "B", f"{test}: series is B ({j.get('series')})")
        check(j.get("sigma3_mpa") == s3, f"{test}: sigma3_mpa is {s3} ({j.get('sigma3_mpa')})")
        check(j.get("name") == test, f"{test}: name is the folder's")
        # The paper has no B at 3 MPa: null, never NaN.
        check((j.get("paper_phi_deg") is None) == (s3 == 3.0), f"{test}: paper_phi_deg {j.get('paper_phi_deg')}")
    # The JSON the other commands print or write.
    for f in ["B_2MPa/final.brc", "B_2MPa/checkpoint.brc"]:
        r = run([a.breccia, "inspect", "--json", os.path.join(out, f)])
        try:
            j = strict_json(r.stdout)
            check(j["kind"] == "checkpoint" and j["stage"] in ("shear", "done"), f"inspect --json {f}")
        except (ValueError, KeyError) as e:
            check(False, f"inspect --json {f} is JSON ({e})")
    recs = [os.path.join(d, f) for f in os.listdir(d) if f.endswith(".brr")]
    check(len(recs) == 2, "one run record per test")
    for rec in recs:
        r = run([a.breccia, "inspect", "--json", "--chunks", rec])
        try:
            j = strict_json(r.stdout)
            check(j["kind"] == "record" and j["complete"] and len(j["chunks"]) > 2, f"inspect --json {rec}")
        except (ValueError, KeyError) as e:
            check(False, f"inspect --json {rec} is JSON ({e})")
    # A path with a quote, a backslash and non-ASCII letters comes back as it was.
    odd = os.path.join(d, 'résumé "q" \\ ü\tx')
    os.makedirs(odd)
    brc = os.path.join(odd, "final.brc")
    shutil.copy(os.path.join(out, "B_2MPa", "final.brc"), brc)
    r = run([a.breccia, "inspect", "--json", brc])
    try:
        check(strict_json(r.stdout)["file"] == brc, "inspect --json: an odd path round-trips")
    except ValueError as e:
        check(False, f"inspect --json with an odd path is JSON ({e})")
    oj = os.path.join(odd, "state.json")
    run([a.breccia, "snapshot", brc, "--json", oj])
    j = check_json_file(oj)
    check(j is not None and j["file"] == brc, "snapshot --json: an odd path round-trips")
    sj = os.path.join(d, "state.json")
    r = run([a.breccia, "snapshot", os.path.join(out, "B_2MPa", "final.brc"), "--json", sj,
             "--rose-csv", os.path.join(d, "rose.csv")])
    check(r.returncode == 0, "snapshot --json exits 0")
    j = check_json_file(sj)
    if j:
        check(isinstance(j["counts"]["bodies"], int) and j["counts"]["bodies"] == len(j["bodies"]["x"]),
              "snapshot JSON: counts are integers and match the arrays")
    check_csv_file(os.path.join(d, "rose.csv"))


CHECKS = {"outputs": do_outputs}


def main():
    p = argparse.ArgumentParser()
    p.add_argument("check", choices=sorted(CHECKS))
    p.add_argument("--breccia", required=True)
    p.add_argument("--work", required=True)
    p.add_argument("--source", required=True)
    a = p.parse_args()
    a.breccia = os.path.abspath(a.breccia)
    a.work = os.path.abspath(os.path.join(a.work, a.check))
    os.makedirs(a.work, exist_ok=True)
    CHECKS[a.check](a)
    print(f"{len(failures)} failure(s)" if failures else "all checks passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
