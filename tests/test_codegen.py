"""icaro.codegen: the generated C equals the numpy model, reports states out of reach by its return
codes, compiles without warnings, and is the same bytes when generated again."""

from __future__ import annotations

import dataclasses
import importlib
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("casadi")

import icaro  # noqa: E402
from icaro import paper  # noqa: E402
from icaro.codegen import BuildError, build, generate, load  # noqa: E402
from icaro.codegen.build import MARKER  # noqa: E402
from icaro.codegen.compiler import CFLAGS, compiler  # noqa: E402
from icaro.paper.regressor import regressor_total, standard_parameters  # noqa: E402
from tests.helpers import random_states  # noqa: E402

build_module = importlib.import_module("icaro.codegen.build")  # the module (the package exports its function build)

TOL = 1e-12
"""Relative agreement of the C with the numpy model: the C performs the model's operations in the
model's order (the shared reciprocals of the legs' q_3 included), so round-off is all that differs
(measured: at most 3e-15 of each output's largest entry, 1.2e-14 for the forward dynamics)."""


@pytest.fixture(scope="module")
def cache(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("codegen-cache")


@pytest.fixture(scope="module")
def other() -> icaro.Params:
    """Another robot of the family: the identification's "true" bodies (heavier crosses, a payload,
    links changed), another geometry and a gravity along -z."""
    from icaro.identification.experiment import plant_params

    return dataclasses.replace(plant_params(icaro.load_params()), c=0.04, e=0.12, gravity=np.array([0.0, 0.0, -9.81]),
                               source="tests: another parameter set")


def _rel(c: np.ndarray, n: np.ndarray, scale: np.ndarray, per_sample: bool = True) -> float:
    """max over samples of |c - n| / scale, the scale per sample (random states) or, along a motion
    that starts at rest (``per_sample`` False), the largest over the motion (eq. 48's normalisation)."""
    err = np.abs(c - n).reshape(n.shape[0], -1).max(axis=1)
    return float(np.max(err / (scale if per_sample else scale.max())))


def _check_all(model, params: icaro.Params, qa, qda, qdda, *, regressor_samples: int, per_sample: bool = True) -> None:
    """Every generated function against the numpy model on the states given (N, 3), each sample's
    error relative to the largest entry of that output (of τ for τ's parts; ``per_sample``: as :func:`_rel`)."""
    def rel(c: np.ndarray, n: np.ndarray, scale: np.ndarray) -> float:
        return _rel(c, n, scale, per_sample)

    for variant in paper.VARIANTS:
        f = paper.inverse_dynamics(params, qa, qda, qdda, variant=variant)
        scale = np.abs(f.total).max(axis=1)
        assert rel(model.inverse_dynamics(qa, qda, qdda, variant=variant), f.total, scale) < TOL
        for c, n in zip(model.inverse_dynamics_parts(qa, qda, qdda, variant=variant), f):
            assert rel(c, n, scale) < TOL, variant
        acc = paper.forward_dynamics(params, qa, qda, f.total, variant=variant)
        assert rel(model.forward_dynamics(qa, qda, f.total, variant=variant), acc, np.abs(acc).max(axis=1)) < TOL
    M = paper.mass_matrix(params, qa)
    assert rel(model.mass_matrix(qa), M, np.abs(M).max(axis=(1, 2))) < TOL
    zero = np.zeros_like(qa)
    f = paper.inverse_dynamics(params, qa, qda, zero)
    assert rel(model.bias(qa, qda), f.coriolis + f.gravity, np.abs(f.gravity).max(axis=1)) < TOL
    assert rel(model.gravity(qa), f.gravity, np.abs(f.gravity).max(axis=1)) < TOL
    k = slice(0, regressor_samples)
    Y = regressor_total(params, qa[k], qda[k], qdda[k])  # eq. 46 body by body: independent of the trace
    assert rel(model.regressor(qa[k], qda[k], qdda[k]), Y, np.abs(Y).max(axis=(1, 2))) < TOL


@pytest.mark.parametrize("which", ["reference", "other"])
def test_equal_to_numpy_on_random_states(which, cache, other):
    params = icaro.load_params() if which == "reference" else other
    model = load(params, cache_dir=cache)
    qa, qda, qdda = random_states(params, 10_000, seed=17, speed=0.6, accel=4.0)
    _check_all(model, params, qa, qda, qdda, regressor_samples=2000)
    # one state per call, the controller's path, and the regressor's Y pi of the numpy model
    for j in range(0, 10_000, 997):
        tau = paper.inverse_dynamics(params, qa[j], qda[j], qdda[j]).total
        assert np.max(np.abs(model.inverse_dynamics(qa[j], qda[j], qdda[j]) - tau)) < TOL * np.abs(tau).max()
    Y = model.regressor(qa[0], qda[0], qdda[0])
    tau = paper.inverse_dynamics(params, qa[0], qda[0], qdda[0]).total
    assert np.allclose(Y @ standard_parameters(params), tau, rtol=0, atol=TOL * np.abs(tau).max())


def test_equal_to_numpy_on_every_validation_case(cache, other):
    from icaro.validation.cases import load_cases

    for params in (icaro.load_params(), other):
        model = load(params, cache_dir=cache)
        for case in load_cases(None):
            tr = case.trajectory(params)
            _check_all(model, params, tr.qa, tr.qda, tr.qdda, regressor_samples=300,
                       per_sample=False)  # the motions start at rest


def test_comparison_fails_on_another_parameter_set(cache, other):
    """The agreement above is not vacuous: the C of another set is far from the reference's model."""
    params = icaro.load_params()
    qa, qda, qdda = random_states(params, 100, seed=3)
    tau = paper.inverse_dynamics(params, qa, qda, qdda).total
    wrong = load(other, cache_dir=cache).inverse_dynamics(qa, qda, qdda)
    assert _rel(wrong, tau, np.abs(tau).max(axis=1)) > 1e-3


def test_out_of_reach_raises_the_numpy_models_error(cache):
    params = icaro.load_params()
    model = load(params, cache_dir=cache)
    far, v = np.array([5.0, 0.55, 0.55]), np.zeros(3)
    with pytest.raises(icaro.ReachError) as numpy_error:
        paper.inverse_dynamics(params, far, v, v)
    with pytest.raises(icaro.ReachError) as c_error:
        model.inverse_dynamics(far, v, v)
    assert str(c_error.value) == str(numpy_error.value)
    qa, qda, qdda = random_states(params, 200, seed=5)
    qa[137] = far
    with pytest.raises(icaro.ReachError, match="sample 137, leg"):
        model.inverse_dynamics(qa, qda, qdda)
    with pytest.raises(icaro.ReachError, match="sample 137"):
        model.regressor(qa, qda, qdda)  # blocks of 8 samples: the 18th block
    qa[137] = qa[136]
    for array, value in ((qda, np.inf), (qdda, np.nan), (qa, -np.inf)):
        keep = array[150, 2]
        array[150, 2] = value
        with pytest.raises(icaro.InputError, match="sample 150: an input is not finite"):
            model._call("inverse_dynamics", [qa, qda, qdda], 3, False)  # the C's batch check itself
        array[150, 2] = keep
    with pytest.raises(icaro.InputError, match="non-finite"):  # as the numpy model says it
        model.mass_matrix(np.array([np.nan, 0.55, 0.55]))
    with pytest.raises(icaro.InputError):
        model.inverse_dynamics([0.55, 0.55], v, v)
    with pytest.raises(icaro.InputError, match="variant"):
        model.inverse_dynamics(qa[0], qda[0], qdda[0], variant="fast")
    home = params.workspace_center + params.c  # lists are accepted, as by the numpy model
    assert np.allclose(model.inverse_dynamics(home.tolist(), [0, 0, 0], [0, 0, 0]),
                       paper.inverse_dynamics(params, home, v, v).total, rtol=1e-14)


_C_TEST = r"""
#include <math.h>
#include <stdio.h>
#include "icaro_model.h"
int main(void)
{
    const double home[3] = {0.55, 0.55, 0.55}, zero[3] = {0.0, 0.0, 0.0};
    const double far[3] = {5.0, 0.55, 0.55}, axis[3] = {0.55, 0.05 + 0.07071067811865475, 0.05 + 0.07071067811865475};
    double nan_q[3] = {0.55, 0.55, 0.55}, tau[3] = {-1.0, -1.0, -1.0}, qa[12], q0[12], Y[150];
    size_t failed = 99;
    int k;
    nan_q[1] = NAN;
    for (k = 0; k < 12; ++k) { qa[k] = 0.55; q0[k] = 0.0; }
    qa[7] = 5.0;
    printf("%d ", icaro_inverse_dynamics(home, zero, zero, tau));
    printf("%d ", icaro_inverse_dynamics(far, zero, zero, tau));
    printf("%d ", icaro_mass_matrix(axis, Y));
    printf("%d ", icaro_regressor(nan_q, zero, zero, Y));
    Y[3] = Y[6] = -1.0;
    printf("%d ", icaro_inverse_dynamics_batch(4, qa, q0, q0, Y, &failed));
    printf("%d %.17g %.17g %.17g ", (int)failed, tau[0], tau[1], tau[2]);
    printf("%d %d\n", Y[3] == tau[0] && Y[4] == tau[1] && Y[5] == tau[2], Y[6] == -1.0);
    return 0;
}
"""


def test_c_return_codes_and_no_warnings(tmp_path):
    """The library and a C program using it compile without a warning (-Wall -Wextra -std=c99
    -pedantic), and the return codes are those of the header: 0 ok, 3 beyond the reach, 2 within
    the singularity margin (D_i on the leg's axis: q_3 = 0, no crash), 1 a NaN input; the batch
    names its failing sample."""
    params = icaro.load_params()
    lib = generate(params)
    (tmp_path / lib.header_name).write_text(lib.header)
    (tmp_path / lib.source_name).write_text(lib.source)
    (tmp_path / "main.c").write_text(_C_TEST)
    flags = ["-Wall", "-Wextra", "-std=c99", "-pedantic"]
    for opt in ("-O0", "-O3"):
        proc = subprocess.run([*compiler(), opt, *flags, "-o", str(tmp_path / "t"), str(tmp_path / "main.c"),
                               str(tmp_path / lib.source_name), "-lm"], capture_output=True, text=True)
        assert proc.returncode == 0 and proc.stderr == "", proc.stderr
    out = subprocess.run([str(tmp_path / "t")], capture_output=True, text=True, check=True).stdout.split()
    assert out[:6] == ["0", "3", "2", "1", "3", "2"]
    home = np.full(3, 0.55)
    tau = paper.inverse_dynamics(params, home, np.zeros(3), np.zeros(3)).total
    assert np.allclose([float(x) for x in out[6:9]], tau, rtol=1e-14, atol=0)
    assert out[9:] == ["1", "1"]  # the batch wrote the samples before the failing one, not that one


def test_same_bytes_when_generated_again(tmp_path):
    """Two runs of `icaro codegen` in fresh processes (different hash seeds) write the same files."""
    outs = []
    for seed in ("1", "2"):
        out = tmp_path / f"out{seed}"
        env = {**os.environ, "PYTHONHASHSEED": seed}
        proc = subprocess.run([sys.executable, "-m", "icaro.cli", "codegen", "--out", str(out)],
                              capture_output=True, text=True, env=env)
        assert proc.returncode == 0, proc.stderr
        outs.append({p.name: p.read_bytes() for p in out.iterdir() if p.name != ".icaro-output"})
    assert outs[0] == outs[1] and set(outs[0]) == {"icaro_model.h", "icaro_model.c"}
    lib = generate(icaro.load_params())
    assert outs[0]["icaro_model.c"] == lib.source.encode()


def test_header_documents_units_layouts_and_codes():
    lib = generate(icaro.load_params(), prefix="robot_a")
    h = lib.header
    for text in ("m/s^2", "row-major", "ROBOT_A_OK 0", "ROBOT_A_OUT_OF_REACH 3", "ROBOT_A_SINGULAR 2",
                 "int robot_a_inverse_dynamics(const double qa[3], const double qda[3], const double qdda[3], double tau[3]);",
                 "int robot_a_forward_dynamics_batch(size_t n,", "robot_a_regressor", "robot_a_mass_matrix"):
        assert text in h, text
    assert lib.flops["inverse_dynamics"]["total"] > 100


def test_cli_codegen(tmp_path):
    from icaro.cli import main

    out = tmp_path / "lib"
    assert main(["codegen", "--out", str(out), "--build"]) == 0
    assert sorted(p.name for p in out.iterdir()) == [".icaro-output", "icaro_model.c", "icaro_model.h", "libicaro_model.so"]
    assert main(["codegen", "--out", str(out)]) == 0  # its own folder: replaced
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.c").write_text("int x;")
    assert main(["codegen", "--out", str(mine)]) == 2  # a user's folder: refused, untouched
    assert (mine / "notes.c").read_text() == "int x;"
    assert main(["codegen", "--out", str(tmp_path / "p"), "--prefix", "not-c"]) == 2
    assert main(["codegen", "--out", str(tmp_path / "q"), "--params", str(tmp_path / "missing.toml")]) == 2
    assert not (tmp_path / "p").exists() and not (tmp_path / "q").exists()


def test_cache_never_touches_a_folder_icaro_did_not_make(tmp_path):
    params = icaro.load_params()
    path, lib = build(params, cache_dir=tmp_path)
    assert path.exists() and (path.parent / MARKER).exists()
    assert build(params, cache_dir=tmp_path)[0] == path  # built once
    foreign = tmp_path / "foreign"
    foreign.mkdir()
    # a folder of the cache's name that a user made is refused
    (foreign / path.parent.name).mkdir()
    (foreign / path.parent.name / "mine.txt").write_text("mine")
    with pytest.raises(icaro.OutputError, match="not made by icaro"):
        build(params, cache_dir=foreign)
    assert (foreign / path.parent.name / "mine.txt").read_text() == "mine"


def test_cache_marker_is_read_as_an_output_folders_marker_is(tmp_path):
    """One reader of icaro's markers (icaro._output.read_marker): a cache folder whose marker is a
    symbolic link (icaro makes none), even to the build's own marker, is not icaro's; it is left as it is."""
    params = icaro.load_params()
    path, _ = build(params, cache_dir=tmp_path)
    marker, kept = path.parent / MARKER, tmp_path / "kept-marker"
    marker.rename(kept)
    marker.symlink_to(kept)
    with pytest.raises(icaro.OutputError, match="not made by icaro"):
        build(params, cache_dir=tmp_path)
    assert marker.is_symlink() and path.exists()


def test_cache_never_replaces_an_empty_folder_made_during_the_build(tmp_path, monkeypatch):
    """An empty folder made at the build's place after the last look and before the rename: a
    plain rename would replace it; the build is refused instead, and the folder stays."""
    params = icaro.load_params()
    name = build(params, cache_dir=tmp_path / "first")[0].parent.name
    cache = tmp_path / "second"
    real, looks = build_module._cached, []

    def user_makes_the_folder_after_the_last_look(folder, *args):
        found = real(folder, *args)
        looks.append(found)
        if len(looks) == 2:  # the look just before the rename
            folder.mkdir()
        return found

    monkeypatch.setattr(build_module, "_cached", user_makes_the_folder_after_the_last_look)
    with pytest.raises(icaro.OutputError, match="not made by icaro"):
        build(params, cache_dir=cache)
    assert [p.name for p in cache.iterdir()] == [name] and not any((cache / name).iterdir())


def test_cache_never_removes_a_changed_build(tmp_path):
    """An icaro build whose files were changed since (the library deleted, the source edited) is
    refused and left as it is: the source may be a user's edit."""
    params = icaro.load_params()
    path, lib = build(params, cache_dir=tmp_path)
    path.unlink()
    edited = path.parent / lib.source_name
    edited.write_text("/* mine */")
    with pytest.raises(icaro.OutputError, match="changed since"):
        build(params, cache_dir=tmp_path)
    assert edited.read_text() == "/* mine */" and not path.exists()


def test_cache_refuses_a_build_whose_content_changed(tmp_path):
    """Ownership by content: the same names but a file edited (the library replaced, or only the
    source) is not icaro's build any more; it is refused, never loaded, and left as it is."""
    params = icaro.load_params()
    path, lib = build(params, cache_dir=tmp_path)
    assert build(params, cache_dir=tmp_path)[0] == path  # untouched: found again
    for name in (path.name, lib.source_name):
        target = path.parent / name
        kept = target.read_bytes()
        target.write_bytes(kept + b"\n")
        with pytest.raises(icaro.OutputError, match="changed since"):
            build(params, cache_dir=tmp_path)
        assert target.read_bytes() == kept + b"\n"
        target.write_bytes(kept)
    assert build(params, cache_dir=tmp_path)[0] == path


def test_missing_compiler_is_a_clear_error(tmp_path, monkeypatch):
    monkeypatch.setenv("CC", str(tmp_path / "no-such-cc"))
    with pytest.raises(BuildError, match="cannot run the C compiler"):
        build(icaro.load_params(), cache_dir=tmp_path)


def test_bench_without_a_compiler_is_a_build_error(tmp_path, monkeypatch):
    """The timing harness is compiled as the library is: no compiler is the BuildError ``icaro bench``
    reports as skipped, not a traceback."""
    from icaro.codegen import bench

    monkeypatch.setenv("CC", str(tmp_path / "no-such-cc"))
    params = icaro.load_params()
    qa, qda, qdda = random_states(params, 10, seed=3)
    with pytest.raises(BuildError, match="cannot run the C compiler"):
        bench.run(params, qa, qda, qdda, repeats=1)


def test_trace_checks_the_linearity_in_the_parameters(monkeypatch):
    """The regressor is ∂τ/∂π; a model whose constants were not linear in π is refused."""
    from icaro.codegen import trace
    from icaro.paper import dynamics

    real = dynamics.inertial_constants

    def squared(pi):
        out = real(pi)
        out["m2"] = out["m2"] * out["m2"]
        return out

    monkeypatch.setattr(trace, "inertial_constants", squared)
    with pytest.raises(icaro.IcaroError, match="not linear"):
        trace.trace(icaro.load_params())


def test_paper_model_does_not_import_the_code_generator():
    code = "import sys, icaro, icaro.paper; assert not {'casadi', 'cffi', 'icaro.codegen'} & set(sys.modules)"
    subprocess.run([sys.executable, "-c", code], check=True)


def test_flags_keep_the_models_arithmetic():
    assert not any("fast-math" in f or f.startswith("-Ofast") for f in CFLAGS)
    assert "-ffp-contract=off" in CFLAGS  # no fused multiply-add where -march=native brings one


def test_native_flags_only_where_the_compiler_takes_them():
    """-march=native is probed, and the instruction set it selects is part of the cache key."""
    from icaro.codegen.build import _key
    from icaro.codegen.compiler import NATIVE_FLAGS, fuses_multiply_add, native_flags, predefined_macros

    assert native_flags(("false",)) == ((), "")  # a compiler that refuses: the portable flags
    flags, isa = native_flags(tuple(compiler()))
    assert flags in ((), NATIVE_FLAGS) and (flags == ()) == (isa == "")
    if flags:  # taken: the instruction set they select has no fused multiply-add
        assert not fuses_multiply_add(predefined_macros(tuple(compiler()), flags))
    lib = generate(icaro.load_params())
    assert _key(lib, CFLAGS, "a") != _key(lib, CFLAGS, "b") != _key(lib, (*CFLAGS, *NATIVE_FLAGS), "b")


def test_native_flags_refuse_an_instruction_set_with_a_fused_multiply_add():
    """The gate of :func:`native_flags`: flags whose instruction set fuses a multiply and an add
    are refused (the portable flags instead). The fusing flags: ``-march=native -mno-fma`` on an
    AVX-512 processor (the flags that gave the last-bit differences), ``-mfma`` on any x86-64,
    none at all on AArch64 (its base instruction set has the instruction)."""
    from icaro.codegen.compiler import fuses_multiply_add, native_flags, predefined_macros

    assert fuses_multiply_add("#define __FP_FAST_FMA 1\n#define __x86_64__ 1")
    assert not fuses_multiply_add("#define __FP_FAST_FMAF 1\n#define __FP_FAST_FMAF64 1\n#define __AVX2__ 1")
    cc = tuple(compiler())
    fusing = [f for f in (("-march=native", "-mno-fma"), ("-mfma",), ())
              if (m := predefined_macros(cc, f)) is not None and fuses_multiply_add(m)]
    if not fusing:
        pytest.skip(f"no flags tried select a fused multiply-add with {' '.join(cc)}")
    for flags in fusing:
        assert native_flags(cc, flags) == ((), "")


def test_the_marker_layout_is_part_of_the_cache_key(monkeypatch):
    """A build an earlier icaro recorded with another marker layout (file names, not their SHA-256)
    lives under another key: it is left alone, not refused as a changed build of this one."""
    lib = generate(icaro.load_params())
    now = build_module._key(lib, CFLAGS, "")
    monkeypatch.setattr(build_module, "MARKER_FORMAT", build_module.MARKER_FORMAT - 1)
    assert build_module._key(lib, CFLAGS, "") != now


def test_binding_module_and_abi_mode_give_the_same_numbers(cache):
    """The binding module (cffi API mode, the packed single calls) and the library in ABI mode are
    the same C: equal bit for bit, one state or N, and the fast path takes what the checked one does.

    A single-state call and the batch entry point are the same operations in the same order: equal
    bit for bit where the library's instruction set has no fused multiply-add (the compiler cannot
    fuse: :func:`~icaro.codegen.compiler.library_fuses`; x86-64, by :data:`NATIVE_FLAGS`). Where it has
    one (AArch64) they rely on the compiler honouring ``-ffp-contract=off``, which GCC 12's vectoriser
    did not on x86: a fused operation skips one rounding of a product, and through the model's
    operations that is round-off, bounded as the C against the numpy model is (:data:`TOL`)."""
    import sysconfig

    from icaro.codegen import CModel
    from icaro.codegen.compiler import library_fuses

    def same(a: np.ndarray, b: np.ndarray) -> bool:
        if not library_fuses():
            return np.array_equal(a, b)
        return a.shape == b.shape and np.allclose(a, b, rtol=0, atol=TOL * np.abs(b).max())

    params = icaro.load_params()
    model = load(params, cache_dir=cache)
    if (Path(sysconfig.get_paths()["include"]) / "Python.h").exists():
        assert model.binding == model.path
    abi = CModel(params, model.path, generate(params), abi=True)
    assert abi.binding is None
    qa, qda, qdda = random_states(params, 300, seed=11)
    for variant in paper.VARIANTS:
        assert np.array_equal(model.inverse_dynamics(qa, qda, qdda, variant=variant),
                              abi.inverse_dynamics(qa, qda, qdda, variant=variant))
        for k in range(0, 300, 37):
            one = model.inverse_dynamics(qa[k], qda[k], qdda[k], variant=variant)
            assert one.shape == (3,) and np.array_equal(one, abi.inverse_dynamics(qa[k], qda[k], qdda[k], variant=variant))
            assert same(one, model.inverse_dynamics(qa[k:k + 1], qda[k:k + 1], qdda[k:k + 1], variant=variant)[0])
            assert same(one, model.inverse_dynamics(qa, qda, qdda, variant=variant)[k])
    assert np.array_equal(model.gravity(qa[5]), abi.gravity(qa[5]))
    assert np.array_equal(model.gravity(qa[5]), paper.inverse_dynamics(params, qa[5], 0 * qa[5], 0 * qa[5]).gravity)
    tau = model.inverse_dynamics(qa[3], qda[3], qdda[3])
    wide = np.zeros((3, 2))
    wide[:, 0] = qa[3]
    for args in ((qa[3].tolist(), qda[3].tolist(), qdda[3].tolist()),   # lists
                 (qa[3].astype(np.float32).astype(np.float64), qda[3], qdda[3]),
                 (wide[:, 0], qda[3], qdda[3])):                      # a strided view
        assert np.array_equal(model.inverse_dynamics(*args), abi.inverse_dynamics(*args))
    assert np.array_equal(model.inverse_dynamics(wide[:, 0], qda[3], qdda[3]), tau)
    assert model.inverse_dynamics(qa[3:4], qda[3:4], qdda[3:4]).shape == (1, 3)  # N = 1 stays (1, 3)
    bad = qda[3].copy()
    bad[1] = np.inf
    with pytest.raises(icaro.InputError, match="argument 'qda'"):
        model.inverse_dynamics(qa[3], bad, qdda[3])
    with pytest.raises(icaro.InputError, match="argument 'qdda'"):
        model.inverse_dynamics(qa[3], qda[3], qdda[3][:2])
    with pytest.raises(icaro.InputError, match="argument 'qa'"):
        model.gravity(np.array([0.5, np.nan, 0.5]))
    if model.binding is not None:  # the fast module: -1 for what it does not take, else the C's code
        fast, out = model._fast["full"], np.empty(3)
        assert fast(qa[3], qda[3], qdda[3], out) == 0 and np.array_equal(out, tau)
        assert fast(qa[3], bad, qdda[3], out) == 1
        assert fast(np.array([5.0, 0.55, 0.55]), qda[3], qdda[3], out) == 3
        frozen = np.empty(3)
        frozen.flags.writeable = False
        for args in ((qa[3].tolist(), qda[3], qdda[3], out), (qa[3:4], qda[3], qdda[3], out),
                     (qa[3].astype(np.float32), qda[3], qdda[3], out), (qa[3], qda[3], qdda[3], frozen),
                     (qa[3], qda[3], qdda[3]), (qa[3], qda[3], qdda[3], np.empty(4))):
            assert fast(*args) == -1


def test_binding_falls_back_to_abi_mode_without_python_headers(tmp_path, monkeypatch):
    import sysconfig

    mod = sys.modules["icaro.codegen.build"]
    paths = dict(sysconfig.get_paths(), include=str(tmp_path / "no-headers"))
    monkeypatch.setattr(mod.sysconfig, "get_paths", lambda *a, **k: paths)
    params = icaro.load_params()
    path, lib = build(params, cache_dir=tmp_path / "cache")
    assert path.name == "libicaro_model.so" and sorted(p.name for p in path.parent.iterdir()) == [
        ".icaro-codegen", "icaro_model.c", "icaro_model.h", "libicaro_model.so"]
    model = load(params, cache_dir=tmp_path / "cache")
    assert model.binding is None
    qa, qda, qdda = random_states(params, 50, seed=2)
    tau = paper.inverse_dynamics(params, qa, qda, qdda).total
    assert _rel(model.inverse_dynamics(qa, qda, qdda), tau, np.abs(tau).max(axis=1)) < TOL
    assert _rel(np.array([model.inverse_dynamics(*s) for s in zip(qa, qda, qdda)]), tau, np.abs(tau).max(axis=1)) < TOL


def test_controllers_on_the_c_backend_command_the_numpy_forces():
    from icaro.control.controllers import CONTROLLERS, make_controller
    from icaro.control.interface import Reference

    params = icaro.load_params().without("cross")
    qa, qda, qdda = random_states(params, 20, seed=8)
    for name in CONTROLLERS:
        a, c = make_controller(name, params), make_controller(name, params, backend="c")
        for k in range(1, 20):
            ref = Reference(qa[k], qda[k], qdda[k])
            ta, tc = a(0.0, qa[k - 1], qda[k - 1], ref), c(0.0, qa[k - 1], qda[k - 1], ref)
            assert np.max(np.abs(ta - tc)) <= TOL * np.abs(ta).max(), name
    with pytest.raises(icaro.InputError, match="backend"):
        make_controller("pd", params, backend="fortran")


def test_control_study_with_the_c_backend(tmp_path, capsys):
    """`icaro control --controller-backend c`: the same tracking as numpy's run, to round-off, and
    the report gives the C's cost per step."""
    import json

    from icaro.cli import main

    common = ["control", "line", "--controllers", "pd_gravity,computed_torque_full", "--duration-cap", "0.1",
              "--step-check", "none", "--jobs", "1"]
    assert main(common + ["--no-reports", "--out", str(tmp_path / "numpy")]) == 0
    assert main(common + ["--controller-backend", "c", "--out", str(tmp_path / "c")]) == 0
    a, c = (json.loads((tmp_path / d / "summary.json").read_text()) for d in ("numpy", "c"))
    assert a["controller_backend"] == "numpy" and c["controller_backend"] == "c"
    for ctrl in ("pd_gravity", "computed_torque_full"):
        ra, rc = a["cases"]["line"][ctrl]["rms_error_m"], c["cases"]["line"][ctrl]["rms_error_m"]
        assert np.allclose(ra, rc, rtol=1e-9, atol=0), ctrl
        assert c["controller_cost_us"][ctrl] > 0
    html = (tmp_path / "c" / "report.html").read_text()
    assert "its generated C (icaro.codegen, --controller-backend c)" in html
    assert main(common + ["--controller-backend", "fortran", "--out", str(tmp_path / "x")]) == 2
