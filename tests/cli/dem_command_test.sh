#!/usr/bin/env bash
# Shows that `diefill dem` runs the CI study to the end with its output in place,
# and that each kind of bad input or fault stops it with one clear message, a
# non-zero exit and no half-written file: a fixed step above critical, a fill
# region that cannot hold the count, an unwritable output folder, --resume with
# nothing to resume or from a damaged checkpoint, and a study needing more memory
# or disk than the machine has (refused before anything is written). Particles
# that leave through an open edge are removed and counted, across a resume too.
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

# A fixed step above the critical step of the contacts the particles land in (800 cycles:
# they land by about cycle 300, moving under 2.5 mm a step, so the load check lets it pass).
expect_error step-above-critical "fixed.*critical|critical.*lower dem.time_step.fixed" -- \
  dem "$study" --quiet --out "$work/dt" --set dem.time_step.fixed=1e-3 --set dem.time_step.fixed_cycles=800
# One in which a landing particle would move more than its radius: refused on load, nothing run.
expect_error step-past-contacts "dem.time_step.fixed = 0.01: the step of the first 100000 cycles .* more than the smallest radius" -- \
  dem "$study" --quiet --out "$work/dt-far" --set dem.time_step.fixed=1e-2 --set dem.time_step.fixed_cycles=100000
[ ! -e "$work/dt-far" ] || fail "step-past-contacts: the output folder was created"
expect_error fill-too-small "holds [0-9]+ particles" -- \
  dem "$study" --quiet --out "$work/fill" --set powder.fill.count=330
# Opening the left wall (edge 10) lets particles out: they are removed and counted, and a
# run resumed mid-outflow writes the same outflow and final frame as one that ran straight.
"$diefill" dem "$study" --quiet --out "$work/leak" --set 'die.open_edges=[9, 10]' --set dem.end.time=0.3 \
  >"$work/leak.out" 2>&1 || fail "a run with an open side failed: $(cat "$work/leak.out")"
grep -q "particles ([0-9]* left through open edges" "$work/leak.out" || fail "no outflow in the summary line: $(cat "$work/leak.out")"
/usr/bin/python3 - "$work/leak" "$study" <<'PY' || fail "outflow of the open side"
import csv, json, sys, tomllib
out, study = sys.argv[1], sys.argv[2]
summary = json.load(open(f"{out}/summary.json"))
generated = tomllib.load(open(study, "rb"))["powder"]["fill"]["count"]
rows = list(csv.DictReader(open(f"{out}/outflow.csv")))
assert rows and all(r["edge"] == "10" for r in rows), "departures not all through edge 10"
assert summary["particles"] + summary["particles_departed"] == generated, summary
assert len(rows) == summary["particles_departed"] == int(rows[-1]["total_count"]), (len(rows), summary)
# The resume below is at t = 0.2 s: particles must leave on both sides of it.
times = [float(r["time"]) for r in rows]
assert min(times) < 0.2 < max(times), (min(times), max(times))
PY
"$diefill" dem "$study" --quiet --out "$work/leak2" --set 'die.open_edges=[9, 10]' --set dem.end.time=0.2 >/dev/null 2>&1 &&
  "$diefill" dem "$study" --quiet --out "$work/leak2" --set 'die.open_edges=[9, 10]' --set dem.end.time=0.2 \
    --extend-to 0.3 >"$work/leak2.out" 2>&1 || fail "the outflow run did not resume: $(cat "$work/leak2.out")"
cmp -s "$work/leak/outflow.csv" "$work/leak2/outflow.csv" || fail "a resumed outflow differs from a straight one"
cmp -s "$work/leak/frames/frame_000006.h5" "$work/leak2/frames/frame_000006.h5" ||
  /usr/bin/python3 -c "
import h5py, numpy, sys
a, b = (h5py.File(f'$work/{d}/frames/frame_000006.h5') for d in ('leak', 'leak2'))
sys.exit(0 if all(numpy.array_equal(a[k][:], b[k][:]) for k in ('particles/id', 'particles/position', 'outflow/count')) else 1)
" || fail "the resumed outflow run's last frame differs"
touch "$work/a-file"
expect_error unwritable "$work/a-file/dem" -- dem "$study" --quiet --out "$work/a-file/dem"
expect_error threads-zero "--threads: must be a whole number from 1 to 1024, not 0" -- dem "$study" --threads 0
expect_error extend-to-zero "--extend-to: must be a number > 0, not 0" -- dem "$study" --extend-to 0
expect_error resume-nothing "no checkpoint to resume from" -- dem "$study" --quiet --out "$work/empty" --resume

