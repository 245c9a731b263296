"""``icaro check``'s human-readable outputs: the structure table (``--structure``), the terminal
summary, and one document (:mod:`icaro._document`) rendered as report.html (self-contained:
plotly.js inline, interactive plots and a 3D stick figure) and report.pdf (typeset A4, the same
tables and figures).

The report shows the structure table, the forces on the coordinates along the motion, the
agreement of every engine pair (eq. 48 per coordinate), the conditioning and the closure residual
along the motion, and the robot: a stick figure of the reference engine's link origins (segments:
every joint's parent → child, and the closure pairs) at home and along the motion.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .._numbers import fmt
from .._plotly import evenly_spaced
from .._report import Figure, text_table
from ..multibody.description import Closure, RobotDescription
from ..multibody.mechanism import Mechanism, tree_model
from ..multibody.stick import link_origins
from .run import CheckResult, engine_regularisation


def closure_frame(description: RobotDescription, name: str) -> str:
    """A closure frame as the structure table shows it: its name, its kind (link, joint, fixed
    joint, site) and the link of the engines' tree it is (or, for a site, is fixed to)."""
    f = description.frames.get(name)
    if f is None or f.kind == "link":
        return f"{name} (link)"
    if f.kind == "site":
        xyz = " ".join(f"{x:.4g}" for x in f.placement.xyz)
        return f"{name} (site on {f.link} at {xyz} m)"
    return f"{name} ({f.kind}; link {f.link})"


def closure_text(description: RobotDescription, closure: Closure) -> str:
    """One closure of the structure table: both frames with their kinds, the type, where read."""
    a, b = closure.names
    return (f"{closure_frame(description, a)} = {closure_frame(description, b)}, {closure.kind}, "
            f"from the {closure.source}")


def structure_rows(mechanism: Mechanism) -> list[tuple[str, str]]:
    """(quantity, value) rows of the structure table: one row per closure (its frames and their
    kinds) and one per note of the reader (limits 0/0 read as none, joint types, ...)."""
    m, d = mechanism, mechanism.description
    s = m.structure
    closures = [(f"closure {k + 1}", closure_text(d, c)) for k, c in enumerate(d.closures)]
    return [("robot", f"{m.name} ({d.source})"),
            ("joints", f"{m.nv} one-dof ({', '.join(m.joint_names[:6])}{', ...' if m.nv > 6 else ''}), "
                       f"{len(d.fixed_joints)} fixed"),
            ("motors", f"{len(m.motor_names)}: {', '.join(m.motor_names)}"),
            ("closures", f"{len(d.closures)}" if d.closures else "none (a tree)"),
            *closures,
            ("constraint rows", str(s.rows)),
            ("rank", str(s.rank)),
            ("redundant rows", str(s.rows - s.rank)),
            ("mobility", f"{m.mobility} = {m.nv} joints - rank {s.rank}"),
            ("idle coordinates", f"{len(m.idle_names)}: {', '.join(m.idle_names)}" if m.idle_names else "0"),
            ("massless moving bodies", f"{len(m.massless_bodies)}: {', '.join(m.massless_bodies[:4])}"
                                       f"{', ...' if len(m.massless_bodies) > 4 else ''}" if m.massless_bodies else "0"),
            ("condition number at home", fmt(s.condition)),
            ("home residual", f"{m.home_residual:.2e} (m, rad)"),
            ("gravity", " ".join(f"{g:.6g}" for g in d.gravity) + " m/s^2"),
            *[("note", n) for n in d.notes]]


def format_structure(mechanism: Mechanism) -> str:
    return "\n".join(text_table(("quantity", "value"), structure_rows(mechanism)))


def engine_rows(result: CheckResult) -> list[list[str]]:
    rows = []
    for name, r in result.engines.items():
        err = result.errors.get(name)
        rows.append([name, "reference" if err is None else fmt(float(np.max(err)), ".2e"), fmt(r.round_trip, ".2e"),
                     fmt(float(np.max(r.motion.residual)), ".1e"), fmt(r.energy_residual, ".2e"),
                     "-" if r.native_forward_deviation_m is None else f"{r.native_forward_deviation_m * 1e6:.3g}",
                     fmt(r.native_max_error, ".3g"), f"{r.us_per_sample:.0f}"])
    rows += [[name, "failed"] + ["-"] * (len(ENGINE_HEADER) - 2) for name in result.failures]
    return rows


