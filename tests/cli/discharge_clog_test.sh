#!/usr/bin/env bash
# Shows that summary.json's discharge block calls a clogged outlet clogged and a
# flowing one not: studies/hopper-discharge.toml with 600 disks (a bed about 25 mm
# deep) through a 2 d slot (4.4 mm: two disks side by side span it), where an arch
# forms over the slot within a few disks and the run ends at rest with disks over
# it (measured: 1 disk left, the run at rest at 0.46 s, 20 disks over the slot);
# and through the study's 6 d slot, which still flows when the run ends at 1.2 s.
set -u
diefill=$1
source_dir=$2
. "$source_dir/tests/lib/cli_test_lib.sh"
python=/usr/bin/python3
study="$source_dir/studies/hopper-discharge.toml"
small=(--quiet --set powder.fill.count=600 --set 'powder.fill.region={ min = [-0.059, 0.0015], max = [0.059, 0.060] }'
  --set dem.end.time=1.2 --set 'die.regions.bed={ min = [-0.045, 0.002], max = [0.045, 0.015] }')
# The study's outline with edge 5, the outlet, 4.4 mm wide (its other split points as they are).
narrow='[[-0.06,0.0],[-0.0154,0.0],[-0.0132,0.0],[-0.011,0.0],[-0.0088,0.0],[-0.0022,0.0],[0.0022,0.0],[0.0088,0.0],[0.011,0.0],[0.0132,0.0],[0.0154,0.0],[0.06,0.0],[0.06,0.2],[-0.06,0.2],[-0.06,0.0]]'
"$diefill" dem "$study" "${small[@]}" --out "$work/narrow" --set "die.outline=$narrow" >"$work/out" 2>&1 ||
  fail "the narrow run failed: $(cat "$work/out")"
"$diefill" dem "$study" "${small[@]}" --out "$work/wide" >"$work/out" 2>&1 || fail "the 6 d run failed: $(cat "$work/out")"

"$python" - "$work" <<'PY' || fail "clogging"
import json, sys
ok = True
for name, want in (("narrow", True), ("wide", False)):
    summary = json.load(open(f"{sys.argv[1]}/{name}/summary.json"))
    d = summary["discharge"]
    print(f"{name}: width {d['width']}, clogged {d['clogged']}, {summary['particles_departed']} left, "
          f"end {summary['end_reason']} at {summary['time']:.3g} s, quiet {d['quiet_time']:.3g} s "
          f"(needed {d['clog_quiet_time']:.3g}), {d['particles_above_opening']} over the opening")
    ok &= d["clogged"] is want
    if want:
        # Stopped with powder over the slot: most of the 600 disks still in the bin.
        ok &= d["particles_above_opening"] > 0 and summary["particles_departed"] < 100
    else:
        # Flowing to the end: the last disk left well within the quiet time that counts as stopped.
        ok &= d["quiet_time"] < d["clog_quiet_time"] and summary["end_reason"] == "time limit reached"
        ok &= isinstance(d["steady"], bool) and "trend_relative_change" in d and len(d["block_rates"]) == 8
sys.exit(0 if ok else 1)
PY

finish discharge-clog
