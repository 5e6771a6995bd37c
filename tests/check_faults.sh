#!/bin/bash
# The CLI under faults (docs/reliability.md): special files at output paths,
# a full disk, unbounded inputs, damaged and unclosed records. Each check
# names what it expects; the script exits 1 on the first that fails.
# Usage: check_faults.sh BRECCIA SOURCE_DIR WORK_DIR
set -u
B=$1 SRC=$2 WORK=$3
rm -rf "$WORK" && mkdir -p "$WORK" && cd "$WORK" || exit 1
fail() { echo "FAIL: $*"; exit 1; }
ok() { echo "ok: $*"; }
SMALL=$SRC/examples/small.toml

# A finished small run with a record, the material of the later checks.
"$B" run "$SMALL" --out base --record base.brr --jobs 1 >run.log 2>&1 || fail "small run: $(tail -3 run.log)"

# 1. Output paths that are not regular files are refused and left as they are;
#    a symlink to a regular file is written through and stays a symlink.
if mknod dev c 1 7 2>/dev/null; then kind="character special file"; else mkfifo dev; kind="fifo"; fi
"$B" snapshot base/B_2MPa/final.brc --json dev >out.txt 2>&1 && fail "snapshot --json onto a $kind exited 0"
grep -q "not a regular file" out.txt || fail "no reason given: $(cat out.txt)"
[ "$(stat -c %F dev)" = "$kind" ] || fail "the $kind became $(stat -c %F dev)"
"$B" run "$SMALL" --out r1 --record dev --jobs 1 >out.txt 2>&1 && fail "run --record onto a $kind exited 0"
[ "$(stat -c %F dev)" = "$kind" ] || fail "run --record: the $kind became $(stat -c %F dev)"
"$B" snapshot base/B_2MPa/final.brc -o dev >out.txt 2>&1 && fail "snapshot -o (PNG) onto a $kind exited 0"
grep -q "not a regular file" out.txt || fail "snapshot -o: no reason given: $(cat out.txt)"
[ "$(stat -c %F dev)" = "$kind" ] || fail "snapshot -o: the $kind became $(stat -c %F dev)"
ok "a $kind at an output path is refused and kept"
echo old >target.txt
ln -s target.txt link.json
"$B" snapshot base/B_2MPa/final.brc --json link.json >out.txt 2>&1 || fail "snapshot --json through a symlink: $(cat out.txt)"
[ -L link.json ] || fail "the symlink was replaced"
grep -q '"bodies"' target.txt || fail "the symlink's target was not written"
ok "a symlink is written through"
# The figures (PNG) are written by the plotting script with the same rules.
if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  ln -s fig_target.png fig_link.png
  /usr/bin/python3 - "$SRC/tools/plot" >out.txt 2>&1 <<'PY' || fail "plot_style.save: $(cat out.txt)"
import os, sys
sys.path.insert(0, sys.argv[1])
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import plot_style
try:
    plot_style.save(plt.figure(), "dev")
    sys.exit("a figure was written onto the special file")
except SystemExit as e:
    if "not a regular file" not in str(e):
        raise
plot_style.save(plt.figure(), "fig_link.png")
assert os.path.islink("fig_link.png") and os.path.getsize("fig_target.png") > 0
PY
  [ "$(stat -c %F dev)" = "$kind" ] || fail "plot: the $kind became $(stat -c %F dev)"
  ok "figures: a $kind refused, a symlink written through"
fi

# 2. A full disk: a clear message, a non-zero exit, no half-written file.
full=""
mkdir -p full
if mount -t tmpfs -o size=96k tmpfs full 2>/dev/null; then
  full=tmpfs
  "$B" run "$SMALL" --out full/x --jobs 1 >out.txt 2>&1
  rc=$?
  umount full
else
  full="ulimit -f 16"   # no mount: the same failure from a file size limit (EFBIG)
  (trap '' XFSZ; ulimit -f 16; exec "$B" run "$SMALL" --out full/x --jobs 1) >out.txt 2>&1
  rc=$?
fi
[ $rc -ne 0 ] || fail "full disk ($full): exit 0: $(cat out.txt)"
grep -Eq "No space left on device|File too large" out.txt || fail "full disk ($full): no reason: $(cat out.txt)"
ok "full disk ($full): exit $rc, $(grep -Eo '[^ ]*: write failed: [^(]*' out.txt | head -1)"
if [ "$full" = tmpfs ]; then
  mount -t tmpfs -o size=96k tmpfs full && "$B" run "$SMALL" --out full/x --jobs 1 >/dev/null 2>&1
  empty=$(find full -type f -size 0 | head -3)
  temps=$(find full -name '*.tmp.*' | head -3)
  umount full
  [ -z "$empty" ] || fail "full disk: empty result files: $empty"
  [ -z "$temps" ] || fail "full disk: temporaries left: $temps"
  ok "full disk: no empty or partial result file, no temporary left"
fi

# 5. Unbounded inputs are refused before they are read.
timeout 20 "$B" run /dev/zero >out.txt 2>&1
rc=$?
[ $rc -eq 2 ] || fail "run /dev/zero: exit $rc (124: it kept reading): $(head -c 300 out.txt)"
grep -q "not a regular file" out.txt || fail "run /dev/zero: $(head -c 300 out.txt)"
ok "run /dev/zero: refused at once"

# 6. Replay: an unclosed record is its own outcome (exit 3), not "identical".
"$B" replay base.brr >out.txt 2>&1 || fail "replay of the whole record: $(cat out.txt)"
# (cut at the end chunk, which carries the final hash: what a killed writer leaves)
end=$("$B" inspect --json base.brr | /usr/bin/python3 -c 'import json, sys; print(json.load(sys.stdin)["chunks"][-1]["offset"])')
head -c "$end" base.brr >unclosed.brr
"$B" replay unclosed.brr >out.txt 2>&1
rc=$?
[ $rc -eq 3 ] || fail "replay of an unclosed record: exit $rc: $(cat out.txt)"
grep -q "record not closed" out.txt || fail "replay of an unclosed record: $(cat out.txt)"
grep -q "bad tail" out.txt && fail "the cut at the end chunk left a bad tail: $(cat out.txt)"
ok "replay of an unclosed record: exit 3, $(grep -o 'replayed steps [0-9]* to [0-9]*' out.txt)"

# 8. inspect: a header-only record is not a valid record.
head -c 80 base.brr >header_only.brr
"$B" inspect header_only.brr >out.txt 2>&1 && fail "inspect of a header-only record exited 0"
grep -q "header only" out.txt || fail "inspect header-only: $(cat out.txt)"
"$B" inspect base.brr >/dev/null 2>&1 || fail "inspect of a complete record failed"
ok "inspect: exit 1 for a header-only record, 0 for a complete one"

# 8. A temporary left by a killed writer is removed by the next save.
echo half >base/B_2MPa/final.brc.tmp.999999999
"$B" run "$SMALL" --out base --force --jobs 1 >/dev/null 2>&1 || fail "second run"
[ ! -e base/B_2MPa/final.brc.tmp.999999999 ] || fail "stale temporary not removed"
ok "stale temporaries removed"
# 8. --checkpoint-every sets the record's checkpoint interval too.
"$B" run "$SMALL" --out ck --record ck.brr --checkpoint-every 1000 --jobs 1 >/dev/null 2>&1 || fail "run --checkpoint-every"
"$B" inspect ck.brr | grep -q "checkpoint every 1000 steps" || fail "record interval: $("$B" inspect ck.brr | grep 'hash every')"
ok "--checkpoint-every 1000: the record holds a checkpoint every 1000 steps"
echo "all fault checks passed"
