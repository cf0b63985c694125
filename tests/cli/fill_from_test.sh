#!/usr/bin/env bash
# Shows that powder.fill.from starts a run from another run's last frame: the
# second run's first frame holds the first run's last positions and radii bit
# for bit, with the lattice particles of its count added clear of them;
# `diefill check` counts both; a resume refuses once the file's bytes change.
set -u
diefill=$1
source_dir=$2
. "$source_dir/tests/lib/cli_test_lib.sh"

"$diefill" dem "$source_dir/studies/ci-small.toml" --out "$work/first" --quiet \
  --set dem.end.time=0.2 --set dem.end.equilibrium=false >"$work/out" 2>&1 || fail "first run: $(cat "$work/out")"
last=$(ls "$work/first/frames"/frame_*.h5 | sort | tail -1)
cp "$last" "$work/bed.h5"

# The same study filled on: 50 more disks in the fill region, from the bed,
# relative to the study file's folder. The bed is in contact: no fixed start
# step (the run would say that 1e-4 s exceeds its contacts' critical step).
sed -e 's/^name = "ci-small"/name = "ci-fill-on"/' -e 's/^count = 200/count = 50\nfrom = "bed.h5"/' \
  -e 's/fixed_cycles = 500/fixed_cycles = 0/' "$source_dir/studies/ci-small.toml" >"$work/fill-on.toml"
grep -q '^from = "bed.h5"' "$work/fill-on.toml" || fail "the test's study has no from"

"$diefill" check "$work/fill-on.toml" >"$work/check" 2>&1 || fail "check: $(cat "$work/check")"
grep -q "Particles: 250 (200 from $work/bed.h5 (DieFill frame) and 50 generated" "$work/check" ||
  fail "check does not count 200 + 50 particles: $(grep Particles "$work/check")"
grep -q "DEM .* kg/m (250 particles" "$work/check" || fail "check: the DEM's starting mass is not of 250 particles"

"$diefill" dem "$work/fill-on.toml" --out "$work/second" --quiet --set dem.end.time=0.05 >"$work/out" 2>&1 ||
  fail "second run: $(cat "$work/out")"

/usr/bin/python3 - "$work/bed.h5" "$work/second/frames/frame_000000.h5" <<'PY' || fail "the second run does not start from the bed"
import sys, h5py, numpy as np
bed, first = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "r")
n = len(bed["particles/id"])
ids, x, r = first["particles/id"][:], first["particles/position"][:], first["particles/radius"][:]
if len(ids) != n + 50:
    sys.exit(f"FAIL: {len(ids)} particles, not {n} + 50")
# Bit for bit: the same doubles, not close ones.
for name in ("position", "radius", "velocity", "spin"):
    if not np.array_equal(bed["particles/" + name][:], first["particles/" + name][:n]):
        sys.exit(f"FAIL: particles/{name} differs from the bed's")
# The lattice's disks overlap nothing (they keep a tenth of radius_min clear).
gaps = np.linalg.norm(x[n:, None] - x[None], axis=2) - r[n:, None] - r[None]
gaps[np.arange(50), n + np.arange(50)] = np.inf
if gaps.min() < 0.0:
    sys.exit(f"FAIL: a generated disk overlaps another by {-gaps.min()} m")
print(f"{n} particles as the bed had them, 50 more clear of them (nearest gap {gaps.min():.3g} m)")
PY

# Other bytes under the same name, the study's text unchanged: no resume.
cp "$(ls "$work/first/frames"/frame_*.h5 | sort | tail -2 | head -1)" "$work/bed.h5"
expect_error "resume after the bed changed" "powder.fill.from_digest" -- dem "$work/fill-on.toml" --out "$work/second" --resume

finish fill_from
