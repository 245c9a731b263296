"""Check the robots of this folder with Pinocchio directly (not icaro's closed-chain code): closure
residual at q = 0 and at the middle of the joint limits, a plain Levenberg-Marquardt assembly from
the middle of the limits, then rank(J_c), redundant rows, mobility nv - rank, and the idle
mobilities (pivoted QR on the passive columns). Prints one block per robot and, with ``--json
FILE``, writes the figures (one entry per robot, :func:`check`'s keys); the facts table of
README.md is rendered from that file (``make robots`` writes ``reports/robot_facts.json``, ``make
readme`` renders it): ``.venv/bin/python robots/check_robots.py [URDF ...] [--json FILE]``.

Independent on purpose: the closure residual and Jacobian, the assembly, the rank, the idle
mobilities and the condition number are written here again with Pinocchio's own calls, so that
``tests/test_mechanism.py`` checks :mod:`icaro.multibody.closed_chain` and ``mechanism`` against
figures they did not compute. Only the file reading is icaro's
(:func:`~icaro.multibody.description.load_description`: the tree URDF, the joints and the closures).
The condition number is the 2-norm one (σ_max / σ_min by SVD) of the dependent columns of J_c
over all its rows (a rows × rank block); icaro's ``Structure.condition`` (summary.json's
``condition_at_home``) is another figure, the 1-norm condition of the square block of
independent rows: the two are not expected to be equal.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin
import scipy.linalg

from icaro._output import check_output_file, write_output_file
from icaro.errors import IcaroError, OutputError
from icaro.multibody.description import RobotDescription, load_description

WRITTEN_BY = "robots/check_robots.py"
JSON_SIGNATURE = f'"written_by": "{WRITTEN_BY}"'
"""What opens the --json file this script writes (and lets it replace one it wrote, never another file)."""

HERE = Path(__file__).resolve().parent


def residual_and_jacobian(model, data, desc, q):
    pin.framesForwardKinematics(model, data, q)
    pin.computeJointJacobians(model, data, q)
    rows, jac = [], []
    for c in desc.closures:
        fa, fb = model.getFrameId(c.frame_a, pin.BODY), model.getFrameId(c.frame_b, pin.BODY)
        Ma, Mb = data.oMf[fa], data.oMf[fb]
        Ja = pin.getFrameJacobian(model, data, fa, pin.LOCAL_WORLD_ALIGNED)
        Jb = pin.getFrameJacobian(model, data, fb, pin.LOCAL_WORLD_ALIGNED)
        r = np.concatenate([Mb.translation - Ma.translation, Ma.rotation @ pin.log3(Ma.rotation.T @ Mb.rotation)])
        J = Jb - Ja
        k = c.rows
        rows.append(r[:k])
        jac.append(J[:k])
    return np.concatenate(rows), np.vstack(jac)


def to_pin(model, desc, q_desc):
    q = pin.neutral(model)
    for k, j in enumerate(desc.joints):
        q[model.joints[model.getJointId(j.name)].idx_q] = q_desc[k]
    return q


def columns(model, desc):
    return np.array([model.joints[model.getJointId(j.name)].idx_v for j in desc.joints])


def levenberg_marquardt(model, data, desc, cols, q, *, damping: float, tol: float, iterations: int):
    """A plain Levenberg-Marquardt on every joint from ``q`` (fixed ``damping``), stopped when
    |r| < ``tol``: (q, iterations taken, r and J_c at the q returned)."""
    q = np.array(q, dtype=float)
    for it in range(iterations + 1):
        r, J = residual_and_jacobian(model, data, desc, to_pin(model, desc, q))
        if np.linalg.norm(r) < tol or it == iterations:
            return q, it, r, J
        Jd = J[:, cols]
        q = q - np.linalg.solve(Jd.T @ Jd + damping * np.eye(desc.nv), Jd.T @ r)


def check(path: Path, desc: RobotDescription) -> dict:
    """The figures of one robot, ``desc`` its description read from ``path`` (also printed)."""
    model = pin.buildModelFromXML(desc.tree_urdf)
    data = model.createData()
    cols = columns(model, desc)
    middle = np.array([0.5 * (j.lower + j.upper) if j.has_limits else 0.0 for j in desc.joints])
    r0, _ = residual_and_jacobian(model, data, desc, to_pin(model, desc, np.zeros(desc.nv)))
    r_mid = np.linalg.norm(residual_and_jacobian(model, data, desc, to_pin(model, desc, middle))[0])
    qd, it, r, J = levenberg_marquardt(model, data, desc, cols, middle, damping=1e-3, tol=1e-13, iterations=100)
    Jd = J[:, cols]
    s = np.linalg.svd(Jd, compute_uv=False)
    rank = int(np.sum(s > 1e-10 * s[0]))
    motors = desc.motor_indices
    passive = np.setdiff1d(np.arange(desc.nv), motors)
    # dependent joints: a pivoted QR of the passive block picks rank of them; the rest are idle
    _, _, piv = scipy.linalg.qr(Jd[:, passive], pivoting=True)
    idle = passive[np.sort(piv[rank:])]
    dep = passive[piv[:rank]]
    Jdep = Jd[:, dep]
    sd = np.linalg.svd(Jdep, compute_uv=False)
    cond = sd[0] / sd[rank - 1]
    lo = np.array([j.lower if j.has_limits else -np.inf for j in desc.joints])
    hi = np.array([j.upper if j.has_limits else np.inf for j in desc.joints])
    inside = bool(np.all(qd >= lo) and np.all(qd <= hi))
    # a plain LM from a start 0.1 off the middle on every joint (the basin of the assembly)
    rng = np.random.default_rng(0)
    _, it_p, rp, _ = levenberg_marquardt(model, data, desc, cols, middle + 0.1 * rng.uniform(-1, 1, desc.nv),
                                         damping=1e-6, tol=1e-12, iterations=200)
    # the motors swept by +-25 % of their half-range (idle held), dependent joints closed by Newton
    worst_cond, worst_out, q = cond, 0.0, qd.copy()
    for phase in np.linspace(0, 2 * np.pi, 41):
        target = qd[motors] + 0.25 * 0.5 * (hi[motors] - lo[motors]) * np.sin(phase)
        q[motors] = target
        for _ in range(30):
            rr, JJ = residual_and_jacobian(model, data, desc, to_pin(model, desc, q))
            if np.linalg.norm(rr) < 1e-13:
                break
            q[dep] -= np.linalg.lstsq(JJ[:, cols][:, dep], rr, rcond=None)[0]
        sv = np.linalg.svd(JJ[:, cols][:, dep], compute_uv=False)
        worst_cond = max(worst_cond, sv[0] / sv[rank - 1])
        worst_out = max(worst_out, float(np.max(np.maximum(lo - q, q - hi))))
        assert np.linalg.norm(rr) < 1e-12, (path, phase, np.linalg.norm(rr))
    print(f"{path.name}: {desc.nv} joints ({len(desc.fixed_joints)} fixed), {len(desc.closures)} closures, "
          f"{desc.constraint_rows} rows, rank {rank}, redundant {desc.constraint_rows - rank}, "
          f"mobility {desc.nv - rank}, motors {len(desc.motors)}, idle {len(idle)}: "
          f"{[desc.joint_names[i] for i in idle]}")
    print(f"    |r(0)| = {np.linalg.norm(r0):.3g}, |r(middle)| = {r_mid:.2g}, LM {it} iterations -> "
          f"{np.linalg.norm(r):.1e}, max |q - middle| = {np.max(np.abs(qd - middle)):.1e}, inside limits {inside}, "
          f"condition {cond:.3g}, total mass {sum(desc.link_masses.values()):.3g} kg, "
          f"lightest {min(m for m in desc.link_masses.values() if m > 0) * 1e3:.3g} g, meshes {len(desc.meshes)}")
    print(f"    LM from middle + U(-0.1, 0.1): {it_p} iterations -> {np.linalg.norm(rp):.1e}; motors swept +-25 % of "
          f"their half-range: worst condition {worst_cond:.3g}, worst limit excess {worst_out:.3g} (<= 0: inside)")
    kinds = [c.rows for c in desc.closures]
    return {"joints": desc.nv, "fixed_joints": len(desc.fixed_joints),
            "closures": {"6d": kinds.count(6), "3d": kinds.count(3)}, "rows": desc.constraint_rows, "rank": rank,
            "redundant": desc.constraint_rows - rank, "mobility": desc.nv - rank, "motors": len(desc.motors),
            "idle": [desc.joint_names[i] for i in idle], "residual_at_zero": float(np.linalg.norm(r0)),
            "residual_at_middle": float(r_mid), "lm_iterations": it, "lm_residual": float(np.linalg.norm(r)),
            "max_from_middle": float(np.max(np.abs(qd - middle))), "inside_limits": inside,
            "condition_at_home": float(cond), "lm_perturbed_iterations": it_p,
            "lm_perturbed_residual": float(np.linalg.norm(rp)), "sweep_worst_condition": float(worst_cond),
            "sweep_worst_limit_excess": worst_out}


def main(argv: list[str]) -> int:
    out = None
    if "--json" in argv:
        k = argv.index("--json")
        if k + 1 == len(argv):
            print("check_robots.py: --json: expected a file name after it", file=sys.stderr)
            return 2
        out, argv = Path(argv[k + 1]), argv[:k] + argv[k + 2:]
    paths = [Path(a) for a in argv] or [*sorted(HERE.glob("*.urdf")), HERE.parent / "urdf" / "icaro.urdf"]
    if out is not None:  # refused before any work if the file is there and this script did not write it
        try:
            check_output_file(out, signature=JSON_SIGNATURE, flag="--json")
        except OutputError as exc:
            print(f"check_robots.py: {exc}", file=sys.stderr)
            return 2
    try:  # every file read before any work: a bad one named in one line, exit 2
        descriptions = {p: load_description(p) for p in paths}
    except IcaroError as exc:
        print(f"check_robots.py: {exc}", file=sys.stderr)
        return 2
    facts = {p.stem: check(p, d) for p, d in descriptions.items()}
    if out is not None:
        try:  # refused at the end too when a file not this script's came to the path during the run
            write_output_file(out, json.dumps({"written_by": WRITTEN_BY, **facts}, indent=1) + "\n",
                              signature=JSON_SIGNATURE, flag="--json")
        except OutputError as exc:
            print(f"check_robots.py: {exc}", file=sys.stderr)
            return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
