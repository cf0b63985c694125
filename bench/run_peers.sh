#!/usr/bin/env bash
# Whole-run benchmark: DieFill (bench_peer_case, 1 thread) against LAMMPS and
# LIGGGHTS on the peers' own cases (/work/shared/peers), same data files,
# contact parameters, time step, skin and step count.
#
#   bench/run_peers.sh [options] [TSV]
#     TSV             where to write the table (default: bench/results-latest.tsv)
#     -r, --reps N    repetitions of every run (default 1)
#     --np2           also run the peers on 2 MPI ranks (mpirun -np 2 --oversubscribe)
#     --cases "A B"   cases (default "model1_2d model2_2d")
#     --codes "A B"   codes (default "lammps liggghts diefill")
#     --steps N       override every case's step count (smoke tests; default: the peers')
#     --keep          keep the work folder (always kept when a run fails)
#
# Runs from any folder. Needs lmp, liggghts, mpirun (--np2), python3 and a
# built DieFill (cmake --build build: ../build/bench/bench_peer_case from here,
# or set DIEFILL_PEER_CASE). Timing = each code's own loop time ("Loop time of
# T on P procs for S steps with N atoms"); particle-steps/s = N*S/T. For
# model1_2d the settled packing fraction of every run's final state is
# computed with the peers' analyze.py. Exits non-zero if any run fails.
set -uo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
peers_src=${DIEFILL_PEERS:-/work/shared/peers}
ours=${DIEFILL_PEER_CASE:-$here/../build/bench/bench_peer_case}
reps=1 np2=0 keep=0 steps=""
cases="model1_2d model2_2d"
codes="lammps liggghts diefill"
tsv=""

usage() { sed -n '2,20p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit "${1:-1}"; }
while [ $# -gt 0 ]; do
  case "$1" in
    -r|--reps) reps=${2:?}; shift 2 ;;
    --np2) np2=1; shift ;;
    --cases) cases=${2:?}; shift 2 ;;
    --codes) codes=${2:?}; shift 2 ;;
    --steps) steps=${2:?}; shift 2 ;;
    --keep) keep=1; shift ;;
    -h|--help) usage 0 ;;
    -*) echo "unknown option $1" >&2; usage 1 ;;
    *) tsv=$1; shift ;;
  esac
done
[ -n "$tsv" ] || tsv=$here/results-latest.tsv
case "$tsv" in /*) ;; *) tsv=$PWD/$tsv ;; esac
[[ $reps =~ ^[1-9][0-9]*$ ]] || { echo "--reps wants a positive integer" >&2; exit 1; }
[ -z "$steps" ] || [[ $steps =~ ^[1-9][0-9]*$ ]] || { echo "--steps wants a positive integer" >&2; exit 1; }

for code in $codes; do
  case $code in
    lammps) command -v lmp >/dev/null || { echo "lmp not found (apt-get install lammps)" >&2; exit 1; } ;;
    liggghts) command -v liggghts >/dev/null || { echo "liggghts not found (apt-get install liggghts)" >&2; exit 1; } ;;
    diefill) [ -x "$ours" ] || { echo "$ours not found: build first (cmake --build build)" >&2; exit 1; }
             ours=$(cd "$(dirname "$ours")" && pwd)/$(basename "$ours") ;;
    *) echo "unknown code $code" >&2; exit 1 ;;
  esac
done
[ $np2 = 0 ] || command -v mpirun >/dev/null || { echo "mpirun not found" >&2; exit 1; }
[ -d "$peers_src" ] || { echo "no peers folder $peers_src" >&2; exit 1; }

work=$(mktemp -d "${TMPDIR:-/tmp}/diefill-peers.XXXXXX")
cp -r "$peers_src" "$work/" || exit 1
cd "$work/peers" || exit 1
mkdir -p logs
python3 gen_data.py > logs/gen_data.log 2>&1 || { echo "gen_data.py failed (see $work/peers/logs/gen_data.log)" >&2; exit 1; }

export OMP_NUM_THREADS=1
MPI=(mpirun -np 2 --allow-run-as-root --oversubscribe)
cores=$(getconf _NPROCESSORS_ONLN)
cpu=$(grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //')
echo "machine: $cores cores, $cpu; load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "work folder: $work/peers"

raw=logs/raw.tsv
printf "code\tcase\tranks\trep\tN\tsteps\tloop_s\tphi_bulk\tphi_core\n" > $raw
failed=0
run_one() {  # code case ranks rep
  local code=$1 case=$2 np=$3 rep=$4 log cmd dump=""
  log=logs/${code}_${case}_np${np}_r${rep}.log
  case $code in
    lammps|liggghts)
      local exe=lmp; [ "$code" = liggghts ] && exe=liggghts
      cmd=("$exe" -in "$code/in.$case" -log "$log")
      [ -z "$steps" ] || cmd+=(-var nsteps "$steps")
      [ "$np" = 1 ] || cmd=("${MPI[@]}" "${cmd[@]}")
      [ "$case" = model1_2d ] && dump=final_model1_$code.dump
      rm -f "$dump"
      "${cmd[@]}" > "$log.screen" 2>&1
      ;;
    diefill)
      cmd=("$ours" "$case" "data/$case.data")
      [ -z "$steps" ] || cmd+=(--steps "$steps")
      [ "$case" = model1_2d ] && { dump=final_model1_diefill.dump; cmd+=(--dump "$dump"); }
      rm -f "$dump"
      "${cmd[@]}" > "$log" 2>&1
      ;;
  esac
  local rc=$?
  # "Loop time of T on P procs for S steps with N atoms"
  local line
  line=$(grep '^Loop time of' "$log" 2>/dev/null | tail -1)
  if [ $rc != 0 ] || [ -z "$line" ]; then
    echo "FAILED: $code $case np$np rep$rep (exit $rc); log: $work/peers/$log" >&2
    tail -5 "$log" "$log.screen" 2>/dev/null >&2
    failed=1
    return
  fi
  local t s n pb=NA pc=NA
  read -r t s n <<< "$(echo "$line" | awk '{print $4, $9, $12}')"
  if [ -n "$dump" ] && [ -f "$dump" ]; then
    local a
    a=$(python3 analyze.py "$dump" 2>&1)
    pb=$(echo "$a" | sed -n 's/.*phi_bulk=\([0-9.]*\).*/\1/p')
    pc=$(echo "$a" | sed -n 's/.*phi_core=\([0-9.]*\).*/\1/p')
    [ -n "$pb" ] || pb=NA
    [ -n "$pc" ] || pc=NA
  fi
  printf "%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n" "$code" "$case" "$np" "$rep" "$n" "$s" "$t" "$pb" "$pc" >> $raw
  printf "  %-8s %-9s np%s rep%s: N=%s steps=%s loop %.3f s  phi_bulk %s phi_core %s\n" \
    "$code" "$case" "$np" "$rep" "$n" "$s" "$t" "$pb" "$pc"
}

