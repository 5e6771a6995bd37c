#!/usr/bin/python3
"""The campaign past one machine, for real (docs/cluster.md), registered by
tests/workflow.cmake. One reference campaign (`breccia run --quick`, the
fixture) is compared with:

  snakemake  the Snakemake workflow on the quick campaign with 2 jobs:
             table3.csv, table3.md and manifest.json (every state hash and
             file hash) byte for byte;
  kill       one test's job killed halfway: `breccia merge` names it missing,
             running the workflow again runs that test only, from its last
             checkpoint, and its files are those of the reference;
  slurm      a one-node SLURM cluster on localhost (tests/slurm_cluster.sh):
             the quick campaign as a job array (workflow/slurm/campaign.sbatch),
             merged, compared; resubmitting runs nothing already complete;
             then the Snakemake workflow with workflow/profiles/slurm;
  calibrate  `breccia calibrate --plan-only`, batch by batch, against a local
             calibration.
             Exit 77 (skipped) with the reason when the cluster cannot run.
  config     a config key the workflow does not know (`quick=1`) or a bad
             plot value is refused, naming the keys, and nothing is planned.
  kinds      the workflow on another test kind (examples/oedometer.toml
             --quick): its merge writes oedometer.csv, not table3.csv, and
             the tables and state hashes are `breccia run`'s.

The cluster's folder lies deliberately deep (a path over 108 bytes, the
limit of a Unix socket's), as in a deep checkout.
"""
import argparse
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

SKIP = 77
HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SNAKEFILE = os.path.join(ROOT, "workflow", "Snakefile")
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if not ok:
        failures.append(what)


def run(cmd, timeout=600, **kw):
    print("$ " + " ".join(cmd), flush=True)
    return subprocess.run(cmd, capture_output=True, text=True, errors="replace", timeout=timeout, **kw)


def read(path, mode="r"):
    with open(path, mode) as f:
        return f.read()


def ref_dir(a):
    return os.path.join(a.work, "reference")


def fresh(path):
    shutil.rmtree(path, ignore_errors=True)
    os.makedirs(path)
    return path


def manifest_tests(path):
    return {t["name"]: t for t in json.loads(read(path))["tests"]}


def snakemake(a, out, plan_args, log, extra=()):
    cmd = ["snakemake", "-s", SNAKEFILE, "-j", "2", "--keep-going", "--directory", os.path.dirname(out),
           "--config", f"out={out}", f"plan_args={plan_args}", f"breccia={a.breccia}", *extra]
    print("$ " + " ".join(cmd), flush=True)
    with open(log, "w") as f:
        return subprocess.Popen(cmd, stdout=f, stderr=subprocess.STDOUT, text=True)


def do_reference(a):
    d = ref_dir(a)
    shutil.rmtree(d, ignore_errors=True)
    r = run([a.breccia, "run", "--quick", "--jobs", "2", "--out", d])
    check(r.returncode == 0, f"breccia run --quick exits 0 (got {r.returncode}: {r.stderr[-400:]})")
    m = json.loads(read(os.path.join(d, "manifest.json")))
    check(m["complete"] == m["planned"] == 12 and not m["missing"], "the quick campaign: 12 tests, all complete")


def do_snakemake(a):
    work = fresh(os.path.join(a.work, "snakemake"))
    out = os.path.join(work, "out")
    log = os.path.join(work, "snakemake.log")
    p = snakemake(a, out, "--quick", log)
    rc = p.wait(timeout=900)
    check(rc == 0, f"snakemake -j 2 exits 0 (got {rc}; {log})")
    if rc != 0:
        print(read(log)[-3000:])
        return
    ref = ref_dir(a)
    for f in ("table3.csv", "table3.md", "manifest.json"):
        check(read(os.path.join(out, f), "rb") == read(os.path.join(ref, f), "rb"),
              f"{f} from Snakemake is byte-identical to breccia run --quick's")
    got, want = manifest_tests(os.path.join(out, "manifest.json")), manifest_tests(os.path.join(ref, "manifest.json"))
    check(sorted(got) == sorted(want) and all(got[n]["state_hash"] == want[n]["state_hash"] for n in want),
          f"the {len(want)} state hashes are breccia run's")
    s = read(log)
    check(s.count("rule run:") == 12, f"one job per test (rule run ran {s.count('rule run:')} times)")


