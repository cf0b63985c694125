#!/usr/bin/env bash
# compare on snapped meshes (tapered-die's slanted walls), in 2D (both powder
# models) and in 3D between front and back walls (both, to 0.3 s): metrics.json's
# CFD masses are the mesh's own, sum of alpha x V x density read here from the
# case's files (to 1e-6: VTK reads the fields as floats), per metre of
# thickness in 2D and in kg in 3D (the depth factor); the DEM's are its first
# and last frames' particle masses; the snapped mesh covers the die to 1e-3 of
# its area (measured 1.5e-5: the snapped walls lie on the outline) and leaves
# no grid cell of the regions uncovered. The continuum constants are set, so
# no calibration runs.
set -u
diefill=$1
source_dir=$2
. "$source_dir/tests/lib/cli_test_lib.sh"
require_openfoam
cd "$work" || exit 1
study="$source_dir/studies/tapered-die.toml"
constants=(--set cfd.bulk_packing=0.839 --set cfd.alpha_max=0.839 --set cfd.friction_angle=15.5)
run() {  # NAME MODELS... : dem, cfd, compare for the study named NAME, with the extra sets in "${extra[@]}"
  local name=$1; shift
  local sets=("${constants[@]}" --set "study.name=\"$name\"" "${extra[@]}")
  "$diefill" dem "$study" --quiet "${sets[@]}" >"$work/$name.log" 2>&1 || { cat "$work/$name.log"; fail "$name: dem failed"; return 1; }
  for model in "$@"; do
    "$diefill" cfd "$study" --quiet --model "$model" "${sets[@]}" >>"$work/$name.log" 2>&1 ||
      { cat "$work/$name.log"; fail "$name: cfd $model failed"; return 1; }
    "$diefill" compare "$study" --model "$model" "${sets[@]}" >>"$work/$name.log" 2>&1 ||
      { cat "$work/$name.log"; fail "$name: compare $model failed"; return 1; }
  done
}
extra=(); run slanted2d interfoam kinetic || finish slanted_compare
extra=(--set die.depth=0.02 --set cfd.end_time=0.3); run slanted3d interfoam kinetic || finish slanted_compare
DIEFILL_TEST_LIB="$source_dir/tests/lib" /usr/bin/python3 - <<'PY' || fail "metrics.json on snapped meshes"
import json, os, re, sys
from pathlib import Path
import h5py

sys.path.insert(0, os.environ["DIEFILL_TEST_LIB"])
from foam_field import foam_field

def frame_mass(path):
    with h5py.File(path, "r") as f:
        return float(f["particles/mass"][:].sum())

failures = []
for name, models, depth in (("slanted2d", ("interfoam", "kinetic"), 0.0), ("slanted3d", ("interfoam", "kinetic"), 0.02)):
    out = Path("out") / name
    frames = sorted((out / "dem" / "frames").glob("frame_*.h5"))
    for model in models:
        case = out / "cfd" / model
        info = json.loads((case / "diefill-case.json").read_text())
        m = json.loads((out / "compare" / model / "metrics.json").read_text())
        if info.get("mesh") != "snappyHexMesh" or info["two_d"] != (depth == 0.0):
            failures.append(f"{name}/{model}: not a snapped {'2D' if depth == 0 else '3D'} case: {info}")
        volume = foam_field(case / "0" / "V")
        per = info["thickness"] if depth == 0.0 else 1.0  # 2D: per metre; 3D: kg
        def mesh_mass(time):
            alpha = foam_field(case / time / info["powder_field"])
            return sum(a * v for a, v in zip(alpha, volume)) * info["powder_density"] / per
        compared = format(m["inputs"]["cfd_time"], "g")
        for key, expected in (("start", mesh_mass("0")), ("in_die", mesh_mass(compared)),
                              ("start_planned", info["start_mass"])):
            if abs(m["mass"]["cfd"][key] / expected - 1) > 1e-6:
                failures.append(f"{name}/{model}: mass.cfd.{key} {m['mass']['cfd'][key]} against {expected}")
        for key, expected in (("start", frame_mass(frames[0])), ("in_die", frame_mass(frames[-1]))):
            if abs(m["mass"]["dem"][key] / expected - 1) > 1e-12:
                failures.append(f"{name}/{model}: mass.dem.{key} {m['mass']['dem'][key]} against {expected}")
        # Same powder: the start column refitted on the snapped cells (log.startFill) holds the
        # DEM's mass to 1e-6 (VTK's float read; before the refit kinetic's held 0.28 % more).
        log = (case / "log.startFill").read_text() if (case / "log.startFill").exists() else ""
        # kinetic's partial row has cut cells (its share changes); interfoam's column has none.
        expected_log = "start fill refitted" if model == "kinetic" else "start fill as planned"
        if not log.startswith(expected_log):
            failures.append(f"{name}/{model}: log.startFill is {log!r}, expected {expected_log!r}")
        if abs(m["mass"]["cfd"]["start"] / m["mass"]["dem"]["start"] - 1) > 1e-6:
            failures.append(f"{name}/{model}: CFD starts with {m['mass']['cfd']['start']}, DEM {m['mass']['dem']['start']}")
        mesh = m["mesh"]
        if abs(mesh["area_error"]) > 1e-3 or mesh["covered_share"] < 0.999 or m["fill_shape"]["uncovered_share"] != 0:
            failures.append(f"{name}/{model}: mesh {mesh}, uncovered {m['fill_shape']['uncovered_share']}")
        if any(r["covered_share"] != 1.0 for r in m["regions"].values()):
            failures.append(f"{name}/{model}: regions' covered shares {[r['covered_share'] for r in m['regions'].values()]}")
for f in failures:
    print("FAIL:", f)
raise SystemExit(1 if failures else 0)
PY
finish slanted_compare
