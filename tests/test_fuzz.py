"""Property-based fuzzing (hypothesis): generated parameter files, case files, closure sidecars and
URDFs, and command lines raise nothing but icaro's own errors, and the command line never prints a
traceback.

Every input starts from a real one (the reference parameter set, the bundled cases, the URDF and
sidecar ``icaro urdf`` writes) and is mutated: a value replaced by any TOML / YAML / XML value
(huge integers, subnormal and infinite floats, booleans, strings, dates, arrays nested thousands
deep, inline tables), a key dropped or added, a table replaced, the text cut or garbled; or
written from scratch. What the loaders accept is then used: the parameter set by the paper's model
and the URDF writer, the case's motion sampled and fed to the paper's model, the description's
joints read.

Two profiles, chosen by the environment variable ``ICARO_FUZZ`` (or ``--hypothesis-profile``):
``fast`` (the default, in ``make test``: 60 examples per target, 240 in all, well under a minute)
and ``long`` (``make fuzz``: ``ICARO_FUZZ_EXAMPLES`` in all, default 10 000, a quarter per target).
At the end the counts (examples, accepted, refused by each error class) are printed, and written as
JSON to the file ``ICARO_FUZZ_COUNTS`` names, if set.
"""

from __future__ import annotations

import contextlib
import datetime
import io
import json
import math
import os
import shutil
import tempfile
import tomllib
import warnings
from collections import Counter
from importlib import resources
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import icaro
from icaro.errors import IcaroError

REPO = Path(__file__).resolve().parents[1]
REFERENCE_TEXT = (resources.files("icaro") / "data" / "icaro.toml").read_text()
CASE_TEXTS = {p.stem: p.read_text() for p in sorted((REPO / "validation").glob("*.toml"))}

_COMMON = dict(deadline=None, suppress_health_check=list(HealthCheck), print_blob=True)
settings.register_profile("fast", max_examples=60, **_COMMON)
TARGETS = 4
"""Parameter files, case files, URDFs + sidecars, command lines: the long profile's examples are shared among them."""
settings.register_profile("long", max_examples=max(1, int(os.environ.get("ICARO_FUZZ_EXAMPLES", "10000")) // TARGETS),
                          **_COMMON)
PROFILE = os.environ.get("ICARO_FUZZ", "fast")
FUZZ = settings(settings.get_profile(PROFILE))

COUNTS: dict[str, Counter] = {}


def _count(target: str, outcome: str) -> None:
    COUNTS.setdefault(target, Counter())[outcome] += 1


@pytest.fixture(scope="module", autouse=True)
def _report_counts(request):
    yield
    reporter = request.config.pluginmanager.get_plugin("terminalreporter")
    lines = [f"fuzz counts ({PROFILE} profile; outcome: examples):"]
    for target, c in COUNTS.items():
        total = sum(c.values())
        lines.append(f"  {target}: {total} examples; " + ", ".join(f"{k} {v}" for k, v in c.most_common()))
    text = "\n".join(lines)
    if reporter is not None:
        reporter.write_line("")
        for line in lines:
            reporter.write_line(line)
    out = os.environ.get("ICARO_FUZZ_COUNTS")
    if out:
        Path(out).write_text(json.dumps({t: dict(c) for t, c in COUNTS.items()}, indent=1) + "\n")
    print(text)


def _outcome(exc: BaseException | None) -> str:
    return "accepted" if exc is None else f"refused ({type(exc).__name__})"


@contextlib.contextmanager
def _strict():
    """numpy's overflow / invalid / divide warnings as errors: a derived quantity that overflows is a bug."""
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        with np.errstate(over="raise", invalid="raise", divide="raise"):
            yield


# --- TOML values and text ------------------------------------------------------------------------------

HUGE_INTS = st.integers(min_value=-(10**450), max_value=10**450)
FLOATS = st.one_of(st.floats(), st.sampled_from([1e-320, -1e-320, 5e-324, 1e300, -1e300, 1e308, 1e-12, 1e9, 1e10,
                                                 0.0, -0.0, 1.0, 0.5, 420.0, 0.6, 1e-9]))
SCALARS = st.one_of(st.integers(-10, 10), HUGE_INTS, FLOATS, st.booleans(), st.text(max_size=8),
                    st.dates(), st.datetimes(), st.times())
VALUES = st.recursive(SCALARS, lambda inner: st.one_of(
    st.lists(inner, max_size=4), st.dictionaries(st.text(max_size=6), inner, max_size=3)), max_leaves=12)


def toml_value(v: object) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, (datetime.datetime, datetime.date, datetime.time)):
        return v.isoformat()
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{json.dumps(str(k))} = {toml_value(x)}" for k, x in v.items()) + "}"
    raise TypeError(type(v))


