"""The report's verdicts: for each conclusion of the reference study that a
comparison can test, whether it holds on one comparison's metrics.json, and
the numbers and the spread the verdict stands on (docs/report.md, "Verdicts").

Each verdict is one of
    "holds", "does not hold", "undecided" (the statistic is within its
    uncertainty of the line between the two), "n/a" (the metrics cannot say:
    too few cells, or a method not at rest when compared).

Each verdict tests one statistic against a line (0: holds above it). With one
DEM seed the statistic's uncertainty is twice its sampling error (the cells'
scatter, or a floor where there is none). With several seeds (dem.replicates)
the statistic is computed per seed and its mean is tested: the 95 % half-width
t(N-1) s / sqrt(N) of the seeds' standard deviation s, which already holds the
cells' scatter; and the verdict says in how many seeds it held.
"""
import math
from dataclasses import dataclass

HOLDS, FAILS, UNDECIDED, NOT_AVAILABLE = "holds", "does not hold", "undecided", "n/a"

# The cavity line: the DEM leaves more of the die regions empty under powder than
# the continuum by over this share of their area (a few cells of a small die).
CAVITY_SHARE = 0.01
# Arching: the continuum's weight ratio (stress at the profile's bottom over the
# weight above it) over the DEM's by more than this share of the weight.
ARCHING_EFFECT = 0.1
# What the continuum's stress measure may leave out of its vertical stress: nothing
# for a fluid's pressure; kinetic theory's solids pressure leaves out the viscous
# normal stress, measured up to 0.3 of the weight in a settled column
# (docs/compare.md), so its true ratio lies between the one measured and 0.3 more.
MISSING_FLUID, MISSING_GRANULAR = 0.0, 0.3

# Student's t, 0.975 quantile, for 1 to 31 degrees of freedom (any statistics table).
T_975 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160, 2.145,
         2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048,
         2.045, 2.042, 2.040]


@dataclass
class Verdict:
    claim: str     # the conclusion tested, in the reference study's terms
    outcome: str   # HOLDS, FAILS, UNDECIDED or NOT_AVAILABLE
    evidence: str  # the numbers and the spread it stands on, plain text


def _finite(*values):
    return all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in values)


def _g(v, digits=3):
    return f"{v:.{digits}g}" if _finite(v) else "n/a"


@dataclass
class Statistic:
    value: float       # the one run's, or the mean over the seeds
    half_width: float  # of its 95 % uncertainty
    runs: int          # seeds it stands on
    held: int          # seeds in which it was past the line (runs > 1)
    text: str          # how the uncertainty was had


def statistic(m, names, compute, own_error):
    """`compute` maps a value lookup (metrics.json path -> number) to the statistic. Over the
    seeds where dem_replicates has every name; else on the run's own metrics, with
    2 x own_error as its half-width."""
    reps = m.get("dem_replicates") or {}
    values = reps.get("values") or {}
    runs = reps.get("runs", 1)
    if runs > 1 and all(len(values.get(n, [])) == runs for n in names):
        per_seed = [compute(lambda n, k=k: values[n][k]) for k in range(runs)]
        per_seed = [x for x in per_seed if _finite(x)]
        if len(per_seed) >= 2:
            n = len(per_seed)
            mean = sum(per_seed) / n
            s = math.sqrt(sum((x - mean) ** 2 for x in per_seed) / (n - 1))
            t = T_975[min(n - 1, len(T_975)) - 1]
            return Statistic(mean, t * s / math.sqrt(n), n, sum(x > 0 for x in per_seed),
                             f"mean over {n} DEM seeds, 95 % half-width t s / sqrt(N) from their spread")
    value = compute(lambda n: lookup(m, n))
    return Statistic(value, 2 * own_error, 1, int(_finite(value) and value > 0),
                     "one DEM seed (dem.replicates = 1), twice its sampling error")


def lookup(metrics, path):
    """The value at a metrics.json path ('profile.janssen_dem.k_mu'), None where there is none."""
    value = metrics
    for key in path.split("."):
        value = value.get(key) if isinstance(value, dict) else None
    return value


def _decide(stat):
    if not _finite(stat.value, stat.half_width):
        return NOT_AVAILABLE
    if stat.value > stat.half_width:
        return HOLDS
    if stat.value < -stat.half_width:
        return FAILS
    return UNDECIDED


def _stat_text(stat, what):
    seeds = f"; past the line in {stat.held} of {stat.runs} seeds" if stat.runs > 1 else ""
    return f"{what} = {_g(stat.value)} +- {_g(stat.half_width, 2)} ({stat.text}{seeds})"


