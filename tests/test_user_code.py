"""icaro._user_code: a user's function named on the command line, loaded and called so that its
errors are one line naming the option, the function, the exception and the user's file:line."""

from __future__ import annotations

import itertools
import textwrap
from pathlib import Path

import pytest

from icaro._user_code import UserCodeError, call, load_function
from icaro.cli import main
from icaro.errors import InputError

ROOT = Path(__file__).resolve().parent.parent
_names = itertools.count()


def _module(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, text: str) -> tuple[str, Path]:
    """A user's module in ``tmp_path`` on sys.path (a new name each time: no import cache); (name, file)."""
    name = f"house_user_module_{next(_names)}"
    path = tmp_path / f"{name}.py"
    path.write_text(textwrap.dedent(text), encoding="utf-8")
    monkeypatch.syspath_prepend(str(tmp_path))
    return name, path


USER = """\
import numpy as np

def forces(q, qd, qdd):
    return q + {1: 2}[q.shape[0]]

def singular(q, qd, qdd):
    return np.linalg.inv(np.zeros((2, 2)))

def fine(q, qd, qdd):
    return q + 1.0

def interrupted(q, qd, qdd):
    raise KeyboardInterrupt
"""


def test_an_exception_in_the_users_function_is_one_line_with_its_file_and_line(tmp_path, monkeypatch):
    import numpy as np

    name, path = _module(tmp_path, monkeypatch, USER)
    func = load_function(f"{name}:forces", "--model")
    with pytest.raises(UserCodeError) as info:
        call(func, "--model", f"{name}:forces", np.zeros(3), None, None)
    assert str(info.value) == f"--model {name}:forces raised KeyError: 3 (at {path}:4)"
    assert isinstance(info.value, InputError)
    assert call(load_function(f"{name}:fine", "--model"), "--model", "x", 1.0, 2, 3) == 2.0


def test_an_error_raised_inside_numpy_is_placed_at_the_users_line(tmp_path, monkeypatch):
    import numpy as np

    name, path = _module(tmp_path, monkeypatch, USER)
    with pytest.raises(UserCodeError, match=rf"raised LinAlgError: Singular matrix \(at {path}:7\)$"):
        call(load_function(f"{name}:singular", "--forces"), "--forces", f"{name}:singular", np.zeros(3), 0, 0)


def test_ctrl_c_in_the_users_function_is_not_turned_into_bad_input(tmp_path, monkeypatch):
    name, _ = _module(tmp_path, monkeypatch, USER)
    with pytest.raises(KeyboardInterrupt):
        call(load_function(f"{name}:interrupted", "--model"), "--model", name, 0, 0, 0)


@pytest.mark.parametrize("text, line, what", [
    ("x = 1\ny = 1 / 0\n", 2, "ZeroDivisionError: division by zero"),
    ("def f(:\n    pass\n", 1, "SyntaxError: "),
])
def test_a_module_that_raises_while_imported_is_named_with_its_line(tmp_path, monkeypatch, text, line, what):
    name, path = _module(tmp_path, monkeypatch, text)
    with pytest.raises(UserCodeError) as info:
        load_function(f"{name}:f", "--model")
    message = str(info.value)
    assert message.startswith(f"--model: importing {name!r} raised {what}") and message.endswith(f"(at {path}:{line})")


@pytest.mark.parametrize("spec, match", [
    ("nomodule", "expected package.module:function, got 'nomodule'"),
    (":f", "expected package.module:function"),
    ("icaro.nope:f", "cannot import 'icaro.nope'"),
    ("icaro.icaro_robot.paper_model:nope", "'icaro.icaro_robot.paper_model' has no function 'nope'"),
    ("icaro.icaro_robot.paper_model:COORDINATES", "has no function 'COORDINATES'"),
])
def test_a_bad_specification_is_named(spec, match):
    with pytest.raises(UserCodeError, match=match):
        load_function(spec, "--model")


def test_icaro_check_with_a_model_that_raises_exits_2_with_one_line_before_the_engines(tmp_path, monkeypatch,
                                                                                        capsys):
    """The function runs on the motion before any engine does: its error is bad input, one line."""
    name, path = _module(tmp_path, monkeypatch, USER)
    out = tmp_path / "out"
    ran = []
    monkeypatch.setattr("icaro.check.run.run_engine", lambda *a, **k: ran.append(a) or 1 / 0)
    rc = main(["check", str(ROOT / "robots" / "four_bar.urdf"), "--model", f"{name}:forces", "--samples", "11",
               "--native-duration", "0", "--out", str(out)])
    err = capsys.readouterr().err.strip()
    assert rc == 2 and "\n" not in err and "Traceback" not in err, err
    assert err == f"icaro: error: --model {name}:forces raised KeyError: 11 (at {path}:4)"
    assert not ran and not out.exists()