def toml_document(doc: dict) -> str:
    return "\n".join(f"{json.dumps(str(k))} = {toml_value(v)}" for k, v in doc.items()) + "\n"


class Raw(str):
    """TOML text put in place of a value as is (nesting thousands deep, integers beyond int's 4300 digits)."""


DEEP = st.integers(1, 6000).flatmap(lambda n: st.sampled_from([Raw("[" * n + "]" * n),
                                                                 Raw("{a=" * min(n, 4000) + "1" + "}" * min(n, 4000)),
                                                                 Raw("9" * (n + 4000))]))


def _paths(doc: object, prefix: tuple = ()) -> list[tuple]:
    out = [prefix] if prefix else []
    if isinstance(doc, dict):
        for k, v in doc.items():
            out += _paths(v, prefix + (k,))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            out += _paths(v, prefix + (i,))
    return out


def _slot(draw, doc: object) -> tuple[object, object]:
    """A container inside ``doc`` and one of its keys or indices, drawn among every path (:func:`_paths`)."""
    path = draw(st.sampled_from(_paths(doc)))
    parent = doc
    for k in path[:-1]:
        parent = parent[k]
    return parent, path[-1]


def _serialise(doc: object) -> str:
    def value(v: object) -> str:
        if isinstance(v, Raw):
            return str(v)
        if isinstance(v, list):
            return "[" + ", ".join(value(x) for x in v) + "]"
        if isinstance(v, dict):
            return "{" + ", ".join(f"{json.dumps(str(k))} = {value(x)}" for k, x in v.items()) + "}"
        return toml_value(v)

    if not isinstance(doc, dict):
        return f"x = {value(doc)}\n"
    return "\n".join(f"{json.dumps(str(k))} = {value(v)}" for k, v in doc.items()) + "\n"


@st.composite
def mutated_toml(draw, base_text: str) -> bytes:
    """A TOML document from ``base_text``: a few values replaced, keys dropped or added, or its text garbled."""
    kind = draw(st.sampled_from(["values", "values", "values", "text", "scratch"]))
    if kind == "scratch":
        return toml_document(draw(st.dictionaries(st.text(max_size=8), VALUES, max_size=4))).encode()
    if kind == "text":
        data = bytearray(base_text.encode())
        for _ in range(draw(st.integers(1, 4))):
            at = draw(st.integers(0, len(data)))
            op = draw(st.sampled_from(["insert", "delete", "cut"]))
            if op == "insert":
                data[at:at] = draw(st.binary(min_size=1, max_size=6))
            elif op == "delete":
                del data[at:at + draw(st.integers(1, 20))]
            else:
                del data[at:]
        return bytes(data)
    doc = tomllib.loads(base_text)
    for _ in range(draw(st.integers(1, 3))):
        parent, key = _slot(draw, doc)
        op = draw(st.sampled_from(["scale", "scale", "scale", "replace", "replace", "deep", "drop", "add"]))
        old = parent[key]
        if op == "scale" and isinstance(old, (int, float)) and not isinstance(old, bool):
            # the same number (or a neighbour) at another scale: plausible files with extreme values
            factor = draw(st.sampled_from([10.0 ** k for k in (-320, -300, -30, -12, -9, -6, -3, -1, 1, 3, 6, 9, 12,
                                                               30, 300)] + [-1.0, 0.0, 2.0, 0.5]))
            try:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    parent[key] = float(old) * factor if old else draw(FLOATS)
            except OverflowError:  # an integer of hundreds of digits put there by an earlier mutation
                parent[key] = draw(FLOATS)
        elif op in ("scale", "replace"):
            parent[key] = draw(VALUES)
        elif op == "deep":
            parent[key] = draw(DEEP)
        elif op == "drop" and isinstance(parent, dict):
            del parent[key]
        elif op == "add" and isinstance(parent, dict):
            parent[draw(st.text(max_size=6))] = draw(VALUES)
    return _serialise(doc).encode()


# --- 1. parameter files -------------------------------------------------------------------------------


