"""icaro._output under fault injection: a run killed at every step of its swap, by every signal.

Each run (a subprocess) writes new outputs over previous ones and sends itself a signal right after
one step of :data:`icaro._output.SWAP_STEPS`; then the test looks at ``--out`` (previous outputs,
new ones, missing, or a mix), lets the next run recover (:func:`icaro._output.recover`, under the
lock) and looks again. ``.venv/bin/python tests/test_output.py`` prints the table.

Also: ownership by content (a file whose bytes are not the ones recorded is not icaro's), an
unreadable sub-folder (checked without root's override capabilities), a read-only previous folder
removed without leftovers, FIFOs where a lock or an output file is expected.

Faults are injected into the module that looks a name up (``_output.folder``, ``_output.files``,
``_output.renames``, ...): a name the package re-exports is a copy, and patching it changes nothing.
"""

from __future__ import annotations

import errno
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest

from icaro import _output
from icaro.errors import OutputError

SIGNALS = ("SIGTERM", "SIGINT", "SIGHUP", "SIGKILL")
PREVIOUS = {"a.txt": "previous a\n", "figures/b.txt": "previous b\n"}
NEW = {"a.txt": "new a\n", "figures/b.txt": "new b\n", "c.txt": "new c\n"}

_SCRIPT = r"""
import os, signal, sys
from pathlib import Path
from icaro import _output, cli

out, step, sig, mode = Path(sys.argv[1]), sys.argv[2], getattr(signal, sys.argv[3]), sys.argv[4]
if mode == "rename":  # a system without an atomic exchange of two folders
    _output.folder.exchange = lambda a, b: False
_output.folder._after_step = lambda s: os.kill(os.getpid(), sig) if s == step else None
signal.signal(signal.SIGTERM, cli._on_sigterm)
signal.signal(signal.SIGHUP, cli._on_sigterm)
# Python's own SIGINT handler, whatever this process inherited: a shell's background job starts with
# SIGINT ignored, and Python then keeps it ignored (no KeyboardInterrupt would ever come).
signal.signal(signal.SIGINT, signal.default_int_handler)
try:
    with _output.output_directory(out, command="test") as tmp:
        (tmp / "figures").mkdir()
        for name, text in {"a.txt": "new a\n", "figures/b.txt": "new b\n", "c.txt": "new c\n"}.items():
            (tmp / name).write_text(text)
except cli.Terminated:  # as icaro.cli.main ends
    print(cli._kept(), file=sys.stderr)
    sys.exit(143)
except KeyboardInterrupt:
    print(cli._kept(), file=sys.stderr)
    sys.exit(130)
"""


def _write(folder: Path, files: dict[str, str]) -> None:
    with _output.output_directory(folder, command="test") as tmp:
        for name, text in files.items():
            (tmp / name).parent.mkdir(parents=True, exist_ok=True)
            (tmp / name).write_text(text)


def _state(out: Path) -> str:
    if not out.exists():
        return "missing"
    got = {p.relative_to(out).as_posix(): p.read_text() for p in out.rglob("*") if p.is_file()
           and p.name != _output.MARKER}
    return "previous" if got == PREVIOUS else "new" if got == NEW else "mixed"


def _leftovers(parent: Path) -> list[str]:
    return sorted(p.name for p in parent.iterdir() if p.name != "out")


def kill_at(step: str, sig: str, mode: str = "exchange") -> dict[str, object]:
    """One run killed by ``sig`` right after ``step``: what --out holds then, and after the next run's recovery."""
    parent = Path(tempfile.mkdtemp())
    try:
        out = parent / "out"
        _write(out, PREVIOUS)
        proc = subprocess.run([sys.executable, "-c", _SCRIPT, str(out), step, sig, mode],
                              capture_output=True, text=True, timeout=60)
        right_after, left = _state(out), _leftovers(parent)
        lines: list[str] = []
        if left:  # the next run's first step, under its lock
            with _output.lock(out, "--out", str(out)):
                _output.recover(out, say=lines.append)
        return {"step": step, "signal": sig, "mode": mode, "code": proc.returncode, "stderr": proc.stderr,
                "right_after": right_after, "leftovers": left, "recovered": _state(out),
                "recovery_lines": lines, "leftovers_after": _leftovers(parent)}
    finally:
        shutil.rmtree(parent, ignore_errors=True)


