#!/usr/bin/python3
"""Runs the benchmark programs and turns their JSON into the tables of
docs/performance.md and the scaling plot (docs/scaling.png).

    /usr/bin/python3 bench/report.py [BUILD_DIR] [--out DIR] [--reuse] [--plot PNG]
                                     [--campaign-seconds LITERAL CALIBRATED]

BUILD_DIR (default build) holds bin/bench_*; each program writes DIR/NAME.json
(default BUILD_DIR/bench-report); --reuse reads those files instead of running
again. Times are medians of the repetitions each benchmark declares (CPU time
for the single-thread kernels and the scaling runs, wall time where threads
are compared). The machine is shared: run it alone if you can. Before and
after the programs, the same 1-thread step runs pinned to each CPU in turn
(DIR/cores.json); the 2-thread targets are marked when the CPUs' speeds
differed by more than 10 %.
"""
import argparse
import json
import math
import os
import subprocess
import sys

PROGRAMS = ["bench_narrow", "bench_step", "bench_scaling", "bench_bonds", "bench_determinism"]


def run(build, out, name, reuse):
    path = os.path.join(out, name + ".json")
    if not (reuse and os.path.exists(path)):
        exe = os.path.join(build, "bin", name)
        if not os.path.exists(exe):
            print(f"report.py: {exe} missing (build the bench targets)", file=sys.stderr)
            return None
        subprocess.run([exe, f"--benchmark_out={path}", "--benchmark_out_format=json"], check=True,
                       stdout=subprocess.DEVNULL)
    return json.load(open(path))


def core_speeds(build):
    """Median microseconds of the same 1-thread step (the settled pile) pinned
    to each CPU in turn. A shared host can run one vCPU 1.4-1.5x slower than
    another for minutes at a time, which no 2-thread figure survives and which
    splits 1-thread figures by the CPU they landed on (docs/performance.md,
    "Two vCPUs of unequal speed")."""
    exe = os.path.join(build, "bin", "bench_step")
    if not os.path.exists(exe):
        return {}
    speeds = {}
    for cpu in sorted(os.sched_getaffinity(0)):
        r = subprocess.run([exe, "--benchmark_filter=BM_step_pile1500/1/0/", "--benchmark_format=json"],
                           capture_output=True, text=True, check=True,
                           preexec_fn=lambda c=cpu: os.sched_setaffinity(0, {c}))
        med = [b for b in json.loads(r.stdout)["benchmarks"] if b.get("aggregate_name") == "median"]
        if med:
            scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}[med[0]["time_unit"]]
            speeds[str(cpu)] = med[0]["real_time"] * scale
    return speeds


def cores_equal(cores, tolerance=1.10):
    """Whether every check found the CPUs within `tolerance` of each other."""
    checks = [c for c in (cores.get("before"), cores.get("after")) if c]
    return bool(checks) and all(max(c.values()) <= tolerance * min(c.values()) for c in checks)


def cores_table(cores):
    print("| check | " + " | ".join(f"CPU {c} (us a step)" for c in sorted(cores.get("before", {}))) + " |")
    print("|---|" + "---|" * len(cores.get("before", {})))
    for when in ("before", "after"):
        c = cores.get(when)
        if c:
            print(f"| {when} | " + " | ".join(f"{c[k]:.1f}" for k in sorted(c)) + " |")
    print("\nThe CPUs ran at the same speed (within 10 %)." if cores_equal(cores) else
          "\n**The CPUs did not run at the same speed**: the 2-thread figures below do not measure the code, "
          "and each 1-thread figure depends on the CPU it ran on. Run again later, or pin (`taskset -c`).")


def key_of(run_name):
    """BM_x/1/0/repeats:5/real_time -> BM_x/1/0"""
    skip = ("repeats:", "iterations:", "min_time:", "real_time", "process_time", "manual_time")
    return "/".join(p for p in run_name.split("/") if not p.startswith(skip))


def medians(data):
    rows = {}
    for b in data["benchmarks"]:
        k = key_of(b["run_name"])
        if b.get("aggregate_name") == "median":
            rows[k] = b
        elif "aggregate_name" not in b and k not in rows:
            rows[k] = b
    return rows


