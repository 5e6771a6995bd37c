#!/usr/bin/python3
"""The hostile-input pass (registered by tests/hostile.cmake as cli_hostile).

Every command that reads a file is fed what is not that file, or that file
damaged or edited: empty files, directories, fifos, dangling links, /dev/zero,
2 GiB sparse files, damaged checkpoints and records, edited plans and specs,
absurd scenarios. For each case it asserts:

- no crash (no exit by a signal) and no hang (killed after --timeout s);
- refused: exit status non-zero (or the documented one), and a message
  (stderr or stdout) that names the file;
- within --seconds of wall time and --rss-mb of peak resident memory
  (os.wait4's ru_maxrss of that process);
- nothing written: the case's folders, the shared hostile files and the
  fixture are unchanged (every entry's type and size, every regular file's
  contents).

    check_hostile.py --breccia EXE --work DIR --source SRC [--no-bounds]

It prints one line per case that fails, and a summary line with the counts.
Exit 0 when every case passes.
"""
import argparse
import hashlib
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import threading
import time

SPARSE_BYTES = 2 << 30


# ---- running one case ----------------------------------------------------------

def tree_state(root):
    """Type, size and contents of everything under `root`, read with lstat only
    (a fifo is never opened, a 2 GiB sparse file is summed by size)."""
    state = {}
    if not os.path.lexists(root):
        return state
    for dirpath, dirnames, filenames in os.walk(root):
        for name in dirnames + filenames:
            p = os.path.join(dirpath, name)
            st = os.lstat(p)
            rel = os.path.relpath(p, root)
            if os.path.islink(p):
                state[rel] = ("link", os.readlink(p))
            elif os.path.isfile(p) and st.st_size <= (1 << 20):
                with open(p, "rb") as f:
                    state[rel] = ("file", hashlib.sha256(f.read()).hexdigest())
            else:
                state[rel] = ("node", st.st_mode, st.st_size, st.st_mtime_ns)
    return state


def run_measured(argv, cwd, timeout):
    """Runs argv; returns (status, seconds, max RSS in KiB, output, hung)."""
    out_path = os.path.join(cwd, "..", os.path.basename(cwd) + ".out")
    with open(out_path, "wb") as out:
        t0 = time.monotonic()
        p = subprocess.Popen(argv, cwd=cwd, stdin=subprocess.DEVNULL, stdout=out, stderr=subprocess.STDOUT,
                             env=dict(os.environ, OMP_NUM_THREADS="1", OMP_WAIT_POLICY="passive"))
        hung = []

        def kill():
            hung.append(True)
            p.kill()

        timer = threading.Timer(timeout, kill)
        timer.start()
        _, status, ru = os.wait4(p.pid, 0)
        timer.cancel()
        p.returncode = status  # reaped here: keep Popen from waiting again
        seconds = time.monotonic() - t0
    with open(out_path, "rb") as f:
        text = f.read().decode("utf-8", "replace")
    os.remove(out_path)
    return status, seconds, ru.ru_maxrss, text, bool(hung)


