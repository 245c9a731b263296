"""The robot as a moving 3D stick figure: an interactive HTML view and a still PNG for the PDF.

Engine-free and robot-agnostic: it takes named points (the joints and link frames of any robot,
as (K, 3) arrays of positions in the base frame, metres) and the segments joining them, plus an
optional path traced by a point of interest (the platform), and draws

- :func:`robot_view_html`: a self-contained HTML fragment (a ``<div>`` and its ``<script>``) with a
  plotly 3D figure the reader rotates and zooms, with play / pause buttons and a scrub slider over
  time. Plotly's JavaScript is not in the fragment: the page carries it once
  (:func:`icaro._plotly.plotly_script`), so several views share one copy and nothing is fetched
  from the network at view time.
- :func:`robot_view_figure`: a matplotlib 3D figure of the stick figure at a few instants (faded
  to solid with time) over the path, for a PDF page.

Why plotly: its offline bundle is one JavaScript file with WebGL 3D scatter/line traces and a
built-in animation machinery (frames, slider, play button), so a view is data plus a few lines of
layout, with no server (meshcat needs a running server or a recorded static file from its own
viewer) and no hand-written three.js. The points come from whoever calls: the reports take them
from the engines' own kinematics (:func:`icaro.multibody.stick.link_origins`), never from the
paper model's kinematics.
"""

from __future__ import annotations

import html
import json
import uuid
from typing import Mapping, Sequence

import numpy as np

from ._plotly import evenly_spaced, lazy_call
from ._report import Figure  # Agg backend selected there

MAX_FRAMES = 120
"""Most animation frames a view carries (the samples are thinned evenly to this many)."""

_JOINT_COLOR = "#1f4e99"
_LINK_COLOR = "#444444"
_PATH_COLOR = "#d62728"


def _check(times: np.ndarray, points: Mapping[str, np.ndarray], segments: Sequence[tuple[str, str]],
           path: np.ndarray | None) -> tuple[np.ndarray, dict[str, np.ndarray], np.ndarray | None]:
    t = np.asarray(times, dtype=float).reshape(-1)
    k = t.shape[0]
    if k == 0:
        raise ValueError("robot view: no samples")
    pts = {}
    for name, p in points.items():
        a = np.asarray(p, dtype=float)
        if a.shape != (k, 3):
            raise ValueError(f"robot view: point {name!r} has shape {a.shape}, expected ({k}, 3)")
        pts[str(name)] = a
    for a, b in segments:
        for n in (a, b):
            if n not in pts:
                raise ValueError(f"robot view: segment ({a!r}, {b!r}) names the unknown point {n!r}")
    pp = None
    if path is not None:
        pp = np.asarray(path, dtype=float)
        if pp.ndim != 2 or pp.shape[1] != 3:
            raise ValueError(f"robot view: path has shape {pp.shape}, expected (M, 3)")
    return t, pts, pp


def _cube(pts: dict[str, np.ndarray], path: np.ndarray | None) -> tuple[np.ndarray, float]:
    """(centre, half side), m: the smallest cube about every point and the path over the motion
    (half side at least 1 mm): both views' equal-scale axes."""
    allp = np.concatenate(list(pts.values()) + ([path] if path is not None else []))
    lo, hi = allp.min(axis=0), allp.max(axis=0)
    return (lo + hi) / 2, max(float((hi - lo).max()) / 2, 1e-3)


def _segments_xyz(pts: dict[str, np.ndarray], segments: Sequence[tuple[str, str]], j: int) -> list[list]:
    xs, ys, zs = [], [], []
    for a, b in segments:
        pa, pb = pts[a][j], pts[b][j]
        xs += [pa[0], pb[0], None]
        ys += [pa[1], pb[1], None]
        zs += [pa[2], pb[2], None]
    return [xs, ys, zs]


def _r(v: float | None) -> float | None:
    return None if v is None else round(float(v), 6)  # µm: far finer than a screen's pixel


