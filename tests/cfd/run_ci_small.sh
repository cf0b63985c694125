#!/usr/bin/env bash
# Fixture of the OpenFOAM tests: runs `diefill cfd` on the CI study, every
# model serially and interfoam on 2 processes, into RUNS/serial and RUNS/np2.
# The physics tests (cfd_openfoam_tests) then read the fields these runs wrote.
# Exits 77 (ctest: skipped) when OpenFOAM is not installed.
set -u
diefill=$1
source_dir=$2
runs=$3
bashrc=${DIEFILL_OPENFOAM_BASHRC:-/usr/share/openfoam/etc/bashrc}
if [ ! -f "$bashrc" ]; then
  echo "SKIPPED: OpenFOAM is not installed ($bashrc is missing); install Debian's openfoam package."
  exit 77
fi
rm -rf "$runs"
study="$source_dir/studies/ci-small.toml"
start=$(date +%s)
"$diefill" cfd "$study" --model interfoam --model kinetic --model mixing --out "$runs/serial" || exit 1
"$diefill" cfd "$study" --model interfoam --np 2 --out "$runs/np2" || exit 1
echo "ci-small cases ran in $(( $(date +%s) - start )) s"
