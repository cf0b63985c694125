"""The report's section "The reference study side by side": each statement of the
thesis (docs/reference-study.md; line numbers of its plain text) that this study's results
can test, beside what DieFill measured, with a verdict (docs/thesis-reproduction.md
lists them all, with the shipped studies' numbers).

Verdicts: "agrees", "differs", "n/a" (this study's results cannot say).
"""
from dataclasses import dataclass

from verdicts import HOLDS, FAILS, verdicts

AGREES, DIFFERS, NA = "agrees", "differs", "n/a"


@dataclass
class Row:
    statement: str  # the thesis's, with its lines
    thesis: str     # its number or outcome
    diefill: str    # what this study measured
    verdict: str


def _g(v, digits=3):
    if isinstance(v, int):
        return f"{v:,}".replace(",", " ")
    return f"{v:.{digits}g}" if isinstance(v, float) else "n/a"


def _stage_seconds(run, prefix):
    return sum(s.get("seconds", 0.0) for s in run.get("stages", []) if s["name"].startswith(prefix)
               and s.get("status") == "ran")


def model_rows(study_name, dem, metrics_by_model):
    """The statements about the thesis's DEM model 1 or 2, for the study that reproduces it."""
    rows = []
    any_metrics = next(iter(metrics_by_model.values()), {})
    cavity = (any_metrics.get("fill_shape") or {}).get("dem_cavity_share")
    if study_name == "thesis-model1" and dem:
        rows.append(Row("Model 1 packs after about 50 000 cycles and reaches its final state (lines 1448-1453, "
                        "1462-1464)", "about 50 000 cycles to packing; final state reached",
                        f"{_g(dem['cycles'])} cycles to {dem['end_reason']} at t = {_g(dem['time'])} s",
                        AGREES if dem["end_reason"] == "equilibrium reached" else DIFFERS))
        seconds = dem["wall_seconds_total"]
        rows.append(Row("Model 1 took about two hours of computing (line 1470-1471)", "about 7200 s",
                        f"{_g(seconds)} s of wall time ({_g(7200 / seconds if seconds > 0 else None)} times less)",
                        AGREES if 0.5 < seconds / 7200 < 2 else DIFFERS))
        if isinstance(cavity, (int, float)):
            rows.append(Row("Model 1: a huge gap on the right, held by bonds, collapses under the weight above; the "
                            "final state has none (lines 1460-1464)", "no gap at the end",
                            f"share of the die empty under powder at the end {_g(cavity)}",
                            AGREES if cavity < 0.01 else DIFFERS))
    if study_name == "thesis-model2" and dem:
        rows.append(Row("Model 2: 900 000 cycles in about 32 h, the run lost after 39 h, the final state never "
                        "found (lines 1504-1510)", "no final state in 39 h",
                        f"{_g(dem['cycles'])} cycles to {dem['end_reason']} in {_g(dem['wall_seconds_total'])} s",
                        DIFFERS if dem["end_reason"] == "equilibrium reached" else AGREES))
        pocket = ((any_metrics.get("regions") or {}).get("pocket") or {}).get("dem", {}).get("fill_fraction")
        if isinstance(pocket, (int, float)):
            rows.append(Row("Model 2: a cover over the passage lets almost no particles into the smaller section "
                            "(lines 1499-1502, 1567-1571)", "the smaller section nearly empty",
                            f"share of the pocket filled {_g(pocket)}", AGREES if pocket < 0.5 else DIFFERS))
        if isinstance(cavity, (int, float)):
            rows.append(Row("Model 2: a cavity stays above the bottom in the middle of the die (lines 1502-1507)",
                            "a cavity stays", f"share of the die empty under powder {_g(cavity)}",
                            AGREES if cavity >= 0.01 else DIFFERS))
    return rows


def side_by_side(study_name, dem, run, metrics_by_model, margin):
    rows = model_rows(study_name, dem, metrics_by_model)
    interfoam = metrics_by_model.get("interfoam")
    if interfoam:
        empty = (interfoam.get("fill_shape") or {}).get("cfd_empty_share")
        ratio = (interfoam.get("profile") or {}).get("cfd_weight_ratio")
        if isinstance(empty, (int, float)) and isinstance(ratio, (int, float)):
            rows.append(Row("CFD example 2: the heavy fluid falls to the bottom without mixing, and its final "
                            "pressure approximates the packing's (lines 869-890)", "falls and settles; a pressure "
                            "that follows the depth", f"interfoam leaves {_g(empty)} of the die empty; its pressure "
                            f"at the profile's bottom is {_g(ratio)} of the weight above",
                            AGREES if empty < 0.05 and abs(ratio - 1) < 0.1 else DIFFERS))
    for model, m in metrics_by_model.items():
        found = verdicts(m, margin)
        fluct = found[0]
        rows.append(Row(f"A continuum gives a continuous density, not the density fluctuations of a packing "
                        f"(lines 888-890, 1533-1538), against {model}", "no fluctuations in the continuum",
                        f"verdict '{fluct.outcome}' (the report's verdicts above)",
                        {HOLDS: AGREES, FAILS: DIFFERS}.get(fluct.outcome, NA)))
        cav = found[2]
        rows.append(Row(f"The DEM shows gaps and cavities the continuum does not (lines 1457-1464, 1502-1507), "
                        f"against {model}", "gaps and cavities in the DEM only", f"verdict '{cav.outcome}'",
                        {HOLDS: AGREES, FAILS: DIFFERS}.get(cav.outcome, NA)))
    dem_seconds, cfd_seconds = _stage_seconds(run, "dem"), _stage_seconds(run, "cfd-")
    if dem_seconds > 0 and cfd_seconds > 0:
        rows.append(Row("The DEM's drawback is its calculation time (lines 1591-1596)", "the DEM costs more",
                        f"this run: DEM {_g(dem_seconds)} s, CFD models {_g(cfd_seconds)} s of wall time",
                        AGREES if dem_seconds > cfd_seconds else DIFFERS))
    return rows


def section(study, dem, run, metrics_by_model, margin, table, escape):
    rows = side_by_side(study["study"]["name"], dem, run, metrics_by_model, margin)
    if not rows:
        return []
    return ["<h2>The reference study side by side</h2>",
            "<p>Each statement of the thesis this study's results can test (<code>thesis.txt</code> line numbers), "
            "beside what DieFill measured; docs/thesis-reproduction.md lists every one with the shipped studies' "
            "numbers. A verdict standing on a comparison verdict is n/a where that one is.</p>",
            table([(escape(r.statement), escape(r.thesis), escape(r.diefill), f"<b>{escape(r.verdict)}</b>")
                   for r in rows], ["statement", "thesis", "DieFill", "verdict"])]