def _rl(xs: list) -> list:
    return [_r(v) for v in xs]


def robot_view_html(times: np.ndarray, points: Mapping[str, np.ndarray], segments: Sequence[tuple[str, str]], *,
                    path: np.ndarray | None = None, title: str, max_frames: int = MAX_FRAMES,
                    height_px: int = 560, div_id: str | None = None) -> str:
    """An interactive 3D stick figure of a moving robot, as an HTML fragment (needs plotly.js on the page).

    Args:
        times: s, shape (K,): the instants of the samples.
        points: name -> positions in the base frame, m, shape (K, 3) each (joints, link frames).
        segments: pairs of point names drawn as links.
        path: m, shape (M, 3): a path drawn whole (e.g. the platform's, every sample), or None.
        title: the figure's title.
        max_frames: the samples are thinned evenly to at most this many animation frames.
        height_px: the view's height in CSS pixels (its width follows the page).
        div_id: the ``<div>``'s id (default: a fresh unique one).

    Returns:
        ``<div>`` + ``<script>`` calling ``Plotly.newPlot`` with the figure, its frames, a play /
        pause button and a time slider; the axes are fixed over the motion and equal in scale. On a
        page with :func:`icaro._plotly.plotly_script` it is drawn when scrolled near; elsewhere at once.

    Raises:
        ValueError: a point not of shape (K, 3), a segment naming an unknown point, a bad path.
    """
    t, pts, pp = _check(times, points, segments, path)
    idx = evenly_spaced(t.shape[0], max_frames)
    names = list(pts)
    centre, half = _cube(pts, pp)
    half *= 1.08  # an 8 % margin about the motion
    ranges = [[_r(c - half), _r(c + half)] for c in centre]

    def joints(j: int) -> list[list]:
        return [_rl([pts[n][j, d] for n in names]) for d in range(3)]

    def moving(j: int) -> list[dict]:
        sx, sy, sz = (_rl(v) for v in _segments_xyz(pts, segments, j))
        jx, jy, jz = joints(j)
        return [{"type": "scatter3d", "x": sx, "y": sy, "z": sz},
                {"type": "scatter3d", "x": jx, "y": jy, "z": jz}]

    j0 = int(idx[0])
    data = moving(j0)
    data[0].update(mode="lines", name="links", line={"color": _LINK_COLOR, "width": 7}, hoverinfo="skip")
    data[1].update(mode="markers", name="joints", text=names, marker={"size": 4, "color": _JOINT_COLOR},
                   hovertemplate="%{text}<br>x %{x:.4f} m<br>y %{y:.4f} m<br>z %{z:.4f} m<extra></extra>")
    if pp is not None:
        data.append({"type": "scatter3d", "mode": "lines", "name": "platform path",
                     "x": _rl(pp[:, 0]), "y": _rl(pp[:, 1]), "z": _rl(pp[:, 2]),
                     "line": {"color": _PATH_COLOR, "width": 3}, "hoverinfo": "skip"})
    frames = [{"name": f"{t[j]:.4g}", "data": moving(int(j)), "traces": [0, 1]} for j in idx]
    step_ms = 1000.0 * float(t[idx[-1]] - t[idx[0]]) / max(len(idx) - 1, 1)
    step_ms = min(max(step_ms, 30.0), 200.0)
    anim = {"frame": {"duration": step_ms, "redraw": True}, "transition": {"duration": 0},
            "mode": "immediate", "fromcurrent": True}
    axis = {"showbackground": True, "backgroundcolor": "#f4f6f9"}
    layout = {
        "title": {"text": html.escape(title), "font": {"size": 14}},
        "height": height_px, "margin": {"l": 0, "r": 0, "t": 40, "b": 0},
        "legend": {"x": 0.0, "y": 0.98, "font": {"size": 12}},
        "scene": {"aspectmode": "cube",
                  "xaxis": {**axis, "title": {"text": "x (m)"}, "range": ranges[0]},
                  "yaxis": {**axis, "title": {"text": "y (m)"}, "range": ranges[1]},
                  "zaxis": {**axis, "title": {"text": "z (m)"}, "range": ranges[2]},
                  "camera": {"eye": {"x": 1.5, "y": 1.5, "z": 1.1}}},
        "updatemenus": [{"type": "buttons", "direction": "left", "x": 0.0, "y": 0.0, "xanchor": "left",
                         "yanchor": "top", "pad": {"t": 10, "r": 10}, "showactive": False,
                         "buttons": [{"label": "\u25b6 play", "method": "animate", "args": [None, anim]},
                                     {"label": "\u275a\u275a pause", "method": "animate",
                                      "args": [[None], {"frame": {"duration": 0, "redraw": False},
                                                        "mode": "immediate", "transition": {"duration": 0}}]}]}],
        "sliders": [{"active": 0, "x": 0.18, "y": 0.0, "len": 0.8, "xanchor": "left", "yanchor": "top",
                     "pad": {"t": 10}, "ticklen": 0, "minorticklen": 0, "tickwidth": 0, "font": {"color": "rgba(0,0,0,0)"}, "currentvalue": {"prefix": "t = ", "suffix": " s", "font": {"size": 12}},
                     "steps": [{"label": f["name"], "method": "animate",
                                "args": [[f["name"]], {"frame": {"duration": 0, "redraw": True},
                                                       "mode": "immediate", "transition": {"duration": 0}}]}
                               for f in frames]}],
    }
    div = div_id or f"robot-{uuid.uuid4().hex[:12]}"
    payload = json.dumps({"data": data, "layout": layout, "frames": frames}, separators=(",", ":"))
    payload = payload.replace("</", "<\\/")  # never close the script early
    draw = ("var f=" + payload + f";Plotly.newPlot('{div}',f.data,f.layout,{{responsive:true,displaylogo:false}})"
            f".then(function(){{Plotly.addFrames('{div}',f.frames);}});")
    return (f"<div id='{html.escape(div)}' class='robot-view' style='width:100%;height:{int(height_px)}px'></div>\n"
            f"<script>{lazy_call(div, draw)}</script>")


