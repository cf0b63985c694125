#!/usr/bin/env bash
# Shows that `diefill cfd --generate-only` writes runnable cases without
# OpenFOAM, and that bad input stops it with one clear message: an unknown
# model, a folder that is not a DieFill case, a mesh too big for the machine, a bad --set.
set -u
diefill=$1
source_dir=$2
. "$source_dir/tests/lib/cli_test_lib.sh"
study="$source_dir/studies/ci-small.toml"

"$diefill" cfd "$study" --generate-only --out "$work/cases" >"$work/out" 2>&1 || fail "generate-only failed: $(cat "$work/out")"
for m in interfoam kinetic; do  # ci-small's cfd.models
  for f in Allrun Allclean case.foam diefill-study.toml system/blockMeshDict 0.orig constant/g; do
    [ -e "$work/cases/$m/$f" ] || fail "$m: missing $f"
  done
done
"$diefill" check "$work/cases/interfoam/diefill-study.toml" >/dev/null 2>&1 || fail "the recorded study does not check"

expect_error unknown-model "unknown CFD model 'vof'" -- cfd "$study" --generate-only --model vof --out "$work/x"
mkdir -p "$work/mine/interfoam" && touch "$work/mine/interfoam/notes.txt"
expect_error not-a-case "is not empty and was not written by diefill" -- cfd "$study" --generate-only --model interfoam --out "$work/mine"
[ -f "$work/mine/interfoam/notes.txt" ] || fail "not-a-case: the folder was touched"
# A mesh the machine cannot hold (432 million cells) is refused before blockMesh, with its estimate.
expect_error too-many-cells "needs about [0-9.e+]+ GiB of memory for 432000000 cells on 1 process" -- \
  cfd "$study" --model interfoam --set cfd.cell_size=1e-5 --set cfd.bulk_packing=0.83 --out "$work/huge"
[ ! -e "$work/huge/interfoam/log.blockMesh" ] || fail "too-many-cells: blockMesh ran"
expect_error bad-set "cfd.time_step" -- cfd "$study" --generate-only --set cfd.time_step=-1 --out "$work/y"

finish cfd-command
