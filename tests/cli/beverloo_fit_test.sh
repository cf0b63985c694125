#!/usr/bin/env bash
# Shows that scripts/plot_sweep.py fits Beverloo's law W = C rho_b sqrt(g) (D - k d)^(3/2)
# to a sweep.csv of discharge rates made from known C and k: exactly from exact data;
# within its 95 % intervals from data with 2 % noise; that over 200 noisy replicates
# the intervals hold the truth about 95 % of the time; that several seeds a width are
# pooled into one point a width (the fit recovers C and k, and its intervals hold the
# truth at the nominal rate over 200 synthetic sweeps of 3 seeds); that clogged runs
# are left out and runs that are not steady named; and that it reports no fit with
# fewer than 3 widths.
set -u
diefill=$1  # unused: the fit is the plot script's
source_dir=$2
. "$source_dir/tests/lib/cli_test_lib.sh"
python=/usr/bin/python3
plot="$source_dir/scripts/plot_sweep.py"

# sweep.csv rows for widths D (m) from (C, K), d = 2.2 mm, rho_b = 6500 kg/m^3, g = 9.81,
# with Gaussian noise of SIGMA relative (fixed seed), its standard error in the error column.
make_csv() {  # FILE "D..." C K SIGMA
  "$python" - "$@" <<'PY'
import sys
import numpy as np
path, widths, C, k, sigma = sys.argv[1], [float(v) for v in sys.argv[2].split()], *map(float, sys.argv[3:6])
rng = np.random.default_rng(11)
with open(path, "w") as f:
    f.write("point,die.open_edges,status,dem.discharge.width,dem.discharge.rate,dem.discharge.rate_standard_error,"
            "dem.discharge.bulk_density,dem.discharge.gravity,dem.discharge.mean_diameter\n")
    for i, D in enumerate(widths):
        W = C * 6500.0 * np.sqrt(9.81) * (D - k * 0.0022) ** 1.5
        se = sigma * W
        W += rng.normal(0.0, se) if sigma > 0 else 0.0
        f.write(f'p{i:03d},"[{i}]",done,{D!r},{W!r},{se if sigma > 0 else 0.5!r},6500.0,9.81,0.0022\n')
PY
}
widths="0.0132 0.0176 0.022 0.0264 0.0308 0.0352"

# Exact data, C = 0.9, k = 1.4: both to 1e-6 (the profile's golden section and Gauss-Newton converge far below it).
make_csv "$work/exact.csv" "$widths" 0.9 1.4 0
"$python" "$plot" "$work/exact.csv" -o "$work/plots" --fit-json "$work/exact.json" >"$work/out" 2>&1 ||
  fail "plot_sweep.py failed: $(cat "$work/out")"
"$python" - "$work/exact.json" <<'PY' || fail "exact: $(cat "$work/exact.json")"
import json, sys
f = json.load(open(sys.argv[1]))["fit"][0]
print(f"exact: C = {f['C']:.9g} (true 0.9), k = {f['k']:.9g} (true 1.4)")
sys.exit(0 if abs(f["C"] / 0.9 - 1) < 1e-6 and abs(f["k"] / 1.4 - 1) < 1e-6 and f["law"] == "beverloo" else 1)
PY
grep -q "fit: C = 0.9 .*k = 1.4 " "$work/out" || fail "the fit is not printed: $(cat "$work/out")"
[ -f "$work/plots/sweep_dem_discharge_rate.png" ] || fail "no figure: $(ls "$work/plots")"

# 2 % noise on each rate, C = 1.1, k = 1.2: the truth inside both 95 % intervals, which are finite and not wide
# (C within 10 %, k within 0.5: the noise on six points allows no more).
make_csv "$work/noisy.csv" "$widths" 1.1 1.2 0.02
"$python" "$plot" "$work/noisy.csv" -o "$work/plots" --fit-json "$work/noisy.json" >"$work/out" 2>&1 || fail "noisy: $(cat "$work/out")"
"$python" - "$work/noisy.json" <<'PY' || fail "noisy: $(cat "$work/noisy.json")"
import json, sys
f = json.load(open(sys.argv[1]))["fit"][0]
(c0, c1), (k0, k1) = f["C_ci95"], f["k_ci95"]
print(f"noisy: C = {f['C']:.4g} [{c0:.4g}, {c1:.4g}] (true 1.1), k = {f['k']:.4g} [{k0:.4g}, {k1:.4g}] (true 1.2)")
sys.exit(0 if c0 < 1.1 < c1 and k0 < 1.2 < k1 and c1 - c0 < 0.2 and k1 - k0 < 1.0 else 1)
PY

