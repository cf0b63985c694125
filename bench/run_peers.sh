#!/usr/bin/env bash
# Whole-run benchmark: DieFill (bench_peer_case) against LAMMPS and LIGGGHTS on
# the peers' own cases (bench/peers) and their dense variants
# (bench/peers-dense), same data files, contact parameters, time step, skin
# and step count, on 1 and 2 cores (DieFill threads, the peers' MPI ranks).
#
#   bench/run_peers.sh [options] [TSV]
#     TSV               where to write the table (default: bench/results-latest.tsv)
#     -r, --reps N      repetitions of every run (default 1)
#     --np2             also run the peers on 2 MPI ranks (mpirun -np 2 --oversubscribe)
#     --threads "1 2"   DieFill's thread counts (default "1"; "1 2" pairs with --np2)
#     --cases "A B"     cases (default "model2_2d bed3d model2_dense bed3d_dense";
#                       also model1_2d)
#     --codes "A B"     codes (default "lammps liggghts diefill")
#     --steps N         override every case's step count (default: each case's own,
#                       model1 150000, model2 30000, bed3d 8000, model2_dense 10000,
#                       bed3d_dense 2000)
#     --dense-cache DIR settled beds: take data/<case>.data from DIR if there, else
#                       settle them (DieFill, bench_peer_case --settle, minutes) and
#                       save them there
#     --passive         DieFill's threads wait passively at barriers
#                       (OMP_WAIT_POLICY=passive: far better when other work holds
#                       the cores, a little slower on idle ones)
#     --keep            keep the work folder (always kept when a run fails)
#
# Runs from any folder. Needs lmp, liggghts, mpirun (--np2), python3 and a
# built DieFill (../build/bench/bench_peer_case from here, or set
# DIEFILL_PEER_CASE). Timing = each code's own loop time ("Loop time of T on P
# procs for S steps with N atoms"); particle-steps/s = N*S/T. For model1_2d the
# settled packing of every run is computed with the peers' analyze.py; for
# every case the final kinetic energy, mean coordination (2 x touching pairs /
# N) and centre-of-mass height of each code are tabulated, and for the dense
# cases checked against DieFill's (same problem: coordination within 10 %,
# centre of mass within 0.5 %). Exits non-zero if any run fails.
set -uo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
peers_src=${DIEFILL_PEERS:-$here/peers}
ours=${DIEFILL_PEER_CASE:-$here/../build/bench/bench_peer_case}
reps=1 np2=0 keep=0 steps="" dense_cache=""
threads="1"
cases="model2_2d bed3d model2_dense bed3d_dense"
codes="lammps liggghts diefill"
tsv=""

usage() { sed -n '2,34p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit "${1:-1}"; }
while [ $# -gt 0 ]; do
  case "$1" in
    -r|--reps) reps=${2:?}; shift 2 ;;
    --np2) np2=1; shift ;;
    --threads) threads=${2:?}; shift 2 ;;
    --cases) cases=${2:?}; shift 2 ;;
    --codes) codes=${2:?}; shift 2 ;;
    --steps) steps=${2:?}; shift 2 ;;
    --dense-cache) dense_cache=${2:?}; shift 2 ;;
    --keep) keep=1; shift ;;
    --passive) export OMP_WAIT_POLICY=passive; shift ;;
    -h|--help) usage 0 ;;
    -*) echo "unknown option $1" >&2; usage 1 ;;
    *) tsv=$1; shift ;;
  esac
