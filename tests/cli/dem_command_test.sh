#!/usr/bin/env bash
# Shows that `diefill dem` runs the CI study to the end with its output in place,
# and that each kind of bad input or fault stops it with one clear message, a
# non-zero exit and no half-written file: a fixed step above critical, a fill
# region that cannot hold the count, a leak through an open edge, an unwritable
# output folder, and --resume with nothing to resume.
set -u
diefill=$1
source_dir=$2
. "$source_dir/tests/lib/cli_test_lib.sh"
study="$source_dir/studies/ci-small.toml"

"$diefill" dem "$study" --quiet --out "$work/ok" >"$work/out" 2>&1 || fail "ci-small run failed: $(cat "$work/out")"
grep -q "ended by" "$work/out" || fail "no summary line: $(cat "$work/out")"
for f in summary.json checkpoint.h5 frames/frame_000000.h5 vtk/particles.pvd vtk/particles_000000.vtp vtk/contacts_000000.vtp; do
  [ -f "$work/ok/$f" ] || fail "missing output $f"
done

expect_error step-above-critical "fixed.*critical|critical.*lower dem.time_step.fixed" -- \
  dem "$study" --quiet --out "$work/dt" --set dem.time_step.fixed=1e-3 --set dem.time_step.fixed_cycles=100000
expect_error fill-too-small "holds [0-9]+ particles" -- \
  dem "$study" --quiet --out "$work/fill" --set powder.fill.count=330
expect_error leak "left the die .* open edge 10" -- \
  dem "$study" --quiet --out "$work/leak" --set 'die.open_edges=[9, 10]'
touch "$work/a-file"
expect_error unwritable "$work/a-file/dem" -- dem "$study" --quiet --out "$work/a-file/dem"
expect_error resume-nothing "no checkpoint to resume from" -- dem "$study" --quiet --out "$work/empty" --resume

finish dem-command
