"""The documents' measured figures, rendered from the files the commands write (``make readme``).

Every block of README.md, docs/*.md and robots/README.md (:data:`DOCUMENTS`) between
``<!-- icaro:NAME from FILE -->`` and ``<!-- /icaro:NAME -->`` is the rendering of :data:`BLOCKS`
[NAME] on FILE, a summary the commands write (``make validate`` -> reports/latest/summary.json,
``make identify``, ``make identify-mc``, ``make identify-robots``, ``make control``, ``make bench``,
``make robots``; a folder stands for the ``summary.json`` of each of its sub-folders), so a figure
the documents quote, in a table or in a sentence, is the latest run's, never typed by hand. The
tables are the studies' own builders (``icaro.<study>.tables``, the ones their reports and terminal
output use, written here as Markdown by :func:`markdown`), the sentences their ``prose`` modules
(computed from the numbers: their wording follows them; the benchmark's, :mod:`icaro.bench`);
this file keeps the plumbing (finding the blocks, the committed copies, the comparison within the
noise, writing) and the mapping of the blocks to them.
A paragraph is wrapped to :data:`WIDTH`, and a block opened inside a list item keeps its
indentation::

    python tools/readme.py            # rewrite the blocks whose file exists; say which are missing
    python tools/readme.py --check    # exit 1 when a block differs from its file beyond the noise

A block is rendered from its command's latest run when that is newer than the committed copy of the
summary in docs/figures/ (:func:`snapshot`), and the copy is then updated with it; otherwise from the
copy. The copies are committed with the documents, so the tests check every block wherever they run.

:func:`compare` is the noise rule ``tests/test_readme_figures.py`` applies too: the same numbers in
the same order, each within the room of its block's noise class (:data:`NOISE`: round-off figures
within a factor 3, timings within a factor 2, the rest to their printed digits). A time is always
rendered with the machine and the load it was measured on (the summaries' ``machine``,
:mod:`icaro._machine`).
"""

from __future__ import annotations

import argparse
import json
import math
import re
import sys
from pathlib import Path
from typing import Any, Callable

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:  # the renderers import icaro from this checkout
    sys.path.insert(0, str(ROOT))
from icaro import bench  # noqa: E402
from icaro._prose import measured_on  # noqa: E402
from icaro.check import prose as check_prose, tables as check  # noqa: E402
from icaro.control import prose as control_prose, tables as control  # noqa: E402
from icaro.identification import prose as identification_prose, tables as identification  # noqa: E402
from icaro.validation import prose as validation_prose, tables as validation  # noqa: E402
from icaro.workspace.atlas import atlas_speed, atlas_table, icaro_findings  # noqa: E402
from icaro.check import cad_table  # noqa: E402
from icaro.simulate import measured as simulate_measured  # noqa: E402

DOCUMENTS = ("README.md", *sorted(f"docs/{p.name}" for p in (ROOT / "docs").glob("*.md")), "robots/README.md")
"""The documents whose blocks are rendered (paths from the repository's root): the README, every page
of the documentation site's folder (a page added there is covered without an edit here) and the test
robots' README."""
BLOCK = re.compile(r"(<!-- icaro:(?P<name>[\w-]+) from (?P<file>\S+) -->\n)(?P<body>.*?)(<!-- /icaro:(?P=name) -->)", re.S)


# -- Markdown --------------------------------------------------------------------------------------


def markdown(header: list[str], rows: list[list[str]]) -> str:
    """A table of a study's builder (``(header, rows)``, plain text cells) as Markdown rows, with no
    newline after the last: a cell's pipes escaped, an empty cell one space wide."""
    def row(cells: list[str]) -> str:
        return "|" + "|".join(" " + c.replace("|", "\\|") + " " if c else " " for c in cells) + "|"

    return "\n".join([row(header), "|---" * len(header) + "|", *(row(r) for r in rows)])


def _md(text: str) -> str:
    """A sentence of a summary (the code's ASCII notation: tau_V, eps, qdd) in the documents' one
    notation (the reports' :func:`icaro._document.typeset`: τ<sub>V</sub>, ε, q̈)."""
    from icaro._document import typeset

    return typeset(text)


# -- the blocks' mapping -------------------------------------------------------------------------


class Md:
    """A study's table builder (``summary -> (header, rows)``) rendered as a Markdown table; the
    cells of the columns ``typeset`` put in the documents' notation (:func:`_md`)."""

    def __init__(self, build: Callable[..., tuple[list[str], list[list[str]]]], *, typeset: tuple[int, ...] = (),
                 **options: Any) -> None:
        self.build, self.typeset, self.options = build, typeset, options

    def __call__(self, s: dict[str, Any]) -> str:
        head, rows = self.build(s, **self.options)
        return markdown(head, [[_md(c) if k in self.typeset else c for k, c in enumerate(r)] for r in rows])


