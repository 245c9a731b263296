r"""Compiling the generated library and calling it from Python (cffi, ABI mode: no extension to build).

:func:`load` generates the C of a parameter set (:func:`icaro.codegen.emit.generate`), compiles
it with the machine's C compiler (``$CC``, else ``cc``; :data:`CFLAGS`) into a cache folder that
icaro owns, and returns a :class:`CModel` whose methods mirror :mod:`icaro.paper`: the same
arguments, units, shapes ((3,) or (N, 3)) and errors (:class:`~icaro.errors.ReachError` for a state
out of reach, :class:`~icaro.errors.InputError` for a bad shape or a non-finite value).

The cache: ``$ICARO_CACHE_DIR``, else ``$XDG_CACHE_HOME/icaro``, else ``~/.cache/icaro``, or the
``cache_dir`` given; in it one folder per library, ``codegen-<key>`` (key: a digest of the source
text, the compiler and its flags), holding the header, the source, the shared library and a marker
file. A folder of that name that icaro did not make (no marker, or other files) is never written
into: :class:`~icaro.errors.OutputError`. A library is built in a temporary folder beside it and
renamed into place, so a crash or a second process at the same time never leaves half a library.
"""

from __future__ import annotations

import hashlib
import json
import os
import shlex
import shutil
import subprocess
import tempfile
from pathlib import Path

import cffi
import numpy as np

from .._arrays import as_motion, as_states, same_shape
from ..errors import IcaroError, InputError, OutputError, ReachError
from ..paper.dynamics import VARIANTS, Forces
from ..paper.kinematics import check_reach
from ..paper.regressor import N_STANDARD
from ..params import Params
from .emit import RETURN_CODES, Library, generate

CFLAGS: tuple[str, ...] = ("-O3", "-std=c99", "-fPIC", "-fno-math-errno", "-Wall", "-Wextra")
"""Compiler flags of the shared library: no ``-ffast-math`` (the compiler keeps the order of the
operations, so the C gives the numpy model's numbers to round-off); ``-O3`` lets it vectorise the
batch kernels across samples (the same operations per lane: the same numbers); ``-fno-math-errno``
only lets ``sqrt`` compile to the instruction (it sets no errno, which nothing reads)."""

MARKER = ".icaro-codegen"
"""The marker file of a cache folder icaro built (JSON: written_by, key, files)."""

_CODES = {value: name for name, value, _ in RETURN_CODES}
"""Return code -> its name (the suffix of the C macro)."""


class BuildError(IcaroError):
    """The C compiler is missing or failed on the generated source (the message carries its output)."""


def default_cache_dir() -> Path:
    """Where compiled libraries go unless told: $ICARO_CACHE_DIR, $XDG_CACHE_HOME/icaro, ~/.cache/icaro."""
    if os.environ.get("ICARO_CACHE_DIR"):
        return Path(os.environ["ICARO_CACHE_DIR"])
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "icaro"


def compiler() -> list[str]:
    """The C compiler command: ``$CC`` split as a shell would, else ``cc``."""
    return shlex.split(os.environ.get("CC", "")) or ["cc"]


def compile_shared(source: Path, library: Path, *, flags: tuple[str, ...] = CFLAGS, extra: tuple[str, ...] = ()) -> str:
    """Compile ``source`` (its header beside it) into the shared library ``library``; returns the
    compiler's diagnostics (empty when it printed none).

    Raises:
        BuildError: no compiler, or it failed (its output in the message).
    """
    cmd = [*compiler(), *flags, *extra, "-shared", "-o", str(library), str(source), "-lm"]
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, cwd=source.parent)
    except OSError as exc:
        raise BuildError(f"codegen: cannot run the C compiler {cmd[0]!r} ({exc.strerror}); set CC") from None
    if proc.returncode != 0:
        raise BuildError(f"codegen: {' '.join(cmd)} failed: {proc.stderr.strip()}")
    return proc.stderr.strip()


