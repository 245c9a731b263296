"""Interactive plots of the HTML reports: plotly's offline JavaScript, once per page, and 2D plots
(zoom, hover values, curves toggled from the legend) as HTML fragments.

Nothing is fetched at view time: :func:`plotly_script` inlines the plotly.js bundle that ships
with the plotly Python package (``plotly.offline.get_plotlyjs``), and every fragment of this
module and of :mod:`icaro._viewer` only calls ``Plotly.newPlot`` on it. The PNG figures of the
PDF stay matplotlib's (:mod:`icaro._report`).
"""

from __future__ import annotations

import functools
import json
import uuid
from typing import Mapping, Sequence

import numpy as np

PALETTE = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f")


@functools.lru_cache(maxsize=1)
def plotly_js() -> str:
    """The plotly.js bundle (minified JavaScript, about 4.8 MB) of the installed plotly package."""
    from plotly.offline import get_plotlyjs

    return get_plotlyjs()


LAZY_JS = ("window.icaroLazy=function(id,draw){var el=document.getElementById(id);"
           "if(!el||!('IntersectionObserver' in window)){draw();return;}"
           "var o=new IntersectionObserver(function(es){es.forEach(function(e){if(e.isIntersecting){"
           "o.disconnect();draw();}});},{rootMargin:'800px 0px'});o.observe(el);};")
"""Draws a plot when it comes within 800 px of the viewport: a page of thirty plots and five 3D
views opens at once, each drawn as the reader scrolls to it."""


def plotly_script() -> str:
    """``<script>`` with plotly.js inline and :data:`LAZY_JS`: put it once in a page, before any
    plot fragment."""
    return ("<script type='text/javascript'>" + plotly_js().replace("</script", "<\\/script") + "</script>"
            f"<script type='text/javascript'>{LAZY_JS}</script>")


def lazy_call(div: str, body: str) -> str:
    """JavaScript running ``body`` (which draws into ``div``) when the div nears the viewport
    (:data:`LAZY_JS`), or at once on a page without it."""
    return f"(window.icaroLazy||function(i,f){{f();}})('{div}',function(){{{body}}});"


def evenly_spaced(n: int, at_most: int) -> np.ndarray:
    """Indices of at most ``at_most`` of ``n`` samples, evenly spaced, the first and the last among
    them (ascending, no repeats): how a plot, a 3D view or a report thins a long run."""
    return np.unique(np.linspace(0, n - 1, min(n, at_most)).round().astype(int))


def _clean(y: np.ndarray, digits: int = 7) -> list:
    """Floats for JSON at ``digits`` significant digits; NaN and inf as null (a gap)."""
    a = np.asarray(y, dtype=float).reshape(-1)
    return [float(f"{v:.{digits}g}") if np.isfinite(v) else None for v in a]


def plot_div(data: list[dict], layout: dict, *, height_px: int = 360, div_id: str | None = None) -> str:
    """A ``<div>`` + ``<script>`` drawing plotly ``data`` (trace dicts) with ``layout``."""
    div = div_id or f"plot-{uuid.uuid4().hex[:12]}"
    lay = {"height": height_px, "margin": {"l": 60, "r": 20, "t": 40, "b": 45},
           "legend": {"font": {"size": 12}}, "hovermode": "x unified", **layout}
    payload = json.dumps({"data": data, "layout": lay}, separators=(",", ":")).replace("</", "<\\/")
    draw = "var f=" + payload + f";Plotly.newPlot('{div}',f.data,f.layout,{{responsive:true,displaylogo:false}});"
    return (f"<div id='{div}' class='plot' style='width:100%;height:{int(height_px)}px'></div>\n"
            f"<script>{lazy_call(div, draw)}</script>")


def line_traces(x: np.ndarray, series: Mapping[str, np.ndarray], *, dash: Mapping[str, str] | None = None,
                color: Mapping[str, str] | None = None, xaxis: str = "x", yaxis: str = "y",
                legendgroup: Mapping[str, str] | None = None, showlegend: bool = True,
                max_points: int = 2000) -> list[dict]:
    """One line trace per series over ``x`` (thinned evenly to ``max_points`` samples)."""
    xv = np.asarray(x, dtype=float)
    idx = evenly_spaced(xv.shape[0], max_points)
    x_json = _clean(xv[idx])  # the same abscissa for every series
    out = []
    for k, (name, y) in enumerate(series.items()):
        line = {"color": (color or {}).get(name, PALETTE[k % len(PALETTE)]), "width": 1.6}
        if dash and name in dash:
            line["dash"] = dash[name]
        tr = {"type": "scatter", "mode": "lines", "name": name, "x": x_json,
              "y": _clean(np.asarray(y, dtype=float)[idx]), "line": line, "xaxis": xaxis, "yaxis": yaxis,
              "showlegend": showlegend}
        if legendgroup and name in legendgroup:
            tr["legendgroup"] = legendgroup[name]
        out.append(tr)
    return out


