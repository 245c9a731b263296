"""Write the test robots of this folder (URDF of the spanning tree + Gepetto-convention sidecar).

Run by hand from the repository root after changing a robot: ``.venv/bin/python robots/make_robots.py``;
the output is committed and ``tests/test_description.py`` checks the committed files are what this
script writes. Each robot is given by its assembled shape (:mod:`icaro.multibody.synthetic`): the
middle of its joint limits is the assembled working configuration, q = 0 is not assembled. What each
robot exercises: README.md beside this file.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

from icaro.multibody.synthetic import Design, ball_inertia, circle_meet, five_bar, rod_inertia, rotation_about

HERE = Path(__file__).resolve().parent
_Y = (0.0, 1.0, 0.0)
HEADER = "Loop closures of the URDF beside this file (Gepetto convention), written by robots/make_robots.py."


def five_bar_3d() -> Design:
    d = Design("five_bar_3d", "base", "planar five-bar, loop cut at the end-effector joint, written by robots/make_robots.py")
    five_bar(d, "base", np.zeros(3), "", weld=False, offsets=(0.7, -0.9, -0.6, 1.1))
    return d


def five_bar_6d() -> Design:
    d = Design("five_bar_6d", "base", "planar five-bar closed by a weld, written by robots/make_robots.py")
    five_bar(d, "base", np.zeros(3), "", weld=True, offsets=(0.7, -0.9, -0.6, 1.1, 0.8))
    return d


def four_bar() -> Design:
    """Crank-rocker (crank 0.1, coupler 0.28, rocker 0.2, ground 0.3 m), cut at the coupler-rocker
    pin (kept in the tree as a continuous joint at the closure frame) and closed by a weld."""
    d = Design("four_bar", "ground", "planar four-bar (crank-rocker), written by robots/make_robots.py")
    a, b = np.zeros(3), np.array([0.3, 0.0, 0.0])
    c = a + 0.1 * np.array([math.cos(1.1), 0, math.sin(1.1)])
    # the rocker tip: 0.2 m from b and 0.28 m from c, above the ground line
    dd = circle_meet(b, 0.2, c, 0.28, -1.0)
    if dd[2] < 0:
        dd = circle_meet(b, 0.2, c, 0.28, +1.0)
    crank = d.joint("crank", "revolute", "ground", "crank", a, _Y, local="-z", offset=0.5, half_range=0.7, motor=True)
    d.inertial(crank, rod_inertia(0.25, a, c, 0.012))
    coupler = d.joint("coupler", "revolute", crank, "coupler", c, _Y, offset=-0.8, half_range=1.2)
    d.inertial(coupler, rod_inertia(0.35, c, dd, 0.01))
    rocker = d.joint("rocker", "revolute", "ground", "rocker", b, _Y, offset=0.6, half_range=1.2)
    d.inertial(rocker, rod_inertia(0.3, b, dd, 0.01))
    pin = d.joint("pin", "continuous", rocker, "pin", dd, _Y, offset=0.0)
    d.inertial(pin, ball_inertia(0.02, dd, 0.01))
    end = d.joint("coupler_end_fixed", "fixed", coupler, "coupler_end", dd, frame=d.links[pin].R)
    d.close(end, pin, "6d")
    return d


def _ball(d: Design, mass: float = 0.002, radius: float = 0.004) -> tuple[float, np.ndarray, np.ndarray]:
    return mass, np.zeros(3), 0.4 * mass * radius**2 * np.eye(3)


def _spherical(d: Design, prefix: str, parent: str, at: np.ndarray, axes: list[np.ndarray], last: str,
               offsets: tuple[float, float, float], limited: tuple[bool, bool, bool]) -> str:
    """Three revolutes with orthogonal axes through one point (a spherical-like joint); the
    intermediate links are small balls of 2 g (inertia 1.3e-8 kg m²). Returns the last link (``last``)."""
    link = parent
    for k in range(3):
        child = last if k == 2 else f"{prefix}/cross{k + 1}"
        link = d.joint(f"{prefix}/r{k + 1}", "revolute" if limited[k] else "continuous", link, child, at, axes[k],
                       offset=offsets[k], half_range=1.0 if limited[k] else None)
        if k < 2:
            m, _, inertia = _ball(d)
            d.inertial(link, (m, at, inertia))
    return link


def delta() -> Design:
    """A Delta robot with ball-jointed arms: 3 motors at the base (radius 0.2 m, upper arms 0.2 m),
    each arm's parallelogram made of two rods (0.45 m, 8 g) between spherical-like joints (three
    revolutes each) so that every rod spins idly about its own axis; the platform hangs from rod
    ``arm1/rod.a`` in the tree and the five other rods are closed on it: four by points (3d), one
    by a weld (6d, its lower spherical-like joint kept in the tree)."""
    d = Design("delta-robot", "base_link", "Delta-like robot exported from CAD (meshes not shipped), "
               "written by robots/make_robots.py")
    d.mesh("base_link", "package://delta_description/meshes/base.STL")
    rb, la, rp, half, alpha = 0.2, 0.2, 0.05, 0.04, math.radians(35)
    h = 0.38
    platform_centre = np.array([0.0, 0.0, -h])
    offsets_motor = (0.45, -0.35, 0.6)
    attach: dict[str, np.ndarray] = {}
    lower_ends: list[tuple[str, np.ndarray, np.ndarray]] = []
    for i in range(3):
        phi = 2 * math.pi * i / 3
        u = np.array([math.cos(phi), math.sin(phi), 0.0])
        t = np.array([-math.sin(phi), math.cos(phi), 0.0])
        m = rb * u
        e = m + la * (math.cos(alpha) * u - math.sin(alpha) * np.array([0, 0, 1.0]))
        arm = f"arm{i + 1}"
        upper = d.joint(f"{arm}/motor", "revolute", "base_link", f"{arm}/upper_arm", m, t, local="-z",
                        offset=offsets_motor[i], half_range=0.8, motor=True)
        d.inertial(upper, rod_inertia(0.35, m, e, 0.015))
        d.mesh(upper, f"package:///{arm}_upper_arm.stl")
        for s, side in ((+1, "a"), (-1, "b")):
            top = e + s * half * t
            bottom = platform_centre + rp * u + s * half * t
            r = (bottom - top) / np.linalg.norm(bottom - top)
            a2 = np.cross(r, t)
            a2 /= np.linalg.norm(a2)
            rod_name = f"{arm}/rod.{side}"
            rod = _spherical(d, f"{arm}/elbow.{side}", upper, top, [t, a2, r], rod_name,
                             (0.3 * s, -0.25, 0.0), (True, True, False))
            d.inertial(rod, rod_inertia(0.008, top, bottom, 0.003))  # 8 g; axial inertia 3.6e-8 kg m2
            d.mesh(rod, "package://delta_description/meshes/carbon rod.STL")
            lower = rotation_about(t, math.pi / 4)
            triad = [lower @ t, lower @ a2, lower @ r]
            lower_ends.append((rod_name, bottom, np.column_stack(triad)))
            attach[rod_name] = bottom
    # the platform: on rod arm1/rod.a through a spherical-like joint
    carrier, bottom, triad = lower_ends[0]
    plat = _spherical(d, "arm1/wrist.a", carrier, bottom, [triad[:, 0], triad[:, 1], triad[:, 2]], "platform",
                      (0.4, 0.3, -0.5), (True, True, True))
    d.inertial(plat, (0.15, platform_centre, np.diag([2e-4, 2e-4, 3.5e-4])))
    d.mesh(plat, "package://delta_description/meshes/platform.STL")
    plat_R = d.links[plat].R
    for rod_name, bottom, triad in lower_ends[1:]:
        ball = rod_name.replace("rod", "ball")
        if rod_name == "arm1/rod.b":  # a weld: the lower spherical-like joint stays in the tree
            end = _spherical(d, "arm1/wrist.b", rod_name, bottom, [triad[:, 0], triad[:, 1], triad[:, 2]],
                             "arm1/wrist.b/cup", (-0.3, 0.5, 0.2), (True, True, True))
            d.inertial(end, (0.002, bottom, 1.3e-8 * np.eye(3)))
            seat = d.joint("platform/seat.1b", "fixed", plat, "platform/seat.1b", bottom, frame=d.links[end].R)
            d.close(seat, end, "6d")
            continue
        tip = d.joint(f"{rod_name}/tip", "fixed", rod_name, f"{ball}/tip", bottom, frame=plat_R)
        seat = d.joint(f"platform/seat.{rod_name[3]}{rod_name[-1]}", "fixed", plat,
                       f"platform/seat.{rod_name[3]}{rod_name[-1]}", bottom, frame=plat_R)
        d.close(tip, seat, "3d")
    return d


def leg() -> Design:
    """A leg in the x-z plane: hip motor, knee (continuous, passive), ankle (passive); the knee is
    driven by a linear actuator (prismatic motor on the thigh) through a rod with a spherical-like
    joint at the slider and a point closure on a shank lever (the rod spins idly); the ankle by a
    motor on the shank through a crank and a coupler closed on the foot by a weld (a revolute pin at
    the closure frame, without limits). Fixed frames: an IMU on the pelvis, the sole."""
    d = Design("leg", "pelvis", "humanoid-style leg with knee and ankle linkages, written by robots/make_robots.py")
    hip, knee = np.zeros(3), np.array([0.02, 0.0, -0.35])
    ankle = knee + np.array([-0.03, 0.0, -0.35])
    d.joint("pelvis/imu", "fixed", "pelvis", "imu", np.array([0.0, 0.0, 0.08]), frame=np.eye(3))
    thigh = d.joint("hip", "revolute", "pelvis", "thigh", hip, _Y, offset=0.4, half_range=0.7, motor=True)
    d.inertial(thigh, rod_inertia(3.2, hip, knee, 0.05))
    shank = d.joint("knee", "continuous", thigh, "shank", knee, _Y)
    d.inertial(shank, rod_inertia(2.1, knee, ankle, 0.04))
    foot = d.joint("ankle", "revolute", shank, "foot", ankle, _Y, offset=-0.3, half_range=0.8)
    d.inertial(foot, (0.6, ankle + np.array([0.04, 0, -0.04]), np.diag([6e-4, 2e-3, 2e-3])))
    d.joint("foot/sole", "fixed", foot, "sole", ankle + np.array([0.05, 0.0, -0.06]), frame=np.eye(3))
    # knee linkage: slider on the thigh, rod to a lever on the shank (point closure)
    along = (knee - hip) / np.linalg.norm(knee - hip)
    s0, lever = np.array([0.07, 0.03, -0.10]), knee + np.array([0.05, 0.0, 0.02])
    slider = d.joint("knee/actuator", "prismatic", thigh, "knee/slider", s0, along, offset=0.03, half_range=0.05,
                     motor=True)
    d.inertial(slider, (0.4, s0, 1e-4 * np.eye(3)))
    r = (lever - s0) / np.linalg.norm(lever - s0)
    a1 = np.array(_Y) - (np.array(_Y) @ r) * r
    a1 /= np.linalg.norm(a1)
    a2 = np.cross(r, a1)
    rod = _spherical(d, "knee/ball", slider, s0, [a1, a2, r], "knee/rod", (0.8, -0.3, 0.0), (True, True, False))
    d.inertial(rod, rod_inertia(0.05, s0, lever, 0.006))
    tip = d.joint("knee/rod_tip_fixed", "fixed", rod, "knee/rod_tip", lever, frame=np.eye(3))
    seat = d.joint("shank/lever_fixed", "fixed", shank, "shank/lever", lever, frame=np.eye(3))
    d.close(tip, seat, "3d")
    # ankle linkage: motor on the shank, crank, coupler welded on a pin of the foot
    m2 = knee + np.array([-0.05, 0.0, -0.06])
    c2 = m2 + np.array([-0.04, 0.0, -0.03])
    f = ankle + np.array([-0.06, 0.0, 0.0])
    crank = d.joint("ankle/motor", "revolute", shank, "ankle/crank", m2, _Y, offset=1.2, half_range=0.6, motor=True)
    d.inertial(crank, rod_inertia(0.15, m2, c2, 0.01))
    coupler = d.joint("ankle/rod_top", "revolute", crank, "ankle/coupler", c2, _Y, offset=-0.9, half_range=0.8)
    d.inertial(coupler, rod_inertia(0.12, c2, f, 0.006))
    pin = d.joint("foot/pin", "revolute", foot, "foot/pin_link", f, _Y, limit_tag=False)
    d.inertial(pin, ball_inertia(0.01, f, 0.008))
    end = d.joint("ankle/coupler_end_fixed", "fixed", coupler, "ankle/coupler_end", f, frame=d.links[pin].R)
    d.close(end, pin, "6d")
    return d


ROBOTS = {"five_bar_3d": (five_bar_3d, "inline"), "five_bar_6d": (five_bar_6d, "block"),
          "four_bar": (four_bar, "inline"), "delta": (delta, "block"), "leg": (leg, "inline")}
"""File stem -> (builder, sidecar list style)."""


def files() -> dict[str, str]:
    """File name -> text, for every robot."""
    out = {}
    for stem, (build, style) in ROBOTS.items():
        design = build()
        out[f"{stem}.urdf"] = design.urdf()
        out[f"{stem}.yaml"] = design.sidecar(style, HEADER)
    return out


def main() -> int:
    for name, text in files().items():
        (HERE / name).write_text(text, encoding="utf-8")
        print(f"wrote robots/{name}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