def _key(lib: Library) -> str:
    text = "\n".join([lib.header, lib.source, " ".join(compiler()), " ".join(CFLAGS)])
    return hashlib.sha256(text.encode()).hexdigest()[:20]


def _ours(folder: Path, key: str, files: list[str]) -> bool | None:
    """True when ``folder`` is icaro's complete build of ``key``, False when it is icaro's but not
    that (or incomplete), None when icaro did not make it."""
    try:
        data = json.loads((folder / MARKER).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(data, dict) or data.get("written_by") != "icaro codegen":
        return None
    present = sorted(p.name for p in folder.iterdir() if p.name != MARKER)
    if not set(present) <= set(files):
        return None  # something else is in there: not ours to touch
    return data.get("key") == key and present == sorted(files)


def build(params: Params, *, cache_dir: str | os.PathLike[str] | None = None, prefix: str = "icaro") -> tuple[Path, Library]:
    """The compiled library of ``params`` in the cache (built on first use); (its path, the generated texts).

    Raises:
        OutputError: the cache folder for this library exists and is not icaro's.
        BuildError: the compiler is missing or fails.
    """
    lib = generate(params, prefix=prefix)
    key = _key(lib)
    root = Path(cache_dir) if cache_dir is not None else default_cache_dir()
    folder = root / f"codegen-{key}"
    so_name = f"lib{lib.source_name[:-2]}.so"
    files = sorted([lib.header_name, lib.source_name, so_name])
    state = _ours(folder, key, files) if folder.exists() else False
    if state is True:
        return folder / so_name, lib
    if state is None:
        raise OutputError(f"codegen cache {folder}: exists and was not made by icaro; remove it or pass another cache_dir")
    try:
        root.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix=f".codegen-{key}.tmp-", dir=root))
    except OSError as exc:
        raise OutputError(f"codegen cache {root}: cannot write there ({exc.strerror}); pass another cache_dir") from None
    try:
        write_sources(tmp, lib)
        compile_shared(tmp / lib.source_name, tmp / so_name)
        (tmp / MARKER).write_text(json.dumps({"written_by": "icaro codegen", "key": key, "files": files}), encoding="utf-8")
        state = _ours(folder, key, files) if folder.exists() else False
        if state is None:
            raise OutputError(f"codegen cache {folder}: appeared during the build and was not made by icaro")
        if state is False:
            if folder.exists():  # icaro's, incomplete: replace it (only icaro's files are in it)
                shutil.rmtree(folder)
            try:
                os.rename(tmp, folder)
            except OSError:
                if _ours(folder, key, files) is not True:  # not another process's identical build
                    raise
        # state True: another process finished the same build meanwhile; it is used, ours dropped
    except OSError as exc:
        raise OutputError(f"codegen cache {folder}: writing failed ({exc.strerror})") from None
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)
    return folder / so_name, lib


def write_sources(folder: Path, lib: Library) -> list[Path]:
    """Write the header and the source of ``lib`` into ``folder`` (an icaro-made folder); returns their paths."""
    out = []
    for name, text in ((lib.header_name, lib.header), (lib.source_name, lib.source)):
        path = folder / name
        path.write_text(text, encoding="utf-8", newline="\n")
        out.append(path)
    return out