def not_at_rest(m):
    """Why the comparison is not of two states at rest, or None."""
    moving = [f"{label} still moving ({_g(r.get('rms_speed'))} m/s at {_g(r.get('run_end_time'))} s, "
              f"{r.get('run_end')})" for key, label in (("dem", "the DEM"), ("cfd", "the CFD"))
              for r in [(m.get("rest") or {}).get(key) or {}] if r.get("known") and not r.get("at_rest")]
    return "; ".join(moving) or None


def _at_rest_or(m, verdict):
    """n/a where a method was still moving: a verdict would set a moving state against a resting one."""
    moving = not_at_rest(m)
    if moving and verdict.outcome != NOT_AVAILABLE:
        return Verdict(verdict.claim, NOT_AVAILABLE,
                       f"not both at rest when compared ({moving}; a longer cfd.end_time lets the CFD come to rest); "
                       f"on the numbers it would be '{verdict.outcome}': {verdict.evidence}")
    return verdict


def density_fluctuations(m):
    """The continuum gives no density fluctuations, the DEM does: the DEM's variation
    (depth trend removed, same cells and cell size) more than twice the continuum's."""
    claim = "A continuum gives no density fluctuations; the DEM does"
    v = m.get("density_variation") or {}
    if v.get("not_available") or not _finite(v.get("dem_cv_detrended"), v.get("cfd_cv_detrended")):
        return Verdict(claim, NOT_AVAILABLE, f"no common packed interior: {v.get('not_available', 'not computed')}")
    dem, cfd = "density_variation.dem_cv_detrended", "density_variation.cfd_cv_detrended"
    error = math.sqrt(v.get("dem_cv_error", 0.0) ** 2 + (2 * v.get("cfd_cv_error", 0.0)) ** 2)
    stat = statistic(m, [dem, cfd], lambda x: x(dem) - 2 * x(cfd), error)
    evidence = (f"coefficient of variation of the solid fraction over {v['cells']} cells of {_g(v['cell_size'])} m "
                f"packed in both, depth trend removed (this run): DEM {_g(v['dem_cv_detrended'])}, CFD "
                f"{_g(v['cfd_cv_detrended'])}; the line is DEM = 2 x CFD: "
                + _stat_text(stat, "DEM - 2 CFD"))
    return Verdict(claim, _decide(stat), evidence)


def packed_density(m, margin):
    """Not a conclusion of the reference study but the premise of reading a continuum's
    density as a packing's: where both have powder, the continuum's mean density is the
    DEM's within `margin` (relative; the study's compare.density_margin)."""
    claim = f"Where both have powder, the continuum's density is the DEM's within {_g(100 * margin)} %"
    p = m.get("packed_density") or {}
    if p.get("cells", 0) < 10 or not _finite(p.get("bias"), p.get("dem_mean")) or p["dem_mean"] <= 0:
        return Verdict(claim, NOT_AVAILABLE, f"{p.get('cells', 0)} cells hold powder in both (10 needed)")
    bias, dem = "packed_density.bias", "packed_density.dem_mean"
    stat = statistic(m, [bias, dem], lambda x: margin - abs(x(bias) / x(dem)), p.get("bias_error", 0.0) / p["dem_mean"])
    evidence = (f"mean density over {p['cells']} cells holding powder in both (this run): DEM {_g(p['dem_mean'], 5)}, "
                f"CFD {_g(p['cfd_mean'], 5)} kg/m^3, CFD - DEM {_g(100 * p['bias'] / p['dem_mean'])} %; the line is "
                f"|CFD - DEM| = {_g(100 * margin)} % of the DEM's: " + _stat_text(stat, "margin - |CFD - DEM| / DEM"))
    return Verdict(claim, _decide(stat), evidence)


def _janssen_text(j):
    if not j or j.get("points", 0) < 3:
        return "not fitted"
    high = _g(j.get("k_mu_high")) if _finite(j.get("k_mu_high")) else "unbounded"
    rows = f"{j['points']} rows, {_g(j.get('effective_points'), 2)} independent"
    if not j.get("arching_measurable"):
        return f"no measurable arching (K mu_w 95 % interval 0 to {high}; {rows})"
    return f"K mu_w {_g(j['k_mu'])} (95 %: {_g(j['k_mu_low'])} to {high}; {rows})"


