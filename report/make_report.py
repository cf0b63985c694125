#!/usr/bin/python3
"""Writes the study report, out/STUDY/report/index.html: the study's
parameters, every plot, the metrics, run times and particle counts, and a
comparison that states from the metrics which conclusions of the reference
study hold. Every number in the text comes from the results.

    report/make_report.py out/STUDY
"""
import html
import re
import sys
import tomllib
from pathlib import Path

from report_lib import fmt, figure, load_json, table, write_page
import thesis
from verdicts import lookup, verdicts


# [powder] keys that are not a contact law's (the resolved study prints a law's own keys only).
POWDER_KEYS = {"density", "radius_min", "radius_max", "contact_model", "friction", "wall_friction",
               "wall_friction_rule", "damping", "fill"}


def contact_law_rows(p):
    """The contact law's rows: the two shipped laws as their users read them, any other by its keys."""
    name = p["contact_model"]
    if name == "linear":
        # "pfc": the numbers are the bodies' stiffnesses, and a contact puts two in series.
        pfc = p.get("stiffness_rule", "contact") == "pfc"
        whose = ("particle", "wall") if pfc else ("particle-particle contact", "particle-wall contact")
        return [("contact law", "linear, PFC's convention" if pfc else "linear"),
                (f"kn, ks ({whose[0]})", f"{p['kn']:g}, {p['ks']:g} N/m"),
                (f"kn, ks ({whose[1]})", f"{p['kn_wall']:g}, {p['ks_wall']:g} N/m")]
    if name == "hertz_mindlin":
        return [("contact law", "Hertz-Mindlin (no slip)"),
                ("E, nu (particle)", f"{p['youngs_modulus']:g} Pa, {p['poisson_ratio']:g}"),
                ("E, nu (wall)", f"{p['wall_youngs_modulus']:g} Pa, {p['wall_poisson_ratio']:g}")]
    own = {key: value for key, value in p.items() if key not in POWDER_KEYS}
    return [("contact law", name)] + [(key, fmt(value)) for key, value in sorted(own.items())]


def parameters(study, study_dir, dem_source=None):
    """The study's inputs, and what its CFD cases stand for; with an engine's DEM
    result (dem_source), the time step its deck ran at (its diefill-export.json)."""
    p, d, c = study["powder"], study["dem"], study["cfd"]
    fill = p["fill"]
    count = fill.get("count", f"packing {fill.get('packing')}")
    # The damping model and its own keys, whatever the model (the study prints only its keys).
    damping = dict(p["damping"])
    damping_text = ", ".join([damping.pop("model")] + [f"{key} {fmt(value)}" for key, value in sorted(damping.items())])
    die = study["die"]
    if die.get("depth", 0) > 0:
        geometry = (f"3D: spheres, the outline extruded by {die['depth'] * 1e3:g} mm, front and back "
                    f"{die.get('front_back', 'walls')}")
    else:
        geometry = "2D: disks of unit thickness"
    law = contact_law_rows(p)
    rows = [
        ("DEM geometry", geometry),
        ("particles", fmt(count)), ("radius", f"{p['radius_min'] * 1e3:g} to {p['radius_max'] * 1e3:g} mm"),
        ("solid density", f"{p['density']:g} kg/m^3"), *law,
        ("friction particle / wall",
         f"{p['friction']:g} / {p['wall_friction']:g}"
         + (" (particle-wall contacts take the smaller)" if p.get("wall_friction_rule") == "pfc" else "")),
        ("damping", damping_text),
        ("DEM time step", f"fixed {d['time_step']['fixed']:g} s for {d['time_step']['fixed_cycles']} cycles, then "
                          f"{d['time_step']['safety']:g} x critical"),
        ("CFD models", ", ".join(c["models"])), ("CFD cell size", f"{c['cell_size']:g} m"),
        ("CFD end time", f"{c['end_time']:g} s"),
    ]
    engine = (dem_source or {}).get("engine", "DieFill")
    if engine != "DieFill":
        manifest = load_json(Path(dem_source.get("dir", "")) / "diefill-export.json") or {}
        step = f"{engine}: fixed {manifest['time_step']:.4g} s" if "time_step" in manifest else f"{engine}'s (not recorded)"
        rows = [(k, step if k == "DEM time step" else v) for k, v in rows]
    # What the CFD cases stand for (2D, a 2D slice of a periodic 3D die, or 3D with its walls), as written.
    cases = [(load_json(case / "diefill-case.json") or {}, case) for case in sorted((study_dir / "cfd").glob("*"))]
    geometries = sorted({f"{info['geometry']}, {meshed_cells(case, info)} cells" for info, case in cases if "geometry" in info})
    if geometries:
        rows.insert(1, ("CFD geometry", "; ".join(geometries)))
    return table([(html.escape(k), v) for k, v in rows], ["parameter", "value"])


