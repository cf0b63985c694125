#!/usr/bin/env bash
# Fixture of openfoam_reader_test: a short interfoam case of the CI study, and a
# copy decomposed into two processor folders (not reconstructed), and a 3D case.
set -u
diefill=$1 test_binary=$2
study=$3
source_dir=$(cd "$(dirname "$study")/.." && pwd)
. "$source_dir/tests/lib/cli_test_lib.sh"
require_openfoam
"$diefill" cfd "$study" --model interfoam --quiet --set cfd.end_time=0.05 --set cfd.write_interval=0.05 \
  --out "$work/serial" >/dev/null || exit 1
"$diefill" cfd "$study" --model interfoam --quiet --generate-only --np 2 --out "$work/parts" >/dev/null || exit 1
(
  cd "$work/parts/interfoam" || exit 1
  set +u
  . "$bashrc" >/dev/null 2>&1
  blockMesh >log.blockMesh 2>&1 && cp -r 0.orig 0 && setFields >log.setFields 2>&1 &&
    decomposePar -force >log.decomposePar 2>&1 && rm -rf 0 ||
    { tail -20 log.*; exit 1; }
) || { echo "FAIL: could not decompose the case"; exit 1; }
# The hydrostatic column (tests/cfd) extruded 30 mm with front and back walls: a 3D case.
"$diefill" cfd "$source_dir/tests/cfd/hydrostatic.toml" --model interfoam --quiet --set die.depth=0.03 \
  --set cfd.end_time=0.05 --out "$work/extruded" >/dev/null || exit 1
"$test_binary" "$work/serial/interfoam" "$work/parts/interfoam" "$work/extruded/interfoam"
