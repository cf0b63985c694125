#!/usr/bin/env bash
# ci-small run by DieFill and by its exported LAMMPS and LIGGGHTS decks (seeds
# 1-3), one disk's impact and two disks' collision in each deck: the engines settle to DieFill's
# packing and carry its weight, and their dashpots give the study's
# restitution, linear and Hertz-Mindlin; their settled beds are at rest in
# DieFill (docs/engines.md, "Agreement").
#   engines_cross_check_test.sh DIEFILL SOURCE_DIR
set -u
diefill=$1 src=$2
for exe in lmp liggghts; do
  command -v "$exe" >/dev/null || { echo "SKIP: $exe is not installed"; exit 77; }
done
study=$src/studies/ci-small.toml
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

for seed in 1 2 3; do
  "$diefill" dem "$study" --set dem.seed=$seed --out "$work/diefill-$seed" --quiet >/dev/null || fail "diefill dem, seed $seed"
  for engine in lammps liggghts; do
    "$diefill" export "$study" --set dem.seed=$seed --to $engine --out "$work/$engine-$seed" >/dev/null ||
      fail "export to $engine, seed $seed"
    (cd "$work/$engine-$seed" && ./run.sh >run.out 2>&1) || fail "$engine, seed $seed: $(tail -5 "$work/$engine-$seed/run.out")"
  done
done

# Each engine's settled bed (seed 1, its write_data) taken back by DieFill
# (powder.fill.from): DieFill finds it static, its own equilibrium test (the
# walls carry the weight within 5e-3 for 0.05 s, no imbalance) passing at once.
for engine in lammps liggghts; do
  sed -e '/^\[powder.fill\]/,/^\[dem\]/{/^region = /d; /^count = /d}' -e 's/^name = "ci-small"/name = "from-'$engine'"/' \
    -e 's|^\[powder.fill\]|[powder.fill]\nfrom = "'"$work/$engine-1/end.data"'"|' "$study" >"$work/from-$engine.toml"
  "$diefill" dem "$work/from-$engine.toml" --set dem.time_step.fixed_cycles=0 --set dem.end.time=0.3 \
    --out "$work/from-$engine" --quiet >/dev/null || fail "diefill dem from $engine's end state"
done

# One disk dropped on the main section's floor, with a step that resolves the
# contact in some 1200 steps (dem.time_step.fixed caps the export's step), in
# DieFill (its history every 0.5 ms) and in both decks (dumps every 0.5 ms).
impact=(--set powder.fill.count=1 --set dem.time_step.fixed=2e-7 --set dem.time_step.fixed_cycles=3000000
        --set dem.end.time=0.45 --set dem.end.equilibrium=false)
"$diefill" dem "$study" "${impact[@]}" --set dem.output.frame_interval=0.45 --set "dem.history.ids=[0]" \
  --set dem.history.every=0 --set dem.history.interval=2500 --out "$work/impact-diefill" --quiet >/dev/null ||
  fail "diefill dem, the impact"
for engine in lammps liggghts; do
  "$diefill" export "$study" --to $engine --out "$work/impact-$engine" "${impact[@]}" \
    --set dem.output.frame_interval=0.0005 >/dev/null ||
    fail "export of the impact to $engine"
  (cd "$work/impact-$engine" && ./run.sh >run.out 2>&1) || fail "$engine impact: $(tail -5 "$work/impact-$engine/run.out")"
done

# The Hertz-Mindlin law in 3D (LIGGGHTS only): ci-small's powder as E = 1e8 Pa,
# nu = 0.3 spheres, one sphere's impact in DieFill and in the deck.
sed -e '/^kn = /d; /^ks = /d' -e 's/^name = "ci-small"/name = "ci-hertz"/' \
  -e 's/^\[powder\]/[powder]\ncontact_model = "hertz_mindlin"\nyoungs_modulus = 1.0e8\npoisson_ratio = 0.3/' "$study" >"$work/ci-hertz.toml"
hertz=(--set die.depth=0.03 --set dem.measure.pattern.radius=0.01 --set powder.fill.count=1 --set dem.time_step.fixed=5e-7
       --set dem.time_step.fixed_cycles=1000000 --set dem.end.time=0.45 --set dem.end.equilibrium=false)
"$diefill" dem "$work/ci-hertz.toml" "${hertz[@]}" --set dem.output.frame_interval=0.45 --set "dem.history.ids=[0]" \
  --set dem.history.every=0 --set dem.history.interval=1000 --out "$work/hertz-diefill" --quiet >/dev/null ||
  fail "diefill dem, the Hertz impact"