def _table(rows: list[dict[str, object]]) -> str:
    head = (f"{'signal':8} {'mode':8} {'after step':18} {'exit':>5}  {'--out after the kill':22} {'leftovers':9}  "
            "next run (leftovers: temporaries and the lock file beside --out)")
    out = [head, "-" * len(head)]
    for r in rows:
        out.append(f"{r['signal']:8} {r['mode']:8} {r['step']:18} {r['code']:>5}  {r['right_after']:22} "
                   f"{len(r['leftovers']):9}  {r['recovered']}" + (f" ({r['recovery_lines'][0]})"
                                                                    if r["recovery_lines"] else ""))
    return "\n".join(out)


def all_rows() -> list[dict[str, object]]:
    rows = [kill_at(step, sig) for sig in SIGNALS for step in _output.SWAP_STEPS if step != "new-moved"]
    rows += [kill_at(step, "SIGKILL", "rename") for step in _output.SWAP_STEPS if step != "exchanged"]
    return rows


def test_every_signal_at_every_step_of_the_swap_leaves_complete_outputs():
    rows = all_rows()
    print("\n" + _table(rows))
    for r in rows:
        where = f"{r['signal']} after {r['step']} ({r['mode']}): {r['stderr']}"
        assert "Traceback" not in r["stderr"], where
        # Before the old folder is made the previous outputs stand; once the new ones are in place they stay.
        if r["signal"] != "SIGKILL":  # held during the swap: the run ends with --out complete, nothing left
            assert r["right_after"] in ("previous", "new") and r["leftovers"] == [], where
            assert r["code"] == (130 if r["signal"] == "SIGINT" else 143), where
            said_new = "new outputs were already in place" in r["stderr"]
            assert said_new == (r["right_after"] == "new"), where
        elif r["mode"] == "exchange":  # the swap is one atomic step: --out is complete at every instant
            assert r["right_after"] in ("previous", "new"), where
        assert r["recovered"] in ("previous", "new") and r["leftovers_after"] == [], where
        if any(".tmp-" in n or ".old-" in n for n in r["leftovers"]):  # (a killed run's lock file is reused)
            assert len(r["recovery_lines"]) >= 1, where
    by = {(r["signal"], r["step"], r["mode"]): r["recovered"] for r in rows}
    assert by[("SIGKILL", "temporary-created", "exchange")] == "previous"
    assert by[("SIGKILL", "exchanged", "exchange")] == "new"
    assert by[("SIGKILL", "previous-moved", "rename")] == "previous"  # --out was missing: restored
    assert by[("SIGTERM", "old-created", "exchange")] == "new"  # held back until the swap was done


def test_a_file_with_a_recorded_name_but_other_content_is_not_icaros(tmp_path):
    out = tmp_path / "out"
    _write(out, PREVIOUS)
    (out / "a.txt").write_text("my own edits\n")
    with pytest.raises(OutputError, match="a.txt.*content is not the one icaro recorded"):
        _write(out, NEW)
    assert (out / "a.txt").read_text() == "my own edits\n"
    # A marker of old (a list of names, no hashes) proves nothing either.
    (out / "a.txt").write_text("previous a\n")
    marker = json.loads((out / _output.MARKER).read_text())
    marker["files"] = sorted(marker["files"])
    (out / _output.MARKER).write_text(json.dumps(marker))
    with pytest.raises(OutputError, match="hashes"):
        _write(out, NEW)


def test_a_fifo_or_a_symlink_inside_an_icaro_folder_is_not_icaros(tmp_path):
    out = tmp_path / "out"
    _write(out, PREVIOUS)
    os.mkfifo(out / "pipe")
    with pytest.raises(OutputError, match="pipe"):
        _write(out, NEW)
    (out / "pipe").unlink()
    (out / "a.txt").unlink()
    (out / "a.txt").symlink_to(tmp_path / "elsewhere")
    with pytest.raises(OutputError, match="a.txt"):
        _write(out, NEW)


