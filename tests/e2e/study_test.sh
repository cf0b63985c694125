#!/usr/bin/env bash
# Shows that `diefill study` on the CI study runs every stage (DEM, the CFD models,
# the comparison, plots, report), that each comparison's metrics.json has every
# field with a finite value, that the report exists and links only to files that
# exist, that every figure is a valid PNG of non-trivial content, and that a second
# run skips the stages that are up to date.
set -u
diefill=$1
source_dir=$2
. "$source_dir/tests/lib/cli_test_lib.sh"
require_openfoam
cd "$work" || exit 1
# Two DEM seeds: the second gives the DEM metrics their spread (dem.replicates).
"$diefill" study "$source_dir/studies/ci-small.toml" --set dem.replicates=2 --quiet >"$work/first.log" 2>&1 || { cat "$work/first.log"; echo "FAIL: the study failed"; exit 1; }
grep -q "Report: out/ci-small/report/index.html" "$work/first.log" || { echo "FAIL: no report path printed"; exit 1; }

DIEFILL_TEST_LIB="$source_dir/tests/lib" /usr/bin/python3 - "$work/out/ci-small" <<'PY' || exit 1
import json, math, os, re, sys
from html.parser import HTMLParser
from pathlib import Path
import matplotlib.image as image

out = Path(sys.argv[1])
failures = []

def walk(value, where):
    if isinstance(value, dict):
        for k, v in value.items():
            walk(v, f"{where}.{k}")
    elif isinstance(value, list):
        for k, v in enumerate(value):
            walk(v, f"{where}[{k}]")
    elif value is None and re.search(r"janssen_\w+\.(k_mu_high|saturation_depth|saturation_stress)$", where):
        pass  # null: unbounded (docs/compare.md)
    elif value is None or (isinstance(value, float) and not math.isfinite(value)):
        failures.append(f"{where} is not a finite value: {value}")

import tomllib
import h5py

sys.path.insert(0, os.environ["DIEFILL_TEST_LIB"])
from foam_field import foam_field

study = tomllib.loads((out / "study.toml").read_text())
models = study["cfd"]["models"]
# Calibrated continuum: ci-small sets none of the models' constants, so each case
# takes the ones diefill calibrate measured on its powder, and says so; the packing
# of its disks lies where 2D random packings do (tests/calibrate/ has the bounds).
calibration = json.loads((out / "calibrate" / "calibration.json").read_text())
packing, repose = calibration["packing"]["solid_fraction"], calibration["repose"]["angle_degrees"]
if not 0.80 < packing < 0.85:
    failures.append(f"calibrated packing {packing} is not a 2D random packing's")
expected = {"interfoam": {"bulk_packing": packing}, "kinetic": {"alpha_max": packing, "friction_angle": repose}}
for model in models:
    constants = json.loads((out / "cfd" / model / "diefill-case.json").read_text()).get("constants", {})
    for name, value in expected.get(model, {}).items():
        c = constants.get(name, {})
        if c.get("value") != value or not c.get("source", "").startswith("calibrated"):
            failures.append(f"{model}: {name} is {c}, not the calibrated {value}")
    if model == "interfoam":
        rho = json.loads((out / "cfd" / model / "diefill-case.json").read_text())["powder_density"]
        if abs(rho - packing * study["powder"]["density"]) > 1e-9 * rho:
            failures.append(f"interfoam: powder density {rho} is not the calibrated packing's")