ENGINE_HEADER = ("engine", "eq. 48 vs ref", "round trip", "closure |r|", "energy", "native fwd (um)",
                 "native inv eq. 48", "us/sample")


def format_result(result: CheckResult) -> str:
    """The terminal summary: the engines' table, the agreement, the model, the gate."""
    lines = text_table(ENGINE_HEADER, engine_rows(result), right_from=1)
    for pair, v in result.agreement.items():
        lines.append(f"agreement {pair}: {v:.2e}")
    if result.model_name:
        lines.append(f"model {result.model_name}: eq. 48 {float(np.max(result.model_error)):.2e}")
    if len(result.mechanism.idle_names):
        lines.append(f"idle forces: max {result.idle_force_max():.3g} (motors: {result.motor_force_max():.3g})")
    bounds = [f"{e} {r.native_regularisation:.1e}" for e, r in result.engines.items()
              if r.native_regularisation is not None]
    if bounds:
        lines.append("native paths' inertia change (relative, N^T dM N): " + ", ".join(bounds))
    lines += [f"note: {n}" for n in result.notes]
    lines.append(f"gate (tolerance {result.tolerance:g}): {'passed' if result.passed else 'FAILED'}")
    return "\n".join(lines)


# -- the figures ------------------------------------------------------------------------------


def stick_figure(result: CheckResult, max_samples: int = 120) -> tuple[np.ndarray, dict[str, np.ndarray],
                                                                        list[tuple[str, str]]]:
    """(times, link name -> origins (K, 3) m, segments) of the reference engine's motion, thinned."""
    m = result.mechanism
    idx = evenly_spaced(len(result.motion.t), max_samples)
    points, segments = link_origins(tree_model(m, result.reference), m.description,
                                    result.reference_result.motion.q[idx])
    return result.motion.t[idx], points, segments


def _forces_figure(result: CheckResult) -> Figure:
    fig = Figure(figsize=(10, 5.5))
    ax = fig.add_subplot()
    t = result.motion.t
    tau = result.reference_result.inverse.tau
    for k, name in enumerate(result.mechanism.coordinate_names):
        line, = ax.plot(t, tau[:, k], label=f"{name} ({result.reference})")
        if result.model_tau is not None:
            ax.plot(t, result.model_tau[:, k], "--", color=line.get_color(), label=f"{name} (model)")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("force on the coordinate (N or N m)")
    ax.set_title("Constrained inverse dynamics: forces on the independent coordinates")
    ax.legend(fontsize=7, ncol=2)
    ax.grid(alpha=0.3)
    return fig


def _worst_errors(result: CheckResult) -> dict[str, np.ndarray]:
    """"<engine> vs <reference>" (and "model vs <reference>") -> eq. 48 of the worst coordinate per
    sample, floored at 1e-18 for a log scale: the curves of the agreement figure and its plot."""
    errors = {f"{e} vs {result.reference}": err for e, err in result.errors.items()}
    if result.model_error is not None:
        errors[f"model vs {result.reference}"] = result.model_error
    return {k: np.maximum(np.max(err, axis=1), 1e-18) for k, err in errors.items()}


def _errors_figure(result: CheckResult, errors: dict[str, np.ndarray]) -> Figure:
    fig = Figure(figsize=(10, 4.8))
    ax = fig.add_subplot()
    for label, worst in errors.items():
        ax.semilogy(result.motion.t, worst, label=label)
    ax.axhline(result.tolerance, ls=":", color="k", label=f"gate {result.tolerance:g}")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("eq. 48, worst coordinate")
    ax.set_title("Agreement along the motion")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    return fig


def _conditioning(result: CheckResult) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
    """(engine -> the closure's condition number per sample, engine -> its residual max |r| (m, rad)
    per sample, floored at 1e-18 for a log scale): the curves of the conditioning figure and plot."""
    return ({e: r.motion.condition for e, r in result.engines.items()},
            {e: np.maximum(r.motion.residual, 1e-18) for e, r in result.engines.items()})