def parts(*ps: Callable[[dict[str, Any]], str]) -> Callable[[dict[str, Any]], str]:
    """A block's renderer from its parts (each ``summary -> Markdown``: a table of :class:`Md`, a
    sentence of a study's ``prose`` module), one blank line between two (an empty part left out)."""
    def render(s: dict[str, Any]) -> str:
        return "\n\n".join(t for t in (p(s).rstrip("\n") for p in ps) if t) + "\n"

    return render


BLOCKS: dict[str, tuple[Callable[[dict[str, Any]], str], str]] = {
    # name: (renderer, noise class of its figures, :data:`NOISE`)
    "validation-table": (parts(Md(validation.cases_compact), validation_prose.gate), "roundoff-below-1e-9"),
    "engine-agreement": (parts(validation_prose.engine_agreement), "roundoff"),
    "forward-table": (parts(Md(validation.forward_compact)), "roundoff-below-1e-3"),
    "identify-table": (parts(Md(identification.parameters_compact), identification_prose.conditioning), "printed"),
    "identify-crosscheck": (parts(Md(identification.cross_check_worst)), "printed"),
    "control-table": (parts(Md(control.rms_compact)), "printed"),
    "control-claims": (parts(Md(control.claims_compact, typeset=(0, 2))), "printed"),
    "bench-table": (parts(bench.table), "timing"),
    "engines-forward": (parts(validation_prose.engines_forward), "roundoff-below-1e-9"),
    "engines-native": (parts(validation_prose.engines_native), "printed"),
    "bench-agreement": (parts(bench.agreement), "roundoff"),
    "bench-machine": (parts(bench.machine), "timing"),
    "codegen-table": (parts(bench.codegen), "timing"),
    "identify-rank": (parts(identification_prose.rank), "roundoff-below-1e-9"),
    "identify-engine-check": (parts(identification_prose.engine_check), "roundoff-below-1e-9"),
    "identify-timing": (parts(identification_prose.timing), "timing"),
    "identify-bound": (parts(identification_prose.crosses_bound), "printed"),
    "identify-estimators": (parts(Md(identification.estimators_compact), identification_prose.estimators_note),
                            "roundoff-below-1e-6"),
    "identify-solvers": (parts(identification_prose.solvers), "timing"),
    "identify-repair": (parts(identification_prose.repair), "roundoff-below-1e-6"),
    "identify-standard": (parts(identification_prose.standard), "printed"),
    "identify-holdout": (parts(Md(identification.validation_compact), identification_prose.validation_note), "printed"),
    "identify-mc-timing": (parts(identification_prose.monte_carlo_timing), "timing"),
    "identify-mc": (parts(Md(identification.monte_carlo_compact), identification_prose.monte_carlo_note), "printed"),
    "control-plant": (parts(control_prose.plant), "roundoff-below-1e-9"),
    "control-gains": (parts(control_prose.gains), "printed"),
    "control-findings": (parts(control_prose.findings), "printed"),
    "control-cost": (parts(control_prose.cost), "timing"),
    "robot-structure": (parts(check_prose.leg_structure), "roundoff-below-1e-9"),
    "robots-check": (parts(Md(check.robots)), "roundoff-below-1e-9"),
    "engines-native-table": (parts(Md(validation.native_compact), validation_prose.engine_agreement),
                             "roundoff-below-1e-9"),
    "forward-table-all": (parts(Md(validation.forward_compact, ungated=True)), "roundoff-below-1e-3"),
    "forward-exact": (parts(validation_prose.forward_exact), "roundoff-below-1e-3"),
    "control-step": (parts(control_prose.step), "roundoff-below-1e-9"),
    "identify-residual": (parts(identification_prose.residual), "printed"),
    "validation-findings": (parts(Md(validation.findings, typeset=(1, 2))), "roundoff-below-1e-9"),
    "validation-reading": (parts(validation_prose.reading), "roundoff-below-1e-9"),
    "robots-facts": (parts(Md(check.robot_facts), check_prose.facts_note), "roundoff-below-1e-9"),
    "robots-delta": (parts(check_prose.delta), "roundoff-below-1e-9"),
    "identify-robots": (parts(Md(identification.robots), identification_prose.robots_note), "roundoff-below-1e-9"),
    "control-gains-default": (parts(control_prose.gains_default), "printed"),
    "workspace-atlas": (atlas_table, "roundoff-below-1e-9"),
    "workspace-atlas-speed": (lambda s: atlas_speed(s, measured_on), "timing"),
    "workspace-icaro": (icaro_findings, "printed"),
    "cad-robots": (cad_table.table, "roundoff-below-1e-3"),
    "cad-robots-speed": (lambda s: cad_table.speed(s, measured_on), "timing"),
    "simulate-table": (simulate_measured.table, "roundoff-below-1e-9"),
    "simulate-closure": (simulate_measured.closure, "roundoff-below-1e-9"),
    "simulate-stopped": (simulate_measured.stopped, "roundoff-below-1e-9"),
}
"""Block name -> its renderer (:func:`parts`: the studies' table builders, ``icaro.<study>.tables``,
and sentences, ``icaro.<study>.prose``; the benchmark's, :mod:`icaro.bench`) and the noise
class of its figures."""