@FUZZ
@given(data=mutated_toml(REFERENCE_TEXT))
def test_fuzz_parameter_files(data):
    from icaro import paper
    from icaro.icaro_robot.urdf_writer import urdf_text, yaml_text

    folder = Path(tempfile.mkdtemp())
    try:
        path = folder / "robot.toml"
        path.write_bytes(data)
        error: BaseException | None = None
        try:
            with _strict():
                params = icaro.load_params(path)
                home = params.workspace_center + params.c
                paper.inverse_dynamics(params, home, np.zeros(3), np.zeros(3))
                paper.mass_matrix(params, home)
                urdf_text(params), yaml_text(params)
        except IcaroError as exc:
            error = exc
            assert "\n" not in str(exc), str(exc)
        _count("parameter files", _outcome(error))
    finally:
        shutil.rmtree(folder, ignore_errors=True)


# --- 2. case files ------------------------------------------------------------------------------------


@FUZZ
@given(name=st.sampled_from(sorted(CASE_TEXTS)), data=st.data(), samples=st.sampled_from([None, 100, 257]))
def test_fuzz_case_files(name, data, samples, params):
    from icaro import paper
    from icaro.validation.cases import load_case
    from icaro.validation.run import check_output_names

    text = data.draw(mutated_toml(CASE_TEXTS[name]))
    folder = Path(tempfile.mkdtemp())
    try:
        path = folder / f"{name}.toml"
        path.write_bytes(text)
        error: BaseException | None = None
        try:
            with _strict():
                case = load_case(path)
                check_output_names([case])
                pm = case.paper_model_params(params)
                case.multibody_params(params)
                tr = case.trajectory(params, samples=samples, max_samples=20_000)
                paper.inverse_dynamics(pm, tr.qa, tr.qda, tr.qdda)
        except IcaroError as exc:
            error = exc
            assert "\n" not in str(exc), str(exc)
        _count("case files", _outcome(error))
    finally:
        shutil.rmtree(folder, ignore_errors=True)


# --- 3. URDFs and closure sidecars ----------------------------------------------------------------------

YAML_SCALARS = st.one_of(st.integers(-3, 3), HUGE_INTS, st.floats(), st.booleans(), st.none(), st.text(max_size=8))
YAML_VALUES = st.recursive(YAML_SCALARS, lambda inner: st.one_of(
    st.lists(inner, max_size=4), st.dictionaries(st.text(max_size=6), inner, max_size=3)), max_leaves=10)
ALIAS_BOMB = "a: &a [x, x, x, x, x, x, x, x, x]\n" + "".join(
    f"{chr(98 + k)}: &{chr(98 + k)} [" + ", ".join([f"*{chr(97 + k)}"] * 9) + "]\n" for k in range(8))


def _garbled(draw, text: str, longest_deletion: int) -> bytes:
    """``text``'s bytes after one to four edits: a few random bytes inserted, or up to ``longest_deletion`` deleted."""
    data = bytearray(text.encode())
    for _ in range(draw(st.integers(1, 4))):
        at = draw(st.integers(0, len(data)))
        if draw(st.booleans()):
            data[at:at] = draw(st.binary(min_size=1, max_size=6))
        else:
            del data[at:at + draw(st.integers(1, longest_deletion))]
    return bytes(data)


@st.composite
def sidecar_texts(draw) -> bytes:
    import yaml

    from icaro.icaro_robot.urdf_writer import yaml_text

    base = yaml.safe_load(yaml_text(icaro.load_params()))
    kind = draw(st.sampled_from(["values", "values", "text", "scratch", "special"]))
    if kind == "special":
        return draw(st.sampled_from([
            ALIAS_BOMB + "closed_loop: [[*i, *i]]\ntype: [*i]\nname_mot: *i\n",
            "closed_loop: &l [*l, *l]\ntype: [6d]\nname_mot: [a]\n",
            "closed_loop: " + "[" * 3000 + "]" * 3000 + "\ntype: []\nname_mot: []\n",
            "", "---\n...\n", "\x00\xff", "closed_loop: !!python/object:os.system {}\n",
            "closed_loop: [[a, b]]\ntype: [6d]\nname_mot: [" + "9" * 5000 + "]\n",
        ])).encode("utf-8", "surrogateescape")
    if kind == "scratch":
        return yaml.safe_dump(draw(YAML_VALUES)).encode()
    if kind == "text":
        return _garbled(draw, yaml_text(icaro.load_params()), longest_deletion=30)
    for _ in range(draw(st.integers(1, 3))):
        parent, key = _slot(draw, base)
        if draw(st.integers(0, 4)) == 0 and isinstance(parent, dict):
            del parent[key]
        else:
            parent[key] = draw(YAML_VALUES)
    return yaml.safe_dump(base).encode()