def _conditioning_figure(result: CheckResult, condition: dict[str, np.ndarray],
                         residual: dict[str, np.ndarray]) -> Figure:
    fig = Figure(figsize=(10, 4.8))
    ax1, ax2 = fig.subplots(1, 2)
    t = result.motion.t
    for name in condition:
        ax1.semilogy(t, condition[name], label=name)
        ax2.semilogy(t, residual[name], label=name)
    ax1.set_title("condition number of the closure")
    ax2.set_title("closure residual max |r| (m, rad)")
    for ax in (ax1, ax2):
        ax.set_xlabel("t (s)")
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
    return fig


COLUMNS = ("eq. 48: per coordinate, |τ<sub>ref</sub> − τ| / max<sub>t</sub> |τ<sub>ref</sub>| (idle coordinates over "
           "the largest motor force), worst coordinate and sample; round trip: the forward dynamics of the computed "
           "forces against q̈<sub>c</sub>, max |Δq̈<sub>c</sub>| / max |q̈<sub>c</sub>|; closure |r|: the largest "
           "residual along the motion (m, rad); energy: |∫τ·v dt − Δ(T+U)| / ∫|τ·v| dt (trapezoid rule, of order "
           "dt²; reported); native fwd: the engine's own closed-loop simulation driven by the same forces, the "
           "largest link-origin deviation from the motion (µm; reported); native inv: the engine's own inverse "
           "dynamics against the closed chain's forces, eq. 48 (a finding); µs/sample: closing plus inverse dynamics.")
"""The caption of the engines' table (markup)."""


# -- the document -----------------------------------------------------------------------------


