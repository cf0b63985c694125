#!/usr/bin/env bash
# Shows that `diefill cfd` reports a broken case as a failure with its cause:
# a fixed time step of 0.05 s, 5 cells of fall per step (impossible), makes interFoam
# blow up; diefill must exit non-zero and name the solver, the cause and the
# log, and keep the log in the case.
set -u
diefill=$1
source_dir=$2
. "$source_dir/tests/lib/cli_test_lib.sh"
require_openfoam
if "$diefill" cfd "$source_dir/studies/ci-small.toml" --model interfoam --quiet --out "$work" \
     --set cfd.time_step=0.05 --set cfd.end_time=1 >"$work/out" 2>"$work/err"; then
  echo "FAIL: an impossible time step ran to the end: $(cat "$work/out")"
  exit 1
fi
cat "$work/err"
grep -q "interFoam failed in" "$work/err" || { echo "FAIL: the message does not name the solver"; exit 1; }
grep -qE "Courant number blow-up|residual blow-up|time step collapse|crashed|FOAM FATAL" "$work/err" ||
  { echo "FAIL: the message gives no cause"; exit 1; }
grep -q "log.interFoam" "$work/err" || { echo "FAIL: the message does not point at the log"; exit 1; }
[ -s "$work/interfoam/log.interFoam" ] || { echo "FAIL: the solver's log was not kept"; exit 1; }
echo "broken case reported"
