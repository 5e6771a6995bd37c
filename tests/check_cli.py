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
    summaries = [p for p in jsons if p.endswith("summary.json")]
    check(len(summaries) == 2, f"one summary.json per test ({len(summaries)})")
    for p in jsons:
        if p.endswith("checkpoint.json"):  # the tracker beside the periodic checkpoint
            j = check_json_file(p)
            check(j is not None and j["step"] > 0, f"{p}: a tracker of its checkpoint's step")
    check(len(csvs) == 5, f"curves.csv and breaks.csv per test and table3.csv ({len(csvs)})")
    for p in sorted(csvs):
        check_csv_file(p)
    for p in sorted(summaries):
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
    # One vocabulary: export's breaks.csv is the test's; docs/outputs.md names
    # every column and key.
    exp = os.path.join(d, "export")
    run([a.breccia, "export", os.path.join(out, "B_2MPa", "final.brc"), "--csv", exp])
    heads = [open(os.path.join(x, "breaks.csv")).readline() for x in (exp, os.path.join(out, "B_2MPa"))]
    check(heads[0] == heads[1], f"one breaks.csv layout ({heads[0].strip()})")
    import re
    doc = open(os.path.join(a.source, "docs", "outputs.md")).read()
    named = set(re.findall(r"`([a-z0-9_]+)`", doc))
    for f in ["B_2MPa/curves.csv", "B_2MPa/breaks.csv", "table3.csv"]:
        cols = open(os.path.join(out, f)).readline().strip().split(",")
        missing = [c for c in cols if c not in named]
        check(not missing, f"docs/outputs.md names every column of {f} (missing {missing})")
    keys = list(strict_json(open(os.path.join(out, "B_2MPa", "summary.json")).read()))
    missing = [k for k in keys if k not in named]
    check(not missing, f"docs/outputs.md names every key of summary.json (missing {missing})")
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


def same_results(a_dir, b_dir, test):
    """curves.csv and breaks.csv byte for byte, summary.json but for the wall time."""
    for f in ["curves.csv", "breaks.csv"]:
        pa, pb = os.path.join(a_dir, test, f), os.path.join(b_dir, test, f)
        check(os.path.isfile(pa) and open(pa).read() == open(pb).read(), f"{test}/{f} is the uninterrupted run's")
    sa = check_json_file(os.path.join(a_dir, test, "summary.json"))
    sb = check_json_file(os.path.join(b_dir, test, "summary.json"))
    if sa and sb:
        sa.pop("wall_seconds")
        sb.pop("wall_seconds")
        check(sa == sb, f"{test}/summary.json is the uninterrupted run's (but for wall_seconds)")


SIGMA3 = ["--sigma3", "1", "--sigma3", "2", "--sigma3", "3", "--jobs", "1"]
TESTS = ["B_1MPa", "B_2MPa", "B_3MPa"]


def reference(a):
    ref = os.path.join(a.work, "ref")
    shutil.rmtree(ref, ignore_errors=True)
    r = run([a.breccia, "run", small(a), "--out", ref] + SIGMA3)
    check(r.returncode == 0, "the uninterrupted run exits 0")
    return ref


def interrupt(a, sig, out):
    """Starts a run, signals it once its first test is 1000 steps in (its first
    periodic checkpoint), returns (rc, stdout, stderr)."""
    import signal
    import time
    shutil.rmtree(out, ignore_errors=True)
    cmd = [a.breccia, "run", small(a), "--out", out, "--checkpoint-every", "1000"] + SIGMA3
    print("$ " + " ".join(cmd) + f"  (then {sig.name})")
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    # (Tests of equal size run from the highest confining pressure down: the
    # signal comes once the first of them has written its first checkpoint.)
    first = os.path.join(out, TESTS[-1], "checkpoint.json")
    t0 = time.time()
    while time.time() - t0 < 60 and p.poll() is None:
        if os.path.isfile(first):
            break
        time.sleep(0.005)
    p.send_signal(sig)
    so, se = p.communicate(timeout=120)
    print(so + "[stderr] " + se)
    return p.returncode, so, se


def do_interrupt(a):
    """SIGINT and SIGTERM: each test leaves a checkpoint, the exact resume commands
    are printed, the exit status is 128 + the signal; resumed, the tests end as
    the uninterrupted run does."""
    import re
    import signal
    ref = reference(a)
    for sig, code in [(signal.SIGINT, 130), (signal.SIGTERM, 143)]:
        out = os.path.join(a.work, sig.name)
        rc, so, se = interrupt(a, sig, out)
        check(rc == code, f"{sig.name}: exit status {code} (is {rc})")
        check(not os.path.exists(os.path.join(out, "table3.csv")), f"{sig.name}: no table3 of a partial campaign")
        cmds = re.findall(r"^  breccia (resume \S+)$", se, re.M)
        want = [f"resume {out}/{t}/checkpoint.brc" for t in TESTS]
        check(cmds == want, f"{sig.name}: one `breccia resume` per test, exactly ({cmds})")
        log = open(os.path.join(out, "breccia.log")).read()
        check("stopped by signal" in log, f"{sig.name}: the log says the campaign was stopped")
        for c in cmds:
            r = run([a.breccia] + c.split())
            check(r.returncode == 0 and "finished" in r.stdout, f"{sig.name}: breccia {c} finishes the test")
        for t in TESTS:
            same_results(out, ref, t)
        # The last resumed test completes the campaign's Table 3.
        for f in ["table3.csv", "table3.md"]:
            pa, pb = os.path.join(out, f), os.path.join(ref, f)
            check(os.path.isfile(pa) and open(pa).read() == open(pb).read(),
                  f"{sig.name}: {f} once every test is resumed is the uninterrupted run's")


