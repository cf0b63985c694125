#!/usr/bin/env bash
# Shows that the snapshot writer draws a DEM frame of the CI study (disks, force
# chains, the die) to a valid PNG with real content, coloured either way, and
# that a missing frame gets a clear message.
set -u
diefill=$1
source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$diefill" dem "$source_dir/studies/ci-small.toml" --quiet --set dem.output.vtk=false --out "$work/dem" >/dev/null || exit 1
frame=$(ls "$work"/dem/frames/frame_*.h5 | tail -1)
for colour in speed solid_fraction; do
  "$source_dir/scripts/plot_dem_snapshot.py" "$frame" -o "$work/$colour.png" --colour $colour --svg >/dev/null || exit 1
  /usr/bin/python3 - "$work/$colour.png" <<'PY' || exit 1
import sys
import matplotlib.image as image
data = open(sys.argv[1], "rb").read()
if not data.startswith(b"\x89PNG\r\n\x1a\n"):
    sys.exit(f"FAIL: {sys.argv[1]} is not a PNG")
pixels = image.imread(sys.argv[1])
# Non-trivial: many distinct colours (disks, colour bar, chains), not a blank canvas.
distinct = len({tuple(p) for p in pixels.reshape(-1, pixels.shape[-1])[::7]})
if distinct < 50:
    sys.exit(f"FAIL: {sys.argv[1]} has only {distinct} colours")
print(f"{sys.argv[1]}: {pixels.shape[1]} x {pixels.shape[0]}, {distinct} colours")
PY
  [ -s "$work/$colour.svg" ] || { echo "FAIL: no SVG"; exit 1; }
done
if "$source_dir/scripts/plot_dem_snapshot.py" "$work/none.h5" -o "$work/x.png" 2>"$work/err"; then
  echo "FAIL: a missing frame was accepted"; exit 1
fi
grep -q "cannot read" "$work/err" || { echo "FAIL: unclear message: $(cat "$work/err")"; exit 1; }
echo "snapshot tests passed"