class Pass:
    def __init__(self, a):
        self.a = a
        self.counts = dict(cases=0, refused=0, crashed=0, hung=0, accepted=0, unnamed=0, slow=0, large=0, wrote=0)
        self.max_seconds = 0.0
        self.max_rss = 0
        self.watched = []  # folders that no case may change
        self.n = 0

    def case(self, label, argv, names, expect=None, may_write=(), cwd=None):
        """One case: `argv` with `names` (a path, or any of several) in its
        message; `expect`: the exit status required (default: any non-zero);
        `may_write`: files under the case folder that it may (re)write."""
        self.n += 1
        root = os.path.join(self.a.work, "cases", f"{self.n:03d}")
        os.makedirs(root, exist_ok=True)
        run_dir = cwd or os.path.join(root, "cwd")
        os.makedirs(run_dir, exist_ok=True)
        watched = [root] + self.watched
        before = [tree_state(w) for w in watched]
        status, seconds, rss, text, hung = run_measured(argv, run_dir, self.a.timeout)
        after = [tree_state(w) for w in watched]
        self.counts["cases"] += 1
        self.max_seconds = max(self.max_seconds, seconds)
        self.max_rss = max(self.max_rss, rss)
        problems = []
        if hung:
            self.counts["hung"] += 1
            problems.append(f"hung (killed after {self.a.timeout} s)")
        elif os.WIFSIGNALED(status):
            self.counts["crashed"] += 1
            problems.append(f"crashed: signal {os.WTERMSIG(status)}")
        else:
            code = os.WEXITSTATUS(status)
            if (expect is None and code == 0) or (expect is not None and code != expect):
                self.counts["accepted"] += 1
                problems.append(f"exit {code}" + (f", expected {expect}" if expect is not None else ", accepted"))
            names = [names] if isinstance(names, str) else names
            if not any(n in text for n in names):
                self.counts["unnamed"] += 1
                problems.append(f"the message does not name {names[0]}")
        if not self.a.no_bounds:
            if seconds > self.a.seconds:
                self.counts["slow"] += 1
                problems.append(f"{seconds:.2f} s")
            if rss > self.a.rss_mb * 1024:
                self.counts["large"] += 1
                problems.append(f"{rss // 1024} MB resident")
        for w, b, c in zip(watched, before, after):
            allowed = {os.path.relpath(m, w) for m in may_write}
            changed = sorted(k for k in set(b) | set(c) if b.get(k) != c.get(k) and k not in allowed)
            if changed:
                self.counts["wrote"] += 1
                problems.append(f"wrote under {w}: {', '.join(changed[:4])}")
                break
        if problems:
            print(f"FAIL {label}: {'; '.join(problems)}\n    $ {' '.join(argv)}\n    " +
                  text.strip().replace("\n", "\n    ")[:600])
        else:
            self.counts["refused"] += 1
            if self.a.verbose:
                print(f"ok   {label} ({seconds:.3f} s, {rss // 1024} MB): {text.strip().splitlines()[-1][:160]}")
        shutil.rmtree(root, ignore_errors=True)


# ---- the hostile files ----------------------------------------------------------

def write(path, data):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())
    return path


def sparse(path, size=SPARSE_BYTES, head=b""):
    write(path, head)
    os.truncate(path, size)
    return path


def generic(h):
    """Files that are no file of any kind breccia reads: name -> path."""
    rnd = random.Random(26)
    files = {
        "empty": write(os.path.join(h, "empty"), b""),
        "garbage": write(os.path.join(h, "garbage"), bytes(rnd.randrange(256) for _ in range(4096))),
        "text": write(os.path.join(h, "text"), "hello\n"),
        "sparse 2 GiB": sparse(os.path.join(h, "sparse")),
        "/dev/zero": "/dev/zero",
    }
    os.makedirs(os.path.join(h, "dir"), exist_ok=True)
    files["directory"] = os.path.join(h, "dir")
    fifo = os.path.join(h, "fifo")
    os.mkfifo(fifo)
    files["fifo"] = fifo
    os.symlink(os.path.join(h, "nowhere"), os.path.join(h, "dangling"))
    files["dangling link"] = os.path.join(h, "dangling")
    os.symlink(fifo, os.path.join(h, "to_fifo"))
    files["link to a fifo"] = os.path.join(h, "to_fifo")
    return files