def do_kinds(a):
    work = fresh(os.path.join(a.work, "kinds"))
    scenario = os.path.join(ROOT, "examples", "oedometer.toml")
    ref = os.path.join(work, "ref")
    r = run([a.breccia, "run", scenario, "--quick", "--jobs", "2", "--out", ref])
    check(r.returncode == 0, f"breccia run examples/oedometer.toml --quick exits 0 (got {r.returncode})")
    out = os.path.join(work, "out")
    log = os.path.join(work, "snakemake.log")
    rc = snakemake(a, out, f"{scenario} --quick", log).wait(timeout=900)
    check(rc == 0, f"snakemake -j 2 on an oedometer campaign exits 0 (got {rc}; {log})")
    if rc != 0:
        print(read(log)[-3000:])
        return
    for f in ("oedometer.csv", "oedometer_stages.csv"):
        check(read(os.path.join(out, f), "rb") == read(os.path.join(ref, f), "rb"),
              f"{f} from Snakemake is byte-identical to breccia run's")
    got, want = manifest_tests(os.path.join(out, "manifest.json")), manifest_tests(os.path.join(ref, "manifest.json"))
    check(sorted(got) == sorted(want) and all(got[n]["state_hash"] == want[n]["state_hash"] for n in want),
          f"the {len(want)} state hashes are breccia run's")


def pid_of_test(spec):
    """The breccia process running `spec` (started by this test's Snakemake)."""
    for p in os.listdir("/proc"):
        if not p.isdigit():
            continue
        try:
            argv = read(f"/proc/{p}/cmdline", "rb").split(b"\0")
        except OSError:
            continue
        if b"--test" in argv and spec.encode() in argv and os.path.basename(argv[0]) == b"breccia":
            return int(p)
    return None


def do_kill(a):
    work = fresh(os.path.join(a.work, "kill"))
    out = os.path.join(work, "out")
    # (with checkpoints, so that the killed test has one to go on from)
    plan_args = "--quick --series B --sigma3 1 2 --checkpoint-every 500"
    victim, other = "B_2MPa", "B_1MPa"
    spec = os.path.join(out, "specs", victim + ".json")
    p = snakemake(a, out, plan_args, os.path.join(work, "first.log"))
    # Halfway: once its curves.csv has 40 rows (of about 100), kill -9 it.
    curves = os.path.join(out, victim, "curves.csv")
    pid, killed_at, t0 = None, 0, time.time()
    while p.poll() is None and time.time() - t0 < 300:
        pid = pid or pid_of_test(spec)
        if pid and os.path.exists(curves) and read(curves).count("\n") >= 40:
            killed_at = read(curves).count("\n")
            os.kill(pid, signal.SIGKILL)
            break
        time.sleep(0.05)
    check(killed_at > 0, f"{victim}'s job killed halfway (at {killed_at} rows of curves.csv)")
    rc = p.wait(timeout=600)
    check(rc != 0, f"Snakemake reports the killed job (exit {rc})")
    check(os.path.exists(os.path.join(out, other, "summary.json")), f"{other} completed beside it")
    check(not os.path.exists(os.path.join(out, victim, "summary.json")), f"{victim} has no summary.json")
    r = run([a.breccia, "merge", out])
    check(r.returncode == 3, f"breccia merge exits 3 when a test is missing (got {r.returncode})")
    check(f"missing {victim}: incomplete" in r.stderr, f"merge names {victim} as incomplete ({r.stderr.strip()})")
    check(f"- {victim}: incomplete" in read(os.path.join(out, "table3.md")), "table3.md names the missing test")
    keep = os.path.join(out, other, "summary.json")
    mtime = os.stat(keep).st_mtime_ns
    log2 = os.path.join(work, "second.log")
    rc = snakemake(a, out, plan_args, log2).wait(timeout=600)
    check(rc == 0, f"the workflow run again exits 0 (got {rc})")
    s = read(log2)
    check(s.count("rule run:") == 1 and f"wildcards: test={victim}" in s,
          f"the second run runs {victim} only (rule run {s.count('rule run:')} times)")
    check(os.stat(keep).st_mtime_ns == mtime, f"{other} was not run again")
    vlog = read(os.path.join(out, "logs", victim + ".log"))
    check("going on from" in vlog and "checkpoint.brc" in vlog,
          f"{victim} went on from its last checkpoint, not from step 0")
    got = manifest_tests(os.path.join(out, "manifest.json"))
    want = manifest_tests(os.path.join(ref_dir(a), "manifest.json"))
    for n in (victim, other):
        check(got[n] == want[n], f"{n}: state hash and file hashes are the reference's")


def deep(base):
    """A folder under base whose path is longer than a Unix socket's may be."""
    d = base
    while len(d) < 120:
        d = os.path.join(d, "a-deep-checkout")
    return d