for rep in $(seq 1 "$reps"); do
  for case in $cases; do
    for code in $codes; do
      run_one "$code" "$case" 1 "$rep"
      if [ $np2 = 1 ] && [ "$code" != diefill ]; then run_one "$code" "$case" 2 "$rep"; fi
    done
  done
done
echo "load average at end: $(cut -d' ' -f1-3 /proc/loadavg)"

# The table: one row per run, with DieFill's (mean over reps) particle-steps/s
# divided by the row's (ours_ratio > 1: DieFill faster).
python3 - "$raw" "$tsv" <<'EOF'
import sys, collections
rows = [l.rstrip('\n').split('\t') for l in open(sys.argv[1])][1:]
ours = collections.defaultdict(list)
for code, case, np, rep, n, s, t, pb, pc in rows:
    if code == 'diefill':
        ours[case].append(float(n) * float(s) / float(t))
out = ["code\tcase\tranks\trep\tN\tsteps\tloop_s\tparticle_steps_per_s\tours_ratio\tphi_bulk\tphi_core"]
print(f"\n{'code':9} {'case':10} {'ranks':>5} {'rep':>3} {'N':>6} {'steps':>7} {'loop s':>8} {'p-steps/s':>10} "
      f"{'ours/this':>9} {'phi_bulk':>8} {'phi_core':>8}")
for code, case, np, rep, n, s, t, pb, pc in rows:
    rate = float(n) * float(s) / float(t)
    ratio = (sum(ours[case]) / len(ours[case]) / rate) if ours[case] else float('nan')
    out.append(f"{code}\t{case}\t{np}\t{rep}\t{n}\t{s}\t{float(t):.4f}\t{rate:.4e}\t{ratio:.3f}\t{pb}\t{pc}")
    print(f"{code:9} {case:10} {np:>5} {rep:>3} {n:>6} {s:>7} {float(t):8.3f} {rate:10.3e} {ratio:9.2f} {pb:>8} {pc:>8}")
open(sys.argv[2], 'w').write('\n'.join(out) + '\n')
EOF
[ $? = 0 ] || failed=1
echo "table: $tsv"

if [ $failed = 1 ]; then
  echo "some runs failed; work folder kept: $work" >&2
  exit 1
fi
if [ $keep = 1 ]; then echo "work folder kept: $work"; else rm -rf "$work"; fi
