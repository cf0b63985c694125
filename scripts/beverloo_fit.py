"""Beverloo's law for a 2D silo, W = C rho_b sqrt(g) (D - k d)^(3/2), fitted to
discharge rates W measured at outlet widths D (docs/discharge.md), with numpy
alone. rho_b (the bed's bulk density), g and d (the mean particle diameter) may
differ from point to point; C and k are the fit's.

The fit is weighted least squares on W (weights 1 / sigma^2 from the rates'
standard errors when every point has one, else equal): C enters linearly, so
for each k its best C is a closed form and the residual is a function of k
alone (the profile), minimised on a grid over k < min(D / d) and refined by
golden section, then polished by Gauss-Newton in (C, k). The 95 % confidence
intervals are +- z standard errors from the covariance at the optimum
(z = 1.96 where the rates' errors set the scale, t(0.975, n - 2) where the
scatter does) (J the Jacobian of the model): with the rates' errors,
max(1, chi^2 / (n - 2)) (J^T S^-1 J)^-1, S = diag(sigma^2) (the errors set the
scale, widened where the points scatter more than they say: Birge's rule);
without, s^2 (J^T J)^-1, s^2 the residual over n - 2.

fit_runs fits a sweep's runs: several seeds a width are pooled into one point a
width (pool_replicates: the mean rate, its error from the runs' within-run
errors and the run-to-run excess over them, pooled over the widths), clogged
runs and runs without a rate are left out (`excluded`), and runs whose window
is not steady are kept and named (`warnings`)."""
import math

import numpy as np

# Student's t at 0.975 for 1 to 30 degrees of freedom.
_T975 = (12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160, 2.145, 2.131,
         2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042)


def t975(dof):
    """The two-sided 95 % quantile of Student's t (beyond 30: 1.96 + 2.5 / dof, within 0.001)."""
    return _T975[dof - 1] if dof <= 30 else 1.959964 + 2.5 / dof


def beverloo(D, C, k, rho_b, g, d):
    """W = C rho_b sqrt(g) (D - k d)^(3/2); zero where D <= k d."""
    gap = np.maximum(np.asarray(D, dtype=float) - k * np.asarray(d, dtype=float), 0.0)
    return C * np.asarray(rho_b, dtype=float) * np.sqrt(np.asarray(g, dtype=float)) * gap ** 1.5


def _profile(k, D, W, w, scale, d):
    """For each k, the best C (a closed form) and the weighted squared residual."""
    k = np.atleast_1d(k)[:, None]
    f = scale[None, :] * np.maximum(D[None, :] - k * d[None, :], 0.0) ** 1.5
    C = (w * f * W).sum(axis=1) / np.maximum((w * f * f).sum(axis=1), 1e-300)
    return C, (w * (W - C[:, None] * f) ** 2).sum(axis=1)