def do_slurm(a):
    script = os.path.join(HERE, "slurm_cluster.sh")
    cluster = os.path.join(deep(os.path.join(a.work, "slurm")), "cluster")
    if os.path.isdir(cluster):
        run([script, "stop", cluster], timeout=60)  # daemons of a run killed before its stop
    work = fresh(os.path.join(a.work, "slurm"))
    r = run([script, "start", cluster], timeout=120)
    if r.returncode == SKIP:
        why = (r.stdout + r.stderr).strip().splitlines()[-1]
        # A cluster that starts from a short folder must start from this deep one too.
        probe = tempfile.mkdtemp(prefix="brc-probe.", dir="/tmp")
        short = run([script, "start", probe], timeout=120)
        run([script, "stop", probe], timeout=60)
        shutil.rmtree(probe, ignore_errors=True)
        if short.returncode == 0:
            check(False, f"the cluster starts from {probe} but not from a {len(cluster)}-byte path: {why}")
            return
        print(r.stdout + r.stderr)
        print("SKIPPED: " + why)
        sys.exit(SKIP)
    try:
        check(r.returncode == 0, f"the test cluster starts ({r.stderr.strip()[-400:]})")
        if r.returncode != 0:
            return
        env = dict(os.environ, SLURM_CONF=os.path.join(cluster, "slurm.conf"), BRECCIA=a.breccia)
        out = os.path.join(work, "out")
        logs = fresh(os.path.join(work, "logs"))
        r = run([a.breccia, "plan", "--quick", "--out", out])
        check(r.returncode == 0, "breccia plan --quick")
        n = len(read(os.path.join(out, "tests.txt")).split())
        sbatch = os.path.join(ROOT, "workflow", "slurm", "campaign.sbatch")

        def submit(array):
            r = run(["sbatch", "--parsable", f"--array={array}", "--chdir", work, "--output",
                     os.path.join(logs, "%A_%a.out"), sbatch, out], env=env, timeout=60)
            check(r.returncode == 0, f"sbatch --array={array} ({r.stderr.strip()})")
            job = r.stdout.strip().split(";")[0]
            t0 = time.time()
            while time.time() - t0 < 600:
                q = run(["squeue", "-h", "-j", job, "-o", "%i %T"], env=env, timeout=30)
                if q.returncode == 0 and not q.stdout.strip():
                    break
                time.sleep(1)
            check(time.time() - t0 < 600, f"job array {job} finished")
            return job

        job = submit(f"0-{n - 1}")
        outs = sorted(os.listdir(logs))
        check(len(outs) == n, f"{n} array tasks ran ({len(outs)} logs)")
        r = run([a.breccia, "merge", out])
        check(r.returncode == 0, f"breccia merge exits 0 (got {r.returncode}: {r.stderr.strip()[-400:]})")
        ref = ref_dir(a)
        for f in ("table3.csv", "table3.md", "manifest.json"):
            check(read(os.path.join(out, f), "rb") == read(os.path.join(ref, f), "rb"),
                  f"{f} from the SLURM array is byte-identical to breccia run --quick's")
        # Submitting again runs nothing that is complete.
        job2 = submit("0,5")
        again = [read(os.path.join(logs, f"{job2}_{k}.out")) for k in (0, 5)]
        check(all("nothing to do" in s for s in again), "a resubmitted task of a complete test does nothing")
        # Snakemake's own SLURM support with the profile: one SLURM job per test.
        if shutil.which("snakemake"):
            sm_out = os.path.join(work, "snakemake", "out")
            os.makedirs(os.path.dirname(sm_out), exist_ok=True)
            log = os.path.join(work, "snakemake", "snakemake.log")
            cmd = ["snakemake", "-s", SNAKEFILE, "--profile", os.path.join(ROOT, "workflow", "profiles", "slurm"),
                   "--latency-wait", "5", "--directory", os.path.dirname(sm_out), "--config", f"out={sm_out}",
                   "plan_args=--quick --series A --sigma3 1 2", f"breccia={a.breccia}"]
            print("$ " + " ".join(cmd), flush=True)
            # Snakemake's SLURM executor reads USER.
            sm_env = dict(env, USER=os.environ.get("USER") or "root")
            with open(log, "w") as f:
                rc = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT, env=sm_env, timeout=600).returncode
            s = read(log)
            check(rc == 0, f"snakemake --profile workflow/profiles/slurm exits 0 (got {rc}; {log})")
            check(s.count("submitted with SLURM jobid") == 2, "each test ran as its own SLURM job")
            got = manifest_tests(os.path.join(sm_out, "manifest.json")) if rc == 0 else {}
            want = manifest_tests(os.path.join(ref_dir(a), "manifest.json"))
            check(all(got.get(n) == want[n] for n in ("A_1MPa", "A_2MPa")),
                  "their state hashes and file hashes are breccia run --quick's")
    finally:
        run([script, "stop", cluster], timeout=60)