# The rates' errors set the intervals' scale: the same data (1 % noise) with errors given as 1 %
# and as 4 %: the intervals widen with the stated errors (4x, to rounding of the fit), though the
# scatter about the law is the same (a covariance scaled by the scatter would not change).
make_csv_with_error() {  # FILE NOISE STATED
  "$python" - "$@" <<'PY'
import sys
import numpy as np
path, noise, stated = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
rng = np.random.default_rng(5)
with open(path, "w") as f:
    f.write("point,die.open_edges,status,dem.discharge.width,dem.discharge.rate,dem.discharge.rate_standard_error,"
            "dem.discharge.bulk_density,dem.discharge.gravity,dem.discharge.mean_diameter\n")
    for i, D in enumerate([0.0132, 0.0176, 0.022, 0.0264, 0.0308, 0.0352]):
        W = 1.0 * 6500.0 * np.sqrt(9.81) * (D - 1.3 * 0.0022) ** 1.5
        f.write(f'p{i:03d},"[{i}]",done,{D!r},{W + rng.normal(0.0, noise * W)!r},{stated * W!r},6500.0,9.81,0.0022\n')
PY
}
make_csv_with_error "$work/true-error.csv" 0.01 0.01
make_csv_with_error "$work/stated-4x.csv" 0.01 0.04
for name in true-error stated-4x; do
  "$python" "$plot" "$work/$name.csv" -o "$work/plots" --fit-json "$work/$name.json" >"$work/out" 2>&1 || fail "$name: $(cat "$work/out")"
done
"$python" - "$work/true-error.json" "$work/stated-4x.json" <<'PY' || fail "the stated errors do not set the intervals"
import json, sys
a, b = (json.load(open(p))["fit"][0] for p in sys.argv[1:])
ratio = (b["k_ci95"][1] - b["k_ci95"][0]) / (a["k_ci95"][1] - a["k_ci95"][0])
print(f"errors stated 4x: k interval {ratio:.3g} x as wide; chi2/dof {a['chi2_per_dof']:.3g} and {b['chi2_per_dof']:.3g}")
# With errors as stated chi2/dof may exceed 1 by chance and widen the first; the ratio lies between 1 and 4.
sys.exit(0 if 1.5 < ratio <= 4.0 * 1.001 else 1)
PY

# The intervals' coverage: 200 replicates with 3 % noise, the errors given as 3 %: Birge's rule only
# widens, so the truth lies inside the 95 % intervals of C and of k somewhat more often than 95 %
# (0.97 to 0.99 with six points); accepted from 90 % (too narrow intervals fail) to 99.5 %.
"$python" - "$source_dir/scripts" <<'PY' || fail "coverage"
import sys
import numpy as np
sys.path.insert(0, sys.argv[1])
from beverloo_fit import fit_beverloo
rng = np.random.default_rng(3)
D = np.array([0.0132, 0.0176, 0.022, 0.0264, 0.0308, 0.0352])
W0 = 1.0 * 6500 * np.sqrt(9.81) * (D - 1.5 * 0.0022) ** 1.5
hits = np.zeros(2)
for _ in range(200):
    f = fit_beverloo(D, W0 * (1 + rng.normal(0, 0.03, D.size)), 6500.0, 9.81, 0.0022, sigma=0.03 * W0)
    hits += [f["C_ci95"][0] < 1.0 < f["C_ci95"][1], f["k_ci95"][0] < 1.5 < f["k_ci95"][1]]
print(f"coverage of the 95 % intervals over 200 replicates: C {hits[0] / 200:.3f}, k {hits[1] / 200:.3f}")
sys.exit(0 if np.all((hits >= 180) & (hits <= 199)) else 1)
PY

