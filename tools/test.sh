#!/usr/bin/env bash
# Installs what is missing, builds (release preset) and runs the fast test suite.
# Extra arguments go to ctest (e.g. -L slow for the long closed-loop tests).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"
ctest --preset release "$@"
