#!/usr/bin/env bash
# Shows that a `diefill study` interrupted at a random moment (SIGKILL, then SIGTERM,
# to diefill alone, whose OpenFOAM tools must end with it; then SIGINT to its process
# group, as a terminal's Ctrl-C sends it) is never taken as done: a
# plain rerun afterwards gives the same comparison as a run never interrupted. The
# interrupted runs are `--force` reruns over a finished one, whose stage marks from
# before must not survive (issue 19). ci-small, interfoam only, shortened runs; the
# interrupted runs and the rerun use two DEM threads (--threads), the first one.
set -u
diefill=$1
source_dir=$2
. "$source_dir/tests/lib/cli_test_lib.sh"
require_openfoam
study="$source_dir/studies/ci-small.toml"
sets=(--set 'cfd.models=["interfoam"]' --set cfd.end_time=0.3 --set dem.end.time=0.6 --set dem.end.equilibrium=false
      --quiet)

mkdir -p "$work/whole" && cd "$work/whole" || exit 1
start=$(date +%s.%N)
"$diefill" study "$study" "${sets[@]}" >run.log 2>&1 || { cat run.log; echo "FAIL: the uninterrupted study failed"; exit 1; }
# The stages after the calibration (which the reruns find cached): their time, from study.json.
seconds=$(/usr/bin/python3 -c "import json; r = json.load(open('out/ci-small/study.json'))
print(r['total_seconds'] - sum(s.get('seconds', 0) for s in r['stages'] if s['name'] == 'calibrate'))")
echo "uninterrupted study: $(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { print b - a }') s, $seconds s after its calibration"

# The interrupted runs and the rerun write where --out says: the finished study moved there.
mkdir -p "$work/stopped" && cp -r "$work/whole/out/ci-small" "$work/stopped/elsewhere" && cd "$work/stopped" || exit 1
RANDOM=19
# A moment from 0.3 s to 80 % of the stages' time (study.json's total stops before the report).
moment() { awk -v s="$seconds" -v r=$((RANDOM % 1000)) 'BEGIN { print 0.3 + (0.8 * s - 0.3) * r / 1000 }'; }
landed=0
for signal in KILL TERM INT; do
  at=$(moment)
  # Its own process group, to signal as a terminal does; SIGINT restored to its default,
  # which a shell's background job would otherwise ignore.
  setsid env --default-signal=INT "$diefill" study "$study" "${sets[@]}" --threads 2 --out elsewhere --force >"stopped-$signal.log" 2>&1 & pid=$!
  sleep "$at"
  stage=$(grep "^== " "stopped-$signal.log" | tail -1)
  if [ "$signal" != INT ]; then
    kill -"$signal" "$pid" 2>/dev/null  # diefill alone: what it started must end with it
  else
    kill -INT -- -"$pid" 2>/dev/null
  fi
  wait "$pid"
  status=$?
  echo "SIG$signal at $at s, in '$stage': exit $status"
  if [ "$signal" != INT ]; then
    # An OpenFOAM tool left running would go on writing into the case the rerun claims.
    for _ in 1 2 3 4 5 6 7 8 9 10; do
      left=$(pgrep -a -g "$pid" | grep -E "Foam|mpirun|blockMesh|setFields|decomposePar")
      [ -z "$left" ] && break
      sleep 1
    done
    kill -KILL -- -"$pid" 2>/dev/null
    [ -z "$left" ] || fail "an OpenFOAM tool outlived diefill (SIG$signal) by 10 s: $left"
  fi
  [ "$signal" != KILL ] && [ $status -ne 0 ] && [ $status -ne 130 ] && fail "SIG$signal: exit $status, not 130"
  [ $status -ne 0 ] && landed=$((landed + 1))
done
[ $landed -gt 0 ] || fail "no signal landed before the study ended: nothing was interrupted"
# The rerun on two DEM threads: the result is the same for any thread count.
"$diefill" study "$study" "${sets[@]}" --threads 2 --out elsewhere >rerun.log 2>&1 || { cat rerun.log; echo "FAIL: the rerun failed"; exit 1; }

[ -e "$work/stopped/out" ] && fail "a study given --out wrote into out/ too"
grep -q "== calibrate: up to date" rerun.log || fail "the rerun did not find the calibration in --out's folder"
/usr/bin/python3 - "$work/whole/out/ci-small" "$work/stopped/elsewhere" <<'PY' || exit 1
import json, sys
from pathlib import Path
whole, stopped = Path(sys.argv[1]), Path(sys.argv[2])
failures = []
for name in ("compare/interfoam/metrics.json", "dem/summary.json"):
    a, b = json.loads((whole / name).read_text()), json.loads((stopped / name).read_text())
    for k in ("wall_seconds_total", "particle_steps_per_second"):  # timings, not results
        a.pop(k, None), b.pop(k, None)
    for k in ("cfd_case", "dem_frame", "dem_source_dir"):  # where the inputs were: under out/ci-small and --out
        a.get("inputs", {}).pop(k, None), b.get("inputs", {}).pop(k, None)
    if a != b:
        failures.append(f"{name} differs from the uninterrupted run's")
for name in ("compare/interfoam/profiles.csv", "cfd/interfoam/0.3/alpha.powder"):
    if (whole / name).exists() and (whole / name).read_bytes() != (stopped / name).read_bytes():
        failures.append(f"{name} differs from the uninterrupted run's")
if not (stopped / "report" / "index.html").exists():
    failures.append("no report after the rerun")
if failures:
    print("\n".join("FAIL: " + f for f in failures))
    sys.exit(1)
print("the rerun after the interruptions equals the uninterrupted run")
PY
finish interrupted-study
