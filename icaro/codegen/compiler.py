"""The C compiler of the generated library: which one (``$CC``, else ``cc``), its flags (:data:`CFLAGS`,
and :data:`NATIVE_FLAGS` where the instruction set they select has no fused multiply-add), and a
compile (:func:`compile_shared`). What the cache (:mod:`.build`), ``icaro codegen --build`` and the
benchmark compile with."""

from __future__ import annotations

import functools
import hashlib
import os
import shlex
import subprocess
from pathlib import Path


from ..errors import IcaroError


CFLAGS: tuple[str, ...] = ("-O3", "-std=c99", "-fPIC", "-fno-math-errno", "-ffp-contract=off", "-Wall", "-Wextra")
"""Compiler flags of the shared library (portable: ``icaro codegen --build``): no ``-ffast-math``
(the compiler keeps the order of the operations, so the C gives the numpy model's numbers to
round-off); ``-O3`` lets it vectorise the batch kernels across samples (the same operations per
lane: the same numbers); ``-fno-math-errno`` only lets ``sqrt`` compile to the instruction (it
sets no errno, which nothing reads); ``-ffp-contract=off``: no multiply-add fused into one
rounding, where the instruction set has it (``-march=native``), so every operation rounds as
numpy's does."""

NATIVE_FLAGS: tuple[str, ...] = ("-march=native", "-mno-fma", "-mno-avx512f")
"""Added to :data:`CFLAGS` by :func:`library_flags` (the cache of :func:`load`, a library that stays on
the machine that compiled it): the processor's widest vectors without AVX-512 (AVX2: four samples per
vector instruction of the batch kernels instead of SSE2's two; ``icaro bench``, ``codegen_batch_us``),
and no fused multiply-add instruction at all: GCC 12's vectoriser fuses ``a * b ± c`` pairs into
``vfmaddsub`` even under ``-ffp-contract=off``, and their results then differ from the unfused
ones in the last bit. ``-mno-fma`` removes the FMA extension's instructions; AVX-512F carries its
own (EVEX ``vfmadd*``, ``vfmaddsub*``), which ``-mno-fma`` leaves in: on an AMD EPYC (``znver3``
for GCC 12) ``-march=native -mno-fma`` still emitted 14 ``vfmaddsub``/``vfmsubadd`` in the
single-state functions, whose results then differed from the batch's in the last bit. Hence
``-mno-avx512f`` (which takes every AVX-512 extension with it), and :func:`native_flags` takes these
flags only where the instruction set they select has no fused multiply-add (:func:`fuses_multiply_add`).
The generated source is the same; only the compiled library is this machine's. A compiler that
takes none of them (``-mno-fma`` is x86's) builds with :data:`CFLAGS` alone."""


class BuildError(IcaroError):
    """The C compiler is missing or failed on the generated source (the message carries its output)."""


def compiler() -> list[str]:
    """The C compiler command: ``$CC`` split as a shell would, else ``cc``."""
    return shlex.split(os.environ.get("CC", "")) or ["cc"]


def compile_shared(source: Path, library: Path, *, flags: tuple[str, ...] = CFLAGS, extra: tuple[str, ...] = (),
                   shared: bool = True) -> str:
    """Compile ``source`` (its header beside it; ``extra``: more flags or sources) into the shared
    library ``library`` (``shared`` False: an executable); returns the compiler's diagnostics
    (empty when it printed none).

    Raises:
        BuildError: no compiler, or it failed (its output in the message).
    """
    cmd = [*compiler(), *flags, *extra, *(("-shared",) if shared else ()), "-o", str(library), str(source), "-lm"]
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, cwd=source.parent)
    except OSError as exc:
        raise BuildError(f"codegen: cannot run the C compiler {cmd[0]!r} ({exc.strerror}); set CC") from None
    if proc.returncode != 0:
        raise BuildError(f"codegen: {' '.join(cmd)} failed: {proc.stderr.strip()}")
    return proc.stderr.strip()


def predefined_macros(cc: tuple[str, ...], flags: tuple[str, ...]) -> str | None:
    """The macros the C compiler ``cc`` predefines with ``flags`` (``cc -E -dM``), one a line, sorted;
    None when it refuses the flags or cannot run. They name the instruction set the flags select."""
    cmd = [*cc, *flags, "-E", "-dM", "-x", "c", os.devnull]
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True)
    except OSError:
        return None
    if proc.returncode != 0:
        return None
    return "\n".join(sorted(proc.stdout.splitlines()))


def fuses_multiply_add(macros: str) -> bool:
    """Whether the instruction set the predefined ``macros`` (:func:`predefined_macros`) describe
    has a fused multiply-add of doubles: the compiler then defines ``__FP_FAST_FMA`` (C99 7.12,
    "fma executes about as fast as a multiply and an add"; GCC and Clang define it exactly when the
    target has the instruction). Where it has none, the compiler cannot fuse: every multiply and
    add of the generated C is rounded on its own, in the source's order, whatever it vectorises."""
    return any(line.split()[1:2] == ["__FP_FAST_FMA"] for line in macros.splitlines())


@functools.lru_cache(maxsize=None)
def native_flags(cc: tuple[str, ...], candidate: tuple[str, ...] = NATIVE_FLAGS) -> tuple[tuple[str, ...], str]:
    """(``candidate`` (:data:`NATIVE_FLAGS`) if the compiler ``cc`` takes them and the instruction
    set they select has no fused multiply-add (:func:`fuses_multiply_add`), else nothing; the digest
    of the macros the compiler predefines with them, which name that instruction set: a library
    built for one processor is not taken for another's from a shared cache)."""
    macros = predefined_macros(cc, candidate)
    if macros is None or fuses_multiply_add(macros):
        return (), ""
    return candidate, hashlib.sha256(macros.encode()).hexdigest()[:16]


def library_flags() -> tuple[tuple[str, ...], str]:
    """(The flags :func:`build` compiles with: :data:`CFLAGS` and :func:`native_flags` where the
    compiler takes them; the digest of the instruction set they select, "" without)."""
    extra, isa = native_flags(tuple(compiler()))
    return (*CFLAGS, *extra), isa


def library_fuses() -> bool:
    """Whether the instruction set :func:`library_flags` select has a fused multiply-add
    (:func:`fuses_multiply_add`; True also when the compiler's macros cannot be read). False: the
    single-state functions and the batch entry points give the same numbers bit for bit (the same
    operations in the same order, each rounded); True (e.g. AArch64, whose base instruction set has
    one), they rely on the compiler honouring ``-ffp-contract=off``."""
    macros = predefined_macros(tuple(compiler()), library_flags()[0])
    return macros is None or fuses_multiply_add(macros)