def lines_html(x: np.ndarray, series: Mapping[str, np.ndarray], *, title: str, xlabel: str, ylabel: str,
               log_y: bool = False, hlines: Sequence[tuple[float, str]] = (), height_px: int = 360,
               dash: Mapping[str, str] | None = None) -> str:
    """An interactive line plot: ``series`` (name -> y, same length as ``x``) against ``x``.

    ``xlabel`` and ``ylabel`` carry their units, e.g. ``"t (s)"``; ``hlines`` are (y, label)
    dotted horizontal lines (a gate, a limit).
    """
    data = line_traces(x, series, dash=dash)
    shapes, notes = [], []
    for y, label in hlines:
        shapes.append({"type": "line", "xref": "paper", "x0": 0, "x1": 1, "y0": y, "y1": y,
                       "line": {"dash": "dot", "color": "#555", "width": 1}})
        notes.append({"xref": "paper", "x": 1, "y": float(np.log10(y)) if log_y and y > 0 else y,
                      "text": label, "showarrow": False, "xanchor": "right", "yanchor": "bottom",
                      "font": {"size": 11, "color": "#555"}})
    layout = {"title": {"text": title, "font": {"size": 14}}, "xaxis": {"title": {"text": xlabel}},
              "yaxis": {"title": {"text": ylabel}, "type": "log" if log_y else "linear",
                        "exponentformat": "power" if log_y else "none"},
              "shapes": shapes, "annotations": notes}
    return plot_div(data, layout, height_px=height_px)


def stacked_html(x: np.ndarray, rows: Sequence[Mapping[str, np.ndarray]], *, title: str, xlabel: str,
                 ylabels: Sequence[str], log_y: bool | Sequence[bool] = False,
                 hlines: Sequence[tuple[float, str]] = (), dash: Mapping[str, str] | None = None,
                 color: Mapping[str, str] | None = None, height_px: int | None = None,
                 columns: int = 1) -> str:
    """Subplots stacked on a shared x axis (one per motor, say), ``columns`` side by side.

    ``rows[k]`` maps series names to y (same length as ``x``) for subplot k (filled row by row);
    a name keeps its colour in every subplot and one legend entry toggles it everywhere.
    ``ylabels[k]`` carries the unit; ``log_y`` per subplot or for all; ``hlines`` (y, label) in every
    subplot (a gate, a limit).
    """
    n = len(rows)
    nrow = -(-n // columns)
    logs = [log_y] * n if isinstance(log_y, bool) else list(log_y)
    names: list[str] = []
    for r in rows:
        names += [k for k in r if k not in names]
    colours = {nm: (color or {}).get(nm, PALETTE[k % len(PALETTE)]) for k, nm in enumerate(names)}
    data, layout, shapes = [], {}, []
    gap = 0.06 if nrow > 1 else 0.0
    hgap = 0.08 if columns > 1 else 0.0
    h = (1.0 - gap * (nrow - 1)) / nrow
    w = (1.0 - hgap * (columns - 1)) / columns
    seen: set[str] = set()
    for k, series in enumerate(rows):
        r, c = divmod(k, columns)
        ax = "" if k == 0 else str(k + 1)
        top = 1.0 - r * (h + gap)
        layout[f"yaxis{ax}"] = {"domain": [top - h, top], "title": {"text": ylabels[k], "font": {"size": 12}},
                                "type": "log" if logs[k] else "linear", "anchor": f"x{ax}",
                                "exponentformat": "power" if logs[k] else "none"}
        layout[f"xaxis{ax}"] = {"domain": [c * (w + hgap), c * (w + hgap) + w], "anchor": f"y{ax}",
                                **({} if k == 0 else {"matches": "x"}),
                                "showticklabels": r == nrow - 1 or k + columns >= n,
                                **({"title": {"text": xlabel}} if (r == nrow - 1 or k + columns >= n) else {})}
        for tr in line_traces(x, series, dash=dash, color=colours, xaxis=f"x{ax}", yaxis=f"y{ax}",
                              legendgroup={nm: nm for nm in series}):
            tr["showlegend"] = tr["name"] not in seen
            seen.add(tr["name"])
            data.append(tr)
        for y, label in hlines:
            shapes.append({"type": "line", "xref": f"x{ax} domain", "yref": f"y{ax}", "x0": 0, "x1": 1,
                           "y0": y, "y1": y, "line": {"dash": "dot", "color": "#c00", "width": 1}})
    layout.update({"title": {"text": title, "font": {"size": 14}}, "shapes": shapes,
                   "legend": {"orientation": "h", "y": 1.0, "yanchor": "bottom", "x": 0, "font": {"size": 12}},
                   "margin": {"l": 70, "r": 20, "t": 80, "b": 45}})
    return plot_div(data, layout, height_px=height_px or 170 * nrow + 120)