def do_resume(a):
    """Resuming continues the test in its own folder; --steps pauses it again;
    a finished test is refused with the reason and nothing is written."""
    import signal
    ref = reference(a)
    out = os.path.join(a.work, "paused")
    interrupt(a, signal.SIGINT, out)
    ck = os.path.join(out, "B_1MPa", "checkpoint.brc")
    step0 = json.load(open(os.path.join(out, "B_1MPa", "checkpoint.json")))["step"]
    r = run([a.breccia, "resume", ck, "--steps", "700"])
    check(r.returncode == 0 and f"stopped at step {step0 + 700}" in r.stdout, "--steps 700 pauses 700 steps later")
    check(json.load(open(os.path.join(out, "B_1MPa", "checkpoint.json")))["step"] == step0 + 700,
          "the checkpoint and its tracker moved on by 700 steps")
    check(not os.path.exists(os.path.join(out, "B_1MPa", "summary.json")), "no summary before the end")
    old_ck = (open(ck, "rb").read(), open(os.path.join(out, "B_1MPa", "checkpoint.json"), "rb").read())
    r = run([a.breccia, "resume", ck, "--out", os.path.join(a.work, "elsewhere")])
    check(r.returncode != 0 and "own folder" in r.stderr, "--out is refused for a campaign test")
    # A checkpoint in a test's folder without its tracker cannot go on with
    # the test, and must not write anywhere either.
    sentinel = os.path.join(a.work, "final.brc")
    with open(sentinel, "w") as f:
        f.write("not to be written over\n")
    lost = os.path.join(out, "B_3MPa")
    os.remove(os.path.join(lost, "checkpoint.json"))
    before = tree(lost)
    r = run([a.breccia, "resume", os.path.join(lost, "checkpoint.brc"), "--steps", "10"], cwd=a.work)
    check(r.returncode != 0 and "checkpoint.json is missing" in r.stderr and
          f"breccia run --test {out}/specs/B_3MPa.json" in r.stderr,
          "a test's checkpoint without its tracker is refused, saying how to run the test again")
    check(tree(lost) == before and open(sentinel, "rb").read() == b"not to be written over\n",
          "the refusal wrote nothing, in the test's folder or the working one")
    # Any other checkpoint: written beside itself (not in the working folder),
    # never over a file without --force.
    plain = fresh(a.work, "plain")
    shutil.copy(os.path.join(out, "B_2MPa", "checkpoint.brc"), os.path.join(plain, "state.brc"))
    r = run([a.breccia, "resume", os.path.join(plain, "state.brc"), "--steps", "10"], cwd=a.work)
    check(r.returncode == 0 and os.path.isfile(os.path.join(plain, "final.brc")) and
          open(sentinel, "rb").read() == b"not to be written over\n", "a plain resume writes final.brc beside its checkpoint")
    again = [a.breccia, "resume", os.path.join(plain, "state.brc"), "--steps", "10"]
    r = run(again, cwd=a.work)
    check(r.returncode != 0 and "final.brc exists" in r.stderr and "--force" in r.stderr,
          "and not over an existing final.brc without --force")
    check(run(again + ["--force"], cwd=a.work).returncode == 0, "with --force it does")
    os.remove(sentinel)
    r = run([a.breccia, "resume", ck], cwd=a.work)
    check(r.returncode == 0, "resume to the end exits 0")
    check(not os.path.exists(os.path.join(a.work, "final.brc")), "nothing is written in the working folder")
    same_results(out, ref, "B_1MPa")
    final = os.path.join(out, "B_1MPa", "final.brc")
    before = sorted(os.listdir(os.path.join(out, "B_1MPa")))
    for extra in [["--steps", "1000"], []]:
        r = run([a.breccia, "resume", final] + extra, cwd=a.work)
        check(r.returncode != 0 and "finished" in r.stderr and "final_strain" in r.stderr,
              f"resume {' '.join(extra)} of a finished test is refused, saying why")
    r = run([a.breccia, "resume", ck])
    check(r.returncode != 0 and "finished" in r.stderr, "resuming an old checkpoint of a finished test is refused")
    # peak.brc of a finished test (no tracker beside it): refused too.
    r = run([a.breccia, "resume", os.path.join(out, "B_1MPa", "peak.brc")], cwd=a.work)
    check(r.returncode != 0 and "finished" in r.stderr, "resuming a finished test's peak.brc is refused")
    check(sorted(os.listdir(os.path.join(out, "B_1MPa"))) == before and
          not os.path.exists(os.path.join(a.work, "final.brc")), "the refusals wrote nothing")
    # A checkpoint of the test from before its end, kept with its tracker:
    # each step quoted is its own, the summary's end and the checkpoint's.
    kept = os.path.join(out, "B_1MPa", "kept.brc")
    for path, data in zip([kept, os.path.join(out, "B_1MPa", "kept.json")], old_ck):
        with open(path, "wb") as f:
            f.write(data)
    r = run([a.breccia, "resume", kept], cwd=a.work)
    end = json.load(open(os.path.join(out, "B_1MPa", "summary.json")))["steps"]
    check(r.returncode != 0 and f"summary.json written at step {end}; this checkpoint is of step {step0 + 700}"
          in r.stderr, "the refusal quotes the summary's step and the checkpoint's, each as its own")
    for path in [kept, os.path.join(out, "B_1MPa", "kept.json")]:
        os.remove(path)
    # The README's line: a test run to its end (no --checkpoint-every) leaves
    # a checkpoint.brc, which resume refuses as finished.
    r = run([a.breccia, "resume", os.path.join(ref, "B_1MPa", "checkpoint.brc")], cwd=a.work)
    check(r.returncode != 0 and "is finished" in r.stderr and "does not exist" not in r.stderr,
          "`breccia resume OUT/<test>/checkpoint.brc` of a test run to its end says it is finished")


