#!/usr/bin/env bash
# Installs the Debian 12 packages vtrbench needs, when they are missing. Idempotent; run as root
# (or with sudo that needs no password). Prints nothing when everything is already there. Not root
# and no usable sudo: prints the apt-get command to run as root and exits 1.
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config
  libmujoco-dev libqhull-dev
  libopencv-dev
  libeigen3-dev
  libtorch-dev libopenblas0-pthread
  libyaml-cpp-dev
  libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri
  libgtest-dev libgmock-dev libbenchmark-dev libtinyxml2-dev
  nlohmann-json3-dev libcli11-dev
  python3-matplotlib                 # vtrbench report (plots with Debian's /usr/bin/python3)
  chromium                           # the report test opens the HTML in headless Chromium
)
# The `slurm` test (tools/slurm/local_cluster.sh) needs a local Slurm: VTRB_SETUP_SLURM=1 adds it.
if [ "${VTRB_SETUP_SLURM:-0}" = 1 ]; then
  packages+=(slurm-wlm munge)
fi
# The `fuzz` preset (libFuzzer targets of the loaders) needs clang: VTRB_SETUP_FUZZ=1 adds it.
if [ "${VTRB_SETUP_FUZZ:-0}" = 1 ]; then
  packages+=(clang libclang-rt-14-dev)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  # Not root: sudo, when it can run without asking (a password prompt would hang CI). Otherwise
  # say what to run and stop: the build would fail later on the missing packages.
  if command -v sudo >/dev/null 2>&1 && sudo -n true >/dev/null 2>&1; then
    sudo_cmd=(sudo -n env DEBIAN_FRONTEND=noninteractive)
  else
    {
      echo "setup: these Debian packages are missing: ${missing[*]}"
      echo "setup: not root, and sudo is not available without a password; install them as root:"
      echo "  apt-get update && apt-get install -y --no-install-recommends ${missing[*]}"
    } >&2
    exit 1
  fi
fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
${sudo_cmd[@]+"${sudo_cmd[@]}"} apt-get update -qq
${sudo_cmd[@]+"${sudo_cmd[@]}"} apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
