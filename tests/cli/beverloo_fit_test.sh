#!/usr/bin/env bash
# Shows that scripts/plot_sweep.py fits Beverloo's law W = C rho_b sqrt(g) (D - k d)^(3/2)
# to a sweep.csv of discharge rates made from known C and k: exactly from exact data;
# within its 95 % intervals from data with 2 % noise; that over 200 noisy replicates
# the intervals hold the truth about 95 % of the time; and that it reports no fit with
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

# Two widths: no fit, and the reason.
make_csv "$work/two.csv" "0.0132 0.0176" 0.9 1.4 0
"$python" "$plot" "$work/two.csv" -o "$work/plots" --fit-json "$work/two.json" >"$work/out" 2>&1 || fail "two: $(cat "$work/out")"
grep -q "fit: none, 2 distinct outlet widths" "$work/out" || fail "two: no reason printed: $(cat "$work/out")"

finish beverloo-fit