def damaged_checkpoints(h, good):
    with open(good, "rb") as f:
        b = f.read()
    out = {}

    def put(name, data):
        out["checkpoint: " + name] = write(os.path.join(h, "ck", name + ".brc"), data)

    def flip(at, bit=1):
        c = bytearray(b)
        c[at] ^= bit
        return bytes(c)

    put("header cut", b[:60])
    put("half", b[: len(b) // 2])
    put("version byte flipped", flip(16))
    put("header size 129", b[:20] + (129).to_bytes(4, "little") + b[24:])
    put("layout hash flipped", flip(60))
    put("payload byte flipped", flip(len(b) // 2, 0x10))
    put("last byte flipped", flip(len(b) - 1))
    put("one byte more", b + b"\0")
    put("record magic", b[:8] + b"RECD" + b[12:])
    out["checkpoint: 2 GiB after the payload"] = sparse(os.path.join(h, "ck", "tail.brc"), SPARSE_BYTES, b)
    out["checkpoint: header, then 2 GiB of zeros"] = sparse(os.path.join(h, "ck", "zeros.brc"), SPARSE_BYTES,
                                                             b[:128])
    return out


def damaged_records(h, good):
    with open(good, "rb") as f:
        b = f.read()
    out = {}

    def put(name, data):
        out["record: " + name] = write(os.path.join(h, "rec", name + ".brr"), data)

    c = bytearray(b)
    c[16] ^= 1
    put("version byte flipped", bytes(c))
    put("header cut", b[:40])
    put("header only", b[:80])
    c = bytearray(b)
    c[80 + 32 + 200] ^= 4  # inside the initial checkpoint
    put("initial checkpoint damaged", bytes(c))
    c = bytearray(b)
    c[80] = 9  # the first chunk's type
    put("first chunk type", bytes(c))
    out["record: header, then 2 GiB of zeros"] = sparse(os.path.join(h, "rec", "zeros.brr"), SPARSE_BYTES, b[:80])
    return out


def edit_json(path, fn):
    with open(path) as f:
        j = json.load(f)
    fn(j)
    with open(path, "w") as f:
        json.dump(j, f, indent=2)


def spec_edits():
    """Edits of a test spec: label -> function of the parsed JSON."""
    def s(key, v):
        return lambda j: j.__setitem__(key, v)

    def resolved(j):
        j["resolved"]["material"]["mu"] = 0.9

    def blob(j):
        t = j["protocol_blob"]
        j["protocol_blob"] = t[:40] + ("0" if t[40] != "0" else "1") + t[41:]

    return {
        "series B -> A": s("series", "A"),
        "sigma3_mpa 99": s("sigma3_mpa", 99.0),
        "sigma3_mpa \"2\"": s("sigma3_mpa", "2"),
        "seed -5": s("seed", -5),
        "seed 1e308": s("seed", 1e308),
        "seed 7.5": s("seed", 7.5),
        "seed_index 7": s("seed_index", 7),
        "checkpoint_every -1": s("checkpoint_every", -1),
        "name 5": s("name", 5),
        "resolved mu 0.9": resolved,
        "one digit of the blob": blob,
        "spec_hash": s("spec_hash", "0x0000000000000001"),
        "fields_hash removed": lambda j: j.pop("fields_hash", None),
        "build layout_hash 0x1": lambda j: j["build"].__setitem__("layout_hash", "0x1"),
    }


def plan_edits(name):
    def dup(j):
        j["tests"].append(j["tests"][0])

    return {
        "layout_hash 0x1": lambda j: j.__setitem__("layout_hash", "0x1"),
        "scenario_hash 0x1": lambda j: j.__setitem__("scenario_hash", "0x1"),
        "breccia_version 9": lambda j: j.__setitem__("breccia_version", "9"),
        "a test listed twice": dup,
        "no test": lambda j: j.__setitem__("tests", []),
        "tests not a list": lambda j: j.__setitem__("tests", {"a": 1}),
        "spec path elsewhere": lambda j: j["tests"][0].__setitem__("spec", "../" + name + ".json"),
        "spec_hash of a test": lambda j: j["tests"][0].__setitem__("spec_hash", "0x1"),
        "format_version 1e308": lambda j: j.__setitem__("format_version", 1e308),
    }


ABSURD_TOML = {
    "sigma3_mpa = [\"1\"]": "[campaign]\nsigma3_mpa = [\"1\"]\n",
    "sigma3_mpa = [1e308]": "[campaign]\nsigma3_mpa = [1e308]\n",
    "sigma3_mpa = []": "[campaign]\nsigma3_mpa = []\n",
    "count = -5": "[generation]\ncount = -5\n",
    "count = 1e308": "[generation]\ncount = 1e308\n",
    "count = 2^63-1": "[generation]\ncount = 9223372036854775807\n",
    "seeds = 7.5": "[campaign]\nseeds = 7.5\n",
    "dt = nan": "[step]\ndt = nan\n",
    "dt = inf": "[step]\ndt = inf\n",
    "unknown key": "[generation]\ncuont = 10\n",
    "unknown table": "[genration]\ncount = 10\n",
    "series = [\"C\"]": "[campaign]\nseries = [\"C\"]\n",
    "name = 5": "name = 5\n",
    "10 000 nested arrays": "x = " + "[" * 10000 + "]" * 10000 + "\n",
    "10 000 nested tables": "x = " + "{a = " * 10000 + "1" + "}" * 10000 + "\n",
    "a 900 KB key": "k" * 900000 + " = 1\n",
    "unterminated string": "name = \"abc\n",
    "invalid UTF-8": b"name = \"\xff\xfe\"\n",
    "a NUL byte": b"name = \"a\0b\"\n",
    "1 MiB + 1 byte": "#" * ((1 << 20) + 1),
}


# ---- the cases -----------------------------------------------------------------

def fixture(a):
    """A planned, run and merged one-test campaign, a record of it."""
    fx = os.path.join(a.work, "fixture")
    plan = os.path.join(fx, "plan")
    B = a.breccia
    r = subprocess.run([B, "plan", os.path.join(a.source, "examples", "small.toml"), "--out", plan],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    with open(os.path.join(plan, "tests.txt")) as f:
        spec = os.path.join(plan, f.readline().strip())
    name = os.path.splitext(os.path.basename(spec))[0]
    r = subprocess.run([B, "run", "--test", spec, "--record", os.path.join(fx, "run.brr")],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    r = subprocess.run([B, "merge", plan], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return fx, plan, name


def copy_plan(src, dst, with_results=True):
    shutil.copytree(src, dst, symlinks=True,
                    ignore=None if with_results else shutil.ignore_patterns("table3.*", "manifest.json"))
    if not with_results:
        for e in os.listdir(dst):
            p = os.path.join(dst, e)
            if os.path.isdir(p) and e != "specs":
                shutil.rmtree(p)
    return dst


def replace_with(path, hostile):
    """`path` becomes (a copy of) the hostile file, keeping its kind."""
    if os.path.lexists(path):
        shutil.rmtree(path) if os.path.isdir(path) and not os.path.islink(path) else os.remove(path)
    if hostile == "/dev/zero" or os.path.islink(hostile):
        os.symlink(os.readlink(hostile) if os.path.islink(hostile) else hostile, path)
    elif os.path.isdir(hostile):
        os.makedirs(path)
    elif not os.path.isfile(hostile):
        os.mkfifo(path)
    elif os.path.getsize(hostile) > (1 << 20):
        sparse(path, os.path.getsize(hostile))
    else:
        shutil.copyfile(hostile, path)


def binary_readers(p, B, files, good_brc, good_brr):
    for label, f in files.items():
        p.case(f"inspect {label}", [B, "inspect", f], f)
        p.case(f"inspect --json {label}", [B, "inspect", "--json", f], f)
        p.case(f"resume {label}", [B, "resume", f, "--steps", "10", "--out", "out"], f)
        p.case(f"replay {label}", [B, "replay", f], f)
        p.case(f"diff {label}", [B, "diff", f, good_brc], f)
        p.case(f"diff (second) {label}", [B, "diff", good_brr, f], f)
        p.case(f"export --csv {label}", [B, "export", f, "--csv", "out"], f)
        p.case(f"export --vtk {label}", [B, "export", f, "--vtk", "out"], f)
        p.case(f"snapshot {label}", [B, "snapshot", f, "-o", "out.png"], f)


def spec_readers(p, B, a, files, plan, name):
    spec_rel = os.path.join("specs", name + ".json")
    for label, f in files.items():
        p.case(f"run --test {label}", [B, "run", "--test", f, "--out", "out"], f)
    for label, fn in spec_edits().items():
        d = copy_plan(plan, os.path.join(a.work, "edited", "spec " + label), with_results=False)
        edit_json(os.path.join(d, spec_rel), fn)
        p.watched.append(d)
        p.case(f"run --test, spec edited: {label}", [B, "run", "--test", os.path.join(d, spec_rel)], spec_rel)
        p.watched.pop()
        shutil.rmtree(d)


def merge_cases(p, B, a, files, plan, name):
    written = ["table3.csv", "table3.md", "manifest.json"]
    base = os.path.join(a.work, "edited")

    def merge_case(label, tweak, names, expect=None, may=()):
        d = copy_plan(plan, os.path.join(base, "merge " + label))
        tweak(d)
        p.watched.append(d)
        p.case(f"merge, {label}", [B, "merge", d], names, expect, [os.path.join(d, m) for m in may])
        p.watched.pop()
        shutil.rmtree(d)

    for label, f in files.items():
        merge_case(f"plan.json is {label}", lambda d: replace_with(os.path.join(d, "plan.json"), f), "plan.json")
        merge_case(f"the spec is {label}", lambda d: replace_with(os.path.join(d, "specs", name + ".json"), f),
                   name + ".json")
        # An unreadable summary is a missing test: exit 3, its tables rewritten.
        merge_case(f"summary.json is {label}", lambda d: replace_with(os.path.join(d, name, "summary.json"), f),
                   "summary.json", 3, written)
        # merge hashes a test's result files (it does not decode them): what
        # is not a regular file refuses the merge.
        if label in ("fifo", "link to a fifo", "directory", "/dev/zero"):
            merge_case(f"final.brc is {label}", lambda d: replace_with(os.path.join(d, name, "final.brc"), f),
                       "final.brc")
    merge_case("summary.json is {\"name\": 5}", lambda d: write(os.path.join(d, name, "summary.json"), '{"name": 5}'),
               "summary.json", 3, written)
    merge_case("error.txt is a fifo", lambda d: os.mkfifo(os.path.join(d, name, "error.txt")), name, 3, written)
    for label, fn in plan_edits(name).items():
        merge_case(f"plan edited: {label}", lambda d: edit_json(os.path.join(d, "plan.json"), fn), "plan.json")
    for label, fn in spec_edits().items():
        merge_case(f"spec edited: {label}", lambda d: edit_json(os.path.join(d, "specs", name + ".json"), fn),
                   name + ".json")
        merge_case(f"the test's spec.json edited: {label}",
                   lambda d: edit_json(os.path.join(d, name, "spec.json"), fn), "spec.json")
    p.case("merge of a fifo", [B, "merge", files["fifo"]], "fifo")


def table3_cases(p, B, a, files, plan):
    for label, f in files.items():
        d = copy_plan(plan, os.path.join(a.work, "edited", "table3 " + label))
        replace_with(os.path.join(d, "table3.csv"), f)
        p.watched.append(d)
        p.case(f"table3 --calibrated, table3.csv is {label}",
               [B, "table3", "--literal", plan, "--calibrated", d, "--out", "out"], "table3.csv")
        p.case(f"table3 --literal, table3.csv is {label}",
               [B, "table3", "--literal", d, "--calibrated", plan, "--out", "out"], "table3.csv")
        p.watched.pop()
        shutil.rmtree(d)


def scenario_cases(p, B, a, files):
    for label, f in files.items():
        p.case(f"run SCENARIO {label}", [B, "run", f, "--out", "out"], f)
        p.case(f"plan SCENARIO {label}", [B, "plan", f, "--out", "out"], f)
    for k, (label, text) in enumerate(ABSURD_TOML.items()):
        f = write(os.path.join(a.work, "toml", f"absurd{k}.toml"), text)
        p.case(f"run SCENARIO, {label}", [B, "run", f, "--out", "out"], os.path.basename(f))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--breccia", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--source", required=True)
    ap.add_argument("--timeout", type=float, default=10.0, help="s before a case counts as hung")
    ap.add_argument("--seconds", type=float, default=1.0, help="wall time a refusal may take")
    ap.add_argument("--rss-mb", type=float, default=50.0, help="peak resident memory a refusal may take")
    ap.add_argument("--no-bounds", action="store_true", help="no time or memory bound (sanitizer builds)")
    ap.add_argument("--verbose", action="store_true", help="a line for each case")
    a = ap.parse_args()
    a.breccia = os.path.abspath(a.breccia)
    a.work = os.path.abspath(a.work)
    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)
    t0 = time.monotonic()
    fx, plan, name = fixture(a)
    h = os.path.join(a.work, "hostile")
    files = generic(h)
    good_brc = os.path.join(plan, name, "final.brc")
    good_brr = os.path.join(fx, "run.brr")
    p = Pass(a)
    p.watched = [h, fx]
    B = a.breccia
    binary = dict(files)
    binary.update(damaged_checkpoints(h, good_brc))
    binary.update(damaged_records(h, good_brr))
    binary_readers(p, B, binary, good_brc, good_brr)
    spec_readers(p, B, a, files, plan, name)
    merge_cases(p, B, a, files, plan, name)
    table3_cases(p, B, a, files, plan)
    scenario_cases(p, B, a, files)
    c = p.counts
    failed = c["cases"] - c["refused"]
    print(f"hostile inputs: {c['cases']} cases, {c['refused']} refused as required; {c['crashed']} crashed, "
          f"{c['hung']} hung, {c['accepted']} accepted (or the wrong exit status), {c['unnamed']} without the "
          f"file's name, {c['slow']} over {a.seconds:g} s, {c['large']} over {a.rss_mb:g} MB, {c['wrote']} wrote; "
          f"slowest {p.max_seconds:.3f} s, largest {p.max_rss / 1024:.1f} MB; {time.monotonic() - t0:.1f} s in all")
    shutil.rmtree(a.work, ignore_errors=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
