"""``icaro check``'s human-readable outputs: the structure table (``--structure``), the terminal
summary, report.html (self-contained: plotly.js inline, interactive plots and a 3D stick figure)
and report.pdf (the same tables and figures as pages).

The report shows the structure table, the forces on the coordinates along the motion, the
agreement of every engine pair (eq. 48 per coordinate), the conditioning and the closure residual
along the motion, and the robot: a stick figure of the reference engine's link origins (segments:
every joint's parent → child, and the closure pairs) at home and along the motion.
"""

from __future__ import annotations

import html
from pathlib import Path

import numpy as np

from .._report import Figure, html_page, html_table, img_figure, png_bytes, text_page, text_table
from ..multibody.mechanism import Mechanism, tree_model
from .run import CheckResult

from matplotlib.backends.backend_pdf import PdfPages  # noqa: E402  (after _report selected Agg)


def _g(x: float | None, fmt: str = ".3g") -> str:
    return "-" if x is None else format(float(x), fmt)


def structure_rows(mechanism: Mechanism) -> list[tuple[str, str]]:
    """(quantity, value) rows of the structure table."""
    m, d = mechanism, mechanism.description
    s = m.structure
    closures = ", ".join(f"{c.frame_a}-{c.frame_b} ({c.kind})" for c in d.closures) or "none (a tree)"
    return [("robot", f"{m.name} ({d.source})"),
            ("joints", f"{m.nv} one-dof ({', '.join(m.joint_names[:6])}{', ...' if m.nv > 6 else ''}), "
                       f"{len(d.fixed_joints)} fixed"),
            ("motors", f"{len(m.motor_names)}: {', '.join(m.motor_names)}"),
            ("closures", f"{len(d.closures)}: {closures}"),
            ("constraint rows", str(s.rows)),
            ("rank", str(s.rank)),
            ("redundant rows", str(s.rows - s.rank)),
            ("mobility", f"{m.mobility} = {m.nv} joints - rank {s.rank}"),
            ("idle coordinates", f"{len(m.idle_names)}: {', '.join(m.idle_names)}" if m.idle_names else "0"),
            ("condition number at home", _g(s.condition)),
            ("home residual", f"{m.home_residual:.2e} (m, rad)"),
            ("gravity", " ".join(f"{g:.6g}" for g in d.gravity) + " m/s^2")]


def format_structure(mechanism: Mechanism) -> str:
    return "\n".join(text_table(("quantity", "value"), structure_rows(mechanism)))


def engine_rows(result: CheckResult) -> list[list[str]]:
    rows = []
    for name, r in result.engines.items():
        err = result.errors.get(name)
        rows.append([name, "reference" if err is None else _g(float(np.max(err)), ".2e"), _g(r.round_trip, ".2e"),
                     _g(float(np.max(r.motion.residual)), ".1e"), _g(r.energy_residual, ".2e"),
                     "-" if r.native_forward_deviation_m is None else f"{r.native_forward_deviation_m * 1e6:.3g}",
                     _g(r.native_max_error, ".3g"), f"{r.us_per_sample:.0f}"])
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
    lines += [f"note: {n}" for n in result.notes]
    lines.append(f"gate (tolerance {result.tolerance:g}): {'passed' if result.passed else 'FAILED'}")
    return "\n".join(lines)


# -- the figures ------------------------------------------------------------------------------


def stick_figure(result: CheckResult, max_samples: int = 120) -> tuple[np.ndarray, dict[str, np.ndarray],
                                                                        list[tuple[str, str]]]:
    """(times, link name -> origins (K, 3) m, segments) of the reference engine's motion, thinned."""
    m = result.mechanism
    d = m.description
    tree = tree_model(m, result.reference)
    motion = result.reference_result.motion
    idx = np.unique(np.linspace(0, len(result.motion.t) - 1, min(len(result.motion.t), max_samples)).round()
                    .astype(int))
    links = list(d.links)
    pos = np.array([tree.frame_positions(motion.q[k], links) for k in idx])  # (K, L, 3)
    points = {ln: pos[:, j] for j, ln in enumerate(links)}
    segments = [(j.parent, j.child) for j in d.joints + d.fixed_joints]
    segments += [(c.frame_a, c.frame_b) for c in d.closures]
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


def _errors_figure(result: CheckResult) -> Figure:
    fig = Figure(figsize=(10, 5.5))
    ax1, ax2 = fig.subplots(1, 2)
    t = result.motion.t
    for name, err in result.errors.items():
        ax1.semilogy(t, np.maximum(np.max(err, axis=1), 1e-18), label=f"{name} vs {result.reference}")
    if result.model_error is not None:
        ax1.semilogy(t, np.maximum(np.max(result.model_error, axis=1), 1e-18), label="model vs " + result.reference)
    ax1.axhline(result.tolerance, ls=":", color="k", label=f"gate {result.tolerance:g}")
    ax1.set_xlabel("t (s)")
    ax1.set_ylabel("eq. 48, worst coordinate")
    ax1.set_title("Agreement")
    ax1.legend(fontsize=7)
    for name, r in result.engines.items():
        ax2.semilogy(t, r.motion.condition, label=f"condition ({name})")
    ax2.set_xlabel("t (s)")
    ax2.set_title("Conditioning of the closure along the motion")
    ax2.legend(fontsize=7)
    return fig