"$diefill" export "$work/ci-hertz.toml" "${hertz[@]}" --set dem.output.frame_interval=0.0005 --to liggghts \
  --out "$work/hertz-liggghts" >/dev/null || fail "export of the Hertz impact"
(cd "$work/hertz-liggghts" && ./run.sh >run.out 2>&1) || fail "liggghts Hertz impact: $(tail -5 "$work/hertz-liggghts/run.out")"

# Two disks of different radius classes (4.1 and 4.9 mm) meeting head on at
# 2 m/s in the main section (powder.fill.from, velocities in the data file):
# the pair dashpot, where LIGGGHTS's classes' gamma stands in for DieFill's.
cat >"$work/pair.data" <<'DATA'
two disks meeting head on

2 atoms
1 atom types

0 0.16 xlo xhi
0 0.38 ylo yhi
-0.005 0.005 zlo zhi

Atoms # sphere

1 1 0.0082 7800 0.03 0.10 0
2 1 0.0098 7800 0.06 0.10 0

Velocities

1 1 0 0 0 0 0
2 -1 0 0 0 0 0
DATA
sed -e '/^\[powder.fill\]/,/^\[dem\]/{/^region = /d; /^count = /d}' -e 's/^name = "ci-small"/name = "pair"/' \
  -e 's|^\[powder.fill\]|[powder.fill]\nfrom = "'"$work/pair.data"'"|' "$study" >"$work/pair.toml"
pair=(--set dem.time_step.fixed=2e-7 --set dem.time_step.fixed_cycles=1000000 --set dem.end.time=0.03
      --set dem.end.equilibrium=false)
"$diefill" dem "$work/pair.toml" "${pair[@]}" --set dem.output.frame_interval=0.03 --set "dem.history.ids=[0, 1]" \
  --set dem.history.every=0 --set dem.history.interval=500 --out "$work/pair-diefill" --quiet >/dev/null ||
  fail "diefill dem, the pair"
for engine in lammps liggghts; do
  "$diefill" export "$work/pair.toml" "${pair[@]}" --set dem.output.frame_interval=0.0001 --to $engine \
    --out "$work/pair-$engine" >/dev/null || fail "export of the pair to $engine"
  (cd "$work/pair-$engine" && ./run.sh >run.out 2>&1) || fail "$engine pair: $(tail -5 "$work/pair-$engine/run.out")"
done

PYTHONPATH=$src/tests/lib /usr/bin/python3 - "$work" <<'PY' || exit 1
import glob, math, os, sys
from disk_box import solid_fraction

work = sys.argv[1]
main = (0.0, 0.06, 0.12, 0.14)  # ci-small's main region
g, rho = 9.81, 7800.0

def dumps(folder):
    files = glob.glob(os.path.join(folder, "dump", "particles.*.dump"))
    return sorted(files, key=lambda f: int(f.split(".")[-2]))

def atoms(path):
    lines = open(path).read().split("\n")
    at = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    cols = lines[at].split()[2:]
    return [dict(zip(cols, map(float, l.split()))) for l in lines[at + 1:] if l.strip()]

def weight(folder):
    w = 0.0
    for l in open(os.path.join(folder, "data.diefill")):
        p = l.split()
        if len(p) == 7 and p[0].isdigit():
            w += rho * math.pi * (float(p[2]) / 2) ** 2 * g
    return w

def last_row(path):
    return [float(v) for v in open(path).read().split("\n")[-2].split()[1:]]