def fit_beverloo(widths, rates, rho_b, g, d, sigma=None, k_min=-3.0):
    """Fits C and k. Returns C, k, their standard errors and 95 % intervals, the
    covariance, rms, points, dof, weighted; or `reason` where the data cannot fix both."""
    D, W = np.asarray(widths, dtype=float), np.asarray(rates, dtype=float)
    rho_b, g, d = (np.broadcast_to(np.asarray(a, dtype=float), D.shape).copy() for a in (rho_b, g, d))
    keep = np.isfinite(D) & np.isfinite(W) & np.isfinite(rho_b) & np.isfinite(g) & np.isfinite(d) & (D > 0) & (d > 0)
    s = None if sigma is None else np.broadcast_to(np.asarray(sigma, dtype=float), D.shape)
    weighted = s is not None and bool(np.all(np.isfinite(s[keep]) & (s[keep] > 0)))
    D, W, rho_b, g, d = D[keep], W[keep], rho_b[keep], g[keep], d[keep]
    n = len(D)
    if len(np.unique(D)) < 3:
        return {"reason": f"{len(np.unique(D))} distinct outlet widths with a rate; the fit needs 3 or more",
                "points": int(n)}
    if np.any(W <= 0):
        return {"reason": "a rate is not positive (a clogged outlet?): leave that point out", "points": int(n)}
    w = 1.0 / s[keep] ** 2 if weighted else np.ones(n)
    w = w / w.mean()
    scale = rho_b * np.sqrt(g)
    k_max = float(np.min(D / d)) * (1.0 - 1e-9)  # beyond it the narrowest outlet would pass nothing

    ks = np.linspace(k_min, k_max, 2001)
    _, sse = _profile(ks, D, W, w, scale, d)
    j = int(np.argmin(sse))
    a, b = ks[max(j - 1, 0)], ks[min(j + 1, len(ks) - 1)]
    ratio = (math.sqrt(5.0) - 1.0) / 2.0
    for _ in range(100):  # golden section on the profile
        c1, c2 = b - ratio * (b - a), a + ratio * (b - a)
        if _profile(c1, D, W, w, scale, d)[1][0] < _profile(c2, D, W, w, scale, d)[1][0]:
            b = c2
        else:
            a = c1
    k = (a + b) / 2.0
    C = float(_profile(k, D, W, w, scale, d)[0][0])

    def jacobian(C, k):
        gap = D - k * d
        return np.column_stack([scale * gap ** 1.5, -1.5 * C * scale * d * gap ** 0.5])

    for _ in range(20):  # Gauss-Newton polish (the profile's optimum is already close)
        if not np.all(D - k * d > 0):
            break
        J = jacobian(C, k)
        r = W - beverloo(D, C, k, rho_b, g, d)
        step = np.linalg.lstsq(J * np.sqrt(w)[:, None], r * np.sqrt(w), rcond=None)[0]
        if not np.all(D - (k + step[1]) * d > 0):
            break
        C, k = C + step[0], k + step[1]
        if abs(step[1]) < 1e-14 * max(1.0, abs(k)) and abs(step[0]) < 1e-14 * abs(C):
            break
    if k <= k_min + 1e-9 * abs(k_min) or k >= k_max * (1.0 - 1e-6):
        return {"reason": f"the best k lies at the edge of its range [{k_min:g}, {k_max:.4g}): the rates do not fix it",
                "points": int(n), "k": float(k), "C": float(C)}
    residual = W - beverloo(D, C, k, rho_b, g, d)
    dof = n - 2
    result = {"C": float(C), "k": float(k), "points": int(n), "dof": int(dof), "weighted": weighted,
              "rms": float(math.sqrt(np.mean(residual ** 2))),
              "rho_b": float(np.mean(rho_b)), "d": float(np.mean(d)), "g": float(np.mean(g))}
    if dof < 1:
        result["reason_no_interval"] = "2 points fix C and k exactly: no interval"
        return result
    J = jacobian(C, k)
    if weighted:
        # The rates' own errors set the scale: (J^T S^-1 J)^-1 with S = diag(sigma^2),
        # widened by chi^2/dof where the points scatter more than their errors say
        # (Birge's rule; never narrowed where they scatter less).
        w_abs = 1.0 / s[keep] ** 2
        chi2_per_dof = float((w_abs * residual ** 2).sum() / dof)
        cov = max(1.0, chi2_per_dof) * np.linalg.inv(J.T @ (J * w_abs[:, None]))
        result["chi2_per_dof"] = chi2_per_dof
    else:
        # No errors given: the scatter about the law is the only scale.
        s2 = float((w * residual ** 2).sum() / dof)
        cov = s2 * np.linalg.inv(J.T @ (J * w[:, None]))
    se = np.sqrt(np.maximum(np.diag(cov), 0.0))
    # Errors known (the rates' own): the normal quantile; scale from the scatter: Student's t.
    t = 1.959964 if weighted and result["chi2_per_dof"] <= 1.0 else t975(dof)
    result.update({"C_standard_error": float(se[0]), "k_standard_error": float(se[1]),
                   "C_ci95": [float(C - t * se[0]), float(C + t * se[0])],
                   "k_ci95": [float(k - t * se[1]), float(k + t * se[1])],
                   "covariance": cov.tolist(), "t975": t,
                   "correlation": float(cov[0, 1] / (se[0] * se[1])) if se[0] > 0 and se[1] > 0 else float("nan")})
    return result


