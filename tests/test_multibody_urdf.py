"""The URDF + YAML generator, the committed reference files, the loader and the ``icaro urdf`` command."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import yaml

from icaro.cli import main
from icaro.params import BODY_NAMES, load_params
from icaro.icaro_robot.pinocchio import build_model, load_model
from icaro.icaro_robot.urdf_writer import urdf_text, write_urdf, yaml_text
from icaro.icaro_robot.urdf_writer import LEG_ROTATIONS, attachment_offset

ROOT = Path(__file__).resolve().parents[1]
COMMITTED_URDF = ROOT / "urdf" / "icaro.urdf"
COMMITTED_YAML = ROOT / "urdf" / "icaro.yaml"


@pytest.fixture(scope="module")
def params():
    return load_params()


def test_committed_files_match_the_generator(params):
    assert COMMITTED_URDF.read_text(encoding="utf-8") == urdf_text(params), \
        "urdf/icaro.urdf is stale: regenerate it with `icaro urdf --out urdf/icaro.urdf`"
    assert COMMITTED_YAML.read_text(encoding="utf-8") == yaml_text(params), \
        "urdf/icaro.yaml is stale: regenerate it with `icaro urdf --out urdf/icaro.urdf`"


def test_generator_is_deterministic(params):
    assert urdf_text(params) == urdf_text(load_params())


def test_sidecar_follows_the_gepetto_convention():
    doc = yaml.safe_load(COMMITTED_YAML.read_text(encoding="utf-8"))
    assert doc["closed_loop"] == [["leg2_D", "platform_D2"], ["leg3_D", "platform_D3"]]
    assert doc["type"] == ["6d", "6d"]
    assert doc["name_mot"] == ["leg1_q1", "leg2_q1", "leg3_q1"]


def _raw_model():
    """The committed URDF as Pinocchio reads it, before the loader shares the platform's inertia."""
    return pin.buildModelFromUrdf(str(COMMITTED_URDF))


def test_urdf_has_the_15_joints_of_the_tree():
    model = _raw_model()
    assert model.nq == model.nv == 15
    names = [f"leg{i}_q{j}" for i in (1, 2, 3) for j in (1, 2, 3, 4, 5)]
    assert list(model.names)[1:] == names
    kinds = [model.joints[model.getJointId(n)].shortname() for n in names]
    assert kinds[:5] == ["JointModelPX", "JointModelRX", "JointModelPrismaticUnaligned", "JointModelRX",
                         "JointModelRY"]
    assert kinds[5:10] == kinds[:5] and kinds[10:] == kinds[:5]
    for fname in ("leg2_D", "leg3_D", "platform_D2", "platform_D3", "platform"):
        assert model.existFrame(fname)


def test_urdf_carries_every_body_with_its_mass_com_and_inertia(params):
    model = _raw_model()
    for i in (1, 2, 3):
        for j, body in zip((1, 2, 3, 4), ("slider", "link1", "link2", "cross")):
            Y = model.inertias[model.getJointId(f"leg{i}_q{j}")]
            b = params.body(body)
            assert Y.mass == pytest.approx(b.mass, rel=1e-15)
            np.testing.assert_allclose(Y.lever, b.com, atol=1e-15)
            np.testing.assert_allclose(Y.inertia, b.inertia, atol=1e-15)
    # The platform is merged on leg 1's joint 5 (through the fixed joint); legs 2, 3 end massless.
    Y5 = model.inertias[model.getJointId("leg1_q5")]
    plat = params.body("platform")
    placement = model.frames[model.getFrameId("platform")].placement
    expected = placement.act(pin.Inertia(plat.mass, plat.com, plat.inertia))
    np.testing.assert_allclose(Y5.matrix(), expected.matrix(), atol=1e-14)
    for i in (2, 3):
        assert model.inertias[model.getJointId(f"leg{i}_q5")].mass == 0.0
    total = sum(Y.mass for Y in model.inertias)
    assert total == pytest.approx(3 * sum(params.body(b).mass for b in BODY_NAMES[:4])
                                  + plat.mass, rel=1e-14)


