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
without, s^2 (J^T J)^-1, s^2 the residual over n - 2."""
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
