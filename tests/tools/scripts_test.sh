#!/usr/bin/env bash
# shellcheck disable=SC2016  # the stubs' bodies are single-quoted on purpose: they expand when run
# Tests of the set-up scripts in a sandbox: tools/test.sh (which ctest preset each suite gets, and
# that a selection matching no test fails), tools/setup.sh (not root and no usable sudo: the
# apt-get command and a non-zero exit) and tools/slurm/local_cluster.sh (it leaves a slurm.conf it
# did not write alone unless forced). Every command the scripts run comes from a fake PATH: stubs
# for sudo, id, dpkg-query, apt-get, cmake, ctest, the Slurm and munge daemons, mkdir, chmod, ...
# plus links to a few harmless tools (cat, grep, head, mv, ...), so nothing is installed, built or
# started and no file outside a temporary folder is written. The presets themselves are checked
# with the real ctest (when there is one) on a hand-written CTestTestfile.cmake: nothing is built.
#   bash tests/tools/scripts_test.sh [REPO_ROOT]     exit 0 when every check passes, 1 otherwise
set -uo pipefail
root=$(cd "${1:-$(dirname "$0")/../..}" && pwd)
sandbox=$(mktemp -d "${TMPDIR:-/tmp}/vtrb_scripts_test.XXXXXX")
trap 'rm -rf "$sandbox"' EXIT
bash_bin=$BASH
failed=0
pass() { echo "ok: $1"; }
fail() { echo "FAIL: $1"; failed=$((failed + 1)); }
check() {  # check DESCRIPTION COMMAND...: passes when the command succeeds
  local what=$1
  shift
  if "$@"; then pass "$what"; else fail "$what"; fi
}
contains() { [[ $1 == *"$2"* ]]; }

# The harmless real tools the scripts may use.
base=$sandbox/base
mkdir -p "$base"
for tool in bash cat grep head dirname basename mv rm env true false seq tr sed; do
  real=$(command -v "$tool") || { echo "scripts_test: needs $tool" >&2; exit 1; }
  ln -s "$real" "$base/$tool"
done
real_mkdir=$(command -v mkdir)

# new_case: a fresh stub folder ($stubs) and log ($log).
case_n=0
new_case() {
  case_n=$((case_n + 1))
  stubs=$sandbox/stubs_$case_n
  log=$sandbox/log_$case_n
  mkdir -p "$stubs"
  : >"$log"
}
stub() {  # stub NAME BODY: a command NAME in $stubs that runs BODY (bash; $LOG is the log)
  printf '#!%s\n%s\n' "$bash_bin" "$2" >"$stubs/$1"
  chmod +x "$stubs/$1"
}
logging_stub() { stub "$1" 'echo "'"$1"' $*" >>"$LOG"'; }
run_sandboxed() {  # run_sandboxed [VAR=value...] -- SCRIPT ARGS...: sets $rc, $out (stdout+stderr)
  local vars=()
  while [ "$1" != -- ]; do vars+=("$1"); shift; done
  shift
  out=$(env -i PATH="$stubs:$base" HOME="$sandbox" LOG="$log" TMPDIR="$sandbox" \
    ${vars[@]+"${vars[@]}"} "$bash_bin" "$@" </dev/null 2>&1)
  rc=$?
}
# dpkg-query as Debian's: "install ok installed" for an installed package, exit 1 for the missing
# ones in $FAKE_MISSING.
dpkg_stub() {
  stub dpkg-query 'p=${!#}; for m in $FAKE_MISSING; do [ "$m" = "$p" ] && { echo "dpkg-query: no packages found matching $p" >&2; exit 1; }; done; printf "install ok installed"'
}
id_stub() { stub id 'if [ "${1:-}" = -u ]; then echo '"$1"'; else echo "uid='"$1"'"; fi'; }

# ------------------------------------------------------------------------------------------------
# tools/setup.sh

setup=$root/tools/setup.sh
missing="chromium libcli11-dev"  # in the order of setup.sh's list:
expected_command="apt-get install -y --no-install-recommends libcli11-dev chromium"

new_case  # nothing missing, not root, no sudo: silent, exit 0
dpkg_stub; id_stub 1000; logging_stub apt-get
run_sandboxed FAKE_MISSING= -- "$setup"
check "setup.sh: nothing missing: exit 0 (got $rc)" [ "$rc" -eq 0 ]
check "setup.sh: nothing missing: prints nothing (got '$out')" [ -z "$out" ]
check "setup.sh: nothing missing: runs no apt-get" [ ! -s "$log" ]

