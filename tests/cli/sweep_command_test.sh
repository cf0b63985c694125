#!/usr/bin/env bash
# Shows that `diefill sweep` runs a 2 x 2 DEM-only sweep of the CI study with one
# sweep.csv row per point and a plot; that a rerun skips every finished point
# (nothing rewritten) and a changed study reruns them all; that a point killed
# midway is run again (resumed from its checkpoint) while a finished one is not;
# that a point failing at run time is reported, fails the sweep and is retried
# next time; and that a metric named fill_ratio in any metrics file of a point
# becomes the sweep's fill_ratio column.
set -u
diefill=$1
source_dir=$2
. "$source_dir/tests/lib/cli_test_lib.sh"
study="$source_dir/studies/ci-small.toml"
short=(--dem-only --set dem.end.time=0.02 --set powder.friction=0.1,0.3 --set dem.seed=1,2)

# --- a 2 x 2 sweep, two at a time -------------------------------------------------
"$diefill" sweep "$study" "${short[@]}" --jobs 2 --out "$work/s" >"$work/run1" 2>&1 || fail "sweep failed: $(cat "$work/run1")"
csv="$work/s/sweep.csv"
[ "$(wc -l <"$csv")" = 5 ] || fail "sweep.csv has $(wc -l <"$csv") lines, not a header and 4 rows: $(cat "$csv")"
header=$(head -n 1 "$csv")
for column in point dem.end.time powder.friction dem.seed status dem.cycles dem.solid_fraction_mean; do
  echo "$header" | tr ',' '\n' | grep -qx "$column" || fail "sweep.csv has no column $column: $header"
done
[ "$(cut -d, -f1,3,4,5 "$csv" | tail -n +2 | tr '\n' ' ')" = "p000,0.1,1,done p001,0.1,2,done p002,0.3,1,done p003,0.3,2,done " ] ||
  fail "points, values or status wrong: $(cut -d, -f1-5 "$csv")"
# Every point ran its own study: 200 cycles of 1e-4 s each.
[ "$(awk -F, -v c="$(echo "$header" | tr ',' '\n' | grep -nx dem.cycles | cut -d: -f1)" 'NR > 1 {print $c}' "$csv" | sort -u)" = 200 ] ||
  fail "dem.cycles is not 200 on every row: $(cat "$csv")"
[ "$(tail -n +2 "$work/s/points.csv" | wc -l)" = 4 ] || fail "points.csv lacks a row per point: $(cat "$work/s/points.csv")"
grep -q "seed = 2" "$work/s/p003/study.toml" || fail "p003 did not run with dem.seed=2"
grep -q '"powder.friction": "0.3"' "$work/s/p003/done.json" || fail "p003's done marker lacks its overrides"
[ -f "$work/s/plots/sweep_dem_solid_fraction_mean.png" ] || fail "no plot: $(ls "$work/s/plots" 2>&1)"
grep -q '"metric": "dem.solid_fraction_mean"' "$work/s/sweep.json" || fail "sweep.json does not name the plotted metric"
grep -q "4 ran, 0 finished earlier" "$work/run1" || fail "first run's summary: $(tail -n 2 "$work/run1")"

# --- a rerun skips every finished point --------------------------------------------
stamps() { stat -c '%n %y' "$work"/s/p00*/done.json "$work"/s/p00*/log.txt "$work"/s/p00*/dem/summary.json; }
stamps >"$work/before"
"$diefill" sweep "$study" "${short[@]}" --jobs 2 --out "$work/s" >"$work/run2" 2>&1 || fail "rerun failed: $(cat "$work/run2")"
[ "$(grep -c 'finished earlier, skipped' "$work/run2")" = 4 ] || fail "rerun did not skip all 4 points: $(cat "$work/run2")"
grep -q "0 ran, 4 finished earlier" "$work/run2" || fail "rerun's summary: $(tail -n 2 "$work/run2")"
stamps | diff "$work/before" - >/dev/null || fail "rerun rewrote a finished point's files"
[ "$(wc -l <"$csv")" = 5 ] || fail "rerun's sweep.csv has $(wc -l <"$csv") lines"

# A changed study (another end time) reuses no result of the old one.
"$diefill" sweep "$study" "${short[@]/dem.end.time=0.02/dem.end.time=0.01}" --collect-only --out "$work/s" >"$work/run3" 2>&1 ||
  fail "collect-only failed: $(cat "$work/run3")"
[ "$(grep -c ',stale' "$csv")" = 4 ] || fail "results of another study version are not marked stale: $(cut -d, -f1-5 "$csv")"
"$diefill" sweep "$study" "${short[@]/dem.end.time=0.02/dem.end.time=0.01}" --jobs 2 --out "$work/s" >"$work/run4" 2>&1 ||
  fail "changed sweep failed: $(cat "$work/run4")"
grep -q "4 ran, 0 finished earlier" "$work/run4" || fail "a changed study did not rerun every point: $(cat "$work/run4")"
grep -q "another version of the study" "$work/run4" || fail "no reason given for the rerun: $(cat "$work/run4")"