def fmt(x, digits=3):
    if x == 0:
        return "0"
    return f"{x:.{digits}g}"


def narrow_table(data):
    rows = medians(data)
    print("| case | path | pairs/s | vs reference | vs kernel scalar | flops/pair | GFLOP/s | roofline pairs/s | fraction of roofline |")
    print("|---|---|---|---|---|---|---|---|---|")
    for case in ["hexagons", "mix5to8", "pile1500"]:
        ref = rows.get(f"BM_reference/{case}")
        sca = rows.get(f"BM_kernel/{case}_scalar")
        for label, key in [("reference (pair_geometry)", f"BM_reference/{case}"),
                           ("kernel, scalar", f"BM_kernel/{case}_scalar"),
                           ("kernel, AVX2", f"BM_kernel/{case}_avx2"),
                           ("kernel, AVX-512", f"BM_kernel/{case}_avx512")]:
            b = rows.get(key)
            if b is None or b.get("error_occurred"):
                continue
            ps = b["items_per_second"]
            print(f"| {case} (hits {b['hit_fraction']:.0%}) | {label} | {fmt(ps)} | {ps / ref['items_per_second']:.2f} | "
                  f"{ps / sca['items_per_second']:.2f} | {b['flops_per_pair']:.0f} | {b['GFLOPs']:.2f} | "
                  f"{fmt(b['roofline_pairs_per_s'])} | {b['roofline_fraction']:.1%} |")


def step_table(data):
    rows = medians(data)
    print("| assembly | threads | SIMD | steps/s | body-steps/s | contacts | speed-up | efficiency |")
    print("|---|---|---|---|---|---|---|---|")
    names = {0: "auto", 1: "scalar", 2: "avx2", 3: "avx512"}
    for prefix, label in [("BM_step_pile1500", "settled pile, 1500 polygons"),
                          ("BM_step_bonded1500", "series B, 500 grains / ~1500 sub-particles, bonded")]:
        base = None
        for key, b in rows.items():
            if not key.startswith(prefix + "/"):
                continue  # (BM_step_pile1500_noreuse: its own row below)
            parts = key.split("/")
            th = int(b["threads"])
            simd = names.get(int(parts[2]), "?") if len(parts) > 2 else "auto"
            sps = b["items_per_second"]
            if th == 1 and simd == "auto":
                base = sps
            speed = f"{sps / base:.2f}" if base and simd == "auto" else ""
            eff = f"{sps / base / th:.0%}" if base and simd == "auto" else ""
            print(f"| {label} | {th} | {simd} | {sps:.0f} | {fmt(b['body_steps_per_s'])} | {b['contacts']:.0f} | {speed} | {eff} |")
    b = rows.get("BM_step_pile1500_noreuse")
    if b:
        print(f"| settled pile, without the reuse of classifications | 1 | auto | {b['items_per_second']:.0f} | "
              f"{fmt(b['body_steps_per_s'])} | {b['contacts']:.0f} | | |")
    print("\n| narrow phase inside the step, settled pile | SIMD | pairs/s | reused |")
    print("|---|---|---|---|")
    for key, b in rows.items():
        if key.startswith("BM_narrow_in_step_pile1500/"):
            print(f"| | {names.get(int(b['simd']), '?')} | {fmt(b['items_per_second'])} | {b['reused_fraction']:.1%} |")