bad = []
# Measured over 20 seeds (2026-12-22, docs/engines.md "Agreement"): the main
# section's solid fraction in DieFill, mean 0.8119, and the seed-to-seed sd of
# an engine's value less DieFill's from the same generated bed (paired), at
# most 0.008; the main floor and well wall's load (LAMMPS's first block)
# less DieFill's edges 0 and 1, sd 0.044 of the weight.
mean20, sd_pair, sd_floor = 0.8119, 0.008, 0.044
packing = {"diefill": [], "lammps": [], "liggghts": []}
floor = {"diefill": [], "lammps": []}
import h5py
for seed in (1, 2, 3):
    d = f"{work}/diefill-{seed}"
    region = next(l.split(",") for l in open(f"{d}/regions.csv") if l.startswith("main,"))
    packing["diefill"].append(float(region[2]))
    # The measure used below for the engines, on DieFill's last frame, agrees with DieFill's own.
    with h5py.File(sorted(glob.glob(f"{d}/frames/*.h5"))[-1]) as f:
        ours = solid_fraction([(p[0], p[1], r) for p, r in zip(f["particles/position"][:], f["particles/radius"][:])], main)
    if abs(ours - float(region[2])) > 1e-9:
        bad.append(f"seed {seed}: the independent measure gives {ours:.9f} on DieFill's frame, DieFill {region[2]}")
    rows = [l.strip().split(",") for l in open(f"{d}/wall_forces.csv")][1:]
    last = {r[2]: float(r[4]) for r in rows if r[0] == rows[-1][0]}
    w = weight(f"{work}/lammps-{seed}")
    loads = {"diefill": -last["die"] / w}
    floor["diefill"].append(-(last["edge0"] + last["edge1"]) / w)
    for engine in ("lammps", "liggghts"):
        e = f"{work}/{engine}-{seed}"
        end = atoms(dumps(e)[-1])
        if len(end) != 200:
            bad.append(f"{engine} seed {seed}: {len(end)} particles at the end, 200 generated")
        packing[engine].append(solid_fraction([(a["x"], a["y"], a["radius"]) for a in end], main))
        row = last_row(f"{e}/wall_forces.txt")
        # LAMMPS: the walls' forces on the particles, x y z per wall fix (dfwall0 first:
        # edges 0 and 1); LIGGGHTS: the force on the mesh.
        loads[engine] = sum(row[1::3]) / w if engine == "lammps" else -row[1] / w
        if engine == "lammps":
            floor["lammps"].append(row[1] / w)
    for code, load in loads.items():
        print(f"seed {seed} {code}: main solid fraction {packing[code][-1]:.4f}, walls carry {load:.6f} of the weight")
        # At rest the walls carry the bed's weight whatever the contact law: this
        # checks masses, gravity and that no wall lets powder through (2 %: the issue's).
        if abs(load - 1.0) > 0.02:
            bad.append(f"seed {seed} {code}: the walls carry {load:.4f} of the weight")
for engine in ("lammps", "liggghts"):
    diffs = [a - b for a, b in zip(packing[engine], packing["diefill"])]
    for seed, diff in zip((1, 2, 3), diffs):
        # Each seed's engine bed within 3 paired sd of DieFill's.
        if abs(diff) > 3 * sd_pair:
            bad.append(f"{engine} seed {seed}: main solid fraction {diff:+.4f} from DieFill's (bound {3 * sd_pair})")
    # Their mean over 3 seeds within 3 sd / sqrt(3): 0.014 (LAMMPS's particle friction
    # raised from 0.1 to 0.5 moves it by -0.021: caught).
    mean = sum(diffs) / 3
    print(f"{engine}: main solid fraction {mean:+.4f} from DieFill's, mean of 3 seeds (bound {3 * sd_pair / math.sqrt(3):.4f})")
    if abs(mean) > 3 * sd_pair / math.sqrt(3):
        bad.append(f"{engine}: main solid fraction {mean:+.4f} from DieFill's over 3 seeds")
# The wall split: the main floor and the well wall carry about 0.74 of the weight,
# the rest the well and pocket floor and the side walls by friction.
diff = sum(a - b for a, b in zip(floor["lammps"], floor["diefill"])) / 3
print(f"lammps: the main floor and well wall carry {diff:+.4f} of the weight more than in DieFill, mean of 3 seeds "
      f"(bound {3 * sd_floor / math.sqrt(3):.3f})")
if abs(diff) > 3 * sd_floor / math.sqrt(3):
    bad.append(f"lammps: the main floor and well wall carry {diff:+.4f} of the weight more than in DieFill")

# The engines' beds in DieFill: at rest at once (the hold is 0.05 s; 0.1 s allows
# the bed to take up DieFill's slightly different contact forces), all 200 in the die.
import json
for engine in ("lammps", "liggghts"):
    summary = json.load(open(f"{work}/from-{engine}/summary.json"))
    print(f"{engine}'s bed in DieFill: {summary['end_reason']} at t = {summary['time']:.4f} s, {summary['particles']} particles")
    if summary["end_reason"] != "equilibrium reached" or summary["time"] > 0.1 or summary["particles"] != 200:
        bad.append(f"{engine}'s settled bed is not at rest in DieFill: {summary['end_reason']} at {summary['time']:.4f} s")