NOISE = {"printed": 0.0, "roundoff": math.inf, "roundoff-below-1e-9": 1e-9, "roundoff-below-1e-6": 1e-6,
         "roundoff-below-1e-3": 1e-3,
         "timing": math.inf}
"""Threshold per noise class, below which a figure sits at round-off. A figure of a deterministic
run is held to its printed digits: within one unit of the README's last digit (6.75 against a
run's 6.70 disagrees). A figure below the threshold (eq. 48 near 1e-14 %, a deviation of 1e-8 µm)
moves with the platform and the library versions: it is held within a factor
:data:`ROUNDOFF_FACTOR`. Timings ("timing") within a factor :data:`TIMING_FACTOR` (a shared
machine: some tens of per cent from run to run)."""

ROUNDOFF_FACTOR = 3.0
TIMING_FACTOR = 2.0

_NUMBER = re.compile(r"(?<![\w.])[-−+]?(\d+)(?:\.(\d+))?(?:e([-+]?\d+))?")


def numbers(text: str) -> list[float]:
    """The numbers of a text, in order (a leading − or - kept)."""
    return [v for v, _ in _tokens(text)]


def _tokens(text: str) -> list[tuple[float, float]]:
    """(value, unit of its last printed digit) of every number of a text."""
    out = []
    for m in _NUMBER.finditer(text):
        frac, exp = m.group(2) or "", int(m.group(3) or 0)
        out.append((float(m.group(0).replace("−", "-")), 10.0 ** (exp - len(frac))))
    return out


def compare(readme_body: str, rendered: str, noise: str) -> list[str]:
    """The disagreements of a README block with its rendering from the run, beyond the noise."""
    a, b = _tokens(readme_body), _tokens(rendered)
    if len(a) != len(b):
        return [f"{len(a)} numbers in the README, {len(b)} in the run's rendering"]
    threshold = NOISE[noise]
    factor = TIMING_FACTOR if noise == "timing" else ROUNDOFF_FACTOR
    out = []
    for k, ((x, unit), (y, _)) in enumerate(zip(a, b)):
        if min(abs(x), abs(y)) < threshold and x * y > 0:
            bad = abs(math.log(x / y)) > math.log(factor)
        else:
            bad = abs(x - y) > unit * 1.0001
        if bad:
            out.append(f"number {k + 1}: README {x:g}, run {y:g}")
    return out


def blocks(text: str) -> list[re.Match]:
    return list(BLOCK.finditer(text))


def load_source(path: Path) -> dict[str, Any] | None:
    """A block's data: the JSON file, or for a folder ``{sub-folder: its summary.json}`` (``make
    robots``' reports/robots/<robot>/summary.json); None when it does not exist."""
    if path.is_file():
        return json.loads(path.read_text(encoding="utf-8"))
    if path.is_dir():
        found = {d.name: json.loads((d / "summary.json").read_text(encoding="utf-8"))
                 for d in sorted(path.iterdir()) if (d / "summary.json").is_file()}
        return found or None
    return None



FIGURES = "docs/figures"
"""The committed copies of the summaries the blocks are rendered from (paths from the root): a block
is checked against its copy wherever the tests run, with no command run first, and the copy against
a fresh run of its command (``tests/test_readme_figures.py``)."""


def snapshot(file: str) -> str:
    """The committed copy of a block's summary: ``reports/identify/summary.json`` ->
    ``docs/figures/identify.json``, ``reports/robots`` (a folder) -> ``docs/figures/robots.json``."""
    parts = Path(file).parts
    parts = parts[1:] if parts[0] == "reports" else parts
    parts = parts[:-1] if len(parts) > 1 and parts[-1] == "summary.json" else parts
    return f"{FIGURES}/{'-'.join(parts).removesuffix('.json')}.json"


def _mtime(path: Path) -> float:
    """When a summary was written (a folder: its newest summary.json); 0 when absent."""
    if path.is_dir():
        return max((f.stat().st_mtime for f in path.glob("*/summary.json")), default=0.0)
    return path.stat().st_mtime if path.is_file() else 0.0


