#!/usr/bin/env bash
# Shows that `diefill study --sensitivity` runs the CFD model again at half the cell
# size and at half the time step, each with what it changed (half of the study's
# values) and compared on the study's own grid with the same DEM, and that the
# report tables the metrics and verdicts of all three. On ci-small with interfoam
# only (the fine kinetic case would take minutes), each case on two processes (--np 2).
set -u
diefill=$1
source_dir=$2
. "$source_dir/tests/lib/cli_test_lib.sh"
require_openfoam
cd "$work" || exit 1
"$diefill" study "$source_dir/studies/ci-small.toml" --set 'cfd.models=["interfoam"]' --sensitivity --np 2 --quiet \
  >"$work/run.log" 2>&1 || { cat "$work/run.log"; echo "FAIL: the study failed"; exit 1; }
/usr/bin/python3 - "$work/out/ci-small" <<'PY' || exit 1
import json, re, sys, tomllib
from pathlib import Path
out = Path(sys.argv[1])
study = tomllib.loads((out / "study.toml").read_text())
base = json.loads((out / "compare" / "interfoam" / "metrics.json").read_text())
failures = []
expected = {"half-cell": ("cell_size", study["cfd"]["cell_size"] / 2),
            "half-time-step": ("max_courant", study["cfd"]["max_courant"] / 2)}
for variant, (key, value) in expected.items():
    d = out / "sensitivity" / "interfoam" / variant
    # The study the case was written from, and what it ran: only the one key changed.
    written = tomllib.loads((d / "case" / "diefill-study.toml").read_text())["cfd"]
    m = json.loads((d / "compare" / "metrics.json").read_text())
    control = (d / "case" / "system" / "controlDict").read_text()
    for k in ("cell_size", "max_courant", "time_step", "end_time"):
        want = value if k == key else study["cfd"][k]
        if abs(written[k] - want) > 1e-12:
            failures.append(f"{variant}: cfd.{k} is {written[k]}, not {want}")
    if not re.search(rf"maxCo\s+{written['max_courant']:g};", control):
        failures.append(f"{variant}: controlDict has no maxCo {written['max_courant']:g}")
    # The same grid and the same DEM frame: only the CFD moved.
    if m["grid"] != base["grid"] or m["inputs"]["dem_frame"] != base["inputs"]["dem_frame"]:
        failures.append(f"{variant}: grid {m['grid']} or DEM frame {m['inputs']['dem_frame']} differ from the study's")
# --np 2: every case, the study's and its variants', was decomposed into two processes.
for case in [out / "cfd" / "interfoam"] + [out / "sensitivity" / "interfoam" / v / "case" for v in expected]:
    if not (case / "processor1").is_dir() or "numberOfSubdomains 2;" not in (case / "system" / "decomposeParDict").read_text():
        failures.append(f"{case}: not run on two processes (--np 2)")
text = (out / "report" / "index.html").read_text()
section = text[text.find("Sensitivity to the CFD"):]
if not section or "half-cell: cell size" not in section or "half-time-step: max Courant number" not in section:
    failures.append("the report has no sensitivity table naming both variants")
elif len(re.findall(r"<td>verdict: ", section)) != 4:
    failures.append("the sensitivity table does not give the four verdicts")
# ci-small's 10 mm cells are about 1 particle diameter (4-5 mm radius): the report warns.
if "mean particle diameters" not in text:
    failures.append("no warning about cells under three particle diameters")
if failures:
    print("\n".join("FAIL: " + f for f in failures)); sys.exit(1)
print("sensitivity: both variants ran, compared on the study's grid, tabled in the report")
PY