def _without_override(code: str, cwd: Path) -> subprocess.CompletedProcess:
    """Run ``code`` in Python without the capabilities that let root read and write anything."""
    if os.geteuid() != 0:
        argv = [sys.executable, "-c", code]
    elif shutil.which("setpriv"):
        caps = "-dac_override,-dac_read_search,-fowner"
        argv = ["setpriv", f"--inh-caps={caps}", f"--bounding-set={caps}", sys.executable, "-c", code]
    else:
        pytest.skip("running as root without setpriv: permissions cannot be tested")
    return subprocess.run(argv, capture_output=True, text=True, cwd=cwd, timeout=60)


def test_an_unreadable_sub_folder_is_not_replaced(tmp_path):
    out = tmp_path / "out"
    _write(out, PREVIOUS)
    (out / "figures" / "mine.txt").write_text("a user's file\n")
    os.chmod(out / "figures", 0o000)
    try:
        proc = _without_override(
            "from icaro import _output\n"
            "with _output.output_directory('out', command='test') as t: (t / 'a.txt').write_text('x')\n", tmp_path)
        assert proc.returncode != 0 and "cannot be read" in proc.stderr, proc.stderr
    finally:
        os.chmod(out / "figures", 0o755)
    assert (out / "figures" / "mine.txt").read_text() == "a user's file\n"
    assert _leftovers(tmp_path) == []


