#!/bin/sh
# The peer comparison of docs/performance.md: Box2D 2.4.1 (Debian
# libbox2d-dev) and breccia on the same scene (1500 settled convex polygons of
# 5-8 vertices in a box, docs/performance.md: same polygons, box and
# friction), one after the other in one run, and their ratio.
#
#   bench/peers/run_peers.sh [BUILD_DIR]      (default: build; needs bin/bench_peer)
#
# Box2D: 3 fresh runs each of 2000 warm-up + 2000 timed steps at dt 1/60
# (Box2D's usual step), and 2000 timed steps at dt 1e-4 after the same warm-up. breccia:
# bench_peer (settled pile, 2000 timed steps, 3 repetitions, 1 and 2 threads).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
out=${PEERS_OUT:-$build/peers}
mkdir -p "$out"
command -v g++ >/dev/null || { echo "run_peers.sh: g++ is needed" >&2; exit 1; }
[ -f /usr/include/box2d/box2d.h ] || { echo "run_peers.sh: install libbox2d-dev (Box2D 2.4.1)" >&2; exit 1; }
[ -x "$build/bin/bench_peer" ] || { echo "run_peers.sh: build bench_peer first (cmake --build $build --target bench_peer)" >&2; exit 1; }
g++ -O2 -std=c++17 "$here/box2d_pile.cpp" -o "$out/box2d_pile" -lbox2d
"$build/bin/bench_peer" --export "$out/scene.txt"
: > "$out/box2d.txt"
for run in 1 2 3; do
  "$out/box2d_pile" "$out/scene.txt" 2000 2000 >> "$out/box2d.txt"
  "$out/box2d_pile" "$out/scene.txt" 2000 2000 0.0001 >> "$out/box2d.txt"
done
"$build/bin/bench_peer" --benchmark_format=json --benchmark_out="$out/breccia.json" --benchmark_out_format=json > "$out/breccia.txt"
/usr/bin/python3 "$here/peers_table.py" "$out/box2d.txt" "$out/breccia.json" | tee "$out/peers.md"
