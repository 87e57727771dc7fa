#!/usr/bin/env bash
# Installs what is missing, builds (release preset) and runs a test suite:
#   bash tools/test.sh                  the fast suite (ctest preset `release`: labels slow and
#                                       slurm excluded); what .ci/run runs
#   bash tools/test.sh slow             the long closed-loop tests (preset `release-slow`);
#                                       `-L slow` (or -Lslow, --label-regex slow) is the same
#   bash tools/test.sh slurm            the Slurm test (preset `release-slurm`, needs root and
#                                       slurm-wlm + munge: VTRB_SETUP_SLURM=1); `-L slurm` too
# Other arguments go to ctest (e.g. -R controller, -j 1, -L GL within the fast suite). ctest fails
# when no test matched (--no-tests=error), so a selection that matches nothing is an error.
set -euo pipefail
cd "$(dirname "$0")/.."

preset=release
choose() {  # choose SUITE: the preset for `slow` or `slurm`, once
  if [ "$preset" != release ] && [ "$preset" != "release-$1" ]; then
    echo "test.sh: choose one of the suites slow and slurm, not both" >&2
    exit 2
  fi
  preset=release-$1
}
ctest_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    slow | slurm) choose "$1" ;;
    -L | --label-regex)
      if [ "${2:-}" = slow ] || [ "${2:-}" = slurm ]; then
        choose "$2"
        shift
      else
        ctest_args+=("$1")
      fi
      ;;
    -Lslow | -Lslurm) choose "${1#-L}" ;;
    --label-regex=slow | --label-regex=slurm) choose "${1#--label-regex=}" ;;
    *) ctest_args+=("$1") ;;
  esac
  shift
done

bash tools/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"
ctest --preset "$preset" --no-tests=error ${ctest_args[@]+"${ctest_args[@]}"}