done
[ -n "$tsv" ] || tsv=$here/results-latest.tsv
case "$tsv" in /*) ;; *) tsv=$PWD/$tsv ;; esac
[[ $reps =~ ^[1-9][0-9]*$ ]] || { echo "--reps wants a positive integer" >&2; exit 1; }
[ -z "$steps" ] || [[ $steps =~ ^[1-9][0-9]*$ ]] || { echo "--steps wants a positive integer" >&2; exit 1; }
for t in $threads; do [[ $t =~ ^[1-9][0-9]*$ ]] || { echo "--threads wants positive integers" >&2; exit 1; }; done
for case in $cases; do
  case $case in model1_2d|model2_2d|bed3d|model2_dense|bed3d_dense) ;; *) echo "unknown case $case" >&2; exit 1 ;; esac
done

for code in $codes; do
  case $code in
    lammps) command -v lmp >/dev/null || { echo "lmp not found (apt-get install lammps)" >&2; exit 1; } ;;
    liggghts) command -v liggghts >/dev/null || { echo "liggghts not found (apt-get install liggghts)" >&2; exit 1; } ;;
    diefill) ;;
    *) echo "unknown code $code" >&2; exit 1 ;;
  esac
done
# DieFill is needed for its runs and to settle the dense beds.
[ -x "$ours" ] || { echo "$ours not found: build first (cmake --build build --target bench_peer_case)" >&2; exit 1; }
ours=$(cd "$(dirname "$ours")" && pwd)/$(basename "$ours")
[ $np2 = 0 ] || command -v mpirun >/dev/null || { echo "mpirun not found" >&2; exit 1; }
[ -d "$peers_src" ] || { echo "no peers folder $peers_src" >&2; exit 1; }
[ -z "$dense_cache" ] || { mkdir -p "$dense_cache" && dense_cache=$(cd "$dense_cache" && pwd); } || exit 1

work=$(mktemp -d "${TMPDIR:-/tmp}/diefill-peers.XXXXXX")
cp -r "$peers_src" "$work/" || exit 1
chmod -R u+w "$work/peers"
cp "$here"/peers-dense/lammps/in.* "$work/peers/lammps/" && cp "$here"/peers-dense/liggghts/in.* "$work/peers/liggghts/" || exit 1
cd "$work/peers" || exit 1
mkdir -p logs
python3 gen_data.py > logs/gen_data.log 2>&1 || { echo "gen_data.py failed (see $work/peers/logs/gen_data.log)" >&2; exit 1; }

# The settled beds: DieFill settles the base case's particles (same for every code).
for case in $cases; do
  case $case in *_dense) ;; *) continue ;; esac
  base=${case%_dense}; [ "$base" = model2 ] && base=model2_2d
  if [ -n "$dense_cache" ] && [ -f "$dense_cache/$case.data" ]; then
    cp "$dense_cache/$case.data" data/ || exit 1
    echo "settled bed data/$case.data from $dense_cache"
    continue
  fi
  echo "settling data/$case.data (bench_peer_case $base --settle) ..."
  "$ours" "$base" "data/$base.data" --settle "data/$case.data" > "logs/settle_$case.log" 2>&1 ||
    { echo "settling $case failed (see $work/peers/logs/settle_$case.log)" >&2; exit 1; }
  grep -E "mean coordination|com y|kinetic" "logs/settle_$case.log" | sed 's/^/  /'
  [ -z "$dense_cache" ] || cp "data/$case.data" "$dense_cache/"
done

export OMP_NUM_THREADS=1
MPI=(mpirun -np 2 --allow-run-as-root --oversubscribe)
cores=$(getconf _NPROCESSORS_ONLN)
cpu=$(grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //')
echo "machine: $cores cores, $cpu; load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "work folder: $work/peers"

raw=logs/raw.tsv
printf "code\tcase\tcores\trep\tN\tsteps\tloop_s\tphi_bulk\tphi_core\tke\tcoordination\tcom_y\tload\n" > $raw
failed=0
run_one() {  # code case cores rep
  local code=$1 case=$2 np=$3 rep=$4 log cmd dump=""
  log=logs/${code}_${case}_c${np}_r${rep}.log
  local load
  load=$(cut -d' ' -f1 /proc/loadavg)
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
      cmd=("$ours" "$case" "data/$case.data" --threads "$np")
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
    echo "FAILED: $code $case cores$np rep$rep (exit $rc); log: $work/peers/$log" >&2
    tail -5 "$log" "$log.screen" 2>/dev/null >&2
    failed=1
    return
  fi
  local t s n pb=NA pc=NA ke=NA z=NA com=NA
  read -r t s n <<< "$(echo "$line" | awk '{print $4, $9, $12}')"
  if [ -n "$dump" ] && [ -f "$dump" ]; then
    local a
    a=$(python3 analyze.py "$dump" 2>&1)
    pb=$(echo "$a" | sed -n 's/.*phi_bulk=\([0-9.]*\).*/\1/p')
    pc=$(echo "$a" | sed -n 's/.*phi_core=\([0-9.]*\).*/\1/p')
    [ -n "$pb" ] || pb=NA
    [ -n "$pc" ] || pc=NA
  fi
  if [ "$code" = diefill ]; then
    ke=$(sed -n 's/^kinetic energy at the end: \([^ ]*\) J.*/\1/p' "$log")
    z=$(sed -n 's/^mean coordination: \([^ ]*\) .*/\1/p' "$log")
    com=$(sed -n 's/^com y: \([^ ]*\) m/\1/p' "$log")
  else
    # The last thermo row: step atoms ke rot [cnsum] [com_y] cpu.
    read -r ke z com <<< "$(awk -v n="$n" '
      /^ *Step / { ncol = NF; cn = 0; cy = 0; for (i = 1; i <= NF; i++) { if ($i ~ /cnsum/) cn = i; if ($i ~ /com/) cy = i } next }
      /^Loop time/ { print lastke, lastz, lastcom; exit }
      ncol && NF == ncol && $1 ~ /^[0-9]+$/ { lastke = $3 + $4; lastz = cn ? $cn / n : "NA"; lastcom = cy ? $cy : "NA" }
    ' "$log")"
  fi
  printf "%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n" "$code" "$case" "$np" "$rep" "$n" "$s" "$t" "$pb" "$pc" \
    "${ke:-NA}" "${z:-NA}" "${com:-NA}" "$load" >> $raw
  printf "  %-8s %-12s %s core(s) rep%s: N=%s steps=%s loop %.3f s  KE %s  Z %s  com_y %s  (load %s)\n" \
    "$code" "$case" "$np" "$rep" "$n" "$s" "$t" "${ke:-NA}" "${z:-NA}" "${com:-NA}" "$load"
}