def test_joint_limits_come_from_the_workspace_and_the_stroke(params):
    model = _raw_model()
    lo, hi = params.workspace_bounds
    for i in (1, 2, 3):
        k = model.joints[model.getJointId(f"leg{i}_q1")].idx_q
        assert model.lowerPositionLimit[k] == pytest.approx(lo[i - 1] + params.c, abs=1e-15)
        assert model.upperPositionLimit[k] == pytest.approx(hi[i - 1] + params.c, abs=1e-15)
        k3 = model.joints[model.getJointId(f"leg{i}_q3")].idx_q
        assert (model.lowerPositionLimit[k3], model.upperPositionLimit[k3]) == params.q3_range


def test_closure_frames_sit_where_the_paper_puts_D_i(params):
    model = _raw_model()
    for i in (2, 3):
        M = model.frames[model.getFrameId(f"platform_D{i}")].placement
        P = model.frames[model.getFrameId("platform")].placement
        M_1D = P.inverse() * M  # placement of {D_i} in the platform frame {1}
        np.testing.assert_allclose(M_1D.rotation, LEG_ROTATIONS[i - 1], atol=1e-15)
        np.testing.assert_allclose(M_1D.translation, attachment_offset(params, i), atol=1e-15)


def test_committed_pair_loads_to_the_same_model_as_the_params(params):
    a = load_model(COMMITTED_URDF, gravity=params.gravity)
    b = build_model(params)
    ma, mb = a.model, b.model
    assert ma.nq == mb.nq and list(ma.names) == list(mb.names)
    np.testing.assert_array_equal(ma.gravity.linear, mb.gravity.linear)
    for k in range(ma.njoints):
        np.testing.assert_array_equal(ma.inertias[k].toDynamicParameters(), mb.inertias[k].toDynamicParameters())
        np.testing.assert_array_equal(ma.jointPlacements[k].homogeneous, mb.jointPlacements[k].homogeneous)
    np.testing.assert_array_equal(ma.lowerPositionLimit, mb.lowerPositionLimit)
    np.testing.assert_array_equal(ma.upperPositionLimit, mb.upperPositionLimit)
    assert len(a.constraint_models) == len(b.constraint_models) == 2
    for ca, cb in zip(a.constraint_models, b.constraint_models):
        assert (ca.joint1_id, ca.joint2_id) == (cb.joint1_id, cb.joint2_id)
        np.testing.assert_array_equal(ca.joint1_placement.homogeneous, cb.joint1_placement.homogeneous)
        np.testing.assert_array_equal(ca.joint2_placement.homogeneous, cb.joint2_placement.homogeneous)
    np.testing.assert_array_equal(a.actuated, b.actuated)


def test_inertia_sharing_keeps_the_total(params):
    """The loader moves platform inertia across the welds; at an assembled state the system's
    total spatial inertia is unchanged (the welded bodies coincide)."""
    from icaro.icaro_robot.pinocchio import joint_state

    raw, shared = _raw_model(), build_model(params).model
    q = joint_state(params, params.workspace_center + params.c + np.array([0.1, -0.05, 0.2])).q
    totals = []
    for model in (raw, shared):
        data = model.createData()
        pin.forwardKinematics(model, data, q)
        Y = pin.Inertia.Zero()
        for k in range(1, model.njoints):
            Y = Y + data.oMi[k].act(model.inertias[k])
        totals.append(Y.matrix())
    np.testing.assert_allclose(totals[0], totals[1], atol=1e-12)


def test_cli_writes_both_files(tmp_path, params):
    out = tmp_path / "sub" / "robot.urdf"
    assert main(["urdf", "--out", str(out)]) == 0
    assert out.read_text(encoding="utf-8") == urdf_text(params)
    assert (tmp_path / "sub" / "robot.yaml").read_text(encoding="utf-8") == yaml_text(params)
    assert sorted(p.name for p in out.parent.iterdir()) == ["robot.urdf", "robot.yaml"]  # no temp file left