def do_config(a):
    """`--config quick=1` used to run the full calibrated campaign silently."""
    work = fresh(os.path.join(a.work, "config"))
    out = os.path.join(work, "out")
    base = ["snakemake", "-s", SNAKEFILE, "-n", "--directory", work, "--config", f"out={out}", f"breccia={a.breccia}"]
    r = run(base + ["quick=1"])
    s = r.stdout + r.stderr
    check(r.returncode != 0, f"--config quick=1 is refused (exit {r.returncode})")
    check("unknown config key 'quick'" in s and "the keys are out, plan_args, breccia, threads, mem_mb, runtime, plot"
          in s and 'plan_args="--quick"' in s, "the refusal names the key, the known keys and plan_args")
    r = run(base + ["qiuck=1", "out_dir=x"])
    check(r.returncode != 0 and "unknown config keys 'out_dir', 'qiuck'" in r.stdout + r.stderr,
          "two unknown keys are both named")
    r = run(base + ["plot=maybe"])
    check(r.returncode != 0 and "config plot='maybe'" in r.stdout + r.stderr, "plot=maybe is refused")
    check(not os.path.exists(out), "nothing was planned or written")
    r = run(base + ["plan_args=--quick", "threads=1", "mem_mb=500", "runtime=60", "plot=false"])
    check(r.returncode == 0 and "plan" in r.stdout, f"every known key is accepted (dry run, exit {r.returncode})")


def do_calibrate(a):
    """`breccia calibrate --plan-only`: each evaluation a batch of specs run
    by `breccia run --test` (as a Snakemake job or array task would), the
    calibration called again after each; the same fit as a local one."""
    work = fresh(os.path.join(a.work, "calibrate"))
    # This bracket gives two ends and one false-position point (3 batches).
    args = ["calibrate", "--quick", "--only-sk", "--max-evals", "3", "--sk-bracket", "8", "256"]
    r = run([a.breccia, *args, "--jobs", "2", "--out", os.path.join(work, "local")])
    check(r.returncode == 0, f"breccia calibrate (local) exits 0 (got {r.returncode}: {r.stderr[-300:]})")
    out = os.path.join(work, "batches")
    batches = 0
    for _ in range(8):
        r = run([a.breccia, *args, "--plan-only", "--out", out])
        if r.returncode != 3:
            break
        line = next(l for l in r.stdout.splitlines() if l.startswith("calibrate: next batch:"))
        d = line.split(" planned in ")[1].strip()
        specs = read(os.path.join(d, "tests.txt")).split()
        check(os.path.exists(os.path.join(d, "plan.json")) and len(specs) == int(line.split()[3]),
              f"batch {batches + 1}: {len(specs)} specs planned in {os.path.basename(d)}, none run")
        check(not any(os.path.exists(os.path.join(d, os.path.basename(s)[:-5], "summary.json")) for s in specs),
              "--plan-only runs no test")
        # Two at once, as two scheduler slots would.
        procs = [subprocess.Popen([a.breccia, "run", "--test", os.path.join(d, s)], stdout=subprocess.DEVNULL)
                 for s in specs]
        for s, p in zip(specs, procs):
            check(p.wait(timeout=600) == 0, f"breccia run --test {s}")
        batches += 1
    check(r.returncode == 0, f"the calibration finishes after {batches} batches (exit {r.returncode}: {r.stderr[-300:]})")
    local = json.loads(read(os.path.join(work, "local", "calibration.json")))
    planned = json.loads(read(os.path.join(out, "calibration.json")))
    ev = lambda j: [(e["parameter"], e["value_text"], e["response_deg"]) for e in j["evaluations"]]
    check(ev(planned) == ev(local) and batches == len(ev(local)),
          f"one batch per evaluation, the same values and responses as the local calibration ({ev(planned)})")
    check(planned["stages"] == local["stages"], "the same outcome")
    check(read(os.path.join(out, "calibrated.toml")) == read(os.path.join(work, "local", "calibrated.toml")),
          "calibrated.toml byte-identical")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("check", choices=["reference", "snakemake", "kill", "slurm", "calibrate", "config", "kinds"])
    ap.add_argument("--breccia", required=True)
    ap.add_argument("--work", required=True)
    a = ap.parse_args()
    a.breccia = os.path.abspath(a.breccia)
    a.work = os.path.abspath(a.work)
    os.makedirs(a.work, exist_ok=True)
    if a.check in ("snakemake", "kill", "config", "kinds") and not shutil.which("snakemake"):
        print("SKIPPED: snakemake is not installed (scripts/bootstrap installs Debian's snakemake)")
        sys.exit(SKIP)
    {"reference": do_reference, "snakemake": do_snakemake, "kill": do_kill, "slurm": do_slurm,
     "calibrate": do_calibrate, "config": do_config, "kinds": do_kinds}[a.check](a)
    print(f"{a.check}: {len(failures)} failed" if failures else f"{a.check}: all checks passed")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