def meshed_cells(case, info):
    """The cells the mesh has (checkMesh's count; a snapped mesh can have fewer than the
    cells the case was planned with), else the planned count."""
    log = case / "log.checkMesh"
    found = re.search(r"^\s*cells:\s+(\d+)", log.read_text(errors="replace"), re.M) if log.exists() else None
    return found.group(1) if found else info.get("cells", "?")


def continuum_constants(study_dir):
    """The material constants each CFD case took (diefill-case.json), with where each came from:
    the study file, diefill calibrate (how it was measured), or a fallback."""
    calibration = load_json(study_dir / "calibrate" / "calibration.json") or {}
    how = {"bulk_packing": calibration.get("packing", {}).get("method"),
           "alpha_max": calibration.get("packing", {}).get("method"),
           "friction_angle": calibration.get("repose", {}).get("method"),
           "yield_stress": calibration.get("repose", {}).get("method")}
    label = {"bulk_packing": "bulk packing (powder density / solid density)", "alpha_max": "alphaMax (maximum packing)",
             "friction_angle": "internal friction angle (degrees)",
             "yield_stress": "Herschel-Bulkley yield stress (Pa)"}
    rows = []
    cfd = study_dir / "cfd"
    for case in sorted(cfd.iterdir()) if cfd.exists() else []:
        info = load_json(case / "diefill-case.json") or {}
        for name, c in info.get("constants", {}).items():
            source = c.get("source", "")
            detail = f": {how[name]}" if source.startswith("calibrated") and how.get(name) else ""
            rows.append((html.escape(case.name), html.escape(label.get(name, name)), fmt(c.get("value")),
                         html.escape(source + detail)))
    if not rows:
        return ""
    return ("<h3>Continuum constants</h3><p>Measured on this study's powder by <code>diefill calibrate</code> (short "
            "DEM runs, <code>calibrate/calibration.json</code>) unless the study file sets them.</p>"
            + table(rows, ["model", "constant", "value", "source"]))


