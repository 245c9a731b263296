"""``icaro simulate``'s human-readable outputs: the terminal summary and one document
(:mod:`icaro._document`) as report.html (interactive) and report.pdf: the verdicts, the structure,
the engines' table, the robot moving in 3D, the energy balance, the closure residual and the
constraint forces over time."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .._numbers import fmt
from .._plotly import evenly_spaced
from .._report import Figure, text_table
from ..multibody.closed_chain import ASSEMBLY_TOLERANCE
from ..multibody.mechanism import tree_model
from ..multibody.stick import link_origins
from .run import SimulationResult

ENGINE_HEADER = ("engine", "deviation (m)", "closure |r|", "energy", "energy (ref model)", "steps", "us/step",
                 "native dev. (m)", "stopped")


def engine_rows(result: SimulationResult) -> list[list[str]]:
    rows = []
    for name, r in result.engines.items():
        i = r.integration
        ref = name == result.reference
        rows.append([name, "reference" if ref else fmt(r.max_deviation, ".2e"), fmt(float(np.max(i.residual)), ".1e"),
                     fmt(i.energy_balance(), ".2e"), "-" if ref else fmt(r.reference_energy_balance, ".2e"), str(i.steps),
                     fmt(r.us_per_step, ".0f"),
                     "-" if r.native is None else ("failed" if r.native.error else fmt(r.native_max_deviation, ".2e")),
                     "no" if i.stop is None else f"t = {i.t[-1]:.4g} s"])
    rows += [[name, "failed"] + ["-"] * (len(ENGINE_HEADER) - 2) for name in result.failures]
    return rows


def format_result(result: SimulationResult) -> str:
    """The terminal summary: the engines' table, the stops, the checks that failed, the verdict."""
    i = result.reference_result.integration
    lines = [f"{result.mechanism.name}: {len(i.t)} samples over {i.t[-1]:.4g} s, {i.method} at rtol {i.rtol:g}, "
             f"atol {i.atol:g}; forces: {result.forces}"]
    lines += text_table(ENGINE_HEADER, engine_rows(result), right_from=1)
    lines += [f"note: {n}" for n in result.notes]
    lines += [f"FAILED: {c}" for c, ok in result.checks.items() if not ok]
    lines.append(f"gate (deviation {result.gate:g} m, energy {result.energy_gate:.3g}, closure drift "
                 f"{ASSEMBLY_TOLERANCE:g}): "
                 f"{'passed' if result.passed else 'FAILED'}")
    return "\n".join(lines)


COLUMNS = ("deviation: the largest distance between the same link origin in the engine's motion and the "
           "reference's, both through the shared algebra (m); closure |r|: the largest closure residual (m, rad); "
           "energy: max |T + U − (T₀ + U₀) − W| over the energy scale (max T, max |ΔU|, max |W|), W the applied "
           "forces' work, integrated with the motion; energy (ref model): the same of this engine's motion with the "
           "reference's T and U; steps, µs/step: the error-controlled integrator's accepted steps and wall time per "
           "step; native dev.: the engine's own closed-loop simulation over the same forces against the reference "
           "(m; reported, not gated).")


def _lines_figure(t: np.ndarray, series: dict[str, np.ndarray], title: str, ylabel: str, log: bool = False) -> Figure:
    fig = Figure(figsize=(10, 4.6))
    ax = fig.add_subplot()
    for label, y in series.items():
        (ax.semilogy if log else ax.plot)(t[:len(y)], y, label=label)
    ax.set_xlabel("t (s)")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    if len(series) < 16:
        ax.legend(fontsize=7, ncol=2)
    ax.grid(alpha=0.3)
    return fig


