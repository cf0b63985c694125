# Shared by the command-line tests: a scratch folder removed on exit, failures
# counted rather than stopping at the first, and the check that a bad input
# fails with a message. Source it after setting `diefill` (the binary).
#   expect_error NAME PATTERN -- ARGS...   diefill ARGS must exit non-zero with
#                                           PATTERN (extended regex) on stderr and
#                                           leave no temporary file in $work
#   finish NAME                             exit 1 if anything failed
#   require_openfoam                        exit 77 (ctest: skipped) without OpenFOAM
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

expect_error() {
  local name=$1 pattern=$2
  shift 3  # NAME PATTERN --
  if "$diefill" "$@" >"$work/out" 2>"$work/err"; then
    fail "$name: exited 0"
  elif ! grep -qE -- "$pattern" "$work/err"; then
    fail "$name: stderr lacks /$pattern/: $(tail -c 600 "$work/err")"
  fi
  if find "$work" -name '*.tmp.*' | grep -q .; then fail "$name: left a temporary file"; fi
}

finish() {
  if [ "$failures" -gt 0 ]; then echo "$failures check(s) failed"; exit 1; fi
  echo "all $1 tests passed"
}

require_openfoam() {
  bashrc=${DIEFILL_OPENFOAM_BASHRC:-/usr/share/openfoam/etc/bashrc}
  if [ ! -f "$bashrc" ]; then
    echo "SKIPPED: OpenFOAM is not installed ($bashrc is missing); install Debian's openfoam package."
    exit 77
  fi
}