def compared_state(m):
    """Each method's compared time, how its run ended, whether it was at rest, its rms speed, and the
    powder mass each started with: the comparison is of the same powder in the same state, or says not."""
    inputs, rest, mass = m.get("inputs", {}), m.get("rest", {}), m.get("start_mass", {})
    in_die = {method: (block.get("in_die") if isinstance(block, dict) else None)
              for method, block in (m.get("mass") or {}).items()}
    rows = []
    source = inputs.get("dem_source", "DieFill")
    dem_label = "DEM" if source == "DieFill" else f"DEM ({source})"
    for method, label, time_key in (("dem", dem_label, "dem_time"), ("cfd", f"CFD {m.get('model', '')}", "cfd_time")):
        r = rest.get(method, {})
        if r.get("known"):
            state = "<b>at rest</b>" if r.get("at_rest") else "<b>still moving</b>"
            ended = f"{html.escape(str(r.get('run_end')))} at {fmt(r.get('run_end_time'))} s"
        else:
            state, ended = "not recorded", "not recorded"
        threshold = f" (rest below {fmt(r.get('threshold'))})" if r.get("threshold") else ""
        rows.append((html.escape(label), fmt(inputs.get(time_key)), ended, state,
                     f"{fmt(r.get('rms_speed'))}{threshold}", fmt(mass.get(method)), fmt(in_die.get(method))))
    departed = m.get("dem_mass_departed") or 0
    note = (f"<p>By the compared time {fmt(departed)} of the DEM's powder had left through the die's open edges "
            "(removed from the run); the DEM's fields are of what stayed.</p>") if departed else ""
    cfd_mass = (m.get("mass") or {}).get("cfd")
    if isinstance(cfd_mass, dict) and cfd_mass.get("start") and cfd_mass.get("left") is not None:
        dem_start = mass.get("dem")
        if dem_start and abs(cfd_mass["start"] / dem_start - 1) >= 1e-3:
            note += (f"<p>The CFD started with {fmt(100 * (cfd_mass['start'] / dem_start - 1))} % more powder than the "
                     "DEM (measured on its mesh: a snapped mesh's cut cells differ from the boxes the start fill was "
                     "planned on).</p>")
        left = cfd_mass["left"] / cfd_mass["start"]
        if abs(left) >= 1e-3:
            change = f"{fmt(100 * left)} % less" if left > 0 else f"{fmt(-100 * left)} % more"
            note += (f"<p>The CFD mesh holds {change} powder at the compared time than at its start "
                     "(through its open patches, or the solver's mass error).</p>")
    mesh, shape = m.get("mesh") or {}, m.get("fill_shape") or {}
    covered = mesh.get("covered_share")
    uncovered = shape.get("uncovered_share") or 0
    if mesh.get("area_error") is not None and (abs(mesh["area_error"]) >= 1e-3 or (covered is not None and covered < 0.999)
                                               or uncovered > (shape.get("cell_share") or 0)):
        note += (f"<p>The CFD mesh holds {fmt(mesh.get('meshed_area'))} m&sup2; of the die's "
                 f"{fmt(mesh.get('die_area'))} m&sup2; ({fmt(100 * mesh['area_error'])} %) and covers "
                 f"{fmt(100 * (covered or 0))} % of it; the die area no cell covers ({fmt(100 * uncovered)} % of the "
                 f"regions compared, where the DEM has powder in {fmt(100 * (shape.get('dem_filled_uncovered_share') or 0))} "
                 "%) is left out of the fill shares of both methods.</p>")
    return table(rows, ["method", "compared at (s)", "run ended", "state", "rms speed (m/s)", "start mass",
                        "mass in the die"]) + note


def verdict_table(items):
    """The verdicts as a table: the claim, its outcome, the numbers and spread it stands on."""
    return table([(html.escape(v.claim), f"<b>{html.escape(v.outcome)}</b>", html.escape(v.evidence)) for v in items],
                 ["conclusion tested", "verdict", "on what"])