new_case  # missing, not root, no sudo at all
dpkg_stub; id_stub 1000; logging_stub apt-get
run_sandboxed FAKE_MISSING="$missing" -- "$setup"
check "setup.sh: no sudo: a non-zero exit (got $rc)" [ "$rc" -ne 0 ]
check "setup.sh: no sudo: prints '$expected_command' (got '$out')" contains "$out" "$expected_command"
check "setup.sh: no sudo: runs no apt-get" [ ! -s "$log" ]

new_case  # missing, not root, sudo that wants a password
dpkg_stub; id_stub 1000; logging_stub apt-get
stub sudo 'echo "sudo $*" >>"$LOG"; echo "sudo: a password is required" >&2; exit 1'
run_sandboxed FAKE_MISSING="$missing" -- "$setup"
check "setup.sh: sudo with a password: a non-zero exit (got $rc)" [ "$rc" -ne 0 ]
check "setup.sh: sudo with a password: prints '$expected_command' (got '$out')" \
  contains "$out" "$expected_command"
check "setup.sh: sudo with a password: runs no apt-get ($(tr '\n' ';' <"$log"))" \
  bash -c '! grep -q "^apt-get" "$1"' _ "$log"

new_case  # missing, not root, sudo without a password: installs through it
dpkg_stub; id_stub 1000; logging_stub apt-get
stub sudo 'echo "sudo $*" >>"$LOG"; [ "$1" = -n ] || { echo "sudo: would ask" >&2; exit 1; }; shift; "$@"'
run_sandboxed FAKE_MISSING="$missing" -- "$setup"
check "setup.sh: sudo without a password: exit 0 (got $rc: $out)" [ "$rc" -eq 0 ]
check "setup.sh: sudo without a password: apt-get installs the missing packages through sudo" \
  grep -q "^sudo .*apt-get install .*libcli11-dev chromium" "$log"
check "setup.sh: sudo without a password: apt-get install ran" grep -q "^apt-get install" "$log"

new_case  # missing, root: apt-get directly
dpkg_stub; id_stub 0; logging_stub apt-get
stub sudo 'echo "sudo $*" >>"$LOG"; exit 1'
run_sandboxed FAKE_MISSING="$missing" -- "$setup"
check "setup.sh: root: exit 0 (got $rc: $out)" [ "$rc" -eq 0 ]
check "setup.sh: root: apt-get installs the missing packages" \
  grep -q "^apt-get install .*libcli11-dev chromium" "$log"
check "setup.sh: root: no sudo" bash -c '! grep -q "^sudo" "$1"' _ "$log"

# ------------------------------------------------------------------------------------------------
# tools/test.sh: setup.sh (real, everything installed), cmake and ctest stubs.

test_sh=$root/tools/test.sh
test_case() {  # test_case: stubs for a test.sh run; ctest logs "ctest ARGS" and exits $CTEST_RC
  new_case
  dpkg_stub; id_stub 0; logging_stub cmake; stub nproc 'echo 2'
  stub ctest 'echo "ctest $*" >>"$LOG"; exit ${CTEST_RC:-0}'
}
ctest_line() { grep '^ctest' "$log"; }
expect_ctest() {  # expect_ctest "ARGS..." "EXPECTED ctest LINE"
  test_case
  # shellcheck disable=SC2086
  run_sandboxed FAKE_MISSING= -- "$test_sh" $1
  local got
  got=$(ctest_line)
  check "test.sh $1: exit 0 (got $rc: $out)" [ "$rc" -eq 0 ]
  check "test.sh $1: runs '$2' (got '$got')" [ "$got" = "$2" ]
}
expect_ctest "" "ctest --preset release --no-tests=error"
check "test.sh: builds with the release preset" grep -qx "cmake --build --preset release -j 2" "$log"
expect_ctest "slow" "ctest --preset release-slow --no-tests=error"
expect_ctest "-L slow" "ctest --preset release-slow --no-tests=error"
expect_ctest "-Lslow" "ctest --preset release-slow --no-tests=error"
expect_ctest "slurm" "ctest --preset release-slurm --no-tests=error"
expect_ctest "-j 1 --label-regex slurm -R Slurm" "ctest --preset release-slurm --no-tests=error -j 1 -R Slurm"
expect_ctest "-L GL" "ctest --preset release --no-tests=error -L GL"
expect_ctest "-R controller" "ctest --preset release --no-tests=error -R controller"