def test_a_read_only_previous_folder_is_removed_without_leftovers(tmp_path):
    out = tmp_path / "out"
    _write(out, PREVIOUS)
    os.chmod(out / "figures", 0o555)
    proc = _without_override(
        "from icaro import _output\n"
        "with _output.output_directory('out', command='test') as t: (t / 'a.txt').write_text('x')\n", tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert (out / "a.txt").read_text() == "x" and _leftovers(tmp_path) == []


def test_removing_a_temporary_never_changes_the_permissions_of_the_users_folder(tmp_path):
    parent = tmp_path / "p"
    (parent / ".out.tmp-1" / "figures").mkdir(parents=True)
    (parent / ".out.tmp-1" / "figures" / "b.txt").write_text("x")
    os.chmod(parent, 0o555)  # the user's folder, read-only meanwhile: the temporary cannot go
    try:
        proc = _without_override("from pathlib import Path\nfrom icaro._output.removal import remove_tree\n"
                                 "print(remove_tree(Path('p/.out.tmp-1')))\n", tmp_path)
        mode = os.stat(parent).st_mode & 0o777
    finally:
        os.chmod(parent, 0o755)
    assert proc.returncode == 0 and proc.stdout.strip() == "False", proc.stderr
    assert mode == 0o555


def test_a_removal_killed_midway_leaves_a_folder_still_signed(tmp_path, monkeypatch):
    tmp = tmp_path / ".out.tmp-1"
    (tmp / "figures").mkdir(parents=True)
    for k in range(20):
        (tmp / f"{k}.csv").write_text("1\n")
        (tmp / "figures" / f"{k}.txt").write_text("1\n")
    _output.write_marker(tmp, "test")
    _output.write_marker(tmp / "figures", "test")
    removed = []
    unlink = os.unlink

    def recorded(p, *a, **kw):  # the path of what goes, also when named relative to a folder's descriptor
        base = os.readlink(f"/proc/self/fd/{kw['dir_fd']}") if kw.get("dir_fd") is not None else ""
        removed.append(os.path.relpath(os.path.join(base, os.fspath(p)), os.path.realpath(tmp)))
        unlink(p, *a, **kw)

    monkeypatch.setattr(os, "unlink", recorded)
    assert _output.removal.remove_tree(tmp) and not tmp.exists()
    in_figures = [r for r in removed if r.startswith("figures/")]
    assert removed[-1] == _output.MARKER and in_figures[-1] == f"figures/{_output.MARKER}", removed
    assert len(removed) == 42


def test_a_folder_swapped_for_a_link_during_a_removal_is_not_gone_through(tmp_path, monkeypatch):
    """Another program puts a link to the user's folder in the place of a sub-folder of a temporary
    while it is being removed (after it was seen to be a folder): the user's files stay."""
    users = tmp_path / "users"
    users.mkdir()
    (users / "thesis.tex").write_text("mine")
    tmp = tmp_path / ".out.tmp-1"
    (tmp / "sub").mkdir(parents=True)
    (tmp / "sub" / "a.csv").write_text("1\n")
    real_open, real_listdir = os.open, os.listdir
    swapped = []

    def swap_once(name):
        if not swapped and os.path.basename(os.fspath(name)) == "sub":
            swapped.append(True)
            shutil.rmtree(tmp / "sub")
            (tmp / "sub").symlink_to(users)

    def spy_open(name, *a, **kw):
        swap_once(name)
        return real_open(name, *a, **kw)

    def spy_listdir(name="."):
        if not isinstance(name, int):
            swap_once(name)
        return real_listdir(name)

    monkeypatch.setattr(os, "open", spy_open)
    monkeypatch.setattr(os, "listdir", spy_listdir)
    _output.removal.remove_tree(tmp)
    monkeypatch.undo()
    assert swapped and (users / "thesis.tex").read_text() == "mine"
    assert not tmp.exists()  # the link went, not what it points at


@pytest.mark.parametrize("failure", [OSError(28, "No space left on device"), KeyboardInterrupt()])
def test_a_failed_file_write_leaves_no_temporary_and_no_folder_it_made(tmp_path, monkeypatch, failure):
    def fail(*_args):
        raise failure

    monkeypatch.setattr(_output.files, "make_ordinary", fail)
    with pytest.raises(OutputError if isinstance(failure, OSError) else KeyboardInterrupt):
        _output.write_output_file(tmp_path / "new" / "sub" / "f.json", '{"written_by": "t"}\n',
                                  signature='"written_by": "t"', flag="--json")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("before", [None, '{"written_by": "t", "old": 1}\n'])
def test_a_file_that_appears_during_a_file_write_is_kept(tmp_path, monkeypatch, before):
    """The check passed (no file, or icaro's own); a user's file put there before the move survives it."""
    target = tmp_path / "f.json"
    if before is not None:
        target.write_text(before)
    real = _output.files.make_ordinary

    def user_writes_meanwhile(*args):
        real(*args)
        if target.exists():
            target.unlink()
        target.write_text("the user's own file\n")

    monkeypatch.setattr(_output.files, "make_ordinary", user_writes_meanwhile)
    with pytest.raises(OutputError, match="appeared there during the run; it is kept"):
        _output.write_output_file(target, '{"written_by": "t"}\n', signature='"written_by": "t"', flag="--json")
    assert target.read_text() == "the user's own file\n"
    assert [p.name for p in tmp_path.iterdir()] == ["f.json"]  # no temporary left


@pytest.mark.parametrize("before", [None, '{"written_by": "t", "old": 1}\n'])
@pytest.mark.parametrize("system", ["linux", "no hard links, no renameat2"])
def test_a_file_write_puts_the_new_text_in_place(tmp_path, monkeypatch, before, system):
    if system != "linux":
        def no_link(*_args, **_kwargs):
            raise OSError(errno.EPERM, "Operation not permitted")

        monkeypatch.setattr(os, "link", no_link)
        monkeypatch.setattr(_output.renames, "_renameat2", lambda a, b, flags: False)  # no exchange either
    target = tmp_path / "f.json"
    if before is not None:
        target.write_text(before)
    _output.write_output_file(target, '{"written_by": "t", "new": 2}\n', signature='"written_by": "t"', flag="--json")
    assert target.read_text() == '{"written_by": "t", "new": 2}\n'
    assert [p.name for p in tmp_path.iterdir()] == ["f.json"]


@pytest.mark.parametrize("system", ["linux", "no renameat2"])
def test_rename_no_replace_refuses_even_an_empty_folder(tmp_path, monkeypatch, system):
    if system != "linux":
        monkeypatch.setattr(_output.renames, "_renameat2", lambda a, b, flags: False)
    src, dst = tmp_path / "src", tmp_path / "dst"
    src.mkdir()
    (src / "a.txt").write_text("a")
    dst.mkdir()
    with pytest.raises(FileExistsError):
        _output.rename_no_replace(src, dst)
    assert (src / "a.txt").exists() and dst.is_dir() and not any(dst.iterdir())
    dst.rmdir()
    _output.rename_no_replace(src, dst)
    assert (dst / "a.txt").read_text() == "a" and not src.exists()


@pytest.mark.parametrize("system", ["linux", "no renameat2"])
def test_rename_no_replace_refuses_a_file_there(tmp_path, monkeypatch, system):
    """A file onto a file: a plain rename would replace it; without renameat2, a hard link refuses it."""
    if system != "linux":
        monkeypatch.setattr(_output.renames, "_renameat2", lambda a, b, flags: False)
    src, dst = tmp_path / "src", tmp_path / "dst"
    src.write_text("new")
    dst.write_text("the user's")
    with pytest.raises(FileExistsError):
        _output.rename_no_replace(src, dst)
    assert src.read_text() == "new" and dst.read_text() == "the user's"
    dst.unlink()
    _output.rename_no_replace(src, dst)
    assert dst.read_text() == "new" and not src.exists()


def test_a_users_file_that_cannot_be_put_back_is_not_removed_with_the_temporary(tmp_path, monkeypatch):
    """The exchange moved a file that appeared meanwhile onto the temporary's name, and the undo fails:
    the cleanup removes only its own temporary (by inode), and the refusal says where the file is."""
    target = tmp_path / "f.json"
    real_make, real_exchange = _output.files.make_ordinary, _output.files.exchange
    calls = []

    def user_writes_meanwhile(*args):
        real_make(*args)
        target.write_text("the user's own file\n")

    def undo_fails(a, b):
        calls.append((a, b))
        if len(calls) == 2:
            raise OSError(errno.EIO, "Input/output error")
        return real_exchange(a, b)

    monkeypatch.setattr(_output.files, "make_ordinary", user_writes_meanwhile)
    monkeypatch.setattr(_output.files, "exchange", undo_fails)
    with pytest.raises(OutputError, match=r"could not be put back \(Input/output error\): it is at .*f\.json\."):
        _output.write_output_file(target, '{"written_by": "t"}\n', signature='"written_by": "t"', flag="--json")
    (moved,) = [p for p in tmp_path.iterdir() if p != target]
    assert moved.read_text() == "the user's own file\n" and target.read_text() == '{"written_by": "t"}\n'


def test_a_run_killed_while_writing_its_marker_leaves_a_temporary_the_next_run_removes(tmp_path, monkeypatch):
    out = tmp_path / "out"
    _write(out, PREVIOUS)

    def killed(*_args):
        raise SystemExit("killed")  # stands for SIGKILL: nothing after this point runs

    with monkeypatch.context() as m:
        m.setattr(_output.folder, "remove_tree", lambda path: False)  # a killed run removes nothing
        with pytest.raises(SystemExit):
            with _output.output_directory(out, command="test") as tmp:
                (tmp / "a.txt").write_text("new a\n")
                m.setattr(os, "replace", killed)
    (left,) = _leftovers(tmp_path)
    assert _output.ownership.signed_temporary(tmp_path / left) == "in progress"  # its first marker, whole
    _write(out, NEW)
    assert _leftovers(tmp_path) == [] and (out / "c.txt").read_text() == "new c\n"


def test_the_temporaries_of_an_output_folder_named_like_a_temporary_are_not_anothers(tmp_path):
    other = tmp_path / ".out.tmp-b.tmp-12345678"  # the temporary of a run writing 'out.tmp-b'
    other.mkdir()
    _output.write_marker(other, "test", state="in progress")
    (other / "half.csv").write_text("1,2\n")
    _write(tmp_path / "out", NEW)
    assert (other / "half.csv").read_text() == "1,2\n"


def test_a_second_ctrl_c_during_the_cleanup_still_leaves_no_temporary(tmp_path, monkeypatch):
    remove = _output.folder.remove_tree

    def interrupted(path):
        os.kill(os.getpid(), signal.SIGINT)  # Ctrl-C again, as the removal starts
        return remove(path)

    monkeypatch.setattr(_output.folder, "remove_tree", interrupted)
    with pytest.raises(KeyboardInterrupt):
        with _output.output_directory(tmp_path / "out", command="test") as tmp:
            (tmp / "a.txt").write_text("x")
            raise KeyboardInterrupt
    assert list(tmp_path.iterdir()) == []


def test_a_fifo_at_the_lock_or_output_path_is_refused_without_blocking(tmp_path):
    os.mkfifo(tmp_path / ".out.icaro-lock")
    with pytest.raises(OutputError, match="not a regular file"):
        _write(tmp_path / "out", NEW)
    os.mkfifo(tmp_path / "x.urdf")
    with pytest.raises(OutputError, match="not a regular file"):
        _output.check_output_file(tmp_path / "x.urdf", signature="icaro", flag="--out", suffix=".urdf")
    with pytest.raises(OutputError, match="not a regular file"):
        _output.check_output_file("/dev/null", signature="icaro", flag="--json")


def test_temporaries_of_killed_runs_are_removed_and_foreign_ones_kept(tmp_path, capsys):
    out = tmp_path / "out"
    _write(out, PREVIOUS)
    for k in range(3):  # what SIGKILL left of three runs: signed temporaries
        tmp = tmp_path / f".out.tmp-{k}"
        tmp.mkdir()
        _output.write_marker(tmp, "test", state="in progress")
        (tmp / "half.csv").write_text("1,2\n")
    (tmp_path / ".out.tmp-empty").mkdir()
    mine = tmp_path / ".out.tmp-mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("not icaro's\n")
    _write(out, NEW)
    err = capsys.readouterr().err
    assert "removed 4 temporary folder(s) left by killed runs" in err and len(err.strip().splitlines()) == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == [".out.tmp-mine", "out"]
    assert (mine / "notes.txt").read_text() == "not icaro's\n"


if __name__ == "__main__":  # the table of signals x swap steps
    print(_table(all_rows()))


def test_remove_output_takes_only_what_icaro_wrote(tmp_path):
    """make clean (tools/clean.py): an output folder icaro owns whole goes; one holding a file of the
    user's stays whole; a file goes only with its writer's signature."""
    owned, mixed = tmp_path / "owned", tmp_path / "mixed"
    for folder in (owned, mixed):
        with _output.output_directory(folder, command="test") as tmp:
            (tmp / "summary.json").write_text("{}", encoding="utf-8")
    (mixed / "my_notes.txt").write_text("mine", encoding="utf-8")
    assert _output.remove_output(owned) is None and not owned.exists()
    why = _output.remove_output(mixed)
    assert why is not None and "my_notes.txt" in why
    assert (mixed / "my_notes.txt").read_text(encoding="utf-8") == "mine" and (mixed / "summary.json").exists()
    signed, plain = tmp_path / "bench.json", tmp_path / "other.json"
    signed.write_text('{"written_by": "icaro bench"}\n', encoding="utf-8")
    plain.write_text('{"mine": 1}\n', encoding="utf-8")
    assert _output.remove_output(signed, signature='"written_by": "icaro bench"') is None and not signed.exists()
    assert _output.remove_output(plain, signature='"written_by": "icaro bench"') is not None and plain.exists()
    assert _output.remove_output(plain) is not None and plain.exists()
    assert _output.remove_output(tmp_path / "absent") is None
    (tmp_path / "empty").mkdir()  # no marker: not known as icaro's, so kept
    assert "without icaro's" in _output.remove_output(tmp_path / "empty") and (tmp_path / "empty").is_dir()
    os.mkfifo(tmp_path / "fifo.json")  # never opened for reading in a way that blocks
    assert "not a regular file" in _output.remove_output(tmp_path / "fifo.json", signature="x")


def test_remove_output_keeps_a_folder_a_file_was_put_in_during_its_check(tmp_path, monkeypatch):
    """make clean: the folder is moved aside and checked again before it goes; a user's file that
    came in after the first check keeps it, back at its name, with no temporary left."""
    out = tmp_path / "latest"
    with _output.output_directory(out, command="test") as tmp:
        (tmp / "summary.json").write_text("{}", encoding="utf-8")
    real = _output.removal.not_owned
    calls = []

    def user_writes_after_the_first_check(folder):
        why = real(folder)
        if not calls:
            (out / "notes.txt").write_text("mine", encoding="utf-8")
        calls.append(folder)
        return why

    monkeypatch.setattr(_output.removal, "not_owned", user_writes_after_the_first_check)
    why = _output.remove_output(out)
    assert why is not None and "notes.txt" in why and "changed while it was checked" in why
    assert (out / "notes.txt").read_text(encoding="utf-8") == "mine" and (out / "summary.json").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["latest"]


def test_remove_output_keeps_a_symbolic_link_of_the_users(tmp_path):
    """make clean: a link the user put at an output path stays, and so does what it points at, even
    an icaro file or folder (icaro writes through links and makes none: the link is the user's)."""
    sig = '"written_by": "icaro bench"'
    signed, owned = tmp_path / "elsewhere.json", tmp_path / "owned"
    signed.write_text('{"written_by": "icaro bench"}\n', encoding="utf-8")
    with _output.output_directory(owned, command="test") as tmp:
        (tmp / "summary.json").write_text("{}", encoding="utf-8")
    for link, to in ((tmp_path / "bench.json", signed), (tmp_path / "latest", owned)):
        link.symlink_to(to)
        why = _output.remove_output(link, signature=sig)
        assert why is not None and "symbolic link" in why
        assert link.is_symlink() and to.exists()
    assert (owned / "summary.json").exists()


def test_make_clean_removes_icaros_outputs_and_names_what_it_keeps(tmp_path, monkeypatch, capsys):
    """tools/clean.py: icaro's folders and signed files go, per-robot folders included, in groups too
    (robots/cad/<robot>, simulate/no-limits/<robot>; each group once empty); a user's file, a folder
    holding one, and a link to a group stay, named one line each."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("_clean", Path(__file__).resolve().parents[1] / "tools" / "clean.py")
    clean = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(clean)
    reports = tmp_path / "reports"
    monkeypatch.setattr(clean, "ROOT", tmp_path)
    monkeypatch.setattr(clean, "REPORTS", reports)
    elsewhere = tmp_path / "elsewhere"
    for folder in (reports / "latest", reports / "control", reports / "robots" / "four_bar",
                   reports / "robots" / "cad" / "biped", reports / "simulate" / "no-limits" / "leg",
                   reports / "workspace" / "delta", elsewhere / "ur5"):
        with _output.output_directory(folder, command="test") as tmp:
            (tmp / "summary.json").write_text("{}", encoding="utf-8")
    (reports / "control" / "mine.txt").write_text("mine", encoding="utf-8")
    (reports / "bench.json").write_text('{"written_by": "icaro bench"}\n', encoding="utf-8")
    (reports / "robot_facts.json").write_text('{"mine": 1}\n', encoding="utf-8")
    (reports / "workspace-bench.json").write_text('{"written_by": "icaro workspace bench"}\n', encoding="utf-8")
    (reports / "robots" / "formats").mkdir()
    (reports / "robots" / "formats" / "notes.txt").write_text("mine", encoding="utf-8")  # a group holding a user's file
    (reports / "identify-robots").symlink_to(elsewhere)
    assert clean.main() == 0
    lines = capsys.readouterr().out.splitlines()
    assert sorted(p.name for p in reports.iterdir()) == ["control", "identify-robots", "robot_facts.json", "robots"]
    assert sorted(p.name for p in (reports / "robots").iterdir()) == ["formats"]  # cad/biped gone, then cad
    assert (reports / "control" / "mine.txt").exists() and (elsewhere / "ur5" / "summary.json").exists()
    assert (reports / "robots" / "formats" / "notes.txt").exists()
    assert len(lines) == 4 and all(line.startswith("make clean: kept reports/") for line in lines), lines
    assert any("mine.txt" in line for line in lines) and any("symbolic link" in line for line in lines)