def conclusions(metrics_by_model, dem_summary, margin):
    """Per model: whether both were at rest, then the verdicts (report/verdicts.py) on the
    reference study's conclusions, each with the numbers and spread it stands on."""
    out = []
    for model, m in metrics_by_model.items():
        rest = m.get("rest", {})
        moving = [(label, rest[key]) for key, label in (("dem", "the DEM"), ("cfd", f"CFD {model}"))
                  if rest.get(key, {}).get("known") and not rest[key].get("at_rest")]
        if moving:
            said = "; ".join(f"{html.escape(label)} at {fmt(r.get('rms_speed'))} m/s ({html.escape(str(r.get('run_end')))} "
                             f"at {fmt(r.get('run_end_time'))} s)" for label, r in moving)
            out.append(f"<li><b>State ({html.escape(model)}).</b> Not both at rest when compared: {said}. The "
                       "verdicts below set a resting state against a moving one; a longer cfd.end_time (the runs "
                       "stop by themselves once at rest) compares like with like.</li>")
        out.append(f"<li><b>Verdicts against {html.escape(model)}</b> (report/verdicts.py, docs/report.md):"
                   + verdict_table(verdicts(m, margin)) + "</li>")
        fluct = m.get("dem_fluctuations") or []
        if fluct:
            out.append(f"<li><b>DEM density fluctuations at growing cell sizes ({html.escape(model)}).</b> "
                       "Coefficient of variation of the solid fraction over packed cells wholly inside the die: "
                       + ", ".join(f"{fmt(r['cv'])} at {fmt(r['length'])} m ({fmt(r['cells'])} cells)" for r in fluct)
                       + ".</li>")
    if "interfoam" in metrics_by_model and "kinetic" in metrics_by_model:
        a, b = metrics_by_model["interfoam"], metrics_by_model["kinetic"]
        out.append(
            f"<li><b>What the granular continuum changes.</b> Against DEM, the filled areas overlap by "
            f"{fmt(a['fill_shape']['overlap'])} for the heavy fluid (interfoam) and {fmt(b['fill_shape']['overlap'])} "
            f"for kinetic theory; where both have powder the density differs by "
            f"{fmt(a['packed_density']['bias'])} and {fmt(b['packed_density']['bias'])} kg/m^3 (CFD - DEM); the "
            f"empty share is {fmt(a['fill_shape']['cfd_empty_share'])} and {fmt(b['fill_shape']['cfd_empty_share'])} "
            f"(DEM {fmt(a['fill_shape']['dem_empty_share'])}).</li>")
    if dem_summary:
        out.append(
            f"<li><b>Computing cost.</b> DEM moved {fmt(dem_summary['particles'])} particles for "
            f"{fmt(dem_summary['cycles'])} cycles to {fmt(dem_summary['time'])} s ({html.escape(dem_summary['end_reason'])}) "
            f"in {fmt(dem_summary['wall_seconds_total'])} s of wall time.</li>")
    return "<ul>" + "\n".join(out) + "</ul>"


# The CFD numbers a change of resolution may move (metrics.json paths); the DEM is the same run.
SENSITIVE = [("fill_shape.cfd_empty_share", "CFD empty share of the die"),
             ("fill_shape.overlap", "overlap of the filled areas"),
             ("packed_density.cfd_mean", "CFD density where both have powder (kg/m^3)"),
             ("density_variation.cfd_cv_detrended", "CFD density variation (detrended cv)"),
             ("profile.cfd_weight_ratio", "CFD weight ratio at the profile's bottom"),
             ("profile.janssen_cfd.k_mu", "CFD Janssen K mu_w")]


def cell_size_warning(study):
    """A continuum needs several particles per cell: say so where a CFD cell is under
    about three mean particle diameters."""
    p, cell = study["powder"], study["cfd"]["cell_size"]
    diameter = p["radius_min"] + p["radius_max"]
    if cell >= 3 * diameter:
        return ""
    return (f"<p class=\"warning\"><b>Warning:</b> the CFD cells ({fmt(cell)} m) are {fmt(cell / diameter)} mean particle "
            f"diameters ({fmt(diameter)} m) across, under about 3: a cell holds too few particles for a continuum's "
            "fields to mean what they do for a powder, and the continuum's numbers below are to be read with that in "
            "mind (docs/compare.md, \"Sensitivity\").</p>")