def arching(m):
    """Janssen arching: the walls carry part of the DEM bed's weight and not of the
    continuum's. With u what the continuum's measure may leave out (MISSING_*) and the
    excess = continuum's weight ratio - the DEM's at the profile's bottom:
    holds where the DEM's Janssen interval excludes the hydrostatic column and the excess
    is over ARCHING_EFFECT (beyond its uncertainty: the true excess is larger still);
    fails where even excess + u stays under ARCHING_EFFECT (the continuum shows as much
    wall support), or where the DEM interval's largest K mu_w leaves the walls under
    ARCHING_EFFECT of the weight; else undecided."""
    claim = "The walls carry part of the DEM bed's weight (Janssen arching), not of the continuum's"
    prof = m.get("profile") or {}
    jd, jc = prof.get("janssen_dem") or {}, prof.get("janssen_cfd") or {}
    rd, rc = prof.get("dem_weight_ratio"), prof.get("cfd_weight_ratio")
    if jd.get("points", 0) < 3 or not _finite(rd, rc):
        return Verdict(claim, NOT_AVAILABLE, f"the DEM profile has {jd.get('points', 0)} rows below its surface "
                                             "(3 needed) or a weight ratio is missing")
    measure = prof.get("cfd_stress", "gauge pressure")
    missing = MISSING_FLUID if measure == "gauge pressure" else MISSING_GRANULAR
    dem, cfd = "profile.dem_weight_ratio", "profile.cfd_weight_ratio"
    # One seed's error on its weight ratio: the fit's rms residual over the weight above.
    weight = prof.get("dem_weight_bottom")
    error = jd.get("rms_residual", 0.0) / weight if _finite(weight, jd.get("rms_residual")) and weight > 0 else 0.0
    excess = statistic(m, [dem, cfd], lambda x: x(cfd) - x(dem) - ARCHING_EFFECT, error)
    numbers = (f"at the bottom of the '{prof.get('region')}' profile (this run) the DEM's sigma_yy carries {_g(rd)} "
               f"of the weight above it, the CFD's {measure} {_g(rc)} (which may leave out up to {_g(missing)} of "
               f"it); the line is a difference of {_g(ARCHING_EFFECT)}: " + _stat_text(excess, "CFD - DEM - line") +
               f"; Janssen fits (this run, measured density row by row): DEM {_janssen_text(jd)}, "
               f"CFD {_janssen_text(jc)}")
    if excess.value + missing < -excess.half_width:
        return Verdict(claim, FAILS, "the continuum carries no more of its weight than the DEM: " + numbers)
    # At most how much of the weight the walls take within the DEM's interval: Janssen
    # with K mu_w at the interval's top over the profile's depth (a constant density).
    # The fits' W: with front and back walls the section's W D / (W + D) (docs/compare.md).
    high, depth, width = jd.get("k_mu_high"), prof.get("depth"), prof.get("janssen_width", prof.get("width"))
    if _finite(high, depth, width) and width > 0 and depth > 0:
        length = width / (2 * high) if high > 0 else math.inf
        most = 1 - length / depth * (1 - math.exp(-depth / length)) if math.isfinite(length) else 0.0
        if most < ARCHING_EFFECT:
            return Verdict(claim, FAILS, f"even the DEM interval's largest K mu_w leaves the walls {_g(most)} of the "
                                         "weight, under the line: " + numbers)
    if not jd.get("arching_measurable"):
        return Verdict(claim, UNDECIDED, "the DEM's arching is not measurable (its interval takes in the hydrostatic "
                                         "column) but not excluded either: " + numbers)
    return Verdict(claim, HOLDS if excess.value > excess.half_width else UNDECIDED, numbers)


def cavities(m):
    """The DEM leaves cavities the continuum fills: more of the die regions empty under powder
    (an empty cell with powder above it in its column) than the continuum, by over
    CAVITY_SHARE of their area."""
    claim = "The DEM leaves cavities (empty cells under powder) that the continuum fills"
    f = m.get("fill_shape") or {}
    if not _finite(f.get("dem_cavity_share"), f.get("cfd_cavity_share")):
        return Verdict(claim, NOT_AVAILABLE, "the cavity shares are missing")
    dem, cfd = "fill_shape.dem_cavity_share", "fill_shape.cfd_cavity_share"
    # One seed: the shares count whole grid cells, so one cell's share is their resolution.
    stat = statistic(m, [dem, cfd], lambda x: x(dem) - x(cfd) - CAVITY_SHARE, 0.5 * f.get("cell_share", 0.0))
    evidence = (f"share of the die regions empty under powder (this run): DEM {_g(f['dem_cavity_share'])}, CFD "
                f"{_g(f['cfd_cavity_share'])} (one cell {_g(f.get('cell_share'))}); left empty at all: DEM "
                f"{_g(f.get('dem_empty_share'))}, CFD {_g(f.get('cfd_empty_share'))}; the line is a difference of "
                f"{_g(CAVITY_SHARE)}: " + _stat_text(stat, "DEM - CFD - line"))
    return Verdict(claim, _decide(stat), evidence)


def verdicts(metrics, density_margin=0.02):
    """Every verdict on one comparison's metrics, in the report's order; n/a where a method
    was not at rest when compared."""
    return [_at_rest_or(metrics, v) for v in (density_fluctuations(metrics), arching(metrics), cavities(metrics),
                                              packed_density(metrics, density_margin))]