def robot_view_figure(times: np.ndarray, points: Mapping[str, np.ndarray], segments: Sequence[tuple[str, str]], *,
                      path: np.ndarray | None = None, title: str, instants: int = 4,
                      size: tuple[float, float] = (7.0, 5.2)) -> Figure:
    """The stick figure at ``instants`` evenly spaced samples (light to dark with time) over ``path``.

    Same arguments as :func:`robot_view_html` (points in m, base frame); a matplotlib Figure for a
    PDF page or a PNG, equal axis scales, the instants' times in the legend.
    """
    t, pts, pp = _check(times, points, segments, path)
    fig = Figure(figsize=size)
    ax = fig.add_subplot(projection="3d")
    idx = evenly_spaced(t.shape[0], max(instants, 1))
    shades = np.linspace(0.35, 1.0, len(idx))
    for s, j in zip(shades, idx):
        colour = (0.12 * s + (1 - s) * 0.85, 0.30 * s + (1 - s) * 0.85, 0.60 * s + (1 - s) * 0.9)
        for n, (a, b) in enumerate(segments):
            pa, pb = pts[a][j], pts[b][j]
            ax.plot(*zip(pa, pb), color=colour, lw=1.8, label=f"t = {t[j]:.3g} s" if n == 0 else None)
        ax.scatter(*np.array([pts[n][j] for n in pts]).T, color=colour, s=6, depthshade=False)
    if pp is not None:
        ax.plot(pp[:, 0], pp[:, 1], pp[:, 2], color=_PATH_COLOR, lw=1.2, label="platform path")
    centre, half = _cube(pts, pp)
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1))
    ax.view_init(elev=22, azim=40)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    return fig
