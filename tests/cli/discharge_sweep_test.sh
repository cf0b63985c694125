#!/usr/bin/env bash
# Shows that a sweep of studies/hopper-discharge.toml over the outlet width runs end
# to end at CI size (1500 disks, outlets of 6, 10 and 14 diameters): each point's
# summary gives the outlet's width (the open edges' lengths, from the outline), a
# steady window after the gate's opening and a rate; the rates rise with the width;
# sweep.csv carries them; and the Beverloo fit in sweep.json and the plot gives a C
# and a k that are finite and physically plausible (the bed, about 57 mm deep,
# measured in its lower part; not literature values: three
# short runs do not fix them that well).
set -u
diefill=$1
source_dir=$2
. "$source_dir/tests/lib/cli_test_lib.sh"
python=/usr/bin/python3
# The plot and report scripts of the tree under test, wherever the binary would look.
export DIEFILL_DATA_DIR=$source_dir

"$diefill" sweep "$source_dir/studies/hopper-discharge.toml" --dem-only --jobs 2 --out "$work/sweep" \
  --set powder.fill.count=1500 --set dem.end.time=1.2 \
  --set 'die.regions.bed={ min = [-0.045, 0.010], max = [0.045, 0.040] }' \
  --set 'die.open_edges=[5],[3,4,5,6,7],[1,2,3,4,5,6,7,8,9]' >"$work/out" 2>&1 ||
  fail "the sweep failed: $(tail -20 "$work/out")"
[ -f "$work/sweep/plots/sweep_dem_discharge_rate.png" ] || fail "no discharge plot: $(ls "$work/sweep/plots" 2>&1)"

"$python" - "$work/sweep" <<'PY' || fail "the discharge results: $(cat "$work/out")"
import csv, json, math, sys
from pathlib import Path
root = Path(sys.argv[1])
ok = True
def check(condition, what):
    global ok
    if not condition:
        print("FAIL:", what)
        ok = False
rows = list(csv.DictReader(open(root / "sweep.csv")))
check([r["status"] for r in rows] == ["done"] * 3, "three finished points")
# The outlets: 6, 10 and 14 times 2.2 mm, the lengths of the open floor edges (to rounding of the corners).
widths = [float(r["dem.discharge.width"]) for r in rows]
for w, want in zip(widths, (0.0132, 0.0220, 0.0308)):
    check(abs(w - want) < 1e-12, f"outlet width {w} (want {want})")
rates = [float(r["dem.discharge.rate"]) for r in rows]
check(rates[0] < rates[1] < rates[2], f"rates rise with the width: {rates}")
for r in rows:
    summary = json.load(open(root / r["point"] / "dem" / "summary.json"))["discharge"]
    # The window begins after the gate opens (0.35 s) and ends before the run does.
    check(0.35 < summary["window_start"] < summary["window_end"] <= float(r["dem.time"]), f"window {summary}")
    check(summary["particles_in_window"] >= 20, f"departures in the window {summary['particles_in_window']}")
    # A settled bed of disks of one size: a solid fraction between random loose and hexagonal packing.
    check(0.78 < summary["bulk_solid_fraction"] < 0.907, f"bulk solid fraction {summary['bulk_solid_fraction']}")
    check(0.0020 < summary["mean_diameter"] < 0.0024, f"mean diameter {summary['mean_diameter']}")
    # Flowing outlets (6 to 14 d): not clogged; the trend test ran on the window's 8 blocks.
    check(summary["clogged"] is False, f"clogged {summary}")
    check(isinstance(summary["steady"], bool) and len(summary["block_rates"]) == 8, f"trend {summary}")
    check(r["dem.discharge.clogged"] == "false" and r["dem.discharge.steady"] in ("true", "false"),
          f"sweep.csv's clogged and steady: {r.get('dem.discharge.clogged')}, {r.get('dem.discharge.steady')}")
fit = json.load(open(root / "sweep.json"))["plot"]["fit"][0]
print(f"Beverloo at CI size: C = {fit.get('C')} {fit.get('C_ci95')}, k = {fit.get('k')} {fit.get('k_ci95')}")
check(fit.get("law") == "beverloo" and "reason" not in fit, f"a fit: {fit}")
# One seed: one run a width, none left out.
check([w["n"] for w in fit.get("widths", [])] == [1, 1, 1] and fit.get("excluded") == [], f"the fit's points: {fit}")
# Plausible: 2D silos give C of order 1 and k of order 1 (docs/discharge.md); a wide margin at CI size.
check(math.isfinite(fit.get("C", math.nan)) and 0.3 < fit["C"] < 3.0, f"C = {fit.get('C')}")
check(math.isfinite(fit.get("k", math.nan)) and 0.0 < fit["k"] < 3.0, f"k = {fit.get('k')}")
sys.exit(0 if ok else 1)
PY
grep -q "Beverloo" "$work/sweep/report/index.html" || fail "the report page has no Beverloo fit"

finish discharge-sweep