for model in models:
    d = out / "compare" / model
    for name in ("metrics.json", "compare.h5", "compare.vti", "profiles.csv", "series.h5"):
        if not (d / name).exists():
            failures.append(f"{d / name} missing")
    metrics = json.loads((d / "metrics.json").read_text())
    walk(metrics, f"{model}/metrics.json")
    for key in ("regions", "fill_shape", "packed_density", "density_variation", "profile", "dem_fluctuations"):
        if key not in metrics:
            failures.append(f"{model}/metrics.json lacks {key}")
    if not metrics["dem_fluctuations"]:
        failures.append(f"{model}: no DEM fluctuation rows")
    # The second seed's run, compared with the same CFD: every DEM number the verdicts use has a spread.
    reps = metrics.get("dem_replicates", {})
    if reps.get("runs") != 2 or reps.get("seeds") != [study["dem"]["seed"], study["dem"]["seed"] + 1]:
        failures.append(f"{model}: dem_replicates is {reps}")
    elif not (out / "dem-replicates" / f"seed-{reps['seeds'][1]}" / "frames").is_dir():
        failures.append(f"{model}: no frames of the second seed's run")
    else:
        for name in ("density_variation.dem_cv_detrended", "packed_density.dem_mean", "profile.dem_weight_ratio"):
            values = reps["values"].get(name, [])
            if len(values) != 2 or values[0] == values[1] or not reps["std"].get(name, 0) > 0:
                failures.append(f"{model}: {name} over the seeds is {values}, std {reps['std'].get(name)}")
    # The density is compared where both have powder, and the two filled areas overlap.
    if metrics.get("packed_density", {}).get("cells", 0) < 10 or not 0.5 < metrics["fill_shape"]["overlap"] <= 1:
        failures.append(f"{model}: packed density over {metrics.get('packed_density')}, fill {metrics['fill_shape']}")
    # Same powder: the case's start after setFields (0/alpha x 0/V, its own files) holds the
    # DEM's mass (pi r^2 rho per disk of the first frame) within 1 %, and metrics.json says so.
    case = out / "cfd" / model
    info = json.loads((case / "diefill-case.json").read_text())
    alpha, volume = foam_field(case / "0" / info["powder_field"]), foam_field(case / "0" / "V")
    cfd_mass = sum(a * v for a, v in zip(alpha, volume)) / info["thickness"] * info["powder_density"]
    with h5py.File(out / "dem" / "frames" / "frame_000000.h5", "r") as f:
        radius = f["particles/radius"][:]
    dem_mass = float((math.pi * radius**2).sum()) * study["powder"]["density"]
    if abs(cfd_mass / dem_mass - 1) > 0.01:
        failures.append(f"{model}: starts with {cfd_mass:.4g} kg/m of powder, the DEM with {dem_mass:.4g}")
    if abs(metrics["start_mass"]["cfd"] / metrics["start_mass"]["dem"] - 1) > 0.01:
        failures.append(f"{model}: metrics.json start_mass {metrics['start_mass']} differ")
    # The CFD's masses are its mesh's: at time 0 and at the compared time, alpha x V read
    # here from the case's own files (to 1e-6: the fields' printed digits), and on this
    # blockMesh die the plan's start mass too; the mesh covers the die exactly (to 1e-6:
    # VTK's reader gives the points in single precision).
    mass = metrics["mass"]["cfd"]
    compared = format(metrics["inputs"]["cfd_time"], "g")
    cfd_mass_now = sum(a * v for a, v in zip(foam_field(case / compared / info["powder_field"]), volume)) \
        / info["thickness"] * info["powder_density"]
    for key, expected in (("start", cfd_mass), ("start_planned", cfd_mass), ("in_die", cfd_mass_now)):
        if abs(mass[key] / expected - 1) > 1e-6:
            failures.append(f"{model}: mass.cfd.{key} {mass[key]} against {expected} from the case's fields")
    if abs(mass["start"] - mass["in_die"] - mass["left"]) > 1e-12 * mass["start"]:
        failures.append(f"{model}: mass.cfd {mass}: start - in_die is not left")
    mesh = metrics["mesh"]
    if abs(mesh["area_error"]) > 1e-6 or abs(mesh["covered_share"] - 1) > 1e-6 or metrics["fill_shape"]["uncovered_share"] != 0:
        failures.append(f"{model}: a blockMesh die not covered exactly: mesh {mesh}, fill_shape {metrics['fill_shape']}")
    # Same state: each method says how its run ended and whether it was compared at rest.
    for method in ("dem", "cfd"):
        rest = metrics["rest"][method]
        if not rest.get("known") or "at_rest" not in rest or rest["rms_speed"] < 0:
            failures.append(f"{model}: rest.{method} incomplete: {rest}")
    if metrics["rest"]["cfd"]["run_end"] not in ("at rest", "end time (cap)"):
        failures.append(f"{model}: rest.cfd.run_end is {metrics['rest']['cfd']['run_end']}")
    if metrics["rest"]["cfd"]["at_rest"] != (metrics["rest"]["cfd"]["rms_speed"] < metrics["rest"]["cfd"]["threshold"]):
        failures.append(f"{model}: rest.cfd.at_rest disagrees with its rms speed and threshold")
    # Same measure: the DEM's vertical stress against the CFD's stress, which for kinetic is
    # the particles' pressure (plus the gauge gas pressure): present, finite, positive at the bottom.
    import csv
    rows = list(csv.DictReader((d / "profiles.csv").open()))
    for column in ("dem_vertical_stress", "dem_mean_stress", "cfd_stress", "cfd_solids_pressure"):
        if not rows or column not in rows[0]:
            failures.append(f"{model}: profiles.csv lacks {column}")
    if metrics["profile"].get("dem_stress") != "vertical stress sigma_yy":
        failures.append(f"{model}: the DEM stress compared is {metrics['profile'].get('dem_stress')}")
    if rows and "cfd_solids_pressure" in rows[0]:
        bottom = float(rows[0]["cfd_solids_pressure"])
        if model == "kinetic" and not (math.isfinite(bottom) and bottom > 0):
            failures.append(f"kinetic: no solids pressure at the bottom of the profile ({bottom})")
        if model != "kinetic" and math.isfinite(bottom):
            failures.append(f"{model}: a solids pressure ({bottom}) for a model without one")
    # Matched times as a ParaView series: every step's .vti present.
    pvd = (d / "series.pvd").read_text() if (d / "series.pvd").exists() else ""
    steps = re.findall(r'file="([^"]+)"', pvd)
    if len(steps) < 2 or not all((d / s).exists() for s in steps):
        failures.append(f"{model}: series.pvd lists {len(steps)} steps, or some are missing")

