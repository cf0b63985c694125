#!/usr/bin/env bash
# Shows that `diefill dem` killed with SIGKILL at random points and resumed each
# time with --resume reaches the final state of an uninterrupted run bit for bit,
# with every frame present once.
set -u
diefill=$1
source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
study="$source_dir/studies/ci-small.toml"
sets=(--set dem.end.time=2.0 --set dem.end.equilibrium=false --set dem.output.checkpoint_interval=0.02
      --set dem.output.vtk=false --quiet)

"$diefill" dem "$study" "${sets[@]}" --out "$work/whole" >/dev/null || { echo "FAIL: uninterrupted run"; exit 1; }

# Start, then kill at a random moment, several times; resume after each kill.
RANDOM=12345
"$diefill" dem "$study" "${sets[@]}" --out "$work/killed" >/dev/null & pid=$!
kills=0
for attempt in 1 2 3 4; do
  sleep "0.$((RANDOM % 4 + 1))"
  if kill -0 $pid 2>/dev/null; then
    kill -9 $pid 2>/dev/null && kills=$((kills + 1))
    wait $pid 2>/dev/null
  else
    wait $pid 2>/dev/null
    break
  fi
  if [ -f "$work/killed/checkpoint.h5" ]; then
    "$diefill" dem "$study" "${sets[@]}" --out "$work/killed" --resume >/dev/null & pid=$!
  else
    "$diefill" dem "$study" "${sets[@]}" --out "$work/killed" >/dev/null & pid=$!
  fi
done
wait $pid || { echo "FAIL: the last resumed run failed"; exit 1; }
echo "killed $kills time(s)"
[ $kills -gt 0 ] || echo "note: the run ended before any kill; the comparison below still runs"

/usr/bin/python3 - "$work/whole" "$work/killed" <<'PY'
import sys, glob, os, h5py, numpy as np
whole, killed = sys.argv[1], sys.argv[2]
a = sorted(os.path.basename(p) for p in glob.glob(whole + "/frames/frame_*.h5"))
b = sorted(os.path.basename(p) for p in glob.glob(killed + "/frames/frame_*.h5"))
if a != b:
    sys.exit(f"FAIL: frames differ: {len(a)} uninterrupted vs {len(b)} killed-and-resumed")
left = glob.glob(killed + "/**/*.tmp.*", recursive=True)
if left:
    sys.exit(f"FAIL: temporary files left: {left}")
for name in a:
    fa, fb = h5py.File(f"{whole}/frames/{name}", "r"), h5py.File(f"{killed}/frames/{name}", "r")
    for key in ("particles/id", "particles/position", "particles/velocity", "particles/spin", "contacts/normal_force"):
        if not np.array_equal(fa[key][:], fb[key][:]):
            sys.exit(f"FAIL: {name} {key} differs")
    if fa.attrs["cycle"] != fb.attrs["cycle"]:
        sys.exit(f"FAIL: {name} cycle differs")
ha, hb = h5py.File(f"{whole}/history.h5", "r"), h5py.File(f"{killed}/history.h5", "r")
for key in ("cycle", "position", "velocity", "force"):
    if not np.array_equal(ha[key][:], hb[key][:]):
        sys.exit(f"FAIL: history {key} differs")
print(f"all {len(a)} frames and the particle histories identical bit for bit")
PY