def do_progress(a):
    """Off a terminal: plain progress lines on stderr every --progress-every
    seconds (no carriage returns, no escape codes), the same in OUT/breccia.log."""
    import re
    out = os.path.join(a.work, "run")
    shutil.rmtree(out, ignore_errors=True)
    # Six samples one after the other, so that the run lasts several
    # intervals however fast the step is (one sample takes ~0.1 s).
    r = run([a.breccia, "run", small(a), "--out", out, "--progress-every", "0.05", "--seeds", "6", "--jobs", "1"])
    check(r.returncode == 0, "run exits 0")
    pat = re.compile(r"^breccia: \[[0-6]/6 tests\] [0-9.]+ s, ~[0-9.?]+ s left( \| B_2MPa(_s\d)?:(compact step \d+|shear \d+%))?$")
    lines = [l for l in r.stderr.splitlines() if "tests]" in l]
    check(len(lines) >= 2, f"plain progress lines on stderr ({len(lines)})")
    check(all(pat.match(l) for l in lines), "each is one plain line: tests done, elapsed, time left, the test")
    check("\r" not in r.stderr and "\033" not in r.stderr, "no carriage return or escape code off a terminal")
    log = open(os.path.join(out, "breccia.log")).read().splitlines()
    check(log and log[0].startswith("breccia ") and "campaign small" in log[0], "the log names the campaign")
    check(sum(1 for l in log if "tests]" in l) >= 2, "the log has the progress lines")
    check(any(l.startswith("B_2MPa_s1: done") and "state_hash=7173ac4ca151c21e" in l for l in log),
          "the log has the test's result (sample 1: the hash of the one-sample run)")
    check(sum(1 for l in log if ": done" in l) == 6, "the log has every sample's result")
    check(log[-1].startswith("finished in"), "the log ends with how the campaign ended")


def do_conventions(a):
    """Usage errors exit 2 with a message a user can read; help and --version."""
    r = run([a.breccia, "rnu"])
    check(r.returncode == 2 and "Did you mean 'run'?" in r.stderr, "a mistyped command: the closest one, exit 2")
    r = run([a.breccia, "xyzzy"])
    check(r.returncode == 2 and "not a command" in r.stderr and "Did you" not in r.stderr, "an unknown command, exit 2")
    r = run([a.breccia, "help", "run"])
    check(r.returncode == 0 and "Usage: breccia run" in r.stdout and "--sigma3" in r.stdout, "breccia help run")
    r = run([a.breccia, "help"])
    check(r.returncode == 0 and "resume" in r.stdout, "breccia help lists the commands")
    for args, what in [(["run", "--sigma3", "abc"], "'abc' is not a positive number (MPa)"),
                       (["run", "--sigma3", "0"], "'0' is not a positive number (MPa)"),
                       (["run", "--checkpoint-every", "-1"], "'-1' is not a whole number >= 0"),
                       (["run", "--jobs", "x"], "--jobs"), ([], "subcommand"),
                       (["run", "--no-such-option"], "no-such-option")]:
        r = run([a.breccia] + args)
        check(r.returncode == 2 and what in r.stderr and len(r.stderr) < 400,
              f"breccia {' '.join(args)}: exit 2, a short message with {what!r}")
    r = run([a.breccia, "--version"])
    v = r.stdout
    check(r.returncode == 0 and all(k in v for k in ["breccia 0.", "compiler:", "SIMD:", "compiled scalar",
                                                       "this CPU runs", "OpenMP", "C API ABI: 2"]),
          "--version: the build (compiler, SIMD compiled and detected, OpenMP, ABI)")
    out = os.path.join(a.work, "run")
    shutil.rmtree(out, ignore_errors=True)
    missing = os.path.join(a.work, "no-such-folder")
    r = run([a.breccia, "run", small(a), "--out", out, "--record", os.path.join(missing, "r.brr")])
    check(r.returncode == 2 and "does not exist" in r.stderr and not os.path.exists(out),
          "--record into a missing folder: exit 2 before anything runs, nothing written")
    # --record into the folder that the run itself creates (--out, or a test's).
    full = os.path.join(a.work, "full")
    shutil.rmtree(full, ignore_errors=True)
    r = run([a.breccia, "run", small(a), "--out", full, "--record", os.path.join(full, "run.brr")])
    check(r.returncode == 0 and os.path.isfile(os.path.join(full, "run.brr")), "--record OUT/run.brr with --out OUT")
    r = run([a.breccia, "plan", small(a), "--out", os.path.join(full, "plan")])
    rec = os.path.join(full, "plan", "B_2MPa", "run.brr")
    r = run([a.breccia, "run", "--test", os.path.join(full, "plan", "specs", "B_2MPa.json"), "--record", rec])
    check(r.returncode == 0 and os.path.isfile(rec), "run --test SPEC --record into the test's own folder")
    r = run([a.breccia, "run", small(a), "--out", out, "--sigma3", "3"])
    check(r.returncode == 0 and "no paper value" in r.stdout and "nan" not in r.stdout.lower(),
          "sigma3 with no paper value: 'no paper value'")
    md = open(os.path.join(out, "table3.md")).read()
    check("nan" not in md.lower() and "| 3 |" in md, "table3.md: no nan for a test with no paper value")
    r = run([a.breccia, "run", small(a), "--out", out])
    check(r.returncode == 2 and "--force" in r.stderr, "a folder with results is refused without --force")
    r = run([a.breccia, "snapshot", os.path.join(out, "B_3MPa", "final.brc"), "-o", os.path.join(missing, "x.png")])
    check(r.returncode == 2 and "does not exist" in r.stderr and "Traceback" not in r.stderr,
          "snapshot -o into a missing folder: a clear error, no traceback")
    comp = os.path.join(a.work, "compaction.toml")
    text = open(small(a)).read().replace('sigma3_mpa = [2.0]', 'sigma3_mpa = [2.0]\nstages = ["compaction"]')
    open(comp, "w").write(text)
    cout = os.path.join(a.work, "compaction")
    shutil.rmtree(cout, ignore_errors=True)
    r = run([a.breccia, "run", comp, "--out", cout])
    check(r.returncode == 0 and "compacted to 2 MPa" in r.stdout and "phi" not in r.stdout,
          "a compaction-only scenario reports no friction angle")
    check(not os.path.exists(os.path.join(cout, "table3.md")), "and writes no Table 3")
    r = run([a.breccia, "run", comp, "--out", cout])
    check(r.returncode == 2 and "--force" in r.stderr, "its folder is refused without --force too")