def build_document(result: SimulationResult):
    from .._document import Document, Heading, Para, Plot, Table, Verdicts, esc, typeset, verdict
    from .._plotly import lines_html
    from .._viewer import robot_view_figure, robot_view_html
    from ..check.report import structure_rows

    m = result.mechanism
    ref = result.reference_result.integration
    t = ref.t
    doc = Document(f"icaro simulate: {esc(m.name)}",
                   subtitle=esc(f"{m.description.source}; {len(t)} samples over {t[-1]:.4g} s; {ref.method} at rtol "
                                f"{ref.rtol:g}, atol {ref.atol:g}; forces: {result.forces}; reference engine "
                                f"{result.reference}"))
    lines = [verdict(result.passed, "gate passed" if result.passed else "gate FAILED")]
    lines += [verdict(ok, "ok" if ok else "failed") + esc(f" {c}") for c, ok in result.checks.items()]
    lines += [verdict(False, "failed") + esc(f" {e}: {why}") for e, why in result.failures.items()]
    doc.add(Verdicts(lines))
    doc.add(Heading("Structure", 1), Table(["quantity", "value"], [[esc(a), esc(b)] for a, b in structure_rows(m)],
                                           align_left=(0, 1), col_widths=(25, 75)))
    doc.add(Heading("Engines", 1), Table.of_text(ENGINE_HEADER, engine_rows(result), header_markup=typeset,
                                                 caption=esc(COLUMNS)))
    for e, r in result.engines.items():
        if r.native is not None:
            doc.add(Para(esc(f"{e} native: {r.native.settings}" + (f"; failed: {r.native.error}" if r.native.error
                                                                   else "")), small=True))
    doc.add(*[Para(esc(f"Note: {n}"), small=True) for n in result.notes])
    # the robot moving
    idx = evenly_spaced(len(t), 120)
    points, segments = link_origins(tree_model(m.description, result.reference), m.description, ref.q[idx])
    doc.add(Heading("The robot moving", 1),
            Plot(robot_view_figure(t[idx], points, segments, title=f"{m.name}, {result.reference}"),
                 esc("The link origins at four instants (light to dark); in the HTML, drag to rotate, play or scrub."),
                 html=robot_view_html(t[idx], points, segments, title=f"{m.name} simulated (drag to rotate)")))
    # the energy
    energy = {f"T + U - W ({e})": r.integration.energy - r.integration.energy[0] - r.integration.work
              for e, r in result.engines.items()}
    parts = {"T": ref.kinetic, "U - U0": ref.potential - ref.potential[0], "W": ref.work,
             "T + U - U0 - W": ref.energy - ref.energy[0] - ref.work}
    doc.add(Heading("Energy", 1),
            Plot(_lines_figure(t, parts, f"Energies ({result.reference})", "J"),
                 esc("Kinetic energy T, potential energy U − U₀, the applied forces' work W and the balance "
                     "T + U − U₀ − W (constant on the exact motion), J."),
                 html=lines_html(t, parts, title=f"Energies ({result.reference})", xlabel="t (s)", ylabel="J")),
            Plot(_lines_figure(t, energy, "Energy balance per engine", "J"),
                 esc("T + U − (T₀ + U₀) − W per engine (J): the integration's error alone."),
                 html=lines_html(t, {k: v for k, v in energy.items()}, title="Energy balance per engine",
                                 xlabel="t (s)", ylabel="J")))
    residual = {e: np.maximum(r.integration.residual, 1e-18) for e, r in result.engines.items()}
    deviation = {f"{e} (shared algebra)": np.maximum(r.deviation, 1e-18) for e, r in result.engines.items()
                 if e != result.reference}
    deviation.update({f"{e} (native)": np.maximum(r.native_deviation, 1e-18) for e, r in result.engines.items()
                      if r.native_deviation is not None})
    doc.add(Heading("Closure residual and deviations", 1),
            Plot(_lines_figure(t, residual, "Closure residual max |r|", "m, rad", log=True),
                 esc("The closure residual per sample and engine (m, rad): the loops closed by Newton at every "
                     "evaluation."),
                 html=lines_html(t, residual, title="Closure residual max |r|", xlabel="t (s)", ylabel="m, rad",
                                 log_y=True, hlines=[(ASSEMBLY_TOLERANCE, "tolerance")])))
    if deviation:
        doc.add(Plot(_lines_figure(t, deviation, f"Largest link deviation from {result.reference}", "m", log=True),
                     esc("The largest link-origin distance from the reference's motion per sample (m)."),
                     html=lines_html(t, {k: v for k, v in deviation.items()}, title="Largest link deviation",
                                     xlabel="t (s)", ylabel="m", log_y=True, hlines=[(result.gate, "gate")])))
    jt = {f"{name}": ref.jt_lambda[:, k] for k, name in enumerate(m.joint_names)}
    if m.description.closures:
        doc.add(Heading("Constraint forces", 1),
                Plot(_lines_figure(t, jt, "Closure forces on the joints, J_c^T lambda", "N m or N"),
                     esc(f"The closures' generalised force on every tree joint, J_cᵀλ ({result.reference}), N m or N."),
                     html=lines_html(t, jt, title="J_c^T lambda per joint", xlabel="t (s)", ylabel="N m or N")))
    return doc


def write_reports(result: SimulationResult, folder: Path) -> list[str]:
    """report.html and report.pdf in ``folder``."""
    from .._document import write_document

    write_document(build_document(result), folder)
    return ["report.html", "report.pdf"]


__all__ = ["ENGINE_HEADER", "build_document", "engine_rows", "format_result", "write_reports"]
