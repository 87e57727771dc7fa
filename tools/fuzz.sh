#!/usr/bin/env bash
# Builds the `fuzz` preset (clang, libFuzzer, ASan + UBSan) and fuzzes the loaders, two targets at
# a time, each for SECONDS (default 600), from a scratch copy of its seed corpus
# (tests/fuzz/corpus/NAME). Prints a CSV line per target: its executions and the outcome; crash,
# timeout and out-of-memory inputs go to OUT/artifacts/NAME/ (OUT: $VTRB_FUZZ_OUT, default
# /tmp/vtrbench_fuzz). Exits non-zero when a target found something.
#   bash tools/fuzz.sh [SECONDS] [TARGET...]    (targets: tests/fuzz/CMakeLists.txt)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-600}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(scenario comparison sweep dataset_config train_config world map
  model torch_pickle checkpoint dataset_index teach)
out=${VTRB_FUZZ_OUT:-/tmp/vtrbench_fuzz}
VTRB_SETUP_FUZZ=1 bash tools/setup.sh
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$(nproc)" --target "${targets[@]/%/_fuzz}" >/dev/null

fuzz_one() {
  local name=$1 corpus="$out/corpus/$1" artifacts="$out/artifacts/$1/"
  rm -rf "$corpus" "$artifacts"
  mkdir -p "$corpus" "$artifacts"
  cp tests/fuzz/corpus/"$name"/* "$corpus"/
  [ "$name" = model ] && cp localization/learned/model/unet_m8.pt "$corpus"/
  local status=0
  ASAN_OPTIONS=detect_leaks=0 ./build/fuzz/tests/fuzz/"$name"_fuzz "$corpus" \
    -max_total_time="$seconds" -timeout=20 -rss_limit_mb=3072 -artifact_prefix="$artifacts" \
    -print_final_stats=1 >"$out/$name.log" 2>&1 || status=$?
  local runs
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$out/$name.log" | grep -o '[0-9]*$' || echo 0)
  local found
  found=$(ls "$artifacts" | head -1)
  echo "$name,$seconds,${runs:-0},${found:-none},exit $status"
}

mkdir -p "$out"
echo "target,seconds,executions,finding,outcome"
failed=0
for ((i = 0; i < ${#targets[@]}; i += 2)); do
  pids=()
  for name in "${targets[@]:i:2}"; do
    fuzz_one "$name" >"$out/$name.csv" &
    pids+=($!)
  done
  for pid in "${pids[@]}"; do wait "$pid"; done
  for name in "${targets[@]:i:2}"; do
    cat "$out/$name.csv"
    grep -q ',none,' "$out/$name.csv" || failed=1
  done
done
exit $failed