def do_install(a):
    """cmake --install to a prefix; from there the CLI runs a test, draws its
    figures (the installed plotting scripts), has a man page, and Python
    imports the installed package, which loads the installed library."""
    import re
    prefix = fresh(a.work, "prefix")
    r = run([a.cmake, "--install", a.build, "--prefix", prefix])
    check(r.returncode == 0, "cmake --install exits 0")
    for f in ["bin/breccia", "share/breccia/plot/breccia_plot.py", "share/man/man1/breccia.1",
              "lib/python3/dist-packages/breccia/__init__.py", "include/breccia/breccia.h"]:
        check(os.path.isfile(os.path.join(prefix, f)), f"installed {f}")
    env = {k: v for k, v in os.environ.items() if not k.startswith("BRECCIA_") and k != "PYTHONPATH"}
    exe = os.path.join(prefix, "bin", "breccia")
    want = re.search(r"project\(breccia VERSION ([0-9.]+)", open(os.path.join(a.source, "CMakeLists.txt")).read())[1]
    r = run([exe, "--version"], env=env, cwd=prefix)
    check(r.returncode == 0 and r.stdout.startswith(f"breccia {want}\n"), f"installed breccia --version is {want}")
    out = os.path.join(a.work, "run")
    shutil.rmtree(out, ignore_errors=True)
    r = run([exe, "run", small(a), "--out", out], env=env, cwd=prefix)
    check(r.returncode == 0, "the installed CLI runs a test")
    r = run([exe, "plot", out], env=env, cwd=prefix)
    check(r.returncode == 0 and os.path.isfile(os.path.join(out, "figures", "fig3_sin_phi.png")),
          "the installed CLI draws the figures with the installed scripts")
    man = open(os.path.join(prefix, "share/man/man1/breccia.1")).read()
    check(man.startswith(".TH BRECCIA 1") and all(f".SS {c}\n" in man for c in ["run", "resume", "plot"])
          and "--sigma3" in man, "the man page has every command's help")
    penv = dict(env, PYTHONPATH=os.path.join(prefix, "lib", "python3", "dist-packages"), PYTHONDONTWRITEBYTECODE="1")
    r = run([a.python, "-c", "import breccia; print(breccia.__version__); print(breccia.version()); "
             "print(breccia.library_path)"], env=penv, cwd=a.work)
    lines = r.stdout.split()
    check(r.returncode == 0 and len(lines) == 3, "python3 -c 'import breccia' from the prefix")
    if len(lines) == 3:
        check(lines[0] == want and lines[1] == want, f"breccia.__version__ and the library's version are {want}")
        check(os.path.realpath(lines[2]).startswith(os.path.realpath(prefix)), "it loads the installed library")