for rep in $(seq 1 "$reps"); do
  for case in $cases; do
    for code in $codes; do
      if [ "$code" = diefill ]; then
        for t in $threads; do run_one diefill "$case" "$t" "$rep"; done
      else
        run_one "$code" "$case" 1 "$rep"
        if [ $np2 = 1 ]; then run_one "$code" "$case" 2 "$rep"; fi
      fi
    done
  done
done
echo "load average at end: $(cut -d' ' -f1-3 /proc/loadavg)"

# The tables: every run; then per case and core count the mean particle-steps/s
# of each code and DieFill's ratios; then the physical check of the dense cases.
python3 - "$raw" "$tsv" <<'EOF'
import sys, collections
rows = [l.rstrip('\n').split('\t') for l in open(sys.argv[1])][1:]
def rate(r): return float(r[4]) * float(r[5]) / float(r[6])
out = ["code\tcase\tcores\trep\tN\tsteps\tloop_s\tparticle_steps_per_s\tphi_bulk\tphi_core\tke\tcoordination\tcom_y\tload"]
print(f"\n{'code':9} {'case':12} {'cores':>5} {'rep':>3} {'N':>6} {'steps':>7} {'loop s':>8} {'p-steps/s':>10} "
      f"{'KE J':>10} {'Z':>7} {'com_y m':>9} {'load':>5}")
rates = collections.defaultdict(list)
state = collections.defaultdict(list)
for r in rows:
    code, case, cores, rep, n, s, t, pb, pc, ke, z, com, load = r
    rates[(case, cores, code)].append(rate(r))
    state[(case, code)].append((ke, z, com))
    out.append('\t'.join([code, case, cores, rep, n, s, f"{float(t):.4f}", f"{rate(r):.4e}", pb, pc, ke, z, com, load]))
    print(f"{code:9} {case:12} {cores:>5} {rep:>3} {n:>6} {s:>7} {float(t):8.3f} {rate(r):10.3e} {ke:>10} {z:>7} {com:>9} {load:>5}")
open(sys.argv[2], 'w').write('\n'.join(out) + '\n')

mean = lambda v: sum(v) / len(v)
print(f"\n{'case':12} {'cores':>5} {'DieFill':>10} {'LAMMPS':>10} {'LIGGGHTS':>10} {'ours/LAMMPS':>11} {'ours/LIGGGHTS':>13}  (mean particle-steps/s)")
for case, cores in sorted({(k[0], k[1]) for k in rates}, key=lambda k: (k[0], int(k[1]))):
    m = {code: mean(rates[(case, cores, code)]) for code in ('diefill', 'lammps', 'liggghts') if rates.get((case, cores, code))}
    f = lambda c: f"{m[c]:10.3e}" if c in m else f"{'-':>10}"
    ratio = lambda c: f"{m['diefill'] / m[c]:.2f}" if 'diefill' in m and c in m else '-'
    print(f"{case:12} {cores:>5} {f('diefill')} {f('lammps')} {f('liggghts')} {ratio('lammps'):>11} {ratio('liggghts'):>13}")
d1 = {k[0]: mean(v) for k, v in rates.items() if k[2] == 'diefill' and k[1] == '1'}
for case, cores, code in sorted(rates):
    if code == 'diefill' and cores != '1' and case in d1:
        sp = mean(rates[(case, cores, code)]) / d1[case]
        print(f"DieFill {case} on {cores} threads: speed-up {sp:.2f}, parallel efficiency {100 * sp / int(cores):.0f} %")

print("\nsame problem? (final state; dense cases checked: coordination within 10 %, centre of mass within 0.5 % of DieFill's)")
bad = False
for case in sorted({k[0] for k in state}):
    ours = state.get((case, 'diefill'))
    for code in ('diefill', 'lammps', 'liggghts'):
        for ke, z, com in state.get((case, code), []):
            verdict = ''
            if case.endswith('_dense') and ours and code != 'diefill' and 'NA' not in (z, com, ours[0][1], ours[0][2]):
                dz = float(z) / float(ours[0][1]) - 1.0
                dc = float(com) / float(ours[0][2]) - 1.0
                ok = abs(dz) <= 0.10 and abs(dc) <= 0.005
                bad = bad or not ok
                verdict = f"Z {100 * dz:+.1f} %, com {100 * dc:+.2f} %: {'agrees' if ok else 'DIFFERS'}"
            print(f"  {case:12} {code:9} KE {ke:>11} J  Z {z:>7}  com_y {com:>9} m  {verdict}")
EOF
[ $? = 0 ] || failed=1
echo "table: $tsv"

if [ $failed = 1 ]; then
  echo "some runs failed; work folder kept: $work" >&2
  exit 1
fi
if [ $keep = 1 ]; then echo "work folder kept: $work"; else rm -rf "$work"; fi
