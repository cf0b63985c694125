#!/usr/bin/env bash
# Whole-run benchmark of one study: the decks `diefill export` writes for LAMMPS
# and LIGGGHTS, run on 1 and 2 MPI ranks, against `diefill dem` on 1 and 2
# threads, same study, same --set overrides.
#
#   bench/run_engines.sh [options] [TSV]
#     TSV               where to write the table (default: bench/engines-latest.tsv)
#     --study FILE      the study (default: studies/thesis-model1.toml)
#     --set KEY=V       override a key of the study, for the export and for DieFill
#                       alike (repeatable), e.g. --set dem.end.time=1.0 to shorten
#                       every run to the same simulated time
#     -r, --reps N      repetitions of every run (default 1)
#     --ranks "1 2"     core counts: the engines' MPI ranks and DieFill's threads
#                       (default "1 2")
#     --codes "A B"     codes (default "lammps liggghts diefill")
#     --passive         DieFill's threads wait passively at barriers
#                       (OMP_WAIT_POLICY=passive, see run_peers.sh)
#     --keep            keep the work folder (always kept when a run fails)
#
# Runs from any folder. Needs lmp, liggghts, mpirun (ranks > 1; MPIRUN_FLAGS
# defaults to --oversubscribe) and a built DieFill (../build/cli/diefill from
# here, or set DIEFILL). The decks are exported once per engine into a work
# folder and run with their own run.sh.
#
# The codes do not run the same number of steps. The decks take a fixed step
# (DieFill's safety factor on the stiffest contact of the lightest particle) to
# dem.end.time; DieFill adapts its step to the contacts present and stops at
# equilibrium, often well before dem.end.time. So the table has both:
#   - throughput: particle-steps/s (engines: N*S/T from "Loop time of T on P
#     procs for S steps with N atoms"; DieFill: its summary.json's own rate,
#     particles summed over its cycles / wall seconds);
#   - time to the end: the engines' loop time and DieFill's wall_seconds_total,
#     the process's whole wall time for every code (start-up, output included),
#     the simulated seconds and the steps, and why each run ended.
# Exits non-zero if any run fails.
set -uo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
diefill=${DIEFILL:-$here/../build/cli/diefill}
study=$here/../studies/thesis-model1.toml
reps=1 keep=0
ranks="1 2"
codes="lammps liggghts diefill"
sets=()
tsv=""

usage() { sed -n '2,35p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit "${1:-1}"; }
while [ $# -gt 0 ]; do
  case "$1" in
    --study) study=${2:?}; shift 2 ;;
    --set) sets+=(--set "${2:?}"); shift 2 ;;
    -r|--reps) reps=${2:?}; shift 2 ;;
    --ranks) ranks=${2:?}; shift 2 ;;
    --codes) codes=${2:?}; shift 2 ;;
    --passive) export OMP_WAIT_POLICY=passive; shift ;;
    --keep) keep=1; shift ;;
    -h|--help) usage 0 ;;
    -*) echo "unknown option $1" >&2; usage 1 ;;
    *) tsv=$1; shift ;;
  esac