test_case  # a failing ctest fails test.sh
run_sandboxed FAKE_MISSING= CTEST_RC=8 -- "$test_sh" slow
check "test.sh slow: a failing ctest (8) fails it (got $rc)" [ "$rc" -ne 0 ]

test_case  # two suites at once: refused before anything runs
run_sandboxed FAKE_MISSING= -- "$test_sh" slow slurm
check "test.sh slow slurm: refused (got $rc)" [ "$rc" -ne 0 ]
check "test.sh slow slurm: runs no ctest" bash -c '! grep -q "^ctest" "$1"' _ "$log"

# The presets, with the real ctest on hand-written test lists (no configure, no build).
if ctest_bin=$(command -v ctest) && [[ $("$ctest_bin" --help 2>/dev/null) == *--preset* ]]; then
  presets=$sandbox/presets
  "$real_mkdir" -p "$presets/build/release"
  cp "$root/CMakePresets.json" "$presets/"
  true_bin=$(command -v true)
  tests_file=$presets/build/release/CTestTestfile.cmake
  printf 'add_test(fast_one "%s")\nset_tests_properties(fast_one PROPERTIES LABELS "GL")\n' \
    "$true_bin" >"$tests_file"
  preset_run() { (cd "$presets" && "$ctest_bin" --preset "$1" 2>&1); }
  out=$(preset_run release); rc=$?
  check "ctest --preset release: runs the fast test (rc $rc)" \
    bash -c '[ "$1" -eq 0 ] && [[ $2 == *"1 tests passed"* || $2 == *"100% tests passed"* ]]' _ "$rc" "$out"
  for preset in release-slow release-slurm; do
    out=$(preset_run "$preset"); rc=$?
    check "ctest --preset $preset with no such test: fails (rc $rc)" [ "$rc" -ne 0 ]
  done
  printf 'add_test(slow_one "%s")\nset_tests_properties(slow_one PROPERTIES LABELS "slow")\n' \
    "$true_bin" >>"$tests_file"
  out=$(preset_run release-slow); rc=$?
  check "ctest --preset release-slow: runs the slow test (rc $rc)" \
    bash -c '[ "$1" -eq 0 ] && [[ $2 == *slow_one* && $2 != *fast_one* ]]' _ "$rc" "$out"
  out=$(preset_run release); rc=$?
  check "ctest --preset release: leaves the slow test out (rc $rc)" \
    bash -c '[ "$1" -eq 0 ] && [[ $2 == *fast_one* && $2 != *slow_one* ]]' _ "$rc" "$out"
else
  echo "skip: no ctest with --preset here; the presets' noTestsAction is not checked"
fi

# ------------------------------------------------------------------------------------------------
# tools/slurm/local_cluster.sh, with its slurm.conf in the sandbox (VTRB_SLURM_CONF).

cluster=$root/tools/slurm/local_cluster.sh
conf_dir=$sandbox/etc_slurm
conf=$conf_dir/slurm.conf
marker="# Written by vtrbench tools/slurm/local_cluster.sh"
cluster_case() {
  new_case
  id_stub 0; stub hostname 'echo testhost'; stub nproc 'echo 4'
  # mkdir makes only folders in the sandbox and logs the rest (/var/spool/..., /run/munge).
  stub mkdir 'echo "mkdir $*" >>"$LOG"; for a in "$@"; do case "$a" in '"$sandbox"'/*) "'"$real_mkdir"'" -p "$a" ;; esac; done'
  for c in dd chown chmod runuser scontrol; do logging_stub "$c"; done
  stub munge 'exit 0'                 # munged runs
  stub pgrep 'exit 1'                 # the Slurm daemons do not, so they are started
  stub sleep 'exit 0'
  stub sinfo 'echo idle'
  stub slurmctld 'echo "slurmctld SLURM_CONF=${SLURM_CONF:-}" >>"$LOG"'
  stub slurmd 'echo "slurmd SLURM_CONF=${SLURM_CONF:-}" >>"$LOG"'
  rm -rf "$conf_dir"
  "$real_mkdir" -p "$conf_dir"
}
written_by_script() { [ "$(head -n 1 "$conf")" = "$marker (a single-node cluster on localhost)." ] &&
  grep -qx "NodeName=testhost NodeAddr=127.0.0.1 CPUs=4 State=UNKNOWN" "$conf"; }
no_leftovers() { [ "$(ls -A "$conf_dir")" = slurm.conf ]; }

# A script that ignores VTRB_SLURM_CONF would write the system's slurm.conf: do not run it.
if ! grep -q VTRB_SLURM_CONF "$cluster"; then
  fail "local_cluster.sh: has no VTRB_SLURM_CONF (its slurm.conf could not be sandboxed; not run)"
