#!/usr/bin/env bash
# Installs what is missing, builds (release preset) and runs the main job headless: the quickstart
# scenario (teach 60 m of the campus loop at noon, repeat it from night to dusk), with a summary
# table at the end.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"
out=${1:-out/quickstart}
./build/release/scenarios/vtrbench run scenarios/quickstart.yaml --out "$out"
echo "outputs are in $out (summary.json, one folder per repeat)"
