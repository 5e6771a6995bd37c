#!/usr/bin/python3
"""`breccia calibrate --quick` end to end: runs it, checks every file it wrote
(calibration.json parses and holds each evaluation with its tests' state
hashes; calibrated.toml is a scenario `breccia` accepts), then runs it again
and checks that it resumed: every evaluation reused, same fitted values."""
import json
import os
import shutil
import subprocess
import sys

breccia, out = sys.argv[1], sys.argv[2]
shutil.rmtree(out, ignore_errors=True)
args = [breccia, "calibrate", "--quick", "--jobs", "2", "--max-evals", "3", "--out", out]
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


r = subprocess.run(args, capture_output=True, text=True, timeout=900)
print(r.stdout)
check(r.returncode == 0, f"calibrate --quick exits 0 (got {r.returncode}: {r.stderr[-400:]})")
with open(os.path.join(out, "calibration.json")) as f:
    cal = json.load(f)
stages = {s["parameter"]: s for s in cal["stages"]}
check(set(stages) == {"contact_stiffness_scale", "lambda"}, "both stages reported")
check(abs(stages["contact_stiffness_scale"]["target_deg"] - 4.2) < 1e-9, "s_k target is the paper's fall, 4.2 deg")
check(abs(stages["lambda"]["target_deg"] - 27.4) < 1e-9, "bond stiffness ratio lambda target is B at 1 MPa, 27.4 deg")
evals = cal["evaluations"]
check(len(evals) >= 4, f"at least the two brackets' ends were run ({len(evals)} evaluations)")
for e in evals:
    check(len(e["tests"]) >= 1 and all(len(t["state_hash"]) == 16 for t in e["tests"]),
          f"{e['parameter']} = {e['value_text']}: tests with state hashes")
    # The response is what its tests say: a fall for s_k, B's phi for the width.
    phis = {(t["series"], t["sigma3_mpa"]): t["phi_peak_deg"] for t in e["tests"]}
    if e["parameter"] == "contact_stiffness_scale":
        s3 = sorted(k[1] for k in phis)
        want = phis[("A", s3[0])] - phis[("A", s3[-1])]
    else:
        want = phis[("B", 1.0)]
    check(abs(e["response_deg"] - want) < 1e-9, f"{e['parameter']} = {e['value_text']}: response from its tests")
for s in cal["stages"]:
    if s["converged"]:
        check(abs(s["response_deg"] - s["target_deg"]) <= s["tolerance_deg"], f"{s['parameter']}: within tolerance")
toml = os.path.join(out, "calibrated.toml")
check(os.path.isfile(toml), "calibrated.toml written")
text = open(toml).read()
for s in cal["stages"]:
    if s["bracketed"]:
        # A bracketed fit is written into the scenario; an unbracketed one leaves the scenario's value.
        check(f"{s['parameter']} = " in text, f"calibrated.toml holds the fitted {s['parameter']}")
r2 = subprocess.run([breccia, "run", toml, "--series", "A", "--sigma3", "1", "--quick", "--out",
                     os.path.join(out, "check-run"), "--force"], capture_output=True, text=True, timeout=600)
check(r2.returncode == 0, f"breccia accepts calibrated.toml ({r2.stderr[-300:]})")

r3 = subprocess.run(args, capture_output=True, text=True, timeout=900)
check(r3.returncode == 0, "second calibrate exits 0")
with open(os.path.join(out, "calibration.json")) as f:
    cal2 = json.load(f)
check(all(e["reused"] for e in cal2["evaluations"]), "the second run reused every evaluation (resumed)")
check([s["value"] for s in cal2["stages"]] == [s["value"] for s in cal["stages"]], "same fitted values on resume")
print(f"{len(failures)} failed")
sys.exit(1 if failures else 0)