done
[ -n "$tsv" ] || tsv=$here/engines-latest.tsv
case "$tsv" in /*) ;; *) tsv=$PWD/$tsv ;; esac
[[ $reps =~ ^[1-9][0-9]*$ ]] || { echo "--reps wants a positive integer" >&2; exit 1; }
for n in $ranks; do [[ $n =~ ^[1-9][0-9]*$ ]] || { echo "--ranks wants positive integers" >&2; exit 1; }; done
[ -f "$study" ] || { echo "no study file $study" >&2; exit 1; }
study=$(cd "$(dirname "$study")" && pwd)/$(basename "$study")
[ -x "$diefill" ] || { echo "$diefill not found: build first (cmake --build build)" >&2; exit 1; }
diefill=$(cd "$(dirname "$diefill")" && pwd)/$(basename "$diefill")
for code in $codes; do
  case $code in
    lammps) command -v lmp >/dev/null || { echo "lmp not found (apt-get install lammps)" >&2; exit 1; } ;;
    liggghts) command -v liggghts >/dev/null || { echo "liggghts not found (apt-get install liggghts)" >&2; exit 1; } ;;
    diefill) ;;
    *) echo "unknown code $code" >&2; exit 1 ;;
  esac
done
for n in $ranks; do
  [ "$n" = 1 ] || command -v mpirun >/dev/null || { echo "mpirun not found" >&2; exit 1; }
done

work=$(mktemp -d "${TMPDIR:-/tmp}/diefill-engines.XXXXXX")
mkdir -p "$work/logs"
export MPIRUN_FLAGS=${MPIRUN_FLAGS:---oversubscribe}

# The decks, once per engine.
for code in $codes; do
  [ "$code" = diefill ] && continue
  "$diefill" export "$study" --to "$code" --out "$work/$code" --force "${sets[@]}" > "$work/logs/export_$code.log" 2>&1 ||
    { echo "export to $code failed (see $work/logs/export_$code.log)" >&2; exit 1; }
  head -1 "$work/logs/export_$code.log"
done

cores=$(getconf _NPROCESSORS_ONLN)
cpu=$(grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //')
echo "study: $study ${sets[*]}"
echo "machine: $cores cores, $cpu; load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "work folder: $work"

raw=$work/logs/raw.tsv
printf "code\tcores\trep\tparticles\tparticles_end\tsteps\tsim_s\tloop_s\tprocess_s\tparticle_steps_per_s\tend\tload\n" > "$raw"
failed=0
now() { date +%s.%N; }
run_one() {  # code cores rep
  local code=$1 np=$2 rep=$3 load t0 t1 rc log
  load=$(cut -d' ' -f1 /proc/loadavg)
  log=$work/logs/${code}_c${np}_r${rep}.log
  case $code in
    lammps|liggghts)
      local dir=$work/$code
      rm -rf "$dir/dump" "$dir/log.$code"
      t0=$(now)
      OMP_NUM_THREADS=1 "$dir/run.sh" "$np" > "$log" 2>&1
      rc=$?
      t1=$(now)
      [ ! -f "$dir/log.$code" ] || cp "$dir/log.$code" "$log.$code"
      local line
      line=$(grep '^Loop time of' "$dir/log.$code" 2>/dev/null | tail -1)
      if [ $rc != 0 ] || [ -z "$line" ]; then
        echo "FAILED: $code $np rank(s) rep$rep (exit $rc); log: $log" >&2
        tail -5 "$log" >&2
        failed=1
        return
      fi
      local t s n
      read -r t s n <<< "$(echo "$line" | awk '{print $4, $9, $12}')"
      python3 - "$dir/diefill-export.json" "$code" "$np" "$rep" "$n" "$s" "$t" "$t0" "$t1" "$load" >> "$raw" <<'EOF'
import json, sys
j = json.load(open(sys.argv[1]))
code, np, rep, n, s, t, t0, t1, load = sys.argv[2:]
sim = int(s) * j["time_step"]
end = "end time (fixed step)" if int(s) == j["steps"] else f"stopped at step {s} of {j['steps']}"
print("\t".join([code, np, rep, str(j["particles"]), n, s, f"{sim:.4f}", t, f"{float(t1) - float(t0):.3f}",
                 f"{int(n) * int(s) / float(t):.4e}", end, load]))
EOF
      ;;
    diefill)
      local out=$work/diefill_c${np}_r${rep}
      t0=$(now)
      "$diefill" dem "$study" --out "$out" --threads "$np" --quiet "${sets[@]}" > "$log" 2>&1
      rc=$?
      t1=$(now)
      if [ $rc != 0 ] || [ ! -f "$out/summary.json" ]; then
        echo "FAILED: diefill $np thread(s) rep$rep (exit $rc); log: $log" >&2
        tail -5 "$log" >&2
        failed=1
        return
      fi
      cp "$out/summary.json" "$log.summary.json"
      python3 - "$out/summary.json" "$np" "$rep" "$t0" "$t1" "$load" >> "$raw" <<'EOF'
import json, sys
j = json.load(open(sys.argv[1]))
np, rep, t0, t1, load = sys.argv[2:]
n0 = j["particles"] + j["particles_departed"]
print("\t".join(["diefill", np, rep, str(n0), str(j["particles"]), str(j["cycles"]), f"{j['time']:.4f}",
                 f"{j['wall_seconds_total']:.4f}", f"{float(t1) - float(t0):.3f}",
                 f"{j['particle_steps_per_second']:.4e}", j["end_reason"], load]))
EOF
      rm -rf "$out"
      ;;
  esac
  tail -1 "$raw" | awk -F'\t' '{printf "  %-8s %s core(s) rep%s: N=%s steps=%s sim %s s, loop %.3f s (process %s s), %s particle-steps/s, %s (load %s)\n", $1, $2, $3, $5, $6, $7, $8, $9, $10, $11, $12}'
}

for rep in $(seq 1 "$reps"); do
  for np in $ranks; do
    for code in $codes; do run_one "$code" "$np" "$rep"; done
  done
done
echo "load average at end: $(cut -d' ' -f1-3 /proc/loadavg)"
cp "$raw" "$tsv" || failed=1

# Per code and core count: the means; DieFill's ratios to each engine.
python3 - "$raw" <<'EOF'
import sys, collections
rows = [l.rstrip('\n').split('\t') for l in open(sys.argv[1])]
head, rows = rows[0], rows[1:]
col = {k: i for i, k in enumerate(head)}
g = collections.defaultdict(list)
for r in rows:
    g[(r[col['code']], int(r[col['cores']]))].append(r)
mean = lambda v: sum(v) / len(v)
def m(code, cores, key):
    v = g.get((code, cores))
    return mean([float(r[col[key]]) for r in v]) if v else None
print(f"\n{'code':9} {'cores':>5} {'runs':>4} {'steps':>8} {'sim s':>7} {'loop s':>8} {'process s':>9} {'p-steps/s':>10}  end")
for (code, cores) in sorted(g, key=lambda k: (k[1], k[0])):
    v = g[(code, cores)]
    print(f"{code:9} {cores:>5} {len(v):>4} {m(code, cores, 'steps'):8.0f} {m(code, cores, 'sim_s'):7.3f} "
          f"{m(code, cores, 'loop_s'):8.3f} {m(code, cores, 'process_s'):9.3f} {m(code, cores, 'particle_steps_per_s'):10.3e}  "
          f"{', '.join(sorted({r[col['end']] for r in v}))}")
print("\nDieFill against each engine, per core count (means):"
      "\n  throughput = DieFill's particle-steps/s / the engine's;"
      "\n  time to end = the engine's loop s / DieFill's wall s (over each code's own simulated time and steps)")
for cores in sorted({k[1] for k in g}):
    d = m('diefill', cores, 'particle_steps_per_s')
    for code, name in (('lammps', 'LAMMPS'), ('liggghts', 'LIGGGHTS')):
        e = m(code, cores, 'particle_steps_per_s')
        if d is None or e is None:
            continue
        print(f"  {cores} core(s): DieFill/{name:8} throughput {d / e:5.2f}x, time to end {m(code, cores, 'loop_s') / m('diefill', cores, 'loop_s'):5.2f}x"
              f" (sim {m(code, cores, 'sim_s'):.3f} s vs {m('diefill', cores, 'sim_s'):.3f} s, steps {m(code, cores, 'steps'):.0f} vs {m('diefill', cores, 'steps'):.0f})")
for code in sorted({k[0] for k in g}):
    one = m(code, 1, 'particle_steps_per_s')
    for cores in sorted({k[1] for k in g if k[0] == code and k[1] > 1}):
        if one:
            sp = m(code, cores, 'particle_steps_per_s') / one
            print(f"  {code} on {cores} cores: speed-up {sp:.2f} over 1 ({100 * sp / cores:.0f} % efficiency)")
EOF
[ $? = 0 ] || failed=1
echo "table: $tsv"

if [ $failed = 1 ]; then
  echo "some runs failed; work folder kept: $work" >&2
  exit 1
fi
if [ $keep = 1 ]; then echo "work folder kept: $work"; else rm -rf "$work"; fi
