#!/usr/bin/env bash
# Installs what is missing, builds (release preset) and runs the main job headless.
# For now the main job renders the default world at a few times of day.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"
out=${1:-out/main}
./build/release/scenarios/vtrbench render --scene proving_ground \
  --time 03:08,05:50,07:16,12:00,17:06,19:57,20:51,22:18 --at 10 --out "$out"
echo "images are in $out (contact sheet: $out/contact_sheet.png)"
