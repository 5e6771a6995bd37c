#!/usr/bin/python3
"""Median body-steps/s of Box2D (box2d_pile output lines) and breccia
(bench_peer JSON), and the ratio breccia / Box2D, as a Markdown table.
Single-thread figures from CPU time (the machine may be shared) and wall
time; the 2-thread breccia figure from wall time only."""
import json
import statistics
import sys


def box2d_rows(path):
    runs = {}
    for line in open(path):
        kv = dict(f.split("=", 1) for f in line.split())
        runs.setdefault(kv["dt"], []).append(kv)
    med = lambda rs, k: statistics.median(float(r[k]) for r in rs)
    return {dt: dict(wall=med(rs, "body_steps_per_s"), steps=med(rs, "steps_per_s"),
                     cpu=med(rs, "cpu_body_steps_per_s"), cpu_steps=med(rs, "cpu_steps_per_s"),
                     touching=int(med(rs, "touching")), n=len(rs), version=rs[0]["version"])
            for dt, rs in runs.items()}


def breccia_rows(path):
    data = json.load(open(path))
    rows = {}
    for b in data["benchmarks"]:
        if b.get("aggregate_name") != "median":
            continue
        scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b.get("time_unit", "ns")]
        cpu_steps = 1.0 / (b["cpu_time"] * scale)  # CPU time of the main thread: meaningful for 1 thread
        rows[int(b["threads"])] = dict(wall=b["body_steps_per_s"], steps=b["items_per_second"],
                                       cpu_steps=cpu_steps, cpu=cpu_steps * b["body_steps_per_s"] / b["items_per_second"],
                                       contacts=int(b["contacts"]), dt=b["dt"])
    return rows


def main():
    box = box2d_rows(sys.argv[1])
    bre = breccia_rows(sys.argv[2])
    ref = box[min(box, key=lambda d: abs(float(d) - 1.0 / 60.0))]
    print("| engine | dt (s) | threads | steps/s (CPU) | body-steps/s (CPU) | body-steps/s (wall) | contacts | "
          "breccia / Box2D dt 1/60 (CPU) | (wall) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for dt, r in sorted(box.items(), key=lambda kv: -float(kv[0])):
        print(f"| Box2D {r['version']} (median of {r['n']}) | {float(dt):.3g} | 1 | {r['cpu_steps']:.0f} | "
              f"{r['cpu']:.3g} | {r['wall']:.3g} | {r['touching']} touching | | |")
    for th, r in sorted(bre.items()):
        cpu = f"{r['cpu_steps']:.0f}" if th == 1 else "-"
        cpub = f"{r['cpu']:.3g}" if th == 1 else "-"
        ratio = f"{r['cpu'] / ref['cpu']:.2f}" if th == 1 else "-"
        print(f"| breccia (median of 3) | {r['dt']:.3g} | {th} | {cpu} | {cpub} | {r['wall']:.3g} | "
              f"{r['contacts']} overlapping | {ratio} | {r['wall'] / ref['wall']:.2f} |")


if __name__ == "__main__":
    main()