URDF_NUMBERS = st.one_of(FLOATS.map(repr), HUGE_INTS.map(str), st.text(max_size=6),
                         st.sampled_from(["nan", "inf", "-inf", "1 2", "1 2 3 4", "", "1e400 0 0"]))


@st.composite
def urdf_texts(draw) -> bytes:
    import xml.etree.ElementTree as ET

    from icaro.icaro_robot.urdf_writer import urdf_text

    text = urdf_text(icaro.load_params())
    kind = draw(st.sampled_from(["attributes", "attributes", "elements", "text", "special"]))
    if kind == "special":
        return draw(st.sampled_from([
            "<robot/>", "<robot name='r'><link name='a'/></robot>", "<notrobot/>", "",
            '<?xml version="1.0"?><!DOCTYPE r [<!ENTITY a "aaaaaaaaaa"><!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;">'
            '<!ENTITY c "&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;"><!ENTITY d "&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;">]>'
            '<robot name="&d;"/>',
            "<robot>" + "<link name='x'>" * 3000 + "</link>" * 3000 + "</robot>",
        ])).encode()
    if kind == "text":
        return _garbled(draw, text, longest_deletion=40)
    root = ET.fromstring(text)
    elements = list(root.iter())
    for _ in range(draw(st.integers(1, 3))):
        el = draw(st.sampled_from(elements))
        if kind == "attributes" and el.attrib:
            key = draw(st.sampled_from(sorted(el.attrib)))
            if draw(st.integers(0, 5)) == 0:
                del el.attrib[key]
            else:
                el.attrib[key] = draw(st.one_of(URDF_NUMBERS, st.sampled_from(
                    ["revolute", "prismatic", "fixed", "floating", "planar", "continuous", "base", "platform",
                     "leg1_q1"])))
        else:
            parent = next((p for p in root.iter() if el in list(p)), None)
            op = draw(st.sampled_from(["drop", "duplicate", "mimic"]))
            if op == "drop" and parent is not None:
                parent.remove(el)
            elif op == "duplicate" and parent is not None:
                parent.append(ET.fromstring(ET.tostring(el)))
            elif op == "mimic" and el.tag == "joint":
                ET.SubElement(el, "mimic", joint="leg1_q1")
    return ET.tostring(root)


@FUZZ
@given(urdf=urdf_texts(), sidecar=st.one_of(st.none(), sidecar_texts()))
def test_fuzz_urdfs_and_sidecars(urdf, sidecar):
    from icaro.multibody.description import load_description
    from icaro.multibody.sidecar import closures_from_yaml

    folder = Path(tempfile.mkdtemp())
    try:
        (folder / "robot.urdf").write_bytes(urdf)
        if sidecar is not None:
            (folder / "robot.yaml").write_bytes(sidecar)
        error: BaseException | None = None
        try:
            d = load_description(folder / "robot.urdf")
            [j.name for j in d.joints], d.tree_urdf
        except IcaroError as exc:
            error = exc
            assert "\n" not in str(exc), str(exc)
        _count("URDF + sidecar (load_description)", _outcome(error))
        if sidecar is not None:
            error = None
            try:
                closures_from_yaml(sidecar.decode("utf-8", "replace"), source="robot.yaml")
            except IcaroError as exc:
                error = exc
            _count("sidecar (closures_from_yaml)", _outcome(error))
    finally:
        shutil.rmtree(folder, ignore_errors=True)


# --- 4. command lines ---------------------------------------------------------------------------------


class _ReachedTheWork(Exception):
    """Raised by the stand-ins of the long computations: every check before them passed."""


ARG_TEXT = st.one_of(
    st.sampled_from(["0", "1", "-1", "2", "100", "1e300", "1e-320", "nan", "inf", "-inf", "1e9", "1e10", "0.5",
                     "9" * 400, "0x10", "", " ", "true", "é", "1,2", "pd", "pd,,", "all", "none", "pinocchio",
                     "mujoco,drake", "nope", "line", "harmonic", "circle"]),
    st.text(max_size=6))
PATHS = st.sampled_from(["good.toml", "bad.toml", "fifo.toml", "/dev/zero", "/dev/stdout", "missing.toml", "folder",
                         "out", "out/x.urdf", "x.urdf", "x.json", "fifo.urdf", "", ".", "..", "cases",
                         "cases/harmonic.toml", "validation/zz.toml"])
