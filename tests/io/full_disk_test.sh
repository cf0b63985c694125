#!/usr/bin/env bash
# Shows that running out of room mid-run, a full disk (a small tmpfs: ENOSPC) or a
# file-size limit (ulimit -f with SIGXFSZ ignored: EFBIG), makes `diefill dem` and
# `diefill cfd --generate-only` exit non-zero with a message naming the path,
# leaving no temporary and no truncated file under a final name (every .h5 opens
# and reads whole, every text file is one a complete run writes), and that a
# run given room again goes on to the end. The tmpfs part needs mount (root and
# a container that allows it), the ulimit part nothing; skipped when neither works.
#   full_disk_test.sh DIEFILL SOURCE_DIR
set -u
diefill=$1 source_dir=$2
. "$source_dir/tests/lib/cli_test_lib.sh"
study="$source_dir/studies/ci-small.toml"
disk="$work/disk"
mkdir -p "$disk"
trap 'umount "$disk" 2>/dev/null; rm -rf "$work"' EXIT

# Every file left under DIR is whole: no *.tmp.*; each .h5 opens and every dataset
# reads; JSON parses; CSV rows are complete; ParaView files end with their closing
# tag; any other file equals the one a run with room wrote (REFERENCE, optional).
check_outputs() {
  local name=$1 dir=$2 reference=${3:-}
  /usr/bin/python3 - "$dir" "$reference" <<'PY' 2>"$work/check.err" || fail "$name: $(cat "$work/check.err")"
import json, os, sys, h5py
root, reference = sys.argv[1], sys.argv[2]
problems = []
for folder, _, files in os.walk(root):
    for f in files:
        path = os.path.join(folder, f)
        rel = os.path.relpath(path, root)
        try:
            if ".tmp." in f:
                problems.append(f"temporary file left: {rel}")
            elif f.endswith(".h5"):
                with h5py.File(path, "r") as h5:
                    h5.visititems(lambda n, o: o[()] if isinstance(o, h5py.Dataset) else None)
            elif f.endswith(".json"):
                json.load(open(path))
            elif f.endswith(".csv"):
                lines = [l for l in open(path).read().split("\n") if not l.startswith("#")]
                if lines[-1] != "" or len({line.count(",") for line in lines[:-1]}) > 1:
                    problems.append(f"{rel}: a truncated CSV")
            elif f.endswith((".vtp", ".vti", ".pvd")):
                if not open(path, "rb").read().rstrip().endswith(b"</VTKFile>"):
                    problems.append(f"{rel}: a truncated ParaView file")
            elif reference and f != ".diefill-lock":  # the lock names its holder's pid
                other = os.path.join(reference, rel)
                if not os.path.exists(other) or open(other, "rb").read() != open(path, "rb").read():
                    problems.append(f"{rel}: differs from the file a run with room writes")
        except Exception as e:
            problems.append(f"{rel}: {e}")
if problems:
    sys.stderr.write("; ".join(problems[:5]))
    sys.exit(1)
PY
}

# NAME LIMIT_KB OUT PATTERN -- ARGS...: diefill ARGS under `ulimit -f LIMIT_KB` must
# fail naming a file under OUT (and PATTERN), leaving only whole files.
expect_file_size_failure() {
  local name=$1 limit=$2 out=$3 pattern=$4
  shift 5
  (ulimit -f "$limit" && trap '' XFSZ && exec "$diefill" "$@") >"$work/out" 2>"$work/err"
  local rc=$?
  if [ $rc -eq 0 ]; then
    fail "$name: exited 0 under a file-size limit of $limit KiB"
  elif [ $rc -gt 128 ]; then
    fail "$name: crashed (signal $((rc - 128))) under a file-size limit of $limit KiB: $(tail -c 300 "$work/err")"
  elif ! grep -qF -- "$out" "$work/err" || ! grep -qE -- "$pattern" "$work/err"; then
    fail "$name: stderr does not name a file under $out (/$pattern/): $(tail -c 600 "$work/err")"
  fi
}

methods=0