def do_dumps(a):
    """--dump-every N: VTK of the state every N steps and at the end, with a
    series.pvd ParaView can follow; the run record ends with its last step in
    full, so exporting the record reaches it."""
    import xml.etree.ElementTree as ET
    out = os.path.join(a.work, "run")
    shutil.rmtree(out, ignore_errors=True)
    rec = os.path.join(a.work, "small.brr")
    r = run([a.breccia, "run", small(a), "--out", out, "--dump-every", "2000", "--record", rec])
    check(r.returncode == 0, "run --dump-every exits 0")
    summ = json.load(open(os.path.join(out, "B_2MPa", "summary.json")))
    last, dt = summ["steps"], summ["calibration"]["dt_s"]
    want = sorted(set(range(0, last + 1, 2000)) | {last})
    vdir = os.path.join(out, "B_2MPa", "vtk")
    pvd = ET.parse(os.path.join(vdir, "series.pvd")).getroot()
    sets = pvd.findall("./Collection/DataSet")
    check(len(sets) == 5 * len(want), f"series.pvd: 5 parts at each of the steps {want} ({len(sets)} entries)")
    steps = sorted({int(x.get("file").split("_")[2]) for x in sets})
    check(steps == want, f"dumps at {want} (at {steps})")
    ok = True
    for x in sets:
        f = os.path.join(vdir, x.get("file"))
        step = int(x.get("file").split("_")[2])
        ok &= os.path.isfile(f) and abs(float(x.get("timestep")) - step * dt) <= 1e-9 * max(1.0, step * dt)
        if os.path.isfile(f):
            ET.parse(f)  # well-formed XML
    check(ok, "each entry's file exists and its time is step x dt")
    final_bodies = ET.parse(os.path.join(vdir, f"B_2MPa_{last}_bodies.vtp")).getroot()
    check(int(final_bodies.find("./PolyData/Piece").get("NumberOfPolys")) == summ["bodies"],
          "the last dump has every body")
    r = run([a.breccia, "inspect", "--json", rec])
    j = strict_json(r.stdout)
    check(j["checkpoints"][-1]["step"] == last and j["complete"], "the record's last checkpoint is the test's last step")
    vexp = os.path.join(a.work, "export")
    shutil.rmtree(vexp, ignore_errors=True)
    r = run([a.breccia, "export", rec, "--vtk", vexp])
    check(r.returncode == 0 and os.path.isfile(os.path.join(vexp, f"small_{last}_bodies.vtp")),
          "export --vtk of the record includes its last step")
    r = run([a.breccia, "replay", rec])
    check(r.returncode == 0 and "identical" in r.stdout, "the record still replays bit-identically")


def do_scenario_options(a):
    """simulation.threads and simd take effect (seen in the checkpoint's run options) unless a flag is given."""
    d = fresh(a.work, "scenario_options")
    text = open(small(a)).read().replace("max_steps = 8000", "max_steps = 600")
    text = text.replace("[shear]", '[simulation]\nthreads = 2\nsimd = "scalar"\n\n[shear]')
    text = text.replace("[campaign]", '[campaign]\nstages = ["compaction"]')
    scen = os.path.join(d, "options.toml")
    with open(scen, "w") as f:
        f.write(text)
    infos = {}
    for name, flags in (("scenario", []), ("flags", ["--threads", "1", "--simd", "auto"])):
        out = os.path.join(d, name)
        r = run([a.breccia, "run", scen, "--out", out] + flags)
        check(r.returncode == 0, f"run ({name}) exits 0: {r.stderr[-300:]}")
        final = [os.path.join(root, f) for root, _, files in os.walk(out) for f in files if f == "final.brc"]
        check(len(final) == 1, f"{name}: one final.brc ({len(final)})")
        if len(final) != 1:
            return
        r = run([a.breccia, "inspect", "--json", final[0]])
        check(r.returncode == 0, f"inspect ({name}) exits 0")
        infos[name] = json.loads(r.stdout)
    check(infos["scenario"]["run_options"] == {"threads": 2, "simd": "scalar"},
          f"the scenario's threads and simd are the run's ({infos['scenario']['run_options']})")
    check(infos["flags"]["run_options"] == {"threads": 1, "simd": "auto"},
          f"flags given win over the scenario ({infos['flags']['run_options']})")
    check(infos["scenario"]["state_hash"] == infos["flags"]["state_hash"],
          "threads and SIMD level never change the bits")
    check(infos["scenario"]["physics"]["dt_s"] == infos["flags"]["physics"]["dt_s"], "the same dt either way")


def walls_and_bodies(a, brc, work):
    """(walls as (nx, ny, offset), {body: (x, y, equivalent diameter)}, wall contacts as (body, depth)) of a checkpoint."""
    sj = os.path.join(work, os.path.basename(brc) + ".json")
    exp = os.path.join(work, os.path.basename(brc) + "-csv")
    run([a.breccia, "snapshot", brc, "--json", sj])
    run([a.breccia, "export", brc, "--csv", exp])
    w = strict_json(open(sj).read())["walls"]
    walls = list(zip(w["nx"], w["ny"], w["offset"]))
    bodies = {int(r["id"]): (float(r["x_m"]), float(r["y_m"]), math.sqrt(4.0 * float(r["area_m2"]) / math.pi))
              for r in csv.DictReader(open(os.path.join(exp, "bodies.csv")))}
    touching = [(int(r["body"]), float(r["depth_m"])) for r in csv.DictReader(open(os.path.join(exp, "wall_contacts.csv")))]
    return walls, bodies, touching