def source(file: str, root: Path = ROOT) -> tuple[dict[str, Any] | None, str]:
    """A block's data and where it came from: the command's latest run (``file``) when it is there
    and newer than the committed copy, else the copy (:func:`snapshot`); (None, "") when neither is."""
    run, copy = root / file, root / snapshot(file)
    if _mtime(run) and _mtime(run) > _mtime(copy):
        return load_source(run), "run"
    if copy.is_file():
        return json.loads(copy.read_text(encoding="utf-8")), "snapshot"
    return None, ""


def portable(data: Any, root: Path = ROOT) -> Any:
    """A summary with this machine's paths taken out (a committed copy names no folder of the machine
    it ran on): the repository's root dropped (paths relative to it), the interpreter's prefix
    written ``<python>``."""
    if isinstance(data, dict):
        return {k: portable(v, root) for k, v in data.items()}
    if isinstance(data, list):
        return [portable(v, root) for v in data]
    if isinstance(data, str):
        return data.replace(f"{root}/", "").replace(f"{sys.prefix}/", "<python>/")
    return data


def write_snapshot(file: str, data: dict[str, Any], root: Path = ROOT) -> bool:
    """The committed copy of ``file`` set to ``data`` (a run's summary, :func:`portable`); True when
    it changed."""
    path = root / snapshot(file)
    text = json.dumps(portable(data, root), indent=1, ensure_ascii=False) + "\n"
    if path.is_file() and path.read_text(encoding="utf-8") == text:
        return False
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")
    return True


WIDTH = 100
"""The documents' line length: a rendered paragraph is wrapped to it (tables are not)."""


def wrap(body: str, width: int = WIDTH) -> str:
    """A rendered body with its prose lines wrapped (a list item's continuation indented by two);
    table rows and blank lines as they are."""
    import textwrap

    out = []
    for line in body.split("\n"):
        if len(line) <= width or line.lstrip().startswith("|"):
            out.append(line)
            continue
        item = line.startswith("- ")
        out.append(textwrap.fill(line, width, subsequent_indent="  " if item else "", break_long_words=False,
                                 break_on_hyphens=False))
    return "\n".join(out)


def _indent(text: str, start: int) -> str:
    """The white space before a block's opening mark on its line (a block inside a list item)."""
    before = text[text.rfind("\n", 0, start) + 1:start]
    return before if not before.strip() else ""


def render(text: str, root: Path = ROOT, used: dict[str, tuple[Any, str]] | None = None) -> tuple[str, list[str]]:
    """A document's text with every block whose data exist (:func:`source`: the latest run, else its
    committed copy) re-rendered; and the blocks left as they were. A block's opening mark indented
    (inside a list item) indents its body and its closing mark alike. ``used`` collects, per file,
    the data rendered and where they came from."""
    missing = []
    sources: dict[str, Any] = {} if used is None else used  # each file read once, however many blocks render it

    def sub(m: re.Match) -> str:
        if m.group("file") not in sources:
            sources[m.group("file")] = source(m.group("file"), root)
        data = sources[m.group("file")][0]
        if data is None:
            missing.append(f"{m.group('name')}: {m.group('file')} not found")
            return m.group(0)
        pad = _indent(text, m.start())
        body = wrap(BLOCKS[m.group("name")][0](data), WIDTH - len(pad))
        if pad:
            body = "".join(pad + line if line.strip() else line for line in body.splitlines(keepends=True))
        return m.group(1) + body + pad + m.group(5)

    return BLOCK.sub(sub, text), missing


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="compare, do not write; exit 1 on a disagreement")
    args = ap.parse_args(argv)
    bad = rendered = total = 0
    used: dict[str, tuple[Any, str]] = {}
    for doc in DOCUMENTS:
        path = ROOT / doc
        text = path.read_text(encoding="utf-8")
        new, missing = render(text, used=used)
        total += len(blocks(text))
        rendered += len(blocks(text)) - len(missing)
        for m in missing:
            print(f"readme: {doc}: kept as it was ({m}; run the command that writes it)", file=sys.stderr)
        if args.check:
            for old, cur in zip(blocks(text), blocks(new)):
                for d in compare(old.group("body"), cur.group("body"), BLOCKS[old.group("name")][1]):  # noqa
                    print(f"readme: {doc}: {old.group('name')}: {d}", file=sys.stderr)
                    bad += 1
        elif new != text:
            path.write_text(new, encoding="utf-8")
    if args.check:
        return 1 if bad else 0
    for file, (data, origin) in sorted(used.items()):
        if origin == "run" and write_snapshot(file, data):
            print(f"readme: {snapshot(file)} updated from {file} (commit it with the documents)")
    print(f"readme: {rendered} of {total} blocks of {', '.join(DOCUMENTS)} rendered from the latest runs")
    return 0


if __name__ == "__main__":
    sys.exit(main())