def sensitivity(study_dir, metrics_by_model, margin):
    """Per model, how far each CFD metric and each verdict moved with half the cell size and
    half the time step (diefill study --sensitivity, out/STUDY/sensitivity/)."""
    root = study_dir / "sensitivity"
    if not root.exists():
        return []
    out = ["<h3>Sensitivity to the CFD's resolution</h3>",
           "<p>Each model run again with half the cell size and with half the time step, and compared with the same "
           "DEM result on the same grid (<code>diefill study --sensitivity</code>). A change comparable to the "
           "difference between the methods means the comparison is not resolved.</p>"]
    for model, base in metrics_by_model.items():
        variants = []
        for d in sorted((root / model).iterdir()) if (root / model).exists() else []:
            m, info = load_json(d / "compare" / "metrics.json"), load_json(d / "variant.json")
            if m and info:
                variants.append((info, m))
        if not variants:
            continue
        header = ["metric", "study"] + [f"{i['variant']}: {i['description']}" for i, _ in variants]
        rows = []
        for path, label in SENSITIVE:
            b = lookup(base, path)
            cells = [html.escape(label), fmt(b)]
            for _, m in variants:
                v = lookup(m, path)
                change = (f" ({fmt(100 * (v - b) / abs(b), 2)} %)" if isinstance(v, float) and isinstance(b, float)
                          and b != 0 else "")
                cells.append(fmt(v) + change)
            rows.append(cells)
        for k, verdict in enumerate(verdicts(base, margin)):
            rows.append([f"verdict: {html.escape(verdict.claim)}", html.escape(verdict.outcome)] +
                        [html.escape(verdicts(m, margin)[k].outcome) for _, m in variants])
        out += [f"<p><b>{html.escape(model)}</b></p>", table(rows, header)]
    return out


def feed_shoe(study_dir, study, report_dir, plots, metrics_by_model):
    """The "Feed shoe" section: the fill ratio (dem/fill_metrics.json) against the
    slow-fill packing, the density map and the wall forces; and, where a CFD case
    filled the cavity from the shoe's powder column at rest, its fill beside the DEM's."""
    metrics = load_json(study_dir / "dem" / "fill_metrics.json")
    sets = study.get("dem", {}).get("walls", {})
    if not metrics and not sets:
        return []
    out = ["<h2>Feed shoe</h2>" if sets else "<h2>Fill</h2>"]
    for name, w in sets.items():
        motion = w.get("motion", {})
        kind = motion.get("kind", "none")
        text = f"wall set <b>{html.escape(name)}</b>: motion {html.escape(kind)}"
        legs = motion.get("legs", [])
        if legs:
            text += f" from {fmt(motion.get('start', 0.0))} s: " + "; then ".join(
                f"velocity ({', '.join(fmt(float(c), 4) for c in leg['velocity'])}) m/s for "
                f"{fmt(leg['duration'], 4)} s" for leg in legs)
        elif kind != "none":
            text += " (" + html.escape(", ".join(f"{k} = {v}" for k, v in motion.items() if k != "kind")) + ")"
        out.append(f"<p>{text}.</p>")
    if metrics:
        region = html.escape(metrics.get("region", ""))
        rows = [("region", region), ("at time", f"{fmt(metrics.get('time'))} s"),
                ("solid fraction", fmt(metrics.get("solid_fraction"), 4)),
                ("particles in it", fmt(metrics.get("particles"))),
                ("solid mass", f"{fmt(metrics.get('mass'), 4)} kg/m")]
        if "fill_ratio" in metrics:
            rows += [("slow-fill packing (the fill ratio is relative to it)", fmt(metrics.get("slow_fill_packing"), 4)),
                     ("mass of the region full at that packing", f"{fmt(metrics.get('mass_full'), 4)} kg/m"),
                     ("<b>fill ratio</b>", f"<b>{fmt(metrics['fill_ratio'], 4)}</b>")]
        if "gamma" in metrics:
            rows.append(("Gamma = A omega^2 / g", fmt(metrics["gamma"])))
        out.append(table(rows, ["DEM fill", ""]))
        packing = metrics.get("slow_fill_packing")
        density = study["powder"]["density"]
        cfd_rows = []
        for model, m in metrics_by_model.items():
            r = m.get("regions", {}).get(metrics.get("region"))
            if not r:
                continue
            phi = r["cfd"]["density_mean"] / density
            cfd_rows.append((html.escape(model), fmt(phi, 4), fmt(phi / packing, 4) if packing else "n/a",
                             fmt(r["cfd"]["fill_fraction"]), fmt(r["dem"]["fill_fraction"])))
        if cfd_rows:
            start = study.get("cfd", {}).get("fill_region")
            where = (f" from a column at rest, {fmt(start['min'])} to {fmt(start['max'])} m"
                     if isinstance(start, dict) else "")
            out += [f"<p>The CFD cases have no moving walls: they fill the {region}{html.escape(where)} (the shoe's "
                    "powder column standing over the die opening), and their fill of it is set beside the DEM's "
                    "(docs/cfd-models.md, \"Feed shoe\").</p>",
                    table(cfd_rows, ["CFD model", "solid fraction", "fill ratio", "share of cells filled (CFD)",
                                     "share of cells filled (DEM)"])]
    out += [figure(report_dir, plots / "density_map.png", "Solid fraction left behind (dem/density_map.csv)"),
            figure(report_dir, plots / "wall_forces.png", "Force of the particles on each wall set over time "
                                                          "(dem/wall_forces.csv)")]
    return out