def build_document(result: CheckResult):
    """The report's blocks (module docstring): an :class:`icaro._document.Document`."""
    from .._document import Document, Heading, Para, Plot, Table, Verdicts, esc, typeset, verdict
    from .._plotly import lines_html, stacked_html
    from .._viewer import robot_view_figure, robot_view_html

    m = result.mechanism
    t = result.motion.t
    tol = result.tolerance
    doc = Document(f"icaro check: {esc(m.name)}",
                   subtitle=f"{esc(m.description.source)}; {esc(result.motion.kind)} motion, {len(t)} samples over "
                            f"{t[-1] - t[0]:.3g} s; reference engine {esc(result.reference)}")
    worst = max(result.agreement.values()) if result.agreement else None
    lines = [verdict(result.passed, "gate passed" if result.passed else "gate FAILED")
             + esc(f": every engine pair, every round trip{' and the model' if result.model_name else ''} within "
                   f"{tol:g} (eq. 48)")]
    if worst is not None:
        lines.append(verdict(worst <= tol, f"{worst:.2e}") + esc(" worst engine pair"))
    if result.model_name:
        me = float(np.max(result.model_error))
        lines.append(verdict(me <= tol, f"{me:.2e}") + esc(f" model {result.model_name} against {result.reference}"))
    lines += [verdict(False, "failed") + esc(f" {e}: {why}") for e, why in result.failures.items()]
    doc.add(Verdicts(lines))
    doc.add(Heading("Structure", 1), Table(["quantity", "value"], [[esc(a), esc(b)] for a, b in structure_rows(m)],
                                           align_left=(0, 1), col_widths=(25, 75)))
    rows = engine_rows(result)

    def engine_class(r: int, k: int) -> str | None:
        if rows[r][1] == "failed":
            return "fail"
        if k not in (1, 2) or rows[r][k] in ("reference", "-"):
            return None
        return "pass" if float(rows[r][k]) <= tol else "fail"

    doc.add(Heading("Engines", 1), Table.of_text(ENGINE_HEADER, rows, header_markup=typeset,
                                                 cell_class=engine_class, caption=COLUMNS))
    pairs = list(result.agreement.items())
    doc.add(Heading("Agreement per pair", 1),
            Table(["pair", "max eq. 48", "within the gate"],
                  [[esc(p), f"{v:.2e}", "yes" if v <= tol else "no"] for p, v in pairs],
                  cell_class=lambda r, k: ("pass" if pairs[r][1] <= tol else "fail") if k == 1 else None))
    if result.errors:
        doc.add(Table(["engine"] + [esc(c) for c in m.coordinate_names],
                      [[esc(e)] + [f"{x:.2e}" for x in np.max(err, axis=0)] for e, err in result.errors.items()],
                      caption=f"max<sub>t</sub> eq. 48 per coordinate against {esc(result.reference)}."))
    if result.model_name:
        doc.add(Table(["model"] + [esc(c) for c in m.coordinate_names],
                      [[esc(result.model_name)] + [f"{x:.2e}" for x in np.max(result.model_error, axis=0)]],
                      caption=f"max<sub>t</sub> eq. 48 per coordinate of the model against {esc(result.reference)}."))
    bounds = [(e, r.native_regularisation) for e, r in result.engines.items() if r.native_regularisation is not None]
    if bounds:
        doc.add(Heading("Massless bodies and regularisation", 1),
                Table(["engine", "native inertia change", "what the engine needs"],
                      [[esc(e), f"{b:.1e}", esc(engine_regularisation(e))] for e, b in bounds], align_left=(0, 2),
                      col_widths=(12, 13, 75),
                      caption="native inertia change: the largest relative change the engine's native model makes "
                              "to the closed chain's mass matrix N<sup>T</sup>MN at the first sample (generalised "
                              "eigenvalues of N<sup>T</sup>(M<sub>native</sub> − M)N against N<sup>T</sup>MN); it "
                              "bounds, to first order, the relative error of the native path's accelerations. The "
                              "shared algebra's primitives carry no regularisation."))
    if m.idle_names:
        doc.add(Para(esc(f"Idle coordinates ({', '.join(m.idle_names)}) held still: the largest force they need is "
                         f"{result.idle_force_max():.3g}, against {result.motor_force_max():.3g} on the motors "
                         "(N or N m).")))
    doc.add(*[Para(esc(f"Note: {n}"), small=True) for n in result.notes])
    tau = result.reference_result.inverse.tau
    series = {f"{n} ({result.reference})": tau[:, k] for k, n in enumerate(m.coordinate_names)}
    dash = {}
    if result.model_tau is not None:
        for k, n in enumerate(m.coordinate_names):
            series[f"{n} (model)"] = result.model_tau[:, k]
            dash[f"{n} (model)"] = "dash"
    doc.add(Heading("Forces along the motion", 1),
            Plot(_forces_figure(result), esc(f"The forces on the independent coordinates (N or N m), "
                                             f"{result.reference}" + (", the model dashed" if dash else "") + "."),
                 html=lines_html(t, series, title="Forces on the independent coordinates", xlabel="t (s)",
                                 ylabel="N or N m", dash=dash)))
    errors = _worst_errors(result)
    if errors:
        doc.add(Heading("Agreement along the motion", 1),
                Plot(_errors_figure(result, errors),
                     esc("eq. 48, worst coordinate, per sample; the dotted line is the gate."),
                     html=lines_html(t, errors, title="eq. 48, worst coordinate", xlabel="t (s)", ylabel="eq. 48",
                                     log_y=True, hlines=[(tol, "gate")])))
    condition, residual = _conditioning(result)
    doc.add(Heading("Conditioning along the motion", 1),
            Plot(_conditioning_figure(result, condition, residual),
                 esc("The 1-norm condition number of the closure's dependent block and the closure residual, per "
                     "sample and engine."),
                 html=stacked_html(t, [condition, residual], title="The closure's condition number and residual",
                                   xlabel="t (s)", ylabels=["1-norm condition", "max |r| (m, rad)"], log_y=True,
                                   columns=2)))
    times, points, segments = stick_figure(result)
    home = {k: v[:1] for k, v in points.items()}
    doc.add(Heading("The robot", 1),
            Plot(robot_view_figure(times[:1], home, segments, title=f"{m.name} at home", instants=1),
                 esc(f"The robot at home: the link origins ({result.reference}), every joint's parent to child and "
                     "the closure pairs.")),
            Plot(robot_view_figure(times, points, segments, title=f"{m.name} along the motion"),
                 esc("The robot at four instants along the motion (light to dark). In the HTML: drag to rotate, play "
                     "or scrub the time."),
                 html=robot_view_html(times, points, segments, title=f"{m.name} along the motion (drag to rotate)")))
    return doc


def write_reports(result: CheckResult, folder: Path) -> list[str]:
    """report.html and report.pdf in ``folder`` (one document, :mod:`icaro._document`); the file names."""
    from .._document import write_document

    write_document(build_document(result), folder)  # its figures carry no png_name: no figures/ folder
    return ["report.html", "report.pdf"]


__all__ = ["COLUMNS", "ENGINE_HEADER", "build_document", "engine_rows", "format_result", "format_structure", "stick_figure", "structure_rows",
           "write_reports"]