def do_small_example(a):
    """examples/small.toml does what it says: some bonds break (under the confining
    stress and in shearing), every overlap stays under the bound a run warns
    above (0.1 of a grain), no grain sinks into a wall, no warning at all; the
    same test with the tabled (soft) contacts is warned about."""
    d = fresh(a.work, "small_example")
    out = os.path.join(d, "run")
    r = run([a.breccia, "run", small(a), "--out", out])
    check(r.returncode == 0, "examples/small.toml runs, exit 0")
    check("warning" not in r.stderr, f"and warns of nothing ({r.stderr.strip()[-200:]!r})")
    t = os.path.join(out, "B_2MPa")
    j = check_json_file(os.path.join(t, "summary.json"))
    if j is None:
        return
    check(j["warning"] == "", "summary.json: no warning")
    check(j["breaks_total"] > 0, f"some bonds break ({j['breaks_total']} of {j['bonds']})")
    steps = [int(b["step"]) for b in csv.DictReader(open(os.path.join(t, "breaks.csv")))]
    check(any(s <= j["compaction_steps"] for s in steps) and any(s > j["compaction_steps"] for s in steps),
          f"under the confining stress and in shearing (breaks at steps {steps}, shearing from {j['compaction_steps']})")
    rows = check_csv_file(os.path.join(t, "curves.csv"))
    worst = max(float(x["max_overlap_rel"]) for x in rows)
    check(worst < 0.1, f"max_overlap_rel under 0.1 in every row ({worst:.3f})")
    for brc in ("final.brc", "peak.brc"):
        walls, bodies, touching = walls_and_bodies(a, os.path.join(t, brc), d)
        inside = all(nx * x + ny * y - off > 0.0 for x, y, _ in bodies.values() for nx, ny, off in walls)
        check(len(walls) == 4 and len(bodies) == j["bodies"] and inside, f"{brc}: every grain's centre inside the walls")
        deepest = max(depth / bodies[b][2] for b, depth in touching)
        check(deepest < 0.1, f"{brc}: no grain sinks into a wall by 0.1 of its size ({deepest:.3f})")
    soft = os.path.join(d, "soft.toml")
    text = open(small(a)).read()
    check("contact_stiffness_scale = 8.0" in text, "the example stiffens its contacts (contact_stiffness_scale)")
    with open(soft, "w") as f:
        f.write(text.replace("contact_stiffness_scale = 8.0", "contact_stiffness_scale = 1.0"))
    r = run([a.breccia, "run", soft, "--out", os.path.join(d, "soft")])
    check(r.returncode == 0 and "max_overlap_rel" in r.stderr and "above 0.1" in r.stderr,
          "with the tabled contacts (overlaps of a third of a grain) the run warns")
    sj = check_json_file(os.path.join(d, "soft", "B_2MPa", "summary.json"))
    check(sj is not None and "max_overlap_rel" in sj["warning"], "and its summary.json says so")


LAW_SCENARIO = """name = "law"
[campaign]
series = ["B"]
sigma3_mpa = [2.0]
stages = ["compaction"]
[generation]
count = 20
[compaction]
min_steps = 100
max_steps = 300
[series.B]
subparticles = [16, 16]
dt_critical_fraction = 0.5
weibull_modulus = 3.0
weibull_reference_diameter_m = 0.3
"""


def do_strength_law(a):
    """The bond strength law: bad keys are named and nothing is written; its factors are
    in the checkpoint, inspect, export and summary; without it every bond shares one strength."""
    d = fresh(a.work, "strength_law")
    for bad, key in (("weibull_modulus = 0.0", "series.B.weibull_modulus = 0"),
                     ("weibull_modulus = -2.0", "series.B.weibull_modulus = -2"),
                     ("weibull_reference_diameter_m = 0.0", "series.B.weibull_reference_diameter_m = 0"),
                     ("weibull_reference_diameter_m = 5000.0", "series.B.weibull_reference_diameter_m = 5000"),
                     ("size_exponent = -0.5", "series.B.size_exponent = -0.5")):
        name = bad.split(" =")[0]
        text = "\n".join(bad if line.startswith(name + " =") else line for line in LAW_SCENARIO.splitlines())
        if name not in LAW_SCENARIO:
            text += "\n" + bad
        scen = os.path.join(d, "bad.toml")
        with open(scen, "w") as f:
            f.write(text + "\n")
        for cmd in ("run", "plan"):
            out = os.path.join(d, "bad_" + cmd)
            r = run([a.breccia, cmd, scen, "--out", out])
            check(r.returncode != 0 and key in r.stderr and not os.path.exists(out),
                  f"{cmd} with {bad}: an error naming {key}, nothing written")
    infos, factors = {}, {}
    for name, text in (("law", LAW_SCENARIO),
                       ("off", "\n".join(l for l in LAW_SCENARIO.splitlines() if not l.startswith("weibull_")))):
        scen = os.path.join(d, name + ".toml")
        with open(scen, "w") as f:
            f.write(text + "\n")
        out = os.path.join(d, name)
        r = run([a.breccia, "run", scen, "--out", out])
        if not check(r.returncode == 0, f"{name}: run exits 0"):
            return
        final = os.path.join(out, "B_2MPa", "final.brc")
        r = run([a.breccia, "inspect", "--json", final])
        infos[name] = json.loads(r.stdout)
        summary = check_json_file(os.path.join(out, "B_2MPa", "summary.json"))
        check(summary["calibration"]["dt_critical_fraction"] == 0.5, f"{name}: the summary states the derived dt")
        check(("strength_law" in summary) == (name == "law"), f"{name}: the summary states the law when on")
        csvdir = os.path.join(d, name + "_csv")
        r = run([a.breccia, "export", final, "--csv", csvdir])
        rows = check_csv_file(os.path.join(csvdir, "bonds.csv"))
        factors[name] = [float(x["strength_factor"]) for x in rows]
        check(all(abs(float(x["sigma_t_pa"]) - float(x["strength_factor"]) * 35e6) <= 1e-6 * 35e6 for x in rows),
              f"{name}: each bond's sigma_t is its factor x the series' (35 MPa)")
    law, off = infos["law"]["bond_strengths"], infos["off"]["bond_strengths"]
    check(law["per_bond"] and law["entries"] == infos["law"]["counts"]["bonds"] + 1,
          f"law: one strength entry per bond after the series' ({law})")
    check(0 < law["factor"]["min"] < law["factor"]["median"] < law["factor"]["max"],
          f"law: the factors scatter ({law['factor']})")
    check(len(set(factors["law"])) == len(factors["law"]) > 100, "law: every bond's factor its own in bonds.csv")
    check(not off["per_bond"] and off["entries"] == 1 and set(factors["off"]) == {1.0},
          "off: every bond shares the series' strength, factor 1")


