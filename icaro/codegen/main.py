"""``icaro codegen``: the paper's model of a parameter set written as a C99 library (and, with
``build``, compiled) into a new output folder; the folder and the parameter set checked first (bad
input: one line, exit 2)."""

from __future__ import annotations

import dataclasses
from pathlib import Path


@dataclasses.dataclass(frozen=True)
class CodegenOptions:
    """``icaro codegen``'s options, as typed on the command line (``icaro codegen --help``)."""

    out: Path
    params: Path | None = None
    prefix: str = "icaro"
    build: bool = False


def run(options: CodegenOptions) -> int:
    """Run ``icaro codegen`` with ``options``; the exit code."""
    from .._output import check_output_directory, output_directory
    from ..params import load_params

    check_output_directory(options.out)
    params = load_params(options.params)

    from .build import write_sources
    from .compiler import compile_shared
    from .emit import generate

    lib = generate(params, prefix=options.prefix)
    with output_directory(options.out, command="codegen") as tmp:
        files = write_sources(tmp, lib)
        if options.build:
            so = tmp / f"lib{lib.source_name[:-2]}.so"
            compile_shared(files[1], so)
            files.append(so)
    ops = lib.flops["inverse_dynamics"]["total"]
    print(f"wrote {', '.join(f.name for f in files)} in {options.out} "
          f"(parameter set {lib.fingerprint}; inverse dynamics: {ops} floating-point operations)")
    return 0


__all__ = ["CodegenOptions", "run"]
