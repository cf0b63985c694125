#!/usr/bin/env bash
# Shows that `diefill check` validates the shipped studies, draws the die, prints a
# resolved study that checks again, and turns bad input into one clear message and a
# non-zero exit without writing anything.
set -u
diefill=$1
source_dir=$2
. "$source_dir/tests/lib/cli_test_lib.sh"

for study in thesis-model1 thesis-model2 ci-small; do
  "$diefill" check "$source_dir/studies/$study.toml" --svg "$work/$study.svg" >"$work/out" 2>&1 || fail "$study: check failed: $(cat "$work/out")"
  grep -q "Study is valid" "$work/out" || fail "$study: no summary"
  grep -q "<svg" "$work/$study.svg" || fail "$study: no SVG drawn"
  # The resolved study is itself a valid study describing the same thing.
  "$diefill" check "$source_dir/studies/$study.toml" --print >"$work/$study.resolved.toml" || fail "$study: --print failed"
  "$diefill" check "$work/$study.resolved.toml" --print >"$work/$study.resolved2.toml" || fail "$study: printed study does not load"
  diff <(tail -n +2 "$work/$study.resolved.toml") <(tail -n +2 "$work/$study.resolved2.toml") >/dev/null ||
    fail "$study: printing is not stable under a load-print round trip"
done

model1="$source_dir/studies/thesis-model1.toml"
grep -q "Particles: 1100" <("$diefill" check "$model1") || fail "model 1 does not report 1100 particles"
grep -q "1267" <("$diefill" check "$model1" --set powder.fill.count=1267) || fail "--set did not change the count"
# Each CFD model's starting mass beside the DEM's: the same, to the 4 digits printed.
"$diefill" check "$model1" >"$work/masses"
grep -q "DEM .* kg/m (1100 particles as generated)" "$work/masses" || fail "model 1: no DEM starting mass"
for model in interfoam kinetic; do
  grep -q "  $model .* kg/m (1.0000 of the DEM's)" "$work/masses" || fail "model 1: $model does not start with the DEM's mass"
done
# A CFD start region given by the study is filled whole, whatever its mass: said, not hidden.
grep -q "  interfoam .* (0.[0-9]* of the DEM's)" <("$diefill" check "$model1" --set 'cfd.fill_region={min = [0.0, 0.9], max = [0.3, 1.0]}') ||
  fail "model 1: a small cfd.fill_region does not show its smaller mass"
# Moving walls and a vibrating die are listed with their motions.
grep -q "shoe .* segments; from 0.15 s: (0.1, 0) m/s for 0.52 s" <("$diefill" check "$source_dir/studies/feed-shoe.toml") ||
  fail "the feed shoe's wall set is not listed with its motion"
grep -q "Die motion: .* 40 Hz, 20 periods (Gamma 1.29)" <("$diefill" check "$source_dir/studies/die-vibration.toml") ||
  fail "the die's vibration is not listed with Gamma"
# 3D: the extrusion and the spheres' volume fraction.
grep -q "3D: the outline extruded over z in \[0, 0.04\] m, front and back periodic" <("$diefill" check "$source_dir/studies/thesis-3d.toml") ||
  fail "thesis-3d is not summarised as 3D"
# Its CFD: the periodic slice gets the 2D case; the same die with walls the extruded one,
# 4 layers of 10 mm through its 40 mm depth.
thesis3d="$source_dir/studies/thesis-3d.toml"
grep -q "CFD: models interfoam, kinetic, cell size 0.01 m, [0-9]* cells (2D, a slice of the DEM's periodic depth)" \
  <("$diefill" check "$thesis3d") || fail "thesis-3d does not say its CFD is the 2D case"
cells_2d=$("$diefill" check "$thesis3d" | sed -n 's/^CFD: .*, \([0-9]*\) cells.*/\1/p')
cells_3d=$("$diefill" check "$thesis3d" --set die.front_back=walls | sed -n 's/^CFD: .*, \([0-9]*\) cells (3D, front and back walls).*/\1/p')
[ -n "$cells_2d" ] && [ "$cells_3d" = "$((4 * cells_2d))" ] ||
  fail "thesis-3d with walls: expected a 3D case of 4 x $cells_2d cells, got '$cells_3d'"
grep -q "  interfoam .* kg (1.0000 of the DEM's)" <("$diefill" check "$thesis3d" --set die.front_back=walls) ||
  fail "thesis-3d with walls: interfoam does not start with the DEM's mass"