# Interrupted (SIGINT), the run names the command that goes on from its checkpoint,
# every option kept (an output folder with a space in it, overrides): followed, it works.
# (SIGINT restored: a shell's background job would ignore it.)
env --default-signal=INT "$diefill" dem "$study" --quiet --out "$work/stopped run" --set dem.end.time=3.0 \
  --set dem.end.equilibrium=false --set dem.output.checkpoint_interval=0.02 >"$work/interrupted" 2>&1 & pid=$!
sleep 1
kill -INT $pid
wait $pid
status=$?
[ $status -eq 130 ] || fail "interrupted: exit $status, not 130: $(cat "$work/interrupted")"
hint=$(sed -n 's/.*Go on with: diefill //p' "$work/interrupted")
[ -n "$hint" ] || fail "interrupted: no resume command: $(cat "$work/interrupted")"
eval "\"\$diefill\" $hint" >"$work/resumed" 2>&1 || fail "the resume command failed: diefill $hint: $(cat "$work/resumed")"
grep -q "t = 3 s, ended by time limit reached" "$work/resumed" || fail "the resumed run did not reach 3 s: $(cat "$work/resumed")"

# Two runs into one folder: the second is refused at once, naming the first's pid and
# command, and the first runs to its end undisturbed.
"$diefill" dem "$study" --quiet --out "$work/shared" --set dem.end.time=2.0 --set dem.end.equilibrium=false \
  >"$work/first" 2>&1 & first=$!
for _ in $(seq 100); do [ -s "$work/shared/.diefill-lock" ] && break; sleep 0.05; done
# (By hand, not expect_error: the first run's temporaries are in flight meanwhile.)
if "$diefill" dem "$study" --quiet --out "$work/shared" --set powder.friction=0.5 >"$work/second" 2>&1; then
  fail "folder-in-use: the second run exited 0"
fi
grep -qE "shared is in use by another run \(pid $first: .*diefill dem .*--out $work/shared" "$work/second" ||
  fail "folder-in-use: no message naming the first run: $(cat "$work/second")"
wait $first || fail "folder-in-use: the first run failed: $(cat "$work/first")"
grep -q "t = 2 s" "$work/first" || fail "folder-in-use: the first run did not reach its end: $(cat "$work/first")"
# A folder the user made, holding their files: refused, and nothing in it touched or added.
mkdir -p "$work/mine" && echo "my notes" >"$work/mine/notes.txt"
expect_error foreign-folder "mine is not empty and was not written by diefill" -- dem "$study" --quiet --out "$work/mine"
[ "$(ls -A "$work/mine")" = "notes.txt" ] || fail "foreign-folder: the folder was changed: $(ls -A "$work/mine")"

# --extend-to: a finished run goes on to a later time, bit for bit the run that went
# there at once, its frames at the same times. It ended at 0.52 s, between frame
# times (every 0.05 s): that last frame stays, one more in the series.
short=(--quiet --set dem.end.time=0.52 --set dem.end.equilibrium=false --set dem.output.vtk=false)
long=(--quiet --set dem.end.time=1.0 --set dem.end.equilibrium=false --set dem.output.vtk=false)
"$diefill" dem "$study" "${short[@]}" --out "$work/extended" >/dev/null || fail "extend: the short run failed"
"$diefill" dem "$study" "${short[@]}" --out "$work/extended" --extend-to 1.0 >"$work/extend.log" 2>&1 ||
  fail "extend: --extend-to failed: $(cat "$work/extend.log")"
grep -q "t = 1 s, ended by time limit reached" "$work/extend.log" || fail "extend: did not reach 1 s: $(cat "$work/extend.log")"
"$diefill" dem "$study" "${long[@]}" --out "$work/at-once" >/dev/null || fail "extend: the long run failed"
/usr/bin/python3 - "$work/at-once" "$work/extended" <<'PY' || fail "extend: the extended run differs from the run that went there at once"
import glob, sys, h5py, numpy as np
a, b = sys.argv[1], sys.argv[2]
def by_cycle(folder):
    frames = {}
    for path in sorted(glob.glob(folder + "/frames/*.h5")):
        f = h5py.File(path, "r")
        frames[int(f.attrs["cycle"])] = f
    return frames
at_once, extended = by_cycle(a), by_cycle(b)
extra = sorted(set(extended) - set(at_once))
if set(at_once) - set(extended) or len(extra) != 1:
    sys.exit(f"frames: {len(at_once)} at once, {len(extended)} extended, {len(extra)} extra (1 expected)")