def outflow(dem_summary, study, report_dir, plots):
    """What left through the open edges: per edge, and the mass against time."""
    edges = dem_summary.get("outflow") or []
    if not dem_summary.get("particles_departed"):
        return []
    unit = "kg" if study["die"].get("depth", 0) > 0 else "kg/m"
    rows = [(f"edge {e['edge']}", fmt(e["count"]), fmt(e["mass"])) for e in edges]
    return ["<h3>Outflow</h3>",
            f"<p>Particles whose centres crossed an open edge were removed from the DEM run and counted "
            f"({fmt(dem_summary.get('particles'))} stayed in the die).</p>",
            table(rows, ["open edge", "particles", f"mass ({unit})"]),
            figure(report_dir, plots / "outflow.png", "Mass that left through each open edge against time")]


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    study_dir = Path(sys.argv[1])
    report_dir = study_dir / "report"
    report_dir.mkdir(parents=True, exist_ok=True)
    plots = study_dir / "plots"
    run = load_json(study_dir / "study.json") or {}
    # The DEM result is DieFill's own run, or an engine's dumps (diefill study --dem-from): then
    # out/STUDY/dem, if there, is another run's and is not shown.
    dem_source = run.get("dem_source") or {"engine": "DieFill"}
    own_dem = dem_source.get("engine", "DieFill") == "DieFill"
    dem_summary = load_json(study_dir / "dem" / "summary.json") if own_dem else None
    compare_dir = study_dir / "compare"
    metrics_by_model = {}
    if compare_dir.exists():
        for d in sorted(compare_dir.iterdir()):
            m = load_json(d / "metrics.json")
            if m:
                metrics_by_model[d.name] = m
    study_text = None
    for source in [study_dir / "study.toml"]:
        if source.exists():
            study_text = source.read_text()
    if study_text is None:
        sys.exit(f"{study_dir}: no study.toml (the resolved study `diefill study` writes); run the study first.")
    study = tomllib.loads(study_text)

    sections = [f"<h1>{html.escape(study['study']['name'])}</h1>",
                f"<p>{html.escape(study['study'].get('description', ''))}</p>",
                "<h2>Study</h2>", parameters(study, study_dir, dem_source), continuum_constants(study_dir),
                figure(report_dir, plots / "calibration.png", "diefill calibrate: the settled packing and its interior "
                       "(top), the same bed slumped through a gate and its fitted flank (bottom)"),
                figure(report_dir, plots / "die.png", "The die: walls, open edges and vents, regions, fill region")]

    runs = []
    for stage in run.get("stages", []):
        runs.append((html.escape(stage["name"]), fmt(stage.get("seconds")), html.escape(stage.get("status", ""))))
    if runs:
        sections += ["<h2>Run</h2>", table(runs, ["stage", "wall time (s)", "status"]),
                     f"<p>Whole study: {fmt(run.get('total_seconds'))} s of wall time.</p>"]
    if dem_summary:
        sections.append(table([(k, fmt(dem_summary.get(k))) for k in
                               ("particles", "particles_departed", "mass_departed", "cycles", "time", "end_reason",
                                "frames", "wall_seconds_total", "particle_steps_per_second")], ["DEM", ""]))
        sections += outflow(dem_summary, study, report_dir, plots)

    sections += feed_shoe(study_dir, study, report_dir, plots, metrics_by_model)

    if not own_dem:
        sections.append(f"<p><b>The DEM result is {html.escape(dem_source['engine'])}'s</b>, read from the dumps of "
                        f"the deck <code>diefill export</code> wrote, in <code>{html.escape(dem_source.get('dir', ''))}"
                        "</code> (<code>--dem-from</code>, docs/compare.md): DieFill's DEM did not run. What the dumps "
                        "do not hold (how the run ended, the measurement circles, particle histories, the outflow "
                        "per edge) is not reported.</p>")
    margin = study.get("compare", {}).get("density_margin", 0.02)
    sections += ["<h2>Comparison</h2>", cell_size_warning(study), conclusions(metrics_by_model, dem_summary, margin)]
    sections += sensitivity(study_dir, metrics_by_model, margin)
    sections += thesis.section(study, dem_summary, run, metrics_by_model, margin, table, html.escape)
    for model, m in metrics_by_model.items():
        rows = []
        for name, r in m["regions"].items():
            rows.append((html.escape(name), fmt(r["dem"]["fill_fraction"]), fmt(r["cfd"]["fill_fraction"]),
                         fmt(r["dem"]["density_mean"], 4), fmt(r["dem"]["density_std"]),
                         fmt(r["cfd"]["density_mean"], 4), fmt(r["cfd"]["density_std"])))
        sections += [f"<h3>Metrics against {html.escape(model)}</h3>",
                     "<p>What was compared (masses: kg per metre of thickness in 2D, kg in 3D; the CFD's measured on its mesh):</p>",
                     compared_state(m),
                     table(rows, ["region", "fill DEM", "fill CFD", "density DEM mean", "DEM std", "density CFD mean",
                                  "CFD std"]),
                     figure(report_dir, plots / f"density_{model}.png", f"Density: CFD {model} against DEM"),
                     figure(report_dir, plots / f"pressure_{model}.png",
                            f"Vertical stress: CFD {model} against DEM sigma_yy (DEM mean stress beside)"),
                     figure(report_dir, plots / f"pressure_depth_{model}.png", "Vertical stress against depth"),
                     figure(report_dir, plots / f"fill_history_{model}.png", "Fill history"),
                     figure(report_dir, plots / f"cfd_snapshots_{model}.png", f"CFD {model} snapshots"),
                     figure(report_dir, plots / f"cfd_pressure_{model}.png", f"CFD {model} final pressure"),
                     figure(report_dir, plots / f"cfd_fill_{model}.gif", f"CFD {model}: the fill, animated")]

    sections.append("<h2>DEM</h2>")
    if not own_dem:
        sections.append(f"<p>{html.escape(dem_source['engine'])}'s run: its fields are in the comparison above.</p>")
        write_page(report_dir, study["study"]["name"], sections)
        return
    for png in sorted(plots.glob("dem_snapshot_*.png")):
        sections.append(figure(report_dir, png, f"DEM snapshot {png.stem.split('_')[-1]}"))
    sections += [figure(report_dir, plots / "dem_fill.gif", "DEM: the fill, animated"),
                 figure(report_dir, plots / "dem_porosity.png", "Porosity in measurement circles (spheres in 3D)"),
                 figure(report_dir, plots / "dem_particle_history.png", "Particle histories")]

    write_page(report_dir, study["study"]["name"], sections)


if __name__ == "__main__":
    main()