expect_error missing-file "no such study file" -- check "$work/nope.toml"
# A study's name names its output folder out/NAME: never a path out of it.
expect_error escaping-name "study.name = '\.\./escape': .*must be a plain name" -- check "$model1" --set 'study.name="../escape"'
expect_error absolute-name "study.name = '/tmp/x': .*must be a plain name" -- check "$model1" --set 'study.name="/tmp/x"'
expect_error unknown-override "unknown key powder.frction" -- check "$model1" --set powder.frction=0.2
expect_error bad-override "powder.friction = -1" -- check "$model1" --set powder.friction=-1
expect_error malformed-override "section.key=value" -- check "$model1" --set powder.friction
printf '[die]\noutline = [[0,0],[1,0],[1,1]]\n' >"$work/open.toml"
expect_error not-closed "open.toml.*not closed" -- check "$work/open.toml"
# A die with slanted edges is checked and drawn: the summary says which, the SVG
# draws the die as its polygon.
hopper="$source_dir/tests/geometry/slanted_hopper.toml"
"$diefill" check "$hopper" --svg "$work/hopper.svg" >"$work/hopper.out" 2>&1 || fail "hopper: check failed: $(cat "$work/hopper.out")"
grep -q "Die: 8 edges, area 0.145 m^2, .*, 2 of them slanted" "$work/hopper.out" || fail "hopper: its slanted edges are not said"
grep -q "Study is valid" "$work/hopper.out" || fail "hopper: no summary"
grep -q '<path d="M' "$work/hopper.svg" || fail "hopper: the die is not drawn as a polygon"
# Corner 7 moved left of the feed column's wall: edge 6, now slanted, crosses edge 8.
sed 's/\[0.34, 0.25\],  # 7/[0.29, 0.25],  # 7/' "$model1" >"$work/crossing.toml"
expect_error crossing "crossing.toml:.*edge 6 from .* and edge 8 from .* cross at .*the outline self-intersects" -- \
  check "$work/crossing.toml"
# The baffle's underside (edge 7, 0.04 m) is shorter than a particle of radius 0.025 m.
expect_error short-side "powder.radius_max = 0.025: the die outline's edge 7 from .* is 0.04 m long, shorter than the largest particle's diameter 0.05 m" -- \
  check "$model1" --set powder.radius_max=0.025
# The baffle lowered to 0.01 m above the main section's floor (its passage region with it):
# a gap no particle of 12 mm passes, refused naming the floor and the baffle's underside.
sed 's/\[0.34, 0.25\],  # 7/[0.34, 0.16],  # 7/; s/\[0.30, 0.25\],  # 8/[0.30, 0.16],  # 8/' "$model1" >"$work/neck.toml"
expect_error neck "powder.radius_max = 0.006: the die outline's edge 0 from .* and edge 7 from \(0.34, 0.16\) to \(0.3, 0.16\) come within 0.01 m of each other.*diameter 0.012 m" -- \
  check "$work/neck.toml" --set 'die.regions.passage={min = [0.30, 0.15], max = [0.34, 0.16]}'
# Drawing onto the study file itself is refused, and the study kept.
cp "$model1" "$work/keep.toml"
expect_error svg-onto-study "--svg .*keep.toml: that is the study file itself" -- check "$work/keep.toml" --svg "$work/keep.toml"
cmp -s "$model1" "$work/keep.toml" || fail "svg-onto-study: the study file was changed"
# An unwritable SVG path is reported and nothing is left behind.
# A fixed step in which a particle landing within the fixed cycles would move more than its
# radius: refused on load, so by check too (the fall from 0.38 m reaches 2.47 m/s at y = 0.06 m).
expect_error fixed-step-too-large "dem.time_step.fixed = 0.1: the step of the first 500 cycles .* land on the edge at y = 0.06 m .* at up to 2.47 m/s, moving 0.247 m in one step, more than the smallest radius 0.004 m" -- \
  check "$source_dir/studies/ci-small.toml" --set dem.time_step.fixed=0.1
# diefill study's own options, refused before anything runs.
: >"$work/a-file"
expect_error study-out-a-file "$work/a-file exists and is not a folder" -- study "$model1" --out "$work/a-file"
expect_error study-jobs-zero "--jobs: must be a whole number from 1 to 1024, not 0" -- study "$model1" --jobs 0
expect_error unwritable-svg "cannot write $work/no/such/dir/die.svg" -- check "$model1" --svg "$work/no/such/dir/die.svg"
[ -z "$(ls "$work" | grep '\.tmp\.')" ] || fail "a temporary file was left behind"

finish check-command