class Links(HTMLParser):
    def __init__(self):
        super().__init__()
        self.links = []
    def handle_starttag(self, tag, attrs):
        for k, v in attrs:
            if k in ("src", "href") and v and not v.startswith(("http:", "https:", "#")):
                self.links.append(v)

report = out / "report" / "index.html"
parser = Links()
parser.feed(report.read_text())
if len(parser.links) < 8:
    failures.append(f"the report links only {len(parser.links)} files")
for link in parser.links:
    target = report.parent / link
    if not target.exists():
        failures.append(f"the report links {link}, which does not exist")
    elif target.suffix == ".png":
        data = target.read_bytes()
        if not data.startswith(b"\x89PNG\r\n\x1a\n"):
            failures.append(f"{link} is not a PNG")
            continue
        pixels = image.imread(target)
        colours = len({tuple(p) for p in pixels.reshape(-1, pixels.shape[-1])[::11]})
        if colours < 30:
            failures.append(f"{link} looks blank ({colours} colours)")
text = report.read_text()
# Every verdict per model, each with an outcome (report/verdicts.py).
comparison = text[text.index("<h2>Comparison</h2>"):text.find("The reference study side by side")]
outcomes = re.findall(r"<td><b>(holds|does not hold|undecided|n/a)</b></td>", comparison)
if len(outcomes) != 4 * len(models):
    failures.append(f"the report has {len(outcomes)} verdicts, not 4 for each of {models}")
if "The reference study side by side" not in text or "lines 1591-1596" not in text:
    failures.append("the report has no thesis side by side")
if "mean over 2 DEM seeds" not in text:
    failures.append("no verdict names the spread over the 2 DEM seeds")
if re.search(r"@[A-Z]+@", text):
    failures.append("a template placeholder is left in the report")
if failures:
    print("\n".join("FAIL: " + f for f in failures))
    sys.exit(1)
print(f"report links {len(parser.links)} files, all present; metrics of {', '.join(models)} all finite")
PY

"$diefill" study "$source_dir/studies/ci-small.toml" --set dem.replicates=2 --quiet >"$work/second.log" 2>&1 || { echo "FAIL: the second run failed"; exit 1; }
for stage in calibrate dem dem-replicates cfd-interfoam cfd-kinetic; do
  grep -q "== $stage: up to date, skipped" "$work/second.log" || { echo "FAIL: $stage was not skipped on the second run"; cat "$work/second.log"; exit 1; }
done
# A time the CFD case does not hold is refused, with the times it holds (it was
# silently its final state).
if "$diefill" compare "$source_dir/studies/ci-small.toml" --model interfoam --set dem.replicates=2 --time 99 \
  >"$work/late.log" 2>&1; then
  fail "compare --time 99: exited 0"
fi
grep -q -- "--time 99: the CFD case .* holds times 0 to [0-9.]* s only" "$work/late.log" ||
  fail "compare --time 99: no message with the times held: $(tail -c 600 "$work/late.log")"

# A CFD case that stands for another die (marked 3D, against this 2D DEM) is refused
# by compare, naming the case, and the comparison already there is left as it was.
mkdir -p "$work/mismatch/out/ci-small/cfd" && cd "$work/mismatch" || exit 1
cp -r "$work/out/ci-small/dem" "$work/out/ci-small/calibrate" "$work/out/ci-small/dem-replicates" out/ci-small/
cp -r "$work/out/ci-small/cfd/interfoam" out/ci-small/cfd/
/usr/bin/python3 -c "import json, sys; p = sys.argv[1]; j = json.load(open(p)); j['two_d'] = False; json.dump(j, open(p, 'w'))" \
  out/ci-small/cfd/interfoam/diefill-case.json
# (expect_error's files would clash with this study's out/ folder: checked by hand.)
if "$diefill" compare "$source_dir/studies/ci-small.toml" --model interfoam --set dem.replicates=2 \
  >"$work/mismatch.log" 2>&1; then
  fail "case-for-another-die: compare exited 0"
fi
grep -q "cfd/interfoam: a 3D CFD case, against a DEM run in 2D" "$work/mismatch.log" ||
  fail "case-for-another-die: no message naming the case: $(tail -c 600 "$work/mismatch.log")"
[ ! -e out/ci-small/compare ] || fail "case-for-another-die: compare wrote its outputs"
[ "$failures" -eq 0 ] || exit 1
echo "study tests passed"
