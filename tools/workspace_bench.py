"""icaro workspace's speed and scale, measured, printed and written as JSON (``make workspace-bench``):
the command line of :func:`icaro.workspace.bench.run` (its module docstring lists the figures).

    python tools/workspace_bench.py [--json FILE] [--rate-samples N] [--speedup-samples N]
                                    [--overhead-tasks N] [--million N]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from icaro.workspace import bench


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python tools/workspace_bench.py", description=bench.__doc__.splitlines()[0])
    parser.add_argument("--json", type=Path, default=None, help="write the figures here")
    parser.add_argument("--rate-samples", type=int, default=2000)
    parser.add_argument("--speedup-samples", type=int, default=20000)
    parser.add_argument("--overhead-tasks", type=int, default=2000)
    parser.add_argument("--million", type=int, default=10**6, help="samples of the scale run (0: skip it)")
    args = parser.parse_args(argv)
    return bench.run(bench.WorkspaceBenchOptions(**vars(args)))


if __name__ == "__main__":
    sys.exit(main())