else
  cluster_case  # no slurm.conf yet: written, daemons started with it
  run_sandboxed VTRB_SLURM_CONF="$conf" -- "$cluster" start
  check "local_cluster.sh start, no slurm.conf: exit 0 (got $rc: $out)" [ "$rc" -eq 0 ]
  check "local_cluster.sh start, no slurm.conf: writes its own" written_by_script
  check "local_cluster.sh start: no temporary file left" no_leftovers
  check "local_cluster.sh start: the daemons get SLURM_CONF=$conf" \
    grep -qx "slurmctld SLURM_CONF=$conf" "$log"

  cluster_case  # its own file again (the slurm test runs it on every run): rewritten
  run_sandboxed VTRB_SLURM_CONF="$conf" -- "$cluster" start
  echo "# edited" >>"$conf"
  run_sandboxed VTRB_SLURM_CONF="$conf" -- "$cluster" start
  check "local_cluster.sh start, its own slurm.conf: exit 0 (got $rc: $out)" [ "$rc" -eq 0 ]
  check "local_cluster.sh start, its own slurm.conf: rewritten" written_by_script
  check "local_cluster.sh start, its own slurm.conf: the edit is gone" \
    bash -c '! grep -q "^# edited" "$1"' _ "$conf"

  cluster_case  # one an earlier version wrote (no marker, first line ClusterName=vtrbench)
  printf 'ClusterName=vtrbench\nSlurmctldHost=old(127.0.0.1)\n' >"$conf"
  run_sandboxed VTRB_SLURM_CONF="$conf" -- "$cluster" start
  check "local_cluster.sh start, an earlier version's slurm.conf: exit 0 (got $rc: $out)" [ "$rc" -eq 0 ]
  check "local_cluster.sh start, an earlier version's slurm.conf: rewritten" written_by_script

  foreign=$'ClusterName=production\nSlurmctldHost=head01\nNodeName=node[01-64] CPUs=128\n'
  cluster_case  # this machine's own slurm.conf: refused, nothing touched
  printf '%s' "$foreign" >"$conf"
  run_sandboxed VTRB_SLURM_CONF="$conf" -- "$cluster" start
  check "local_cluster.sh start, a foreign slurm.conf: a non-zero exit (got $rc)" [ "$rc" -ne 0 ]
  check "local_cluster.sh start, a foreign slurm.conf: says so, and how to force (got '$out')" \
    bash -c '[[ $1 == *"$2"* && $1 == *--force* && $1 == *VTRB_SLURM_FORCE=1* ]]' _ "$out" "$conf"
  check "local_cluster.sh start, a foreign slurm.conf: left as it was" \
    [ "$(cat "$conf"; echo x)" = "${foreign}x" ]
  check "local_cluster.sh start, a foreign slurm.conf: nothing else done ($(tr '\n' ';' <"$log"))" \
    [ ! -s "$log" ]
  check "local_cluster.sh start, a foreign slurm.conf: no temporary file left" no_leftovers

  cluster_case  # ... unless forced by the flag
  printf '%s' "$foreign" >"$conf"
  run_sandboxed VTRB_SLURM_CONF="$conf" -- "$cluster" start --force
  check "local_cluster.sh start --force, a foreign slurm.conf: exit 0 (got $rc: $out)" [ "$rc" -eq 0 ]
  check "local_cluster.sh start --force, a foreign slurm.conf: replaced" written_by_script

  cluster_case  # ... or by the variable
  printf '%s' "$foreign" >"$conf"
  run_sandboxed VTRB_SLURM_CONF="$conf" VTRB_SLURM_FORCE=1 -- "$cluster" start
  check "local_cluster.sh, VTRB_SLURM_FORCE=1, a foreign slurm.conf: exit 0 (got $rc: $out)" [ "$rc" -eq 0 ]
  check "local_cluster.sh, VTRB_SLURM_FORCE=1, a foreign slurm.conf: replaced" written_by_script

  cluster_case  # an unknown option
  run_sandboxed VTRB_SLURM_CONF="$conf" -- "$cluster" start --forse
  check "local_cluster.sh start --forse: refused (got $rc)" [ "$rc" -ne 0 ]
  check "local_cluster.sh start --forse: writes nothing" [ ! -e "$conf" ]
fi

if [ "$failed" -gt 0 ]; then
  echo "$failed failed"
  exit 1
fi
echo "all passed"