# --- a point killed midway is run again, a finished one is not ----------------------
long=(--dem-only --set dem.end.equilibrium=false --set dem.end.time=1.5 --set powder.friction=0.1,0.3 --no-plot --out "$work/k")
setsid "$diefill" sweep "$study" "${long[@]}" >"$work/kill1" 2>&1 &
sweep_pid=$!
for _ in $(seq 300); do [ -f "$work/k/p000/dem/checkpoint.h5" ] && break; sleep 0.05; done
kill -KILL -- "-$sweep_pid"  # the sweep and its running point, as a lost node would
wait "$sweep_pid" 2>/dev/null
[ -f "$work/k/p000/dem/checkpoint.h5" ] || fail "p000 wrote no checkpoint before the kill"
[ ! -f "$work/k/p000/done.json" ] || fail "the killed point has a done marker (killed too late? $(cat "$work/kill1"))"
"$diefill" sweep "$study" "${long[@]}" >"$work/kill2" 2>&1 || fail "sweep after the kill failed: $(cat "$work/kill2")"
grep -q "p000 .*running again (its earlier run did not finish)" "$work/kill2" || fail "killed point not rerun: $(cat "$work/kill2")"
grep -q "resumed: .*--resume" "$work/k/p000/log.txt" || fail "killed point did not resume from its checkpoint: $(cat "$work/k/p000/log.txt")"
grep -q '"time": 1.5' "$work/k/p000/dem/summary.json" || fail "resumed point did not reach t = 1.5 s: $(cat "$work/k/p000/dem/summary.json")"
[ "$(grep -c ',done' "$work/k/sweep.csv")" = 2 ] || fail "after the rerun not both points are done: $(cat "$work/k/sweep.csv")"
stat -c '%y' "$work/k/p001/done.json" >"$work/k-before"
"$diefill" sweep "$study" "${long[@]}" >"$work/kill3" 2>&1 || fail "third sweep failed"
[ "$(grep -c 'finished earlier, skipped' "$work/kill3")" = 2 ] || fail "finished points rerun: $(cat "$work/kill3")"
stat -c '%y' "$work/k/p001/done.json" | diff "$work/k-before" - >/dev/null || fail "p001 ran again"

# --- a point that fails at run time --------------------------------------------------
# A fixed step of 1 ms over the first 800 cycles exceeds the critical step of the contacts
# the particles land in: that point's DEM stops. The open edges, an array with a comma, are
# one value (commas inside brackets do not split): the left wall open, particles leave.
bad=(--dem-only --set dem.end.time=0.3 --set dem.time_step.fixed_cycles=800 --set 'dem.time_step.fixed=1e-4,1e-3'
  --set 'die.open_edges=[9, 10]' --no-plot --out "$work/f")
if "$diefill" sweep "$study" "${bad[@]}" >"$work/fail1" 2>"$work/fail1.err"; then fail "a sweep with a failing point exited 0"; fi
grep -q "1 of 2 points failed (p001)" "$work/fail1.err" || fail "failure not reported: $(cat "$work/fail1" "$work/fail1.err")"
grep -q "p001 dem.time_step.fixed=1e-3: FAILED (exit 1).*exceeds the critical step" "$work/fail1" ||
  fail "the point's own message is not shown: $(cat "$work/fail1")"
grep -q '^p000,0.3,800,1e-4,"\[9, 10\]",done,' "$work/f/sweep.csv" && grep -q '^p001,0.3,800,1e-3,"\[9, 10\]",failed,' "$work/f/sweep.csv" ||
  fail "rows of a failed sweep: $(cat "$work/f/sweep.csv")"
"$diefill" sweep "$study" "${bad[@]}" >"$work/fail2" 2>&1
grep -q "p001 .*running again (it failed earlier)" "$work/fail2" || fail "failed point not retried: $(cat "$work/fail2")"
grep -q "p000 .*finished earlier, skipped" "$work/fail2" || fail "finished point not skipped: $(cat "$work/fail2")"

# --- fill_ratio from any metrics file ------------------------------------------------
for p in 0 1 2 3; do echo "{\"fill\": {\"fill_ratio\": 0.$((p + 5))}}" >"$work/s/p00$p/dem/shoe_metrics.json"; done
"$diefill" sweep "$study" "${short[@]/dem.end.time=0.02/dem.end.time=0.01}" --collect-only --out "$work/s" >"$work/collect" 2>&1 ||
  fail "collect-only failed: $(cat "$work/collect")"
[ "$(head -n 1 "$csv" | cut -d, -f6)" = fill_ratio ] || fail "no fill_ratio column after the keys and status: $(head -n 1 "$csv")"
[ "$(cut -d, -f6 "$csv" | tail -n +2 | tr '\n' ' ')" = "0.5 0.6 0.7 0.8 " ] || fail "fill_ratio values: $(cut -d, -f1-6 "$csv")"
head -n 1 "$csv" | tr ',' '\n' | grep -qx "dem.shoe_metrics.fill.fill_ratio" || fail "the metrics file's own column is missing"
[ -f "$work/s/plots/sweep_fill_ratio.png" ] || fail "the plot is not of fill_ratio by default: $(ls "$work/s/plots")"

finish sweep-command
