"""The identification study's reports, report.html and report.pdf, from one list of blocks
(:mod:`icaro._document`; the tables of :mod:`.tables`, the figures of :mod:`.figures`), in the
validation reports' style: the verdicts and the base
parameters (with their units) first, then the contents, the cross-check, the paper's
simplification, the robot along the exciting motion in 3D (the Pinocchio engine's frames), the
figures (interactive in the HTML), and the experiment's set-up last.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from .._document import write_document, Document, Heading, Para, Plot, Table, Verdicts, esc, typeset, verdict
from . import tables
from .figures import (CAPTIONS, cross_check_figure, excitation_figure, forces_figure, interactive, monte_carlo_figure,
                      parameters_figure, robot_along, validation_figure)
from .tables import unit


def _load(average: float | None) -> str:
    """The load average a run started at, for a sentence (where the platform has none: so said)."""
    return "load average not known" if average is None or average != average else f"load average {average:.2f}"


def _verdicts(s: dict[str, Any]) -> Verdicts:
    worst = max(abs(r["error_over_sigma"]) for r in s["base_parameters"])
    eng = s["engine_check"]
    after = {n: max(c["eq48_after"]) for n, c in s["cross_check"].items()}
    lines = [f"Every identified base parameter within {worst:.2g} σ of the true one: "
             f"{verdict(worst < 3, 'within 3 σ' if worst < 3 else 'beyond 3 σ')}",
             f"Rank {s['rank']} of {s['standard_parameters']}; Pinocchio's own regressor through the closure gives rank "
             f"{eng['rank']} and {'the same' if eng['same_combinations'] else '<b>other</b>'} combinations: "
             f"{verdict(bool(eng['rank'] == s['rank'] and eng['same_combinations']), 'agree' if eng['same_combinations'] and eng['rank'] == s['rank'] else 'disagree')}",
             "Cross-check on motions the identification never saw, eq. 48 after identification: "
             + ", ".join(f"{esc(n)} {100 * v:.2g} %" for n, v in after.items())
             + f": {verdict(all(v < 0.01 for v in after.values()), 'under 1 %' if all(v < 0.01 for v in after.values()) else 'over 1 %')}"]
    return Verdicts(lines)


def build_document(summary: dict[str, Any], arrays: dict[str, Any] | None, params: Any,
                   *, interactive_plots: bool = True) -> Document:
    """The report's blocks (module docstring); ``arrays`` None: the tables and sentences only."""
    s = summary
    head, rows = tables.parameters(s)
    doc = Document("I.Ca.Ro. identification: the paper's model as regressor, the Pinocchio engine as the robot",
                   subtitle=f"icaro identify; the run took {s['timing_s']['total']:.1f} s")
    doc.add(_verdicts(s),
            Table(head, [[f"<b>{esc(r[0])}</b>", r[1], esc(r[2]), *r[3:]] for r in rows], align_left=(2,),
                  col_widths=(13, 6, 30, 10, 17, 10, 10),
                  caption="The base parameters, in SI units; true: the plant's (the robot stand-in's) values; "
                          "reference set: the values of the parameter set before identification."))
    cross = tables.cross_check(s)
    cr, mb, eng, ex = s["crosses"], s["crosses"]["mass_bound"], s["engine_check"], s["excited_by"]
    doc.add(Heading("Cross-check on the circle cases", 1, anchor="cross-check"),
            Para("eq. 48 against the plant, max over time per axis, of the reference set's model (before), of the "
                 "identified model (after) and of the paper's model, which neglects the crosses, on motions the "
                 "identification did not use."),
            Table(cross[0], [[esc(r[0]), *r[1:]] for r in cross[1]],
                  cell_class=lambda r, k: ("pass" if max(list(s["cross_check"].values())[r]["eq48_after"]) < 0.01
                                           else "fail") if k == 2 else None))
    changed = "; ".join(f"{esc(k)} by {v:+.4g} {unit(k)} ({100 * cr['relative'][k]:+.3g} %)".replace("-", "−")
                        for k, v in cr["changed"].items()) or "nothing"
    doc.add(Heading("The paper's simplification (the U-joint crosses neglected)", 1, anchor="crosses"),
            Para(f"Neglecting the crosses changes {changed}; it leaves {esc(', '.join(cr['unchanged']))} as they are."),
            Para(f"The paper's ε &lt; 1 % on its harmonic case holds up to crosses of {mb['mass_kg']:.4g} kg each "
                 f"(bisection on the cross mass; the engine gives eq. 48 = {100 * mb['eq48_at_bound_engine']:.4f} % "
                 f"there); the reference set's {mb['reference_mass_kg']:g} kg crosses give "
                 f"{100 * mb['eq48_at_reference_mass']:.3g} %."))
    doc.add(Heading("Base parameters: how they were found", 1, anchor="base"),
            Para(f"Rank {s['rank']} of {s['standard_parameters']} standard parameters: pivoted QR on the column-normalised "
                 f"stacked regressor, tolerance {s['rank_tolerance']:g}; the last kept |R<sub>kk</sub>|/|R<sub>11</sub>| "
                 f"is {s['rank_gap'][0]:.3g}, the first dropped {s['rank_gap'][1]:.2g}."),
            Para(f"The independent count: Pinocchio's joint-torque regressor projected through the closure gives rank "
                 f"{eng['rank']}, {'the same' if eng['same_combinations'] else 'other'} combinations, base values that "
                 f"differ by at most {eng['max_base_value_difference']:.3g}, and columns equal to the paper model's "
                 f"to {eng['max_column_difference_relative']:.2g} (relative)."),
            Para(f"Gravity excites {esc(', '.join(ex['gravity']))}; velocity {esc(', '.join(ex['velocity']))}; "
                 f"acceleration {esc(', '.join(ex['acceleration']))}."))
    if arrays is not None:
        tr = arrays["traces"]
        doc.add(Heading("Figures", 1, anchor="figures"))
        ex_tr = tr["excitation"]
        stick = robot_along(params, ex_tr) if interactive_plots else None
        if stick is not None:
            from .._viewer import robot_view_figure, robot_view_html

            t, pts, segs = stick
            doc.add(Heading("The robot along the exciting motion", 2),
                    Plot(robot_view_figure(t, pts, segs, path=pts.get("platform"), title="The robot (Pinocchio's "
                                           "frames) along one period of the exciting motion", size=(6.4, 5.4)),
                         "The robot at four instants (light to dark) and the platform's path over one period of the "
                         "exciting motion, in frame {0}, from the Pinocchio engine's frames. In the HTML: drag to "
                         "rotate, play or scrub the time.",
                         html=robot_view_html(t, pts, segs, path=pts.get("platform"),
                                              title="the robot along the exciting motion (drag to rotate)"),
                         png_name="robot"))
        html = interactive(tr) if interactive_plots else {}
        for key, title, fig in (("parameters", "Base parameters", parameters_figure(s)),
                                ("forces", "Measured and predicted forces", forces_figure(ex_tr)),
                                ("cross_check", "Cross-check on the circle case", cross_check_figure(tr["circle"])),
                                ("excitation", "The exciting motion", excitation_figure(ex_tr, s, params))):
            doc.add(Heading(title, 2), Plot(fig, esc(CAPTIONS[key]), html=html.get(key), png_name=key))
    for head, prose, header, rows in sections(s):  # issue 18: estimators, consistency, validation, Monte-Carlo
        doc.add(Heading(esc(head), 1), *[Para(esc(x)) for x in prose],
                Table.of_text(header, rows))
    if arrays is not None and "validation_traces" in arrays:
        doc.add(Heading("Validation and Monte-Carlo figures", 2),
                Plot(validation_figure(arrays["validation_traces"]["excitation_2"]), esc(CAPTIONS["validation"]),
                     png_name="validation"),
                Plot(monte_carlo_figure(s, arrays["monte_carlo_runs"], arrays["beta_true"]),
                     esc(CAPTIONS["monte_carlo"]), png_name="monte_carlo"))
    cons = "; ".join(f"{esc(k)}: {'holds' if v else '<b>fails</b>'}" for k, v in s["estimate"]["consistency"].items())
    e = s["excitation"]
    doc.add(Heading("The experiment", 1, anchor="experiment"),
            Para(f"Plant: {typeset(s['plant_params'])}. Model: <code>{esc(s['model_params'])}</code>."),
            Para(f"Excitation: a Fourier series per slider, period {e['period_s']:g} s, {e['harmonics']} harmonics, "
                 f"{e['periods_recorded']} periods recorded at {e['sample_rate_hz']:g} Hz; condition number of the base "
                 f"regressor {s['condition_number']['excitation']:.3g} (the paper's harmonic case: "
                 f"{s['condition_number']['harmonic']:.3g})."),
            Para(f"Noise: {s['noise']['force_N']:g} N on the forces, {1e6 * s['noise']['position_m']:g} µm on the "
                 f"positions; velocities and accelerations by a {esc(s['filter']['kind'])} filter, "
                 f"{s['filter']['window_samples']} samples, order {s['filter']['order']}; residual RMS "
                 + " / ".join(f"{x:.3g}" for x in s["estimate"]["residual_rms_N"]) + " N per motor."),
            Para(f"Physical consistency: {esc(s['estimate']['enforced'])}; {cons}."))
    return doc


