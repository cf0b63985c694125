#!/usr/bin/env bash
# Shows that the snapshot writer draws a DEM frame of the CI study (disks, force
# chains, the die) to a valid PNG with real content, coloured either way, and
# that a missing, cut-short or foreign frame gets a message naming the file
# (never a Python traceback), from the snapshot and the measurement plots alike.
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
# A frame cut short (a full disk, a copy stopped halfway) and an HDF5 file
# without the DEM's datasets, inside a DEM output folder.
cp -r "$work/dem" "$work/damaged"
head -c 4000 "$frame" >"$work/damaged/frames/$(basename "$frame")"
/usr/bin/python3 -c 'import h5py, sys; h5py.File(sys.argv[1], "w").attrs["time"] = 0.0' "$work/foreign.h5"
expect_named() {  # expect_named FILE COMMAND...: fails, names FILE, no traceback
  local file=$1; shift
  if "$@" >/dev/null 2>"$work/err"; then echo "FAIL: $* accepted $file"; exit 1; fi
  grep -qF "$file" "$work/err" || { echo "FAIL: $* does not name $file: $(cat "$work/err")"; exit 1; }
  if grep -q Traceback "$work/err"; then echo "FAIL: $* ended in a traceback: $(cat "$work/err")"; exit 1; fi
}
damaged="$work/damaged/frames/$(basename "$frame")"
expect_named "$damaged" "$source_dir/scripts/plot_dem_snapshot.py" "$damaged" -o "$work/x.png"
expect_named "$work/foreign.h5" "$source_dir/scripts/plot_dem_snapshot.py" "$work/foreign.h5" -o "$work/x.png"
expect_named "$damaged" /usr/bin/python3 "$source_dir/scripts/plot_dem_measurements.py" "$work/damaged" -o "$work/plots"
echo "snapshot tests passed"
