#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan) and runs each for a
# bounded time from the committed seed corpus.
#   fuzz/run.sh [SECONDS_PER_TARGET]   (default 30; env BUILD_DIR, JOBS)
# Exit status non-zero when a target finds a crash; the reproducer is left in
# $BUILD_DIR/findings/<target>/.
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_PER_TARGET="${1:-30}"
BUILD_DIR="${BUILD_DIR:-build-fuzz}"
JOBS="${JOBS:-$(nproc)}"

cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
  -DCMAKE_CXX_COMPILER=clang++ -DBRECCIA_FUZZ=ON -DBRECCIA_BENCH=OFF -DBUILD_TESTING=OFF >/dev/null
targets=()
for src in fuzz/fuzz_*.cpp; do targets+=("$(basename "$src" .cpp)"); done
cmake --build "$BUILD_DIR" -j "$JOBS" --target "${targets[@]}"

status=0
for t in "${targets[@]}"; do
  bin="$BUILD_DIR/bin/$t"
  seeds="fuzz/corpus/${t#fuzz_}"
  work="$BUILD_DIR/corpus/$t"        # new inputs go here, not into the committed corpus
  findings="$BUILD_DIR/findings/$t"
  mkdir -p "$work" "$findings"
  [ -d "$seeds" ] || seeds=""
  echo "== $t for ${SECONDS_PER_TARGET}s"
  if ! "$bin" -max_total_time="$SECONDS_PER_TARGET" -rss_limit_mb=2048 -max_len=65536 -timeout=20 \
       -print_final_stats=1 -artifact_prefix="$findings/" "$work" $seeds; then
    echo "!! $t found a problem; reproducer(s) in $findings" >&2
    status=1
  fi
done
exit $status