def _tables_page(result: CheckResult) -> Figure:
    blocks = [("Structure", text_table(("quantity", "value"), structure_rows(result.mechanism))),
              ("Engines", text_table(ENGINE_HEADER, engine_rows(result), right_from=1)),
              ("Agreement and gate", [f"{p}: {v:.2e}" for p, v in result.agreement.items()]
               + ([f"model {result.model_name}: {float(np.max(result.model_error)):.2e}"] if result.model_name else [])
               + [f"gate (tolerance {result.tolerance:g}): {'passed' if result.passed else 'FAILED'}"]
               + [f"note: {n}" for n in result.notes])]
    return text_page(f"icaro check: {result.mechanism.name}", blocks)


# -- the documents ----------------------------------------------------------------------------


def write_reports(result: CheckResult, folder: Path) -> list[str]:
    """report.html and report.pdf in ``folder``; the file names."""
    from .._plotly import lines_html, plotly_script
    from .._viewer import robot_view_figure, robot_view_html

    m = result.mechanism
    t = result.motion.t
    times, points, segments = stick_figure(result)
    home_points = {k: v[:1] for k, v in points.items()}
    verdict = ("<p class='verdict-pass'>gate passed</p>" if result.passed else "<p class='verdict-fail'>gate FAILED</p>")
    tau = result.reference_result.inverse.tau
    series = {f"{n} ({result.reference})": tau[:, k] for k, n in enumerate(m.coordinate_names)}
    dash = {}
    if result.model_tau is not None:
        for k, n in enumerate(m.coordinate_names):
            series[f"{n} (model)"] = result.model_tau[:, k]
            dash[f"{n} (model)"] = "dash"
    errors = {f"{e} vs {result.reference}": np.maximum(np.max(err, axis=1), 1e-18) for e, err in result.errors.items()}
    if result.model_error is not None:
        errors[f"model vs {result.reference}"] = np.maximum(np.max(result.model_error, axis=1), 1e-18)
    pair_rows = [[p, f"{v:.2e}", "yes" if v <= result.tolerance else "no"] for p, v in result.agreement.items()]
    per_coord = [[e] + [f"{x:.2e}" for x in np.max(err, axis=0)] for e, err in result.errors.items()]
    e = html.escape
    body = [f"<h1>icaro check: {e(m.name)}</h1>", verdict,
            f"<p>Motion: {e(result.motion.kind)}, {len(t)} samples over {t[-1] - t[0]:.3g} s; reference engine "
            f"{e(result.reference)}; gate: every pair of engines, every round trip"
            f"{' and the model' if result.model_name else ''} within {result.tolerance:g} (eq. 48).</p>",
            "<h2>Structure</h2>", html_table(("quantity", "value"), structure_rows(m)),
            "<h2>Engines</h2>", html_table(ENGINE_HEADER, engine_rows(result)),
            "<p>eq. 48: per coordinate, |τ_ref − τ| / max_t |τ_ref| (idle coordinates over the largest motor "
            "force); round trip: forward dynamics of the inverse-dynamics forces against q̈_c; energy: "
            "|∫τ·v dt − Δ(T+U)| / ∫|τ·v| dt (trapezoid rule, of order dt²); native forward: the engine's own "
            "closed-loop simulation driven by the same forces, largest link-origin deviation; native inverse: "
            "the engine's own inverse dynamics, eq. 48 against the closed chain's forces (a finding).</p>",
            "<h2>Agreement per pair</h2>", html_table(("pair", "max eq. 48", "within gate"), pair_rows)]
    if per_coord:
        body.append(html_table(("engine",) + m.coordinate_names, per_coord))
    if result.model_name:
        body.append(html_table(("model",) + m.coordinate_names,
                               [[result.model_name] + [f"{x:.2e}" for x in np.max(result.model_error, axis=0)]]))
    if m.idle_names:
        body.append(f"<p>Idle coordinates ({e(', '.join(m.idle_names))}) held still: the largest force they need "
                    f"is {result.idle_force_max():.3g} against {result.motor_force_max():.3g} on the motors.</p>")
    body += [f"<p>Note: {e(n)}</p>" for n in result.notes]
    body += ["<h2>Forces along the motion</h2>",
             lines_html(t, series, title="Forces on the independent coordinates", xlabel="t (s)",
                        ylabel="N or N m", dash=dash),
             "<h2>Agreement along the motion</h2>",
             lines_html(t, errors, title="eq. 48, worst coordinate", xlabel="t (s)", ylabel="eq. 48", log_y=True,
                        hlines=[(result.tolerance, "gate")]) if errors else "<p>One engine only.</p>",
             "<h2>Conditioning along the motion</h2>",
             lines_html(t, {e_: r.motion.condition for e_, r in result.engines.items()},
                        title="condition number of the closure", xlabel="t (s)", ylabel="1-norm condition",
                        log_y=True),
             lines_html(t, {e_: np.maximum(r.motion.residual, 1e-18) for e_, r in result.engines.items()},
                        title="closure residual", xlabel="t (s)", ylabel="max |r| (m, rad)", log_y=True),
             "<h2>The robot</h2>",
             robot_view_html(times, points, segments, title=f"{m.name} along the motion ({result.reference})"),
             img_figure(png_bytes(robot_view_figure(times[:1], home_points, segments, title=f"{m.name} at home",
                                                    instants=1)), "the robot at home (link origins)")]
    page = html_page(f"icaro check: {m.name}", plotly_script() + "\n" + "\n".join(body))
    (folder / "report.html").write_text(page, encoding="utf-8")
    with PdfPages(folder / "report.pdf") as pdf:
        for fig in (_tables_page(result), _forces_figure(result), _errors_figure(result),
                    robot_view_figure(times, points, segments, title=f"{m.name} along the motion")):
            pdf.savefig(fig)
    return ["report.html", "report.pdf"]


__all__ = ["ENGINE_HEADER", "engine_rows", "format_result", "format_structure", "stick_figure", "structure_rows",
           "write_reports"]
