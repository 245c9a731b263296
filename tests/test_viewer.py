"""The 3D robot view (icaro._viewer), the interactive plots' fragments (icaro._plotly) and the
stick figure from Pinocchio's frames (icaro.multibody.pinocchio.frames)."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

from icaro import _plotly, _viewer


def _toy(k=50):
    t = np.linspace(0.0, 2.0, k)
    a = np.zeros((k, 3))
    b = np.c_[np.cos(t), np.sin(t), np.ones(k)]
    c = b + [0.0, 0.0, 0.5]
    return t, {"a": a, "b": b, "c": c}, [("a", "b"), ("b", "c")]


def _payload(fragment: str) -> dict:
    m = re.search(r"var f=(\{.*?\});Plotly", fragment, re.S)
    assert m, fragment[:200]
    return json.loads(m.group(1).replace("<\\/", "</"))


def test_view_carries_frames_slider_and_path():
    t, pts, segs = _toy(300)
    frag = _viewer.robot_view_html(t, pts, segs, path=pts["c"], title="toy </script>", max_frames=40)
    assert "</script>" not in frag[: frag.rindex("</script>")]  # nothing closes the script early
    f = _payload(frag)
    assert len(f["frames"]) == 40
    assert len(f["layout"]["sliders"][0]["steps"]) == 40
    assert [tr["name"] for tr in f["data"]] == ["links", "joints", "platform path"]
    last = f["frames"][-1]["data"][0]  # segments at the last instant: b -> c ends where c ends
    assert last["x"][3:5] == pytest.approx([np.cos(2.0), np.cos(2.0)], abs=1e-6)
    assert last["z"][4] == pytest.approx(1.5)
    assert f["frames"][0]["data"][1]["x"] != f["frames"][-1]["data"][1]["x"]  # the joints move
    for lo, hi in (f["layout"]["scene"][a]["range"] for a in ("xaxis", "yaxis", "zaxis")):
        assert hi - lo == pytest.approx(f["layout"]["scene"]["xaxis"]["range"][1] - f["layout"]["scene"]["xaxis"]["range"][0])


def test_view_refuses_bad_input():
    t, pts, segs = _toy()
    with pytest.raises(ValueError, match="unknown point 'z'"):
        _viewer.robot_view_html(t, pts, segs + [("a", "z")], title="x")
    with pytest.raises(ValueError, match="point 'a' has shape"):
        _viewer.robot_view_html(t, {**pts, "a": pts["a"][:-1]}, segs, title="x")


def test_still_figure_draws_every_instant():
    t, pts, segs = _toy(51)
    fig = _viewer.robot_view_figure(t, pts, segs, path=pts["c"], title="toy", instants=3)
    labels = fig.axes[0].get_legend_handles_labels()[1]
    assert labels == ["t = 0 s", "t = 1 s", "t = 2 s", "platform path"]


def test_plotly_script_is_the_offline_bundle():
    s = _plotly.plotly_script()
    assert s.startswith("<script") and "newPlot" in s and "https://cdn" not in s[:200]
    frag = _plotly.lines_html(np.arange(5.0), {"y": np.arange(5.0) ** 2}, title="t", xlabel="t (s)",
                              ylabel="f (N)", hlines=[(3.0, "limit")])
    f = _payload(frag)
    assert f["data"][0]["y"] == [0, 1, 4, 9, 16] and f["layout"]["shapes"][0]["y0"] == 3.0


def test_stick_figure_from_pinocchio_closes_the_loops(params):
    frames = pytest.importorskip("icaro.icaro_robot.pinocchio")
    p = params
    t = np.linspace(0.0, 1.0, 7)
    qa = p.workspace_center + p.c + 0.05 * np.c_[np.sin(3 * t), np.cos(2 * t), t]
    sf = frames.robot_stick_figure(p, qa)
    pts = sf.points
    assert all(v.shape == (7, 3) for v in pts.values())
    # the welds of legs 2 and 3 close: the leg's last joint sits on the platform's frame of D_i
    np.testing.assert_allclose(pts["leg2_q3"], pts["platform_D2"], atol=1e-11)
    np.testing.assert_allclose(pts["leg3_q3"], pts["platform_D3"], atol=1e-11)
    # the sliders are where q_a puts them, on their axes a_i
    for i in range(3):
        np.testing.assert_allclose(pts[f"leg{i + 1}_q1"][:, i], qa[:, i], atol=1e-12)
    # the translational mode: the platform moves as the sliders do (p = q_a - c (1, 1, 1))
    np.testing.assert_allclose(pts["platform"] - pts["platform"][0], qa - qa[0], atol=1e-10)
    names = set(pts)
    assert all(a in names and b in names for a, b in sf.segments)
    frag = _viewer.robot_view_html(t, pts, sf.segments, path=pts["platform"], title="I.Ca.Ro.")
    assert len(_payload(frag)["frames"]) == 7
