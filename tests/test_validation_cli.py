"""``icaro validate`` and ``icaro cases``: exit codes, outputs (CSV, summary.json, reports), the gate
failing on a perturbed parameter set, atomic outputs."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from importlib import resources
from pathlib import Path

import pandas as pd
import pytest

from icaro._output import MARKER
from icaro.cli import main
from icaro.validation.results import CSV_COLUMNS

ICARO = Path(sys.executable).with_name("icaro")
REFERENCE = resources.files("icaro") / "data" / "icaro.toml"


def expected_columns():
    cols = ["t"]
    for name in ("qa", "qda", "qdda", "tau_paper", "tau_multibody", "tau_M", "tau_V", "tau_G", "err"):
        cols += [f"{name}_{i}" for i in (1, 2, 3)]
    return cols


def perturbed_params(tmp_path: Path) -> Path:
    """The reference parameter file with link 2's mass 5 % off."""
    text = REFERENCE.read_text()
    new, n = re.subn(r"(\[bodies\.link2\]\s*\nmass = )11\.12", r"\g<1>11.676", text)
    assert n == 1
    p = tmp_path / "link2_plus_5pct.toml"
    p.write_text(new)
    return p


def run_cli(args, capsys):
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture(scope="module")
def small_run(tmp_path_factory):
    """One real run of two cases, few samples, with the reports."""
    out = tmp_path_factory.mktemp("run") / "out"
    proc = subprocess.run([str(ICARO), "validate", "fast_circle", "line", "--samples", "100", "--out", str(out)],
                          capture_output=True, text=True, timeout=300)
    return proc, out


def test_validate_passes_and_writes_everything(small_run):
    proc, out = small_run
    assert proc.returncode == 0, proc.stderr
    # Progress on stderr, one line per case; the summary table on stdout.
    assert sum(1 for line in proc.stderr.splitlines() if line.startswith("[")) == 2
    assert "fast_circle" in proc.stdout and "PASSED" in proc.stdout
    for name in ("summary.json", "report.html", "report.pdf", "fast_circle.csv", "line.csv",
                 "fast_circle_eq51.csv", "figures/line_error.png", "figures/line_robot.png",
                 "figures/line_motion.png", "figures/line_engines.png"):
        assert (out / name).is_file(), name
    assert (out / "report.pdf").read_bytes()[:5] == b"%PDF-"
    html = (out / "report.html").read_text()
    assert "Plotly.newPlot" in html and html.count("class='robot-view'") == 2  # one 3D view a case
    # self-contained: no tag outside the inline scripts loads anything (plotly.js itself is inline;
    # tests/test_reports_browser.py checks in a browser that nothing is fetched)
    markup = re.sub(r"<script[^>]*>.*?</script>", "", html, flags=re.S)
    assert not re.search(r"""(src|href)=['"]?(https?:|//)""", markup)
    assert "<script src" not in html
    assert "the paper's finding" in html and "gravity prevails" not in html  # only the two cases run
    # No temporary folder left beside the output.
    assert [p.name for p in out.parent.iterdir()] == ["out"]


def test_csv_columns(small_run):
    _, out = small_run
    assert list(CSV_COLUMNS) == expected_columns()
    df = pd.read_csv(out / "line.csv")
    assert list(df.columns) == expected_columns()
    assert len(df) == 100 and df.notna().all().all()
    # err_i is eq. 48 of the two force columns.
    for i in (1, 2, 3):
        ref, mod = df[f"tau_multibody_{i}"], df[f"tau_paper_{i}"]
        # (The CSV holds 10 significant digits.)
        assert ((ref - mod).abs() / ref.abs().max() - df[f"err_{i}"]).abs().max() < 1e-8
        parts = df[f"tau_M_{i}"] + df[f"tau_V_{i}"] + df[f"tau_G_{i}"]
        assert (parts - df[f"tau_paper_{i}"]).abs().max() < 1e-8 * df[f"tau_paper_{i}"].abs().max()


def test_summary_json(small_run):
    _, out = small_run
    s = json.loads((out / "summary.json").read_text())
    assert s["passed"] is True and s["gate"] == 0.01
    assert set(s["cases"]) == {"fast_circle", "line"}
    for name, c in s["cases"].items():
        for key in ("max_error", "mean_error", "passed", "gated", "eq51_max_error", "shares",
                    "motor_limits", "timing_s", "paper_finding", "our_finding"):
            assert key in c, (name, key)
        assert len(c["max_error"]) == 3 and len(c["mean_error"]) == 3
        assert all(0 <= e < 0.01 for e in c["max_error"])
        assert c["passed"] is True and c["gated"] is True
        assert set(c["shares"]) == {"inertia", "coriolis", "gravity"}