class CModel:
    """The generated C library of one parameter set, bound with cffi (see :func:`load`).

    Every method takes one state, shape (3,), or N states, shape (N, 3), like :mod:`icaro.paper`;
    one state is one C call, N states one call of the batch entry point. Not thread-safe: the
    single-state call writes its arguments to buffers the object owns.

    Attributes:
        params: the parameter set; path: the shared library; flops: operations of each function;
        fingerprint: of the parameter set, as the library reports it.
    """

    def __init__(self, params: Params, path: Path, library: Library) -> None:
        self.params = params
        self.path = path
        self.flops = library.flops
        self._prefix = library.prefix
        self._ffi = ffi = cffi.FFI()
        ffi.cdef(library.declarations)
        try:
            self._lib = ffi.dlopen(str(path))
        except OSError as exc:
            raise BuildError(f"codegen: cannot load {path} ({exc})") from None
        self.fingerprint = ffi.string(getattr(self._lib, f"{self._prefix}_fingerprint")()).decode()
        if self.fingerprint != library.fingerprint:
            raise BuildError(f"codegen: {path} was built for another parameter set")
        # The single-state inverse dynamics, the controller's call: fixed C buffers seen by numpy,
        # pointers made once; no allocation but the result's copy.
        self._buf = ffi.new("double[12]")
        view = np.frombuffer(ffi.buffer(self._buf), dtype=np.float64)
        self._views = (view[0:3], view[3:6], view[6:9])
        self._out = view[9:12]
        self._ptrs = (self._buf, self._buf + 3, self._buf + 6, self._buf + 9)
        self._single = {v: getattr(self._lib, f"{self._prefix}_inverse_dynamics{'' if v == 'full' else '_' + v}")
                        for v in VARIANTS}
        self._gravity_one = getattr(self._lib, f"{self._prefix}_gravity")
        self._failed = ffi.new("size_t *")

    def _raise(self, code: int, qa: np.ndarray, sample: int | None) -> None:
        where = "" if sample is None else f"sample {sample}: "
        name = _CODES.get(code)
        if name == "NOT_FINITE":
            raise InputError(f"{where}an input is not finite (NaN or infinite)")
        if name in ("SINGULAR", "OUT_OF_REACH"):
            check_reach(self.params, qa, first_sample=sample or 0)  # the numpy model's message: sample, leg
            raise ReachError(f"{where}a leg's q_3 is "
                             f"{'within the singularity margin' if name == 'SINGULAR' else 'beyond its reach'}")
        raise IcaroError(f"codegen: {self.path} returned the unknown code {code}")

    def _call(self, name: str, arrays: list[np.ndarray], size: int, single: bool) -> np.ndarray:
        ffi = self._ffi
        n = arrays[0].shape[0]
        out = np.empty((n, size))
        ins = [np.ascontiguousarray(a, dtype=np.float64) for a in arrays]
        ptrs = [ffi.from_buffer("double[]", a) for a in ins]
        optr = ffi.from_buffer("double[]", out)
        if single:
            code = getattr(self._lib, f"{self._prefix}_{name}")(*ptrs, optr)
            if code:
                self._raise(code, ins[0], None)
            return out[0]
        code = getattr(self._lib, f"{self._prefix}_{name}_batch")(n, *ptrs, optr, self._failed)
        if code:
            k = int(self._failed[0])
            self._raise(code, ins[0][k:k + 1], k)
        return out

    @staticmethod
    def _variant(variant: str) -> str:
        if not isinstance(variant, str) or variant not in VARIANTS:
            raise InputError(f"argument 'variant': expected one of {', '.join(VARIANTS)}, got {variant!r}")
        return "" if variant == "full" else f"_{variant}"

    def inverse_dynamics(self, qa: object, qda: object, qdda: object, *, variant: str = "full") -> np.ndarray:
        """τ = M q̈_a + V + G (eq. 47; ``variant`` as :func:`icaro.paper.inverse_dynamics`), N:
        the ``total`` of the numpy model's :class:`~icaro.paper.Forces`, shape of ``qa``."""
        try:  # the fast path: one state of three sequences of 3 numbers, a known variant
            if len(qa) == len(qda) == len(qdda) == 3:  # type: ignore[arg-type]
                va, vv, vacc = self._views
                va[...] = qa  # raises unless it is one (3,) state: a (1, 3) one has length 1
                vv[...] = qda
                vacc[...] = qdda
                if self._single[variant](*self._ptrs) == 0:
                    return self._out.copy()
        except (KeyError, TypeError, ValueError):
            pass  # not one state, an unknown variant, a value numpy cannot take: the checked path says what
        a, ad, add, single = as_motion(qa, qda, qdda)
        return self._call(f"inverse_dynamics{self._variant(variant)}", [a, ad, add], 3, single)

    def inverse_dynamics_parts(self, qa: object, qda: object, qdda: object, *, variant: str = "full") -> Forces:
        """:class:`~icaro.paper.Forces` (total, inertia, coriolis, gravity), N, as :func:`icaro.paper.inverse_dynamics`."""
        a, ad, add, single = as_motion(qa, qda, qdda)
        out = self._call(f"inverse_dynamics_parts{self._variant(variant)}", [a, ad, add], 12, single)
        return Forces(*(out[..., 3 * j:3 * j + 3] for j in range(4)))

    def mass_matrix(self, qa: object) -> np.ndarray:
        """M(q_a) of eq. 47, kg, (3, 3) or (N, 3, 3)."""
        a, single = as_states("qa", qa)
        return self._call("mass_matrix", [a], 9, single).reshape((3, 3) if single else (-1, 3, 3))

    def bias(self, qa: object, qda: object) -> np.ndarray:
        """V + G of eq. 47, N, the shape of ``qa``."""
        a, single = as_states("qa", qa)
        ad, _ = as_states("qda", qda)
        same_shape(("qa", "qda"), (a, ad))
        return self._call("bias", [a, ad], 3, single)

    def gravity(self, qa: object) -> np.ndarray:
        """G of eq. 47, N, the shape of ``qa``."""
        try:  # the fast path of one state, as in inverse_dynamics (PD + gravity's call)
            if len(qa) == 3:  # type: ignore[arg-type]
                self._views[0][...] = qa
                if self._gravity_one(self._ptrs[0], self._ptrs[3]) == 0:
                    return self._out.copy()
        except (TypeError, ValueError):
            pass
        a, single = as_states("qa", qa)
        return self._call("gravity", [a], 3, single)

    def forward_dynamics(self, qa: object, qda: object, tau: object, *, variant: str = "full") -> np.ndarray:
        """q̈_a = M⁻¹ (τ − V − G) (eq. 47), m/s², as :func:`icaro.paper.forward_dynamics`."""
        a, ad, f, single = as_motion(qa, qda, tau, names=("qa", "qda", "tau"))
        return self._call(f"forward_dynamics{self._variant(variant)}", [a, ad, f], 3, single)

    def regressor(self, qa: object, qda: object, qdda: object) -> np.ndarray:
        """Y of τ = Y π, (3, 50) or (N, 3, 50), as :func:`icaro.paper.regressor.regressor_total`."""
        a, ad, add, single = as_motion(qa, qda, qdda)
        out = self._call("regressor", [a, ad, add], 3 * N_STANDARD, single)
        return out.reshape((3, N_STANDARD) if single else (-1, 3, N_STANDARD))


_LOADED: dict[tuple[str, str], CModel] = {}
"""The libraries loaded in this process, by parameter fingerprint and cache folder."""


def load(params: Params | None = None, *, cache_dir: str | os.PathLike[str] | None = None) -> CModel:
    """The paper's model of ``params`` (default: the reference set) as compiled C, bound in this process.

    Generates the C, compiles it into the cache on first use (module docstring) and loads it;
    later calls with an equal parameter set return the same object.

    Raises:
        BuildError: no C compiler, or it fails; OutputError: the cache folder is not icaro's.
    """
    from ..params import load_params
    from .emit import fingerprint

    params = params if params is not None else load_params()
    key = (fingerprint(params), str(cache_dir))
    if key not in _LOADED:
        path, lib = build(params, cache_dir=cache_dir)
        _LOADED[key] = CModel(params, path, lib)
    return _LOADED[key]