FLAGS = {
    "validate": ["--params", "--multibody-params", "--out", "--gate", "--cases-dir", "--samples", "--engines"],
    "cases": ["--cases-dir"],
    "urdf": ["--params", "--out"],
    "bench": ["--samples", "--engine-samples", "--repeats", "--big-samples", "--params", "--json", "--engines"],
    "identify": ["--plant-params", "--model-params", "--out", "--periods", "--seed"],
    "control": ["--controllers", "--plant-params", "--model-params", "--rate", "--out", "--jobs", "--cases-dir",
                "--natural-frequency", "--damping", "--encoder-resolution", "--position-noise", "--velocity-noise",
                "--seed", "--duration-cap", "--step-check"],
}
SWITCHES = {"validate": ["--no-reports", "--no-forward"], "bench": ["--no-validate"], "identify": ["--no-reports"],
            "control": ["--no-reports"], "cases": [], "urdf": []}
PATH_FLAGS = {"--params", "--multibody-params", "--out", "--cases-dir", "--json", "--plant-params", "--model-params"}


@st.composite
def command_lines(draw) -> list[str]:
    command = draw(st.sampled_from(sorted(FLAGS)))
    argv = [command]
    if command in ("validate", "control"):
        argv += draw(st.lists(st.sampled_from(["line", "harmonic", "circle", "nope", "harmonic_eq51"]), max_size=2))
    for flag in draw(st.lists(st.sampled_from(FLAGS[command] + SWITCHES[command]), max_size=4)):
        argv.append(flag)
        if flag not in SWITCHES[command]:
            argv.append(draw(PATHS if flag in PATH_FLAGS and draw(st.integers(0, 4)) else ARG_TEXT))
    return argv


@pytest.fixture(scope="module")
def cli_place():
    """A working folder with good and bad files, FIFOs and a cases folder whose outputs collide."""
    place = Path(tempfile.mkdtemp())
    (place / "good.toml").write_text(REFERENCE_TEXT)
    (place / "bad.toml").write_text(REFERENCE_TEXT.replace("max_force = 420.0", "max_force = " + "9" * 400))
    os.mkfifo(place / "fifo.toml")
    os.mkfifo(place / "fifo.urdf")
    (place / "folder").mkdir()
    (place / "cases").mkdir()
    (place / "cases" / "harmonic.toml").write_text(CASE_TEXTS["harmonic"])
    (place / "cases" / "harmonic_eq51.toml").write_text(CASE_TEXTS["harmonic"])
    (place / "validation").mkdir()
    (place / "validation" / "line.toml").write_text(CASE_TEXTS["line"])
    yield place
    shutil.rmtree(place, ignore_errors=True)


@FUZZ
@given(argv=command_lines())
def test_fuzz_command_lines(argv, cli_place, params):
    from icaro import cli
    from icaro.control import study as control_study
    from icaro.identification import study as identify_study
    from icaro.validation import bench, run

    def validation_checks(cases, p, *a, **k):  # run_validation's checks, then the work
        run.check_output_names(cases)
        for case in cases:
            case.paper_model_params(p)
            case.trajectory(p, samples=100, max_samples=20_000)
        raise _ReachedTheWork()

    def reached(*a, **k):
        raise _ReachedTheWork()

    saved = (run.run_validation, control_study.run_study, identify_study.run_study, bench.run)
    run.run_validation, control_study.run_study, identify_study.run_study, bench.run = (
        validation_checks, reached, reached, reached)
    cwd, err = os.getcwd(), io.StringIO()
    os.chdir(cli_place)
    try:
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            try:
                code = cli.main(argv)
                outcome = f"exit {code}"
            except _ReachedTheWork:
                code, outcome = 0, "reached the work"
    finally:
        os.chdir(cwd)
        run.run_validation, control_study.run_study, identify_study.run_study, bench.run = saved
        for p in ("out", "x.urdf", "x.yaml", "x.json", "validation/zz.toml"):
            target = cli_place / p
            if target.is_dir() and not target.is_symlink():
                shutil.rmtree(target, ignore_errors=True)
            elif target.exists() and p != "fifo.urdf":
                target.unlink()
    text = err.getvalue()
    assert "Traceback" not in text, (argv, text)
    assert code in (0, 1, 2), (argv, code, text)
    if code == 2:
        assert len([l for l in text.strip().splitlines() if "error" in l]) == 1, (argv, text)
    _count("command lines", outcome)