def write_reports(folder: str | Path, summary: dict[str, Any], arrays: dict[str, Any], params) -> None:
    """Write ``figures/*.png``, ``report.pdf`` and ``report.html`` into ``folder``."""
    write_document(build_document(summary, arrays, params), folder)


# --- The estimators, physical consistency, validation and Monte-Carlo (issue 18) ------------------

def sections(summary: dict[str, Any]) -> list[tuple[str, list[str], list[str], list[list[str]]]]:
    """(heading, prose, table header, table rows) of the estimator, consistency, validation and
    Monte-Carlo sections."""
    s = summary
    if "estimators" not in s:
        return []
    det = s["standard_parameters_determined"]
    sc = s["solver"]["comparison"]
    mc = s["monte_carlo"]
    ck = s["checks"]
    rp = s["repair"]
    solver = ("; ".join(f"{k} {v['options'] or '(defaults)'}: {1e3 * v['pc_wls_solve_s']:.3g} ms, status {v['status']}, smallest λmin(J) "
                        f"{v['min_eigenvalue_of_estimate']:.2g}, χ² increase {v['chi2_increase']:.4g}"
                        for k, v in sc.items()))
    if "clarabel_minus_scs_max_over_sigma" in rp:
        solver += f"; the two estimates differ by up to {rp['clarabel_minus_scs_max_over_sigma']:.2g} σ"
    return [
        ("Estimators side by side (same experiment)", [
            "ols: ordinary least squares (pooled σ); wls: weighted least squares (σ̂ per motor); pc_wls: the weighted "
            "residual minimised over the standard parameters with every body's pseudo-inertia ≥ 0 (semi-definite) (cvxpy, "
            f"{s['solver']['name']}); its σ is the weighted fit's. %σ = 100 σ/|value|.",
            f"solvers compared on the repair demonstration's consistent estimate (a constraint active): {solver}.",
        ], *tables.estimators(s)),
        ("Physical consistency per body", [
            "For each estimate, the standard parameters closest to the prior (min Σ‖J_b − J_b,prior‖_F) that reproduce "
            "its base parameters exactly, with J_b ≥ 0 (semi-definite) where the base parameters allow it; shift = the least "
            "eigenvalue shift t_b (J_b + t_b·1 ≥ 0 (semi-definite)) a non-realisable estimate needs; realisable when the shift is "
            f"≤ {s['estimators']['wls']['realisable_tolerance']:.2g} (SI: kg, kg m, kg m²).",
        ], *tables.consistency(s)),
        ("Standard parameters from the base ones", [
            f"determined by the data alone: {', '.join(det['determined']) or 'none'}; in a combination (the data fix "
            f"the sum, the prior and the constraints the split): {', '.join(det['in_combination']) or 'none'}; the "
            f"other {len(det['prior_only'])} come from the prior alone (they never move the motors).",
            f"pc_wls standard set: base residual {s['estimators']['pc_wls']['standard_parameters']['base_residual']:.2g}.",
        ], *tables.standard(s)),
        ("What the consistent estimator repairs: a plant at the edge of physical consistency", [
            f"plant: point-mass links placed so that the true base parameters lie just inside the realisable set "
            f"(experiment.boundary_plant); one period, {rp['noise_force_N']:g} N force noise; noise draws tried "
            f"{rp['draws_tried']}, least squares not realisable on the last: {rp['found']}. Distance to the truth "
            "in the weighted norm (β̂ − β)ᵀF(β̂ − β), F the information matrix.",
        ], *tables.repair(s)),
        ("Validation on motions never used for fitting", [
            "Each motion run on the plant and measured like the experiment (same noise and filter); every model predicts "
            "the measured forces from the estimated states. RMS and max of measured − predicted per motor; eq. 48 on the "
            "exact states against the plant's noise-free forces (max over time and axes). prior = the model's "
            "parameter set (before).",
            "pc_wls no worse than wls (RMS, 1e-6 relative): " +
            ", ".join(f"{m} {v}" for m, v in ck["pc_wls_validation_rms_no_worse_than_wls"].items()) + ".",
        ], *tables.validation(s)),
        (f"Monte-Carlo ({mc['trials']} noise draws of the same experiment, wls)", [
            f"{mc['trials']} trials in {mc['wall_s']:.1f} s wall on {mc['jobs']} processes ({mc['cpu_count']} cores, "
            f"shared: {_load(mc['load_average_1min_at_start'])} at the start). A calibrated σ gives mean z² "
            f"≈ 1 ± {mc['mean_z2_spread_if_calibrated']:.2f} and std ≈ mean σ.",
        ], *tables.monte_carlo(s)),
        ("σ against the experiment's length (wls, one experiment each)", [
            "White noise: σ ∝ 1/√length, so σ·√periods stays constant (last row: its ratio to the first length)."],
         *tables.length(s)),
    ]


__all__ = ["build_document", "sections", "unit", "write_reports"]