# The impact: falling from rest by h onto the floor (y = 0.06), it rises by
# e^2 h, less what gravity takes during the contact (g t_c / v, some 1e-3 of
# e) and the step's error (each code's its own, O(dt): at 120 steps a contact
# DieFill's e was 0.8 % above LAMMPS's): at 1200 steps a contact each
# engine's e is compared with DieFill's on the same input. LAMMPS's Tsuji
# damping is exact for every mass: 0.2 %; LIGGGHTS's is exact at its radius
# class's middle radius, within 1.2 % of e for this disk: 1.5 %. DieFill's own
# e is within 0.5 % of the study's.
def rebound(track):
    r, y0 = track[0]["radius"], track[0]["y"]
    floor = 0.06 + r
    low = min(range(len(track)), key=lambda k: track[k]["y"])
    apex = max(a["y"] for a in track[low:])
    return math.sqrt((apex - floor) / (y0 - floor))
import h5py
def diefill_track(folder):
    with h5py.File(f"{folder}/history.h5") as h:
        ys = h["position"][:, 0, 1]
    with h5py.File(sorted(glob.glob(f"{folder}/frames/*.h5"))[0]) as f:
        radius = f["particles/radius"][0]
    return [{"y": y, "radius": radius} for y in ys]
e_ours = rebound(diefill_track(f"{work}/impact-diefill"))
print(f"diefill: one disk rebounds at e = {e_ours:.5f} (study: 0.5)")
if abs(e_ours - 0.5) > 0.005 * 0.5:
    bad.append(f"diefill: the impact rebounds at e = {e_ours:.5f}, the study's is 0.5")
for engine, tol in (("lammps", 0.002), ("liggghts", 0.015)):
    e = rebound([atoms(f)[0] for f in dumps(f"{work}/impact-{engine}")])
    print(f"{engine}: one disk rebounds at e = {e:.5f} (DieFill: {e_ours:.5f})")
    if abs(e - e_ours) > tol * e_ours:
        bad.append(f"{engine}: the impact rebounds at e = {e:.5f}, DieFill's at {e_ours:.5f}")
# The pair: e = -(relative x velocity after) / (before), 2 before they meet.
# LIGGGHTS's gamma is its two classes' middle radii's, within 1 % of DieFill's
# damping ratio: 1.5 %; LAMMPS's is exact: 0.2 %.
def pair_e(tracks):
    before = tracks[0][0]["vx"] - tracks[0][1]["vx"]
    after = tracks[-1][0]["vx"] - tracks[-1][1]["vx"]
    return -after / before
with h5py.File(f"{work}/pair-diefill/history.h5") as h:
    v = h["velocity"][:]
e_ours = pair_e([[{"vx": v[0, 0, 0]}, {"vx": v[0, 1, 0]}], [{"vx": v[-1, 0, 0]}, {"vx": v[-1, 1, 0]}]])
print(f"diefill: two disks of 4.1 and 4.9 mm rebound at e = {e_ours:.5f} (study: 0.5)")
if abs(e_ours - 0.5) > 0.005 * 0.5:
    bad.append(f"diefill: the pair rebounds at e = {e_ours:.5f}, the study's is 0.5")
for engine, tol in (("lammps", 0.002), ("liggghts", 0.015)):
    tracks = [sorted(atoms(f), key=lambda a: a["id"]) for f in dumps(f"{work}/pair-{engine}")]
    e = pair_e([tracks[0], tracks[-1]])
    print(f"{engine}: the pair rebounds at e = {e:.5f} (DieFill: {e_ours:.5f})")
    if abs(e - e_ours) > tol * e_ours:
        bad.append(f"{engine}: the pair rebounds at e = {e:.5f}, DieFill's at {e_ours:.5f}")

# Hertz: LIGGGHTS's coefficientRestitution is set for DieFill's zeta (its own
# formula would rebound at 0.55 for 0.5 with a force that never pulls); the
# contact lasts some 1000 steps: 0.1 %.
e_ours = rebound(diefill_track(f"{work}/hertz-diefill"))
e = rebound([atoms(f)[0] for f in dumps(f"{work}/hertz-liggghts")])
print(f"hertz_mindlin: one sphere rebounds at e = {e_ours:.5f} in DieFill, {e:.5f} in LIGGGHTS (study: 0.5)")
if abs(e - e_ours) > 0.001 * e_ours or abs(e_ours - 0.5) > 0.005 * 0.5:
    bad.append(f"hertz_mindlin: the impact rebounds at e = {e:.5f} in LIGGGHTS, {e_ours:.5f} in DieFill")
if bad:
    print("FAIL:\n  " + "\n  ".join(bad))
    sys.exit(1)
print("PASS")
PY