if abs(float(extended[extra[0]].attrs["time"]) - 0.52) > 1e-4:
    sys.exit(f"the extra frame is at t = {float(extended[extra[0]].attrs['time'])}, not the first run's end")
for cycle, fa in at_once.items():
    for key in ("particles/position", "particles/velocity", "contacts/normal_force"):
        if not np.array_equal(fa[key][:], extended[cycle][key][:]):
            sys.exit(f"the frame at cycle {cycle}: {key} differs")
PY
# A resume that would change the run so far is refused, naming the key and both values:
# another powder, an end limit already passed, another frame interval.
expect_error resume-changed-powder "powder.friction: 0.1 in the checkpoint, 0.5 now" -- \
  dem "$study" "${long[@]}" --out "$work/extended" --resume --set powder.friction=0.5
expect_error resume-end-passed "dem.end.time: 1 in the checkpoint, 0.7 now" -- \
  dem "$study" "${long[@]}" --out "$work/extended" --resume --set dem.end.time=0.7
expect_error resume-frame-interval "dem.output.frame_interval: 0.05 in the checkpoint, 0.01 now" -- \
  dem "$study" "${long[@]}" --out "$work/extended" --resume --set dem.output.frame_interval=0.01
# One that changes nothing of it (a comment in the study file, the file renamed, so
# the study's name with it) goes on; its end limits as before, a run that ended at
# equilibrium stays as it ended (no cycle added).
{ grep -v '^name = ' "$study"; echo "# a note added after the run"; } >"$work/commented.toml"
cycles() { /usr/bin/python3 -c "import json, sys; print(json.load(open(sys.argv[1]))['cycles'])" "$1/summary.json"; }
before=$(cycles "$work/ok")
"$diefill" dem "$work/commented.toml" --quiet --out "$work/ok" --resume >"$work/commented.log" 2>&1 ||
  fail "resume-comment: refused: $(cat "$work/commented.log")"
grep -q "ended by equilibrium reached" "$work/commented.log" && [ "$(cycles "$work/ok")" = "$before" ] ||
  fail "resume-comment: the finished run moved ($before cycles before): $(cat "$work/commented.log")"

# A damaged checkpoint (a NaN velocity) is refused, naming the folder and the
# particle, and left as it was.
cp -r "$work/ok" "$work/damaged"
rm -f "$work/damaged/checkpoint.previous.h5"
/usr/bin/python3 - "$work/damaged/checkpoint.h5" <<'PY' || fail "could not damage the checkpoint"
import sys, h5py, numpy as np
with h5py.File(sys.argv[1], "r+") as f:
    v = f["particles/velocity"][...]
    v[3, 0] = np.nan
    f["particles/velocity"][...] = v
PY
cp "$work/damaged/checkpoint.h5" "$work/damaged.h5"
expect_error resume-damaged "cannot resume from the checkpoint in .*damaged: the checkpoint's particle [0-9]+ has a non-finite" -- \
  dem "$study" --quiet --out "$work/damaged" --resume
cmp -s "$work/damaged/checkpoint.h5" "$work/damaged.h5" || fail "resume-damaged: the checkpoint was changed"

# A study the machine cannot hold is refused up front, with its estimate.
sed -e 's/^count = 200/packing = 0.5/' -e 's/^radius_min = 0.004/radius_min = 1.0e-5/' \
    -e 's/^radius_max = 0.005/radius_max = 1.0e-5/' -e 's/fixed_cycles = 500/fixed_cycles = 0/' "$study" >"$work/huge.toml"
free_bytes=$(df --output=avail -B1 "$work" | tail -1)
if [ "$free_bytes" -lt 700000000000 ]; then  # the 40 million particles' frames need ~717 GiB
  expect_error too-much-disk "would write about [0-9.]+ GiB .* frames" -- dem "$work/huge.toml" --out "$work/huge"
  [ ! -e "$work/huge" ] || fail "too-much-disk: the output folder was created"
fi
sed -e 's/^radius_min = 1.0e-5/radius_min = 7.0e-6/' -e 's/^radius_max = 1.0e-5/radius_max = 7.0e-6/' \
    "$work/huge.toml" >"$work/huger.toml"
available_kib=$(awk '/MemAvailable/ {print $2}' /proc/meminfo)
if [ "$available_kib" -lt 30000000 ]; then  # 82 million particles need ~30 GiB
  expect_error too-much-memory "needs about [0-9.]+ GiB of memory for [0-9]+ particles" -- dem "$work/huger.toml" --out "$work/huger"
fi

finish dem-command