def scaling(data, png):
    rows = medians(data)
    pts = sorted(((b["N"], b) for k, b in rows.items() if k.startswith("BM_step_N/")), key=lambda p: p[0])
    print("| N | ms/step | ns per body-step | contacts/body | candidates/body | rebuilds/step | state B/body | contact B/contact | candidate B/body | RSS B/body |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    xs, ys = [], []
    for n, b in pts:
        ms = b["cpu_time"]  # the benchmark's unit is ms
        xs.append(math.log10(n))
        ys.append(math.log10(ms))
        print(f"| {n:.0e} | {ms:.3g} | {b['ns_per_body_step']:.0f} | {b['contacts_per_body']:.2f} | "
              f"{b['candidates_per_body']:.2f} | {b['rebuilds_per_step']:.2f} | {b['body_bytes_per_body']:.0f} | "
              f"{b['contact_bytes_per_contact']:.0f} | {b['candidate_bytes_per_body']:.0f} | {b['rss_bytes_per_body']:.0f} |")
    if len(xs) < 2:
        return
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
    print(f"\nlog-log slope (least squares over N = {', '.join(f'{10**x:.0e}' for x in xs)}): {slope:.3f}")
    if png:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        ns = [10 ** x for x in xs]
        ms = [10 ** y for y in ys]
        fig, ax = plt.subplots(figsize=(5.5, 4.0), dpi=120)
        ax.loglog(ns, ms, "o-", label=f"breccia, 1 thread (slope {slope:.2f})")
        ref = [ms[0] * n / ns[0] for n in ns]
        ax.loglog(ns, ref, "--", color="grey", label="linear in N")
        ax.set_xlabel("bodies N")
        ax.set_ylabel("time per step (ms, CPU)")
        ax.set_title("Dense packing, time per step against N")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
        fig.tight_layout()
        fig.savefig(png)
        print(f"plot: {png}")


def simple(data, title):
    rows = medians(data)
    print(f"| {title} | items/s | time (median) |")
    print("|---|---|---|")
    for key, b in rows.items():
        print(f"| {key} | {fmt(b.get('items_per_second', 0))} | {fmt(b['real_time'])} {b['time_unit']} |")


def targets(data, build, campaigns, cores_ok=True):
    """The performance targets: measured, target, ratio, met or missed. Box2D
    comes from bench/peers/run_peers.sh's output in BUILD/peers (same machine;
    run it in the same session), the campaigns' wall times from
    --campaign-seconds LITERAL CALIBRATED (measured by `make run`)."""
    step = medians(data["bench_step"]) if data.get("bench_step") else {}
    narrow = medians(data["bench_narrow"]) if data.get("bench_narrow") else {}
    scal = medians(data["bench_scaling"]) if data.get("bench_scaling") else {}
    rows = []

    def add(name, measured, target, higher=True, unit="", needs_equal_cores=False):
        if measured is None:
            rows.append((name, "not measured", f"{fmt(target)}{unit}", "", "missing"))
            return
        ratio = measured / target if higher else target / measured
        status = "met" if ratio >= 1.0 else "missed"
        if needs_equal_cores and cores_ok is None:
            status += " (the CPUs' speeds not checked)"
        elif needs_equal_cores and not cores_ok:
            status += " (CPUs of unequal speed: not a measure of the code)"
        rows.append((name, f"{fmt(measured)}{unit}", f"{'>=' if higher else '<='} {fmt(target)}{unit}",
                     f"{ratio:.2f}", status))

    def get(rows_, key, field):
        b = rows_.get(key)
        return None if b is None or b.get("error_occurred") else b.get(field)

    pile1 = get(step, "BM_step_pile1500/1/0", "body_steps_per_s")
    add("full step, 1500-polygon pile, 1 thread (body-steps/s)", pile1, 1.3e7)
    box = os.path.join(build, "peers", "box2d.txt")
    if pile1 and os.path.exists(box):
        sys.path.insert(0, os.path.join(os.path.dirname(__file__), "peers"))
        import peers_table
        ref = peers_table.box2d_rows(box)
        r = ref[min(ref, key=lambda d: abs(float(d) - 1.0 / 60.0))]
        add("  same, against Box2D 2.4.1 (ratio, wall)", pile1 / r["wall"], 20.0)
    else:
        add("  same, against Box2D 2.4.1 (ratio; run bench/peers/run_peers.sh first)", None, 20.0)
    add("full step, series-B bonded assembly, 1 thread (body-steps/s)",
        get(step, "BM_step_bonded1500/1", "body_steps_per_s"), 1.0e7)
    n512 = get(step, "BM_narrow_in_step_pile1500/3", "items_per_second")
    n2 = get(step, "BM_narrow_in_step_pile1500/2", "items_per_second")
    add("narrow phase in the step, pile, AVX-512 (pairs/s)", n512, 4.5e7)
    add("narrow phase in the step, pile, AVX2 (pairs/s)", n2, 0.6 * 4.5e7)
    add("narrow phase alone (no reuse), pile, AVX-512 (pairs/s)", get(narrow, "BM_kernel/pile1500_avx512",
                                                                     "items_per_second"), 4.5e7)
    lit, cal = campaigns if campaigns else (None, None)
    add("literal campaign, 2 cores (s)", lit, 90.0, higher=False)
    add("calibrated campaign, 2 cores (s)", cal, 300.0, higher=False)
    t1 = get(scal, "BM_step_threads/100000/1", "real_time")
    t2 = get(scal, "BM_step_threads/100000/2", "real_time")
    add("2 threads on 1e5 bodies (speed-up)", t1 / t2 if t1 and t2 else None, 1.8, needs_equal_cores=True)
    p1 = get(step, "BM_step_pile1500/1/0", "real_time")
    p2 = get(step, "BM_step_pile1500/2/0", "real_time")
    add("2 threads on the 1500-body pile (speed-up)", p1 / p2 if p1 and p2 else None, 1.5, needs_equal_cores=True)
    pts = sorted((b["N"], b["ns_per_body_step"]) for k, b in scal.items() if k.startswith("BM_step_N/"))
    if len(pts) >= 2:
        xs = [math.log10(n) for n, _ in pts]
        ys = [math.log10(n * t) for n, t in pts]
        mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
        slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
        add("per-body-step cost 1e3..1e6 (log-log slope)", slope, 1.05, higher=False)
        big = max(scal.values(), key=lambda b: b.get("N", 0))
        add("state per body (B)", big.get("body_bytes_per_body"), 400.0, higher=False)
    print("| target | measured | goal | ratio | status |")
    print("|---|---|---|---|---|")
    for r in rows:
        print("| " + " | ".join(r) + " |")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build", nargs="?", default="build")
    ap.add_argument("--out")
    ap.add_argument("--reuse", action="store_true")
    ap.add_argument("--plot", default=os.path.join(os.path.dirname(__file__), "..", "docs", "scaling.png"))
    ap.add_argument("--campaign-seconds", nargs=2, type=float, metavar=("LITERAL", "CALIBRATED"),
                    help="wall times of `breccia run --literal` and `breccia run`, for the targets table")
    args = ap.parse_args()
    out = args.out or os.path.join(args.build, "bench-report")
    os.makedirs(out, exist_ok=True)
    # (With --reuse, the check recorded with the figures, if any: one taken
    # now would say nothing of them.)
    cores_path = os.path.join(out, "cores.json")
    fresh = not args.reuse
    cores = {"before": core_speeds(args.build)} if fresh else \
        (json.load(open(cores_path)) if os.path.exists(cores_path) else {})
    data = {p: run(args.build, out, p, args.reuse) for p in PROGRAMS}
    if fresh:
        cores["after"] = core_speeds(args.build)
        with open(cores_path, "w") as f:
            json.dump(cores, f, indent=1)
    print("\n### The cores\n")
    if cores:
        cores_table(cores)
    else:
        print("Not checked: these figures were reused from a run that did not record the CPUs' speeds.")
    if data["bench_narrow"]:
        print("\n### Narrow phase\n")
        narrow_table(data["bench_narrow"])
    if data["bench_step"]:
        print("\n### Full step\n")
        step_table(data["bench_step"])
    if data["bench_scaling"]:
        print("\n### Scaling\n")
        scaling(data["bench_scaling"], args.plot)
    if data["bench_bonds"]:
        print("\n### Bonds\n")
        simple(data["bench_bonds"], "bond force + failure")
    if data["bench_determinism"]:
        print("\n### Determinism cost\n")
        simple(data["bench_determinism"], "benchmark")
    print("\n### Targets\n")
    targets(data, args.build, args.campaign_seconds, cores_equal(cores) if cores else None)


if __name__ == "__main__":
    main()