def tree(d):
    """Every file and folder under d, with the size and mtime of each file."""
    out = {}
    for root, dirs, files in os.walk(d):
        for x in dirs:
            out[os.path.relpath(os.path.join(root, x), d)] = "dir"
        for x in files:
            st = os.stat(os.path.join(root, x))
            out[os.path.relpath(os.path.join(root, x), d)] = (st.st_size, st.st_mtime_ns)
    return out


def scenario_with(a, path, **keys):
    """examples/small.toml with top-level `name` or [campaign] keys replaced (TOML values as text)."""
    import re
    text = open(small(a)).read()
    for k, v in keys.items():
        text, n = re.subn(r"^" + k + r" = .*$", lambda m: f"{k} = {v}", text, flags=re.M)
        assert n == 1, k
    with open(path, "w") as f:
        f.write(text)
    return path


def do_names(a):
    """A name that becomes a path (a scenario's name, a test's) is one plain
    path component; names that would collide are refused; either refusal
    names the key and the value and writes nothing."""
    d = fresh(a.work, "names")
    # A deep working folder, so that "../.." stays inside d.
    cwd = os.path.join(d, "a", "b", "work")
    os.makedirs(cwd)
    bad = {"..": "it holds \"..\"", "../../escaped": "path separator '/'", "": "it is empty",
           "x/y": "path separator '/'", "\x01x": "control character (byte 0x01)", ".": "the folder itself"}
    for value, why in bad.items():
        scen = scenario_with(a, os.path.join(d, "s.toml"), name=json.dumps(value))
        before = tree(d)
        for cmd in (["run", scen], ["plan", scen]):
            r = run([a.breccia] + cmd, cwd=cwd)
            check(r.returncode == 2 and f"name = {json.dumps(value)}" in r.stderr and why in r.stderr,
                  f"{cmd[0]}: name = {json.dumps(value)} is refused, naming the key, the value and why")
            check(tree(d) == before, f"{cmd[0]}: name = {json.dumps(value)}: nothing written anywhere")
    # Collisions: tests that would share a folder.
    out = os.path.join(d, "out")
    for args, what in [(["plan", "--quick", "--series", "A", "--series", "A", "--sigma3", "1"],
                        '--series: "A" is given twice'),
                       (["plan", "--quick", "--series", "A", "--sigma3", "1", "--sigma3", "1.0"],
                        "--sigma3: 1 is given twice"),
                       (["run", small(a), "--sigma3", "1", "--sigma3", "1.0000000001"],
                        '--sigma3: 1 and 1.0000000001 make one test name ("1MPa")'),
                       (["plan", small(a), "--sigma3", "0.5", "--sigma3", "0.50000001"],
                        '0.5 and 0.50000001 make one test name ("0.5MPa")')]:
        r = run([a.breccia] + args + ["--out", out], cwd=cwd)
        check(r.returncode == 2 and what in r.stderr and not os.path.exists(out),
              f"{' '.join(os.path.basename(x) for x in args)}: refused ({what!r}), nothing written")
    for key, value, what in [("sigma3_mpa", "[1.0, 1.0]", "campaign.sigma3_mpa = [1, 1]: 1 is given twice"),
                             ("series", '["B", "B"]', 'campaign.series = ["B", "B"]: "B" is given twice')]:
        scen = scenario_with(a, os.path.join(d, "dup.toml"), **{key: value})
        for cmd in ("run", "plan"):
            r = run([a.breccia, cmd, scen, "--out", out], cwd=cwd)
            check(r.returncode == 2 and "dup.toml:" in r.stderr and what in r.stderr and not os.path.exists(out),
                  f"{cmd}: {key} = {value} is refused ({what!r}), nothing written")