# Seed replicates: 1000 synthetic sweeps of 6 widths x 3 seeds (C = 1, k = 1.5), each run's rate off
# the law by a run-to-run part (3 %, as different packings) and its flow's noise (1 %), each stated
# with a within-run error scattered as an estimate from 8 blocks (7 degrees of freedom). Pooled
# (fit_runs: the mean a width, its error from the within-run errors and the run-to-run excess pooled
# over the widths), the 95 % intervals hold the truth 94 to 99 % of the time (0.96-0.97 expected,
# Birge's rule only widening; binomial spread 0.6 %). Shown to tell: with each width's error the
# larger of its between-run standard error (2 degrees of freedom) and its within-run one, they
# hold it about 90 % of the time, below 94 %.
"$python" - "$source_dir/scripts" <<'PY' || fail "replicate coverage"
import sys
import numpy as np
sys.path.insert(0, sys.argv[1])
from beverloo_fit import fit_beverloo, fit_runs
rng = np.random.default_rng(8)
D = np.array([0.0132, 0.0176, 0.022, 0.0264, 0.0308, 0.0352])
W0 = 1.0 * 6500 * np.sqrt(9.81) * (D - 1.5 * 0.0022) ** 1.5
sweeps = 1000
hits, larger, first, estimates = np.zeros(2), np.zeros(2), None, []
for replicate in range(sweeps):
    rates = W0[:, None] * (1 + rng.normal(0, 0.03, (6, 3)) + rng.normal(0, 0.01, (6, 3)))
    stated = 0.01 * W0[:, None] * np.sqrt(rng.chisquare(7, (6, 3)) / 7)
    runs = [{"point": f"p{i:03d}", "width": D[i // 3], "rate": rates.flat[i], "rate_standard_error": stated.flat[i],
             "bulk_density": 6500.0, "gravity": 9.81, "mean_diameter": 0.0022} for i in range(18)]
    f = fit_runs(runs)
    if first is None:
        first = f
    estimates.append((f["C"], f["k"]))
    hits += [f["C_ci95"][0] < 1.0 < f["C_ci95"][1], f["k_ci95"][0] < 1.5 < f["k_ci95"][1]]
    between = rates.std(axis=1, ddof=1) / np.sqrt(3)
    within = np.sqrt((stated ** 2).sum(axis=1)) / 3
    g = fit_beverloo(D, rates.mean(axis=1), 6500.0, 9.81, 0.0022, sigma=np.maximum(between, within))
    larger += [g["C_ci95"][0] < 1.0 < g["C_ci95"][1], g["k_ci95"][0] < 1.5 < g["k_ci95"][1]]
hits, larger = hits / sweeps, larger / sweeps
print(f"pooled seeds: coverage over {sweeps} sweeps C {hits[0]:.3f}, k {hits[1]:.3f}; "
      f"the larger of between and within C {larger[0]:.3f}, k {larger[1]:.3f}")
ok = bool(np.all((hits >= 0.94) & (hits <= 0.99)) and np.all(larger < 0.94))
# Recovered: the estimates' means within 0.5 % of C and 0.05 of k (their spread over 1000 sweeps,
# about 2 % and 0.1, gives the means errors of 0.06 % and 0.003; the fit's bias is what is bounded).
mean_C, mean_k = np.mean(estimates, axis=0)
print(f"mean over the sweeps: C = {mean_C:.4f} (true 1), k = {mean_k:.4f} (true 1.5)")
ok &= abs(mean_C - 1.0) < 0.005 and abs(mean_k - 1.5) < 0.05
# The first sweep: one point a width, 3 runs each, the mean and the spread of its runs.
w = first["widths"]
ok &= [r["n"] for r in w] == [3] * 6 and first["points"] == 6 and first["runs"] == 18
ok &= all(abs(r["rate"] - np.mean(r["rates"])) < 1e-9 * r["rate"] for r in w)
ok &= all(abs(r["between_standard_error"] - np.std(r["rates"], ddof=1) / np.sqrt(3)) < 1e-9 * r["rate"] for r in w)
# The run-to-run excess found about the 3 % put in (pooled over 12 degrees of freedom: within 1.5 to 5 %).
excess = first["replicate_excess"]
print(f"first sweep: excess {excess}, C = {first['C']:.4g} {first['C_ci95']}, k = {first['k']:.4g} {first['k_ci95']}")
ok &= excess["excess_dof"] == 12 and 0.015 < excess["excess_relative_sd"] < 0.05
# Exact replicates (three equal runs a width): the pooled fit gives C and k to 1e-6.
exact = fit_runs([{"point": f"q{i}", "width": D[i % 6], "rate": W0[i % 6], "rate_standard_error": 0.01 * W0[i % 6],
                   "bulk_density": 6500.0, "gravity": 9.81, "mean_diameter": 0.0022} for i in range(18)])
ok &= abs(exact["C"] - 1.0) < 1e-6 and abs(exact["k"] / 1.5 - 1) < 1e-6 and exact["widths"][0]["spread"] == 0.0
sys.exit(0 if ok else 1)
PY

# Through plot_sweep.py: a sweep.csv over the outlet and dem.seed (seeds first, as a --set may put them)
# is one line, pooled; a clogged run (its rate far off) is left out and said so; a run whose window is not
# steady is kept and named.
"$python" - "$work/seeds.csv" <<'PY'
import sys
import numpy as np
rng = np.random.default_rng(2)
with open(sys.argv[1], "w") as f:
    f.write("point,dem.seed,die.open_edges,status,dem.discharge.width,dem.discharge.rate,"
            "dem.discharge.rate_standard_error,dem.discharge.bulk_density,dem.discharge.gravity,"
            "dem.discharge.mean_diameter,dem.discharge.steady,dem.discharge.clogged,dem.discharge.trend_relative_change,"
            "dem.discharge.trend_p,dem.discharge.quiet_time,dem.discharge.particles_above_opening\n")
    i = 0
    for seed in (1, 2):
        for j, D in enumerate((0.0132, 0.0176, 0.022, 0.0264, 0.0308)):
            W = 1.1 * 6500.0 * np.sqrt(9.81) * (D - 1.2 * 0.0022) ** 1.5 * (1 + rng.normal(0, 0.01))
            clogged = "true" if i == 1 else "false"
            W = W / 5 if i == 1 else W
            steady = "false" if i == 7 else "true"
            f.write(f'p{i:03d},{seed},"[{j}]",done,{D!r},{W!r},{0.01 * W!r},6500.0,9.81,0.0022,{steady},{clogged},'
                    f'-0.2,0.003,0.4,12\n')
            i += 1
PY
"$python" "$plot" "$work/seeds.csv" -o "$work/plots" --fit-json "$work/seeds.json" >"$work/out" 2>&1 || fail "seeds: $(cat "$work/out")"
grep -q "left out p001 (D = 17.6 mm): clogged: no departure in its last 0.4 s, 12 particles over the opening" "$work/out" ||
  fail "seeds: the clogged run is not named: $(cat "$work/out")"
grep -q "warning: p007 (D = 22 mm) not steady: the rate changed by -20 % across its window (p = 0.003)" "$work/out" ||
  fail "seeds: the unsteady run is not named: $(cat "$work/out")"
"$python" - "$work/seeds.json" <<'PY' || fail "seeds: $(cat "$work/seeds.json")"
import json, sys
record = json.load(open(sys.argv[1]))
fits = record["fit"]
f = fits[0]
n = {round(w["width"], 6): w["n"] for w in f["widths"]}
print(f"seeds: {len(fits)} fit(s), runs a width {n}, C = {f.get('C')}, k = {f.get('k')}")
ok = len(fits) == 1 and record["swept_key"] == "die.open_edges" and f["replicate_keys"] == ["dem.seed"]
ok &= n == {0.0132: 2, 0.0176: 1, 0.022: 2, 0.0264: 2, 0.0308: 2} and f["runs"] == 9
ok &= [e["point"] for e in f["excluded"]] == ["p001"] and [w["point"] for w in f["warnings"]] == ["p007"]
# 1 % noise: C and k near the truth (1.1, 1.2), which a fifth of the rate at 17.6 mm would have pulled far off.
ok &= abs(f["C"] / 1.1 - 1) < 0.05 and abs(f["k"] - 1.2) < 0.3
sys.exit(0 if ok else 1)
PY

# Two widths: no fit, and the reason.
make_csv "$work/two.csv" "0.0132 0.0176" 0.9 1.4 0
"$python" "$plot" "$work/two.csv" -o "$work/plots" --fit-json "$work/two.json" >"$work/out" 2>&1 || fail "two: $(cat "$work/out")"
grep -q "fit: none, 2 distinct outlet widths" "$work/out" || fail "two: no reason printed: $(cat "$work/out")"

finish beverloo-fit
