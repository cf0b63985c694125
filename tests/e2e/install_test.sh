#!/usr/bin/env bash
# Shows that diefill installs like a Debian tool: `cmake --install` puts the
# command under PREFIX/bin and what it runs (plot scripts, report generator, CFD
# templates, studies) under PREFIX/share/diefill, where the installed command
# finds them without the source tree; and that `cpack -G DEB` makes a package
# holding all of it. (A whole study run by the installed command was checked by
# hand: its study.json names PREFIX/share/diefill/scripts.)
set -u
diefill=$1
source_dir=$2
build_dir=$3
. "$source_dir/tests/lib/cli_test_lib.sh"
prefix="$work/prefix"
cmake --install "$build_dir" --prefix "$prefix" >"$work/install.log" 2>&1 || fail "cmake --install failed: $(tail -5 "$work/install.log")"
for f in bin/diefill share/diefill/scripts/plotlib.py share/diefill/report/make_report.py \
         share/diefill/report/template.html share/diefill/studies/thesis-model1.toml \
         share/diefill/cfd_templates/interfoam; do
  [ -e "$prefix/$f" ] || fail "not installed: $f"
done
# The installed command takes its own share/diefill, not the source tree it was built from.
"$prefix/bin/diefill" --version >"$work/version" 2>&1 || fail "installed diefill --version failed"
# (/proc/self/exe is the real path: a symbolic link in TMPDIR resolved.)
grep -q "plot scripts and report generator: $(realpath "$prefix")/share/diefill\$" "$work/version" ||
  fail "the installed diefill does not take PREFIX/share/diefill: $(cat "$work/version")"
"$prefix/bin/diefill" check "$prefix/share/diefill/studies/ci-small.toml" >/dev/null 2>&1 ||
  fail "the installed diefill cannot check an installed study"
# A wrong DIEFILL_DATA_DIR is named, not silently passed over.
DIEFILL_DATA_DIR="$work/nowhere" "$prefix/bin/diefill" --version 2>&1 | grep -q "DIEFILL_DATA_DIR = $work/nowhere holds no" ||
  fail "a wrong DIEFILL_DATA_DIR is not named"
# The Debian package.
if command -v dpkg-shlibdeps >/dev/null && command -v dpkg-deb >/dev/null; then
  (cd "$build_dir" && cpack -G DEB -B "$work/deb" >"$work/cpack.log" 2>&1) || fail "cpack failed: $(tail -5 "$work/cpack.log")"
  deb=$(ls "$work"/deb/diefill_*.deb 2>/dev/null | head -1)
  [ -n "$deb" ] || fail "cpack made no .deb"
  dpkg-deb -c "$deb" >"$work/contents"
  for f in ./usr/bin/diefill ./usr/share/diefill/scripts/plotlib.py ./usr/share/diefill/report/make_report.py; do
    grep -q " $f\$" "$work/contents" || fail "the package lacks $f"
  done
  dpkg-deb -f "$deb" Depends | grep -q "python3-matplotlib" || fail "the package does not depend on python3-matplotlib"
else
  echo "(no dpkg-dev: the .deb is not built here)"
fi
finish install