def do_lock(a):
    """A second `run --test` or `resume` of a test while one runs says
    "already running", naming the folder, exits non-zero and touches
    nothing; the first goes on to its end."""
    import signal
    import time
    d = fresh(a.work, "lock")
    # Long enough (a few seconds) that the first is caught running.
    scen = scenario_with(a, os.path.join(d, "long.toml"), final_strain="0.2")
    plan = os.path.join(d, "p")
    check(run([a.breccia, "plan", scen, "--out", plan, "--checkpoint-every", "500"]).returncode == 0, "plan")
    spec = os.path.join(plan, "specs", "B_2MPa.json")
    test = os.path.join(plan, "B_2MPa")

    def start(cmd, ready):
        print("$ " + " ".join(cmd) + "  (stopped once it runs)")
        p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        t0 = time.time()
        while time.time() - t0 < 60 and p.poll() is None and not ready():
            time.sleep(0.002)
        p.send_signal(signal.SIGSTOP)
        check(p.poll() is None, "the first is still running when the second starts")
        return p

    def lock_held(test):
        """Whether a process holds the test folder's lock, read from /proc/locks
        without touching it (the file exists a moment before it is locked)."""
        try:
            ino = os.stat(os.path.join(test, ".breccia.lock")).st_ino
            with open("/proc/locks") as f:
                rows = [l.split() for l in f]
        except OSError:
            return False
        return any(len(r) > 5 and r[1] == "FLOCK" and r[5].split(":")[-1] == str(ino) for r in rows)

    def second_refused(first_cmd, test):
        before = tree(test)
        spec = os.path.join(os.path.dirname(test), "specs", "B_2MPa.json")
        for cmd in first_cmd, [a.breccia, "run", "--test", spec, "--force"]:
            r = run(cmd)
            check(r.returncode != 0 and f"{test}: already running" in r.stderr,
                  f"a second `{' '.join(cmd[1:3])}` says \"already running\" naming the folder, exit {r.returncode}")
        check(tree(test) == before, "the second touched nothing in the test's folder")

    first = [a.breccia, "run", "--test", spec]
    p = start(first, lambda: lock_held(test))
    second_refused(first, test)
    p.send_signal(signal.SIGCONT)
    so, se = p.communicate(timeout=120)
    check(p.returncode == 0 and os.path.isfile(os.path.join(test, "summary.json")), "the first ran to its end")
    check(not os.path.exists(os.path.join(test, ".breccia.lock")), "and removed its lock file")
    want = json.load(open(os.path.join(test, "summary.json")))["state_hash"]
    # SIGTERM (a SLURM job's end) stops a `run --test` with a checkpoint, and
    # the same command goes on from it to the uninterrupted run's bits.
    ckj = os.path.join(test, "checkpoint.json")
    old = os.stat(ckj).st_mtime_ns  # (the finished run's end)
    p = subprocess.Popen(first + ["--force"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    t0 = time.time()
    while time.time() - t0 < 60 and p.poll() is None and (not os.path.isfile(ckj) or os.stat(ckj).st_mtime_ns == old):
        time.sleep(0.002)
    p.send_signal(signal.SIGTERM)
    so, se = p.communicate(timeout=120)
    check(p.returncode == 143 and "stopped at step" in so and "breccia resume" in so,
          f"SIGTERM stops `run --test` with a checkpoint and says how to go on (exit {p.returncode})")
    check(not os.path.exists(os.path.join(test, "summary.json")), "no summary of the stopped test")
    r = run(first)
    check(r.returncode == 0 and "going on from" in r.stdout and f"state_hash={want}" in r.stdout,
          "the same `run --test` goes on from the checkpoint to the uninterrupted run's state hash")
    # A stopped test resumed twice at once.
    camp = os.path.join(d, "campaign")
    test = os.path.join(camp, "B_2MPa")
    p = subprocess.Popen([a.breccia, "run", scen, "--out", camp, "--checkpoint-every", "500"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    t0 = time.time()
    while time.time() - t0 < 60 and p.poll() is None and not os.path.isfile(os.path.join(test, "checkpoint.json")):
        time.sleep(0.002)
    p.send_signal(signal.SIGINT)
    p.communicate(timeout=120)
    check(p.returncode == 130, f"the campaign stopped by SIGINT (exit {p.returncode})")
    ck = os.path.join(test, "checkpoint.brc")
    first = [a.breccia, "resume", ck]
    p = start(first, lambda: lock_held(test))
    second_refused(first, test)
    p.send_signal(signal.SIGCONT)
    so, se = p.communicate(timeout=120)
    check(p.returncode == 0 and "finished" in so, "the first resume ran the test to its end")
    # A second campaign into a running campaign's folder, even with --force,
    # is refused before it writes plan.json or truncates the log.
    camp = os.path.join(d, "campaign2")
    first = [a.breccia, "run", scen, "--out", camp]
    p = start(first, lambda: lock_held(camp))
    before = tree(camp)
    r = run(first + ["--force"])
    check(r.returncode == 2 and f"{camp}: already running" in r.stderr,
          f"a second `run --force` into a running campaign's folder says \"already running\", exit {r.returncode}")
    check(tree(camp) == before, "and touched nothing in it (plan.json, breccia.log)")
    p.send_signal(signal.SIGCONT)
    so, se = p.communicate(timeout=120)
    check(p.returncode == 0 and os.path.isfile(os.path.join(camp, "table3.csv")), "the first campaign ran to its end")
    check(not os.path.exists(os.path.join(camp, ".breccia.lock")), "and removed its lock file")


CHECKS = {"names": do_names, "lock": do_lock, "small_example": do_small_example, "strength_law": do_strength_law, "scenario_options": do_scenario_options, "outputs": do_outputs, "dumps": do_dumps, "install": do_install, "conventions": do_conventions, "progress": do_progress, "interrupt": do_interrupt, "resume": do_resume}


def main():
    p = argparse.ArgumentParser()
    p.add_argument("check", choices=sorted(CHECKS))
    p.add_argument("--breccia", required=True)
    p.add_argument("--work", required=True)
    p.add_argument("--source", required=True)
    p.add_argument("--build", help="the build folder (install)")
    p.add_argument("--cmake", default="cmake")
    p.add_argument("--python", default=sys.executable)
    a = p.parse_args()
    a.breccia = os.path.abspath(a.breccia)
    a.source = os.path.abspath(a.source)
    a.work = os.path.abspath(os.path.join(a.work, a.check))
    os.makedirs(a.work, exist_ok=True)
    CHECKS[a.check](a)
    print(f"{len(failures)} failure(s)" if failures else "all checks passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