def _urdf_write_failing():
    """(the pair writer's module, its real write_output_file, a stand-in that fails on the .urdf only)."""
    import icaro.multibody.formats.urdf_write as um
    from icaro.errors import OutputError

    real = um.write_output_file

    def failing_urdf(path, text, **kw):
        if str(path).endswith(".urdf"):
            raise OutputError("--out r.urdf: writing failed (test)")
        return real(path, text, **kw)

    return um, real, failing_urdf


def test_a_urdf_that_cannot_be_written_leaves_no_new_sidecar(tmp_path, params, monkeypatch):
    """The sidecar is written first (the same for every parameter set); if the URDF then fails, the
    sidecar this call created goes too: the output is complete or absent, and an existing pair is kept."""
    um, real, failing_urdf = _urdf_write_failing()
    from icaro.errors import OutputError

    monkeypatch.setattr(um, "write_output_file", failing_urdf)
    out = tmp_path / "r.urdf"
    with pytest.raises(OutputError, match="writing failed"):
        write_urdf(params, out)
    assert list(tmp_path.iterdir()) == []
    (tmp_path / "kept").mkdir()  # folders the sidecar's write made go too; one that was there stays
    with pytest.raises(OutputError, match="writing failed"):
        write_urdf(params, tmp_path / "kept" / "new" / "sub" / "r.urdf")
    assert [p.name for p in tmp_path.iterdir()] == ["kept"] and not any((tmp_path / "kept").iterdir())
    (tmp_path / "kept").rmdir()
    monkeypatch.setattr(um, "write_output_file", real)
    write_urdf(params, out)
    before = out.read_text(encoding="utf-8")
    monkeypatch.setattr(um, "write_output_file", failing_urdf)
    with pytest.raises(OutputError):
        write_urdf(params, out)
    assert out.read_text(encoding="utf-8") == before and out.with_suffix(".yaml").exists()


def test_a_new_sidecar_written_through_a_link_goes_when_the_urdf_fails(tmp_path, params, monkeypatch):
    """The sidecar's path is a link to a file not there yet: it is written through the link, and
    removed from there again when the URDF cannot be written (the link, the user's, stays)."""
    um, real, failing_urdf = _urdf_write_failing()
    from icaro.errors import OutputError

    monkeypatch.setattr(um, "write_output_file", failing_urdf)
    (tmp_path / "elsewhere").mkdir()
    (tmp_path / "r.yaml").symlink_to(tmp_path / "elsewhere" / "side.yaml")
    with pytest.raises(OutputError, match="writing failed"):
        write_urdf(params, tmp_path / "r.urdf")
    assert list((tmp_path / "elsewhere").iterdir()) == [] and (tmp_path / "r.yaml").is_symlink()


def test_cli_reads_a_params_file(tmp_path):
    src = ROOT / "icaro" / "data" / "icaro.toml"
    text = src.read_text(encoding="utf-8").replace("e = 0.10 ", "e = 0.12 ")
    pfile = tmp_path / "p.toml"
    pfile.write_text(text, encoding="utf-8")
    out = tmp_path / "r.urdf"
    assert main(["urdf", "--params", str(pfile), "--out", str(out)]) == 0
    assert out.read_text(encoding="utf-8") == urdf_text(load_params(pfile))
    assert out.read_text(encoding="utf-8") != urdf_text(load_params())


def test_cli_bad_params_exits_2_with_one_line(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[geometry]\nc = 'x'\n", encoding="utf-8")
    out = tmp_path / "r.urdf"
    proc = subprocess.run([sys.executable, "-m", "icaro.cli", "urdf", "--params", str(bad), "--out", str(out)],
                          capture_output=True, text=True, cwd=tmp_path)
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1 and proc.stderr.startswith("icaro: error:")
    assert not out.exists() and not out.with_suffix(".yaml").exists()