# 1. A file-size limit (EFBIG): the DEM run fails at its first frame over 64 KiB
#    (frames of this study grow from 30 to 75 KiB once contacts form), the case
#    writer at its first file over 2 KiB (blockMeshDict, 3.8 KiB).
if (ulimit -f 64) 2>/dev/null; then
  methods=$((methods + 1))
  dem_sets=(--set dem.end.time=2.0 --set dem.end.equilibrium=false --quiet)
  "$diefill" dem "$study" "${dem_sets[@]}" --out "$work/dem-room" >/dev/null 2>&1 || fail "dem with room failed"
  expect_file_size_failure dem.efbig 64 "$work/dem-limit" "File too large|disk full" -- \
    dem "$study" "${dem_sets[@]}" --out "$work/dem-limit"
  check_outputs dem.efbig "$work/dem-limit"
  [ -f "$work/dem-limit/frames/frame_000000.h5" ] || fail "dem.efbig: the run failed before its first frame, not mid-run"
  # Given room again, the run goes on (from its checkpoint where one was written) to the end.
  resume=()
  [ -f "$work/dem-limit/checkpoint.h5" ] && resume=(--resume)
  "$diefill" dem "$study" "${dem_sets[@]}" "${resume[@]}" --out "$work/dem-limit" >/dev/null 2>"$work/err" ||
    fail "dem.efbig: the run given room again failed: $(tail -c 400 "$work/err")"
  check_outputs dem.efbig.after "$work/dem-limit"
  [ "$(ls "$work/dem-limit/frames" | wc -l)" = "$(ls "$work/dem-room/frames" | wc -l)" ] ||
    fail "dem.efbig: $(ls "$work/dem-limit/frames" | wc -l) frames after going on, $(ls "$work/dem-room/frames" | wc -l) in a run with room"

  cfd_args=(cfd "$study" --model interfoam --generate-only --quiet)
  "$diefill" "${cfd_args[@]}" --out "$work/cfd-room" >/dev/null 2>&1 || fail "cfd --generate-only with room failed"
  expect_file_size_failure cfd.efbig 2 "$work/cfd-limit" "File too large" -- "${cfd_args[@]}" --out "$work/cfd-limit"
  check_outputs cfd.efbig "$work/cfd-limit" "$work/cfd-room"
  echo "file-size limit: checked"
fi

# 2. A full disk (ENOSPC) on a 800 KiB tmpfs: the resources check passes (this run
#    is estimated at 600 KB), then the particle history, which grows to 1.1 MB over
#    4 s, fills it mid-run. Then the disk is enlarged and the run resumes to the end.
if mount -t tmpfs -o size=800k tmpfs "$disk" 2>/dev/null; then
  methods=$((methods + 1))
  sets=(--set dem.end.time=4.0 --set dem.end.equilibrium=false --set dem.output.frame_interval=1.0 --quiet)
  "$diefill" dem "$study" "${sets[@]}" --out "$disk/dem" >"$work/out" 2>"$work/err"
  rc=$?
  if [ $rc -eq 0 ]; then
    fail "dem.enospc: exited 0 on a full disk"
  elif [ $rc -gt 128 ]; then
    fail "dem.enospc: crashed (signal $((rc - 128))) on a full disk: $(tail -c 300 "$work/err")"
  elif ! grep -qF -- "$disk/dem" "$work/err"; then
    fail "dem.enospc: stderr does not name a file under $disk/dem: $(tail -c 600 "$work/err")"
  elif grep -q "would write about" "$work/err"; then
    fail "dem.enospc: refused before the start, not full mid-run (resize the tmpfs): $(tail -c 300 "$work/err")"
  fi
  check_outputs dem.enospc "$disk/dem"
  mount -o remount,size=16m "$disk" || fail "dem.enospc: could not enlarge the tmpfs"
  resume=()
  [ -f "$disk/dem/checkpoint.h5" ] && resume=(--resume)
  "$diefill" dem "$study" "${sets[@]}" "${resume[@]}" --out "$disk/dem" >/dev/null 2>"$work/err" ||
    fail "dem.enospc: the run given room again failed: $(tail -c 400 "$work/err")"
  check_outputs dem.enospc.after "$disk/dem"
  [ "$(ls "$disk/dem/frames" | wc -l)" = 5 ] || fail "dem.enospc: $(ls "$disk/dem/frames" | wc -l) frames after going on, not 5"
  umount "$disk"
  echo "full tmpfs: checked"
else
  echo "note: mount -t tmpfs is not permitted here; the full-disk (ENOSPC) part is not run"
fi

if [ $methods -eq 0 ]; then
  echo "SKIPPED: neither a tmpfs can be mounted nor a file-size limit set on this machine."
  exit 77
fi
finish full-disk