def pool_replicates(widths, rates, sigma, rho_b, g, d):
    """Groups runs by outlet width (equal widths: the same open edges) into one
    point a width: its mean rate, rho_b, g and d, and the mean's standard error

        se^2 = (mean_i sigma_i^2 + tau^2 mean_W^2) / n,

    sigma_i each run's within-run error (the LS slope's, docs/discharge.md) and
    tau^2 the run-to-run variance beyond them, relative to the rate, pooled over
    every width with n >= 2: sum_j (n_j - 1) (s_j^2 - mean_i sigma_ij^2) / W_j^2
    over sum_j (n_j - 1), s_j the runs' standard deviation (0 where negative).
    The between-run standard error s_j / sqrt(n_j) alone rests on n_j - 1 degrees
    of freedom (1 or 2 with 2 or 3 seeds): a chance small spread gives a point a
    weight it does not deserve (and the larger of it and the within-run error
    still leaves the intervals too narrow where runs differ by more than their
    flow's noise); pooled over the widths the excess has sum_j (n_j - 1). With
    one run a width, tau = 0 and se = sigma: the unpooled fit. Without within-run
    errors (sigma None), tau^2 is the pooled relative variance and se^2 =
    tau^2 W^2 / n (no errors at all where no width has two runs).

    Returns (table, tau): per width, in order of width, a dict with width, n,
    rate (the mean), rates, spread (their standard deviation, None for n = 1),
    between_standard_error (spread / sqrt(n)), within_standard_error
    (sqrt(sum sigma_i^2) / n), standard_error (se above; None without any
    error), rho_b, g and d (means) and `index` (the runs' positions)."""
    D, W = np.asarray(widths, dtype=float), np.asarray(rates, dtype=float)
    s = None if sigma is None else np.asarray(sigma, dtype=float)
    rho_b, g, d = (np.broadcast_to(np.asarray(a, dtype=float), D.shape) for a in (rho_b, g, d))
    table = []
    for width in np.unique(D):
        i = np.flatnonzero(D == width)
        n = len(i)
        row = {"width": float(width), "n": int(n), "rate": float(W[i].mean()), "rates": W[i].tolist(),
               "spread": float(W[i].std(ddof=1)) if n >= 2 else None,
               "rho_b": float(rho_b[i].mean()), "g": float(g[i].mean()), "d": float(d[i].mean()),
               "index": i.tolist()}
        row["between_standard_error"] = row["spread"] / math.sqrt(n) if n >= 2 else None
        row["within_variance"] = float(np.mean(s[i] ** 2)) if s is not None else None
        row["within_standard_error"] = (math.sqrt(row["within_variance"] * n) / n
                                        if row["within_variance"] is not None else None)
        table.append(row)
    replicated = [r for r in table if r["n"] >= 2]
    dof = sum(r["n"] - 1 for r in replicated)
    tau2 = 0.0
    if dof > 0:
        excess = sum((r["n"] - 1) * (r["spread"] ** 2 - (r["within_variance"] or 0.0)) / r["rate"] ** 2
                     for r in replicated)
        tau2 = max(0.0, excess / dof)
    for r in table:
        within = r.pop("within_variance")
        if within is None and dof == 0:
            r["standard_error"] = None
        else:
            r["standard_error"] = math.sqrt(((within or 0.0) + tau2 * r["rate"] ** 2) / r["n"])
    return table, {"excess_relative_sd": math.sqrt(tau2), "excess_dof": int(dof)}


def _flag(value):
    """A sweep.csv true/false (or 1/0) cell: True, False or None (absent)."""
    text = str(value).strip().lower() if value is not None else ""
    return {"true": True, "1": True, "false": False, "0": False}.get(text)


def fit_runs(runs):
    """Beverloo's law fitted to a sweep's runs, replicates pooled (pool_replicates).
    `runs`: dicts with width, rate, rate_standard_error, bulk_density, gravity,
    mean_diameter (numbers or None) and optionally point, clogged, steady,
    trend_relative_change, trend_p, quiet_time, particles_above_opening. A
    clogged run (clogged true) or one without a width or rate is left out and
    listed in `excluded` (point, width, reason); a run whose window is not
    steady (steady false) is kept and listed in `warnings`. Returns
    fit_beverloo's dict with `widths` (the pooled table), `replicate_excess` and
    those two lists."""
    excluded, warnings, kept = [], [], []
    for r in runs:
        name, width = r.get("point"), r.get("width")
        if _flag(r.get("clogged")):
            quiet, above = r.get("quiet_time"), r.get("particles_above_opening")
            detail = (f": no departure in its last {quiet:.3g} s, {above:.0f} particles over the opening"
                      if quiet is not None and above is not None else "")
            excluded.append({"point": name, "width": width, "reason": "clogged" + detail})
        elif width is None or r.get("rate") is None:
            excluded.append({"point": name, "width": width, "reason": "no steady rate"})
        else:
            kept.append(r)
            if _flag(r.get("steady")) is False:
                change, p = r.get("trend_relative_change"), r.get("trend_p")
                what = (f"the rate changed by {100 * change:+.0f} % across its window (p = {p:.2g})"
                        if change is not None and p is not None else "a trend in its window")
                warnings.append({"point": name, "width": width, "warning": "not steady: " + what})
    def column(name):
        return np.array([np.nan if r.get(name) is None else r[name] for r in kept], dtype=float)
    sigma = column("rate_standard_error")
    if len(kept) == 0:
        return {"reason": "no run with a rate to fit", "points": 0, "runs": 0, "widths": [], "excluded": excluded,
                "warnings": warnings}
    if not np.all(np.isfinite(sigma) & (sigma > 0)):
        sigma = None
    table, excess = pool_replicates(column("width"), column("rate"), sigma, column("bulk_density"),
                                    column("gravity"), column("mean_diameter"))
    for row in table:
        row["points"] = [kept[i].get("point") for i in row.pop("index")]
    get = lambda name: np.array([np.nan if row[name] is None else row[name] for row in table])  # noqa: E731
    errors = get("standard_error")
    fit = fit_beverloo(get("width"), get("rate"), get("rho_b"), get("g"), get("d"),
                       sigma=errors if np.all(np.isfinite(errors)) else None)
    fit.update({"runs": len(kept), "widths": table, "replicate_excess": excess, "excluded": excluded,
                "warnings": warnings})
    return fit