def test_gate_fails_on_a_model_perturbed_for_one_model_only(tmp_path):
    bad = perturbed_params(tmp_path)
    out = tmp_path / "gate"
    proc = subprocess.run([str(ICARO), "validate", "line", "--samples", "100", "--no-reports",
                           "--multibody-params", str(bad), "--out", str(out)],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 1, proc.stderr
    s = json.loads((out / "summary.json").read_text())
    assert s["passed"] is False and s["cases"]["line"]["passed"] is False
    assert max(s["cases"]["line"]["max_error"]) > 0.01
    assert "FAILED" in proc.stdout
    # The same file for both models: they agree again.
    code = main(["validate", "line", "--samples", "100", "--no-reports", "--params", str(bad),
                 "--out", str(tmp_path / "both")])
    assert code == 0


def test_cases_command(capsys):
    code, out, err = run_cli(["cases"], capsys)
    assert code == 0 and err == ""
    lines = out.strip().splitlines()
    names = [line.split()[0] for line in lines]
    assert names[:5] == ["harmonic", "line", "circle", "fast_circle", "paper_fidelity"]


def _one_line_error(code, err):
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("icaro: error:")
    assert "Traceback" not in err


def test_exit_2_unknown_case(tmp_path, capsys):
    code, _, err = run_cli(["validate", "no_such_case", "--out", str(tmp_path / "o")], capsys)
    _one_line_error(code, err)
    assert "no_such_case" in err
    assert not (tmp_path / "o").exists()


def test_exit_2_invalid_case_file(tmp_path, capsys):
    cases = tmp_path / "cases"
    cases.mkdir()
    (cases / "broken.toml").write_text('title = "x"\n[motion]\nkind = "line"\n')
    code, _, err = run_cli(["validate", "--cases-dir", str(cases), "--out", str(tmp_path / "o")], capsys)
    _one_line_error(code, err)
    assert "broken.toml" in err


def test_exit_2_invalid_params(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text(REFERENCE.read_text().replace("mass = 11.12", "mass = -11.12"))
    code, _, err = run_cli(["validate", "line", "--params", str(bad), "--out", str(tmp_path / "o")], capsys)
    _one_line_error(code, err)
    assert "bodies.link2.mass" in err
    code, _, err = run_cli(["validate", "line", "--multibody-params", str(tmp_path / "absent.toml"),
                            "--out", str(tmp_path / "o")], capsys)
    _one_line_error(code, err)
    # argparse's own one-line error, exit 2 (main returns it rather than raising SystemExit)
    assert main(["validate", "line", "--gate", "five"]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1


def test_exit_2_console_script_one_line(tmp_path):
    proc = subprocess.run([str(ICARO), "validate", "nope", "--out", str(tmp_path / "o")],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2
    assert len(proc.stderr.strip().splitlines()) == 1 and "Traceback" not in proc.stderr


def test_outputs_are_atomic(tmp_path, capsys, monkeypatch):
    """A refused motion fails before any model runs; a run that fails half-way keeps the existing
    report and leaves no temporary behind."""
    cases = tmp_path / "cases"
    cases.mkdir()
    good = (Path(__file__).parents[1] / "validation" / "line.toml").read_text()
    (cases / "a_good.toml").write_text(good)
    (cases / "b_out_of_cube.toml").write_text(good.replace("distance = 0.5", "distance = 0.9"))
    out = tmp_path / "out"
    out.mkdir()  # a previous report, as icaro marks it
    (out / "summary.json").write_text('{"previous": true}')
    (out / MARKER).write_text(json.dumps({"written_by": "icaro", "files": ["summary.json"]}))
    code, _, err = run_cli(["validate", "--cases-dir", str(cases), "--samples", "100", "--no-reports",
                            "--out", str(out)], capsys)
    # Every motion is generated before any case runs: no progress line, one error line.
    assert code == 2 and not err.startswith("[1/2]")
    _one_line_error(code, err.splitlines()[-1])
    assert "workspace cube" in err and "sample" in err
    assert sorted(p.name for p in out.iterdir()) == [MARKER, "summary.json"]
    assert json.loads((out / "summary.json").read_text()) == {"previous": True}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cases", "out"]  # no temporary left
    # A failure half-way, after the first case has written its CSVs into the temporary folder.
    (cases / "b_out_of_cube.toml").write_text(good)
    from icaro.errors import ClosureError
    from icaro.validation import run as run_mod
    real_run_case = run_mod.run_case

    def second_case_fails(case, *args, **kwargs):
        if case.name == "b_out_of_cube":
            raise ClosureError("sample 3: Newton did not close the loops (injected)")
        return real_run_case(case, *args, **kwargs)

    monkeypatch.setattr(run_mod, "run_case", second_case_fails)
    code, _, err = run_cli(["validate", "--cases-dir", str(cases), "--samples", "100", "--no-reports",
                            "--out", str(out)], capsys)
    assert code == 2 and err.splitlines()[0].startswith("[1/2] a_good")
    _one_line_error(code, err.splitlines()[-1])
    assert json.loads((out / "summary.json").read_text()) == {"previous": True}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cases", "out"]
    monkeypatch.setattr(run_mod, "run_case", real_run_case)
    (cases / "b_out_of_cube.toml").unlink()
    # A run that succeeds replaces the folder as a whole.
    code, _, _ = run_cli(["validate", "a_good", "--cases-dir", str(cases), "--samples", "100", "--no-reports",
                          "--out", str(out)], capsys)
    assert code == 0
    assert "a_good" in json.loads((out / "summary.json").read_text())["cases"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cases", "out"]
