r"""Compiling the generated library and calling it from Python (cffi).

:func:`load` generates the C of a parameter set (:func:`icaro.codegen.emit.generate`), compiles
it with the machine's C compiler (``$CC``, else ``cc``; :data:`CFLAGS`, and ``-march=native`` where
the compiler takes it: :func:`native_flags`) into a cache folder that icaro owns, and returns a
:class:`CModel` whose methods mirror :mod:`icaro.paper`: the same arguments, units, shapes ((3,)
or (N, 3)) and errors (:class:`~icaro.errors.ReachError` for a state out of reach,
:class:`~icaro.errors.InputError` for a bad shape or a non-finite value).

The compiled library, in the cache, is a cffi binding module where Python's headers are (API
mode: cffi's C wrappers of the header's functions compiled with the generated source into one
Python extension), else the plain shared library (what ``icaro codegen --build`` gives) loaded by
cffi in ABI mode. The binding module's calls are direct C calls, several times cheaper than ABI
mode's generic call through libffi. For the single-state calls of :data:`FAST` (the controller's),
it also holds a second, plain CPython module, ``_icaro_fast_<key>`` (:data:`FAST_GLUE`): one C
call that reads the three states through the buffer protocol (float64 vectors of 3, any strides),
evaluates and writes the forces into the array it is given, where cffi would need three copies
into its buffer, the call and a copy out (about half the time of the call from Python: ``icaro
bench``, ``codegen_binding_single_us``). Both are the same C compiled with the same flags: the
same numbers.

The cache: ``$ICARO_CACHE_DIR``, else ``$XDG_CACHE_HOME/icaro``, else ``~/.cache/icaro``, or the
``cache_dir`` given; in it one folder per library, ``codegen-<key>`` (key: a digest of the source
text, the compiler and its flags, the instruction set ``-march=native`` selects, the Python and
cffi versions), holding the header, the source, the compiled library (the binding module and its
C, or the shared library) and a marker file naming it. A folder of that name that icaro did not
make (no marker, or other files), or an icaro build whose files were changed since, is never
written into nor removed: :class:`~icaro.errors.OutputError`. A library is built in a temporary
folder beside it and renamed into place, so a crash or a second process at the same time never
leaves half a library.
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import importlib.util
import io
import json
import os
import shlex
import shutil
import subprocess
import sys
import sysconfig
import tempfile
from pathlib import Path

import cffi
import numpy as np

from .._arrays import as_motion, as_states, same_shape
from .._output import read_marker, recorded_files, rename_no_replace, sha256
from ..errors import IcaroError, InputError, OutputError, ReachError
from ..paper.dynamics import VARIANTS, Forces
from ..paper.kinematics import check_reach
from ..paper.regressor import N_STANDARD
from ..params import Params, load_params
from .emit import RETURN_CODES, Library, fingerprint, generate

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


def _suffix(variant: str) -> str:
    """The suffix of the C functions of a model ``variant`` (one of :data:`~icaro.paper.dynamics.VARIANTS`):
    none for the full model, ``_<variant>`` for the others (``inverse_dynamics_no_coriolis``, ...)."""
    return "" if variant == "full" else f"_{variant}"


FAST: tuple[str, ...] = (*(f"inverse_dynamics{_suffix(v)}" for v in VARIANTS), "gravity")
"""The single-state functions the binding module's fast module exposes (:data:`FAST_GLUE`)."""

FAST_GLUE = r"""
/* The fast module: single-state calls from Python without cffi's copies. Each function takes
   the inputs and the output as objects with the buffer protocol and returns the C's return code,
   or -1 when an argument is not a vector of 3 float64 (the caller then takes its general path). */
#include <string.h>

static int {prefix}_fast_vector(PyObject *o, double *x, int write)
{{
    Py_buffer v;
    Py_ssize_t j;
    int ok;
    if (PyObject_GetBuffer(o, &v, (write ? PyBUF_STRIDED : PyBUF_STRIDED_RO) | PyBUF_FORMAT) != 0) {{
        PyErr_Clear();
        return 0;
    }}
    ok = v.ndim == 1 && v.shape[0] == 3 && v.itemsize == 8 && v.format != NULL && strcmp(v.format, "d") == 0;
    for (j = 0; ok && j < 3; ++j) {{
        char *at = (char *)v.buf + j * v.strides[0];
        if (write) memcpy(at, x + j, sizeof(double));
        else memcpy(x + j, at, sizeof(double));
    }}
    PyBuffer_Release(&v);
    return ok;
}}
{functions}
static PyMethodDef {prefix}_fast_methods[] = {{
{methods}    {{NULL, NULL, 0, NULL}}
}};

static struct PyModuleDef {prefix}_fast_module = {{
    PyModuleDef_HEAD_INIT, "{module}", NULL, -1, {prefix}_fast_methods, NULL, NULL, NULL, NULL
}};

PyMODINIT_FUNC PyInit_{module}(void)
{{
    return PyModule_Create(&{prefix}_fast_module);
}}
"""
"""The C of the fast module (a template: prefix, module, functions, methods), in the binding
module's source: CPython's API, no numpy's (the output array is made by the caller)."""

_FAST_FUNCTION = """
static PyObject *{prefix}_fast_{name}(PyObject *self, PyObject *const *args, Py_ssize_t nargs)
{{
    double x[{size}], y[3];
    int code;
    (void)self;
    if (nargs != {nargs} || {reads})
        return PyLong_FromLong(-1);
    code = {prefix}_{name}({inputs}, y);
    if (code == 0 && !{prefix}_fast_vector(args[{n}], y, 1))
        return PyLong_FromLong(-1);
    return PyLong_FromLong(code);
}}
"""

MARKER = ".icaro-codegen"
"""The marker file of a cache folder icaro built (JSON: written_by "icaro codegen", key, library: the
compiled file, files: each file's SHA-256 by name, flags), read by :func:`icaro._output.read_marker`
as an output folder's marker is. A name of its own: a cache folder is not an output folder (no
sub-folders, a key, and never replaced: reused or refused)."""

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


def _binding_module(lib: Library, key: str) -> tuple[str, str, str]:
    """(module name, cdef, C preamble) of the cffi binding module of ``lib`` (module docstring):
    the library's prototypes, and the fast module of :data:`FAST` in the preamble."""
    functions, methods = [], []
    for name in FAST:
        n = 1 if name == "gravity" else 3
        functions.append(_FAST_FUNCTION.format(
            prefix=lib.prefix, name=name, size=3 * n, nargs=n + 1, n=n,
            reads=" || ".join(f"!{lib.prefix}_fast_vector(args[{j}], x + {3 * j}, 0)" for j in range(n)),
            inputs=", ".join(f"x + {3 * j}" for j in range(n))))
        methods.append(f'    {{"{name}", (PyCFunction)(void (*)(void)){lib.prefix}_fast_{name}, METH_FASTCALL, NULL}},\n')
    glue = FAST_GLUE.format(prefix=lib.prefix, module=f"_icaro_fast_{key}", functions="".join(functions),
                            methods="".join(methods))
    return _module_name(key), lib.declarations, f'#include "{lib.header_name}"\n' + glue


def _module_name(key: str) -> str:
    """The name of the binding module of the library ``key`` (:func:`is_binding_module` knows it by it)."""
    return f"_icaro_codegen_{key}"


def _binding_files(key: str) -> list[str]:
    """(its C, the compiled extension): the file names of the binding module of the library ``key``."""
    module = _module_name(key)
    return [f"{module}.c", module + (sysconfig.get_config_var("EXT_SUFFIX") or ".so")]


MARKER_FORMAT = 2
"""The layout of the marker's record (2: each file's SHA-256). Part of the cache key, so that a build
an earlier icaro recorded otherwise sits in a folder of its own, untouched, not refused as changed."""


def _key(lib: Library, flags: tuple[str, ...], isa: str) -> str:
    text = "\n".join([lib.header, lib.source, " ".join(compiler()), " ".join(flags), isa,
                      sysconfig.get_config_var("EXT_SUFFIX") or "", cffi.__version__, FAST_GLUE, _FAST_FUNCTION,
                      f"marker {MARKER_FORMAT}"])
    return hashlib.sha256(text.encode()).hexdigest()[:20]


def _ours(folder: Path, key: str, files: list[str], required: list[str]) -> str | bool | None:
    """The file name of the compiled library when ``folder`` is icaro's complete build of ``key``,
    False when it is icaro's but not that (incomplete, or a file's content is not the one the
    marker records: ownership by content, with :mod:`icaro._output`'s reader and hashes), None when
    icaro did not make it. ``files``: every name it may hold (the marker lists those it does),
    ``required``: those it must (the marker's ``library`` too)."""
    data = read_marker(folder, MARKER, written_by="icaro codegen")
    if data is None:
        return None
    try:
        present = sorted(p.name for p in folder.iterdir() if p.name != MARKER)
    except OSError:
        return None
    if not set(present) <= set(files):
        return None  # something else is in there: not ours to touch
    listed, library = recorded_files(data), data.get("library")
    complete = (data.get("key") == key and listed is not None and present == sorted(listed)
                and set(required) <= set(present) and library in present
                and all(sha256(folder / name) == listed[name] for name in present))
    return str(library) if complete else False


def _cached(folder: Path, key: str, files: list[str], required: list[str]) -> str | None:
    """The file name of the compiled library of icaro's complete build of ``key`` in ``folder``, or
    None when there is no ``folder``.

    Raises:
        OutputError: ``folder`` exists and is not that (made by someone else, or an icaro build
            whose files were changed since): it is never written into nor removed.
    """
    if not os.path.lexists(folder):
        return None
    state = _ours(folder, key, files, required)
    if state is None:
        raise OutputError(f"codegen cache {folder}: exists and was not made by icaro; remove it or pass another cache_dir")
    if state is False:
        raise OutputError(f"codegen cache {folder}: an icaro build whose files were changed since (some missing, "
                          "added or edited); remove it or pass another cache_dir")
    return state


def _compile_binding(folder: Path, lib: Library, key: str, flags: tuple[str, ...]) -> str | None:
    """Build the binding module of ``lib`` in ``folder`` (beside the header and the source); its
    file name, or None when it cannot be built here (no Python headers, or the compiler fails)."""
    include = sysconfig.get_paths().get("include")
    if not include or not (Path(include) / "Python.h").exists():
        return None
    module, cdef, preamble = _binding_module(lib, key)
    c_name, so_name = _binding_files(key)
    ffi = cffi.FFI()
    ffi.cdef(cdef)
    ffi.set_source(module, preamble)
    with contextlib.redirect_stdout(io.StringIO()):  # cffi says "generating ..."
        ffi.emit_c_code(str(folder / c_name))
    # the full C API, not cffi's default limited one: the fast module reads buffers, METH_FASTCALL
    extra = ("-D_CFFI_NO_LIMITED_API", "-I", include,
             *(("-undefined", "dynamic_lookup") if sys.platform == "darwin" else ()))
    try:
        compile_shared(folder / c_name, folder / so_name, flags=flags, extra=(*extra, str(folder / lib.source_name)))
    except BuildError:
        for name in (c_name, so_name):
            (folder / name).unlink(missing_ok=True)
        return None
    return so_name


def build(params: Params, *, cache_dir: str | os.PathLike[str] | None = None) -> tuple[Path, Library]:
    """The compiled library of ``params`` in the cache (built on first use); (its path, the generated texts).

    The library is the binding module (module docstring) where it can be built, else the shared
    library ``libicaro_model.so``; either exports the C functions of the header. Compiled with
    :func:`library_flags` (this machine's).

    Raises:
        OutputError: the cache folder for this library exists and is not icaro's complete build
            of it (never written into nor removed).
        BuildError: the compiler is missing or fails.
    """
    lib = generate(params)
    flags, isa = library_flags()
    key = _key(lib, flags, isa)
    root = Path(cache_dir) if cache_dir is not None else default_cache_dir()
    folder = root / f"codegen-{key}"
    so_name = f"lib{lib.source_name[:-2]}.so"
    required = sorted([lib.header_name, lib.source_name])
    files = sorted([*required, so_name, *_binding_files(key)])
    library = _cached(folder, key, files, required)
    if library is not None:
        return folder / library, lib
    try:
        root.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix=f".codegen-{key}.tmp-", dir=root))
    except OSError as exc:
        raise OutputError(f"codegen cache {root}: cannot write there ({exc.strerror}); pass another cache_dir") from None
    try:
        write_sources(tmp, lib)
        library = _compile_binding(tmp, lib, key, flags)
        if library is None:  # no binding module here: the shared library, for cffi's ABI mode
            compile_shared(tmp / lib.source_name, tmp / so_name, flags=flags)
            library = so_name
        (tmp / MARKER).write_text(json.dumps({"written_by": "icaro codegen", "key": key, "library": library,
                                              "files": {p.name: sha256(p) for p in sorted(tmp.iterdir())},
                                              "flags": list(flags)}), encoding="utf-8")
        done = _cached(folder, key, files, required)  # a folder that appeared meanwhile: used or refused
        if done is None:
            try:
                rename_no_replace(tmp, folder)  # never onto anything that appeared meanwhile, an empty folder included
            except OSError:  # another process renamed its build there first
                done = _cached(folder, key, files, required)
                if done is None:
                    raise
        library = done or library  # another process's finished build: used, ours dropped
    except OSError as exc:
        raise OutputError(f"codegen cache {folder}: writing failed ({exc.strerror})") from None
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)
    return folder / library, lib


def _import_extension(path: Path, name: str):  # noqa: ANN202 (a module)
    """The extension module ``name`` of the file ``path`` (not put in ``sys.modules``)."""
    spec = importlib.util.spec_from_file_location(name, path)
    try:
        module = importlib.util.module_from_spec(spec)  # type: ignore[arg-type]
        spec.loader.exec_module(module)  # type: ignore[union-attr]
    except (ImportError, OSError) as exc:
        raise BuildError(f"codegen: cannot load {path} ({exc})") from None
    return module


def is_binding_module(path: Path) -> bool:
    """Whether ``path`` (from :func:`build`) is a binding module rather than the plain shared library."""
    return path.name.startswith(_module_name(""))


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

    ``path``: the compiled library, a binding module (cffi API mode) or the plain shared library;
    ``abi``: load either in cffi's ABI mode (the binding module exports the header's functions too).

    Attributes:
        params: the parameter set; path: the compiled library; library: its generated texts;
        flops: the operations of each function (``library.flops``); fingerprint: of the parameter
        set, as the library reports it; binding: the binding module in use, or None (ABI mode).
    """

    def __init__(self, params: Params, path: Path, library: Library, *, abi: bool = False) -> None:
        self.params = params
        self.path = path
        self.library = library
        self._prefix = prefix = library.prefix
        self.binding = binding = None if abi or not is_binding_module(path) else path
        self._fast: dict[str, object] = {}  # the fast module's functions (binding module only)
        self._fast_gravity: object = None
        if binding is not None:
            module, fast = (_import_extension(binding, name) for name in (
                binding.name.split(".")[0], binding.name.split(".")[0].replace("_icaro_codegen_", "_icaro_fast_")))
            self._ffi, self._lib = ffi, lib = module.ffi, module.lib
            self._fast = {v: getattr(fast, f"inverse_dynamics{_suffix(v)}") for v in VARIANTS}
            self._fast_gravity = fast.gravity
        else:
            self._ffi = ffi = cffi.FFI()
            ffi.cdef(library.declarations)
            try:
                self._lib = lib = ffi.dlopen(str(path))
            except OSError as exc:
                raise BuildError(f"codegen: cannot load {path} ({exc})") from None
        self.fingerprint = ffi.string(getattr(lib, f"{prefix}_fingerprint")()).decode()
        if self.fingerprint != library.fingerprint:
            raise BuildError(f"codegen: {path} was built for another parameter set")
        # The single-state calls through cffi (ABI mode, or inputs the fast module does not take):
        # one C buffer x[12] seen by numpy (inputs x[0:3], x[3:6], x[6:9], output x[9:12]), its
        # pointers made once; no allocation but the result's copy.
        self._buf = buf = ffi.new("double[12]")
        view = np.frombuffer(ffi.buffer(buf), dtype=np.float64)
        self._qa, self._qda, self._qdda, self._out = view[0:3], view[3:6], view[6:9], view[9:12]
        self._mqa, self._mqda, self._mqdda = (memoryview(v) for v in (self._qa, self._qda, self._qdda))
        self._single = {v: (getattr(lib, f"{prefix}_inverse_dynamics{_suffix(v)}"),
                            (buf, buf + 3, buf + 6, buf + 9)) for v in VARIANTS}
        self._gravity_one = (getattr(lib, f"{prefix}_gravity"), (buf, buf + 9))
        self._failed = ffi.new("size_t *")

    @property
    def flops(self) -> dict[str, dict[str, int]]:
        """The floating-point operations of each generated function, by kind (:attr:`Library.flops`)."""
        return self.library.flops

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
        return _suffix(variant)

    def inverse_dynamics(self, qa: object, qda: object, qdda: object, *, variant: str = "full") -> np.ndarray:
        """τ = M q̈_a + V + G (eq. 47; ``variant`` as :func:`icaro.paper.inverse_dynamics`), N:
        the ``total`` of the numpy model's :class:`~icaro.paper.Forces`, shape of ``qa``."""
        fast = self._fast.get(variant) if type(variant) is str else None  # the fast module: float64 vectors of 3
        if fast is not None:
            out = np.empty(3)
            if fast(qa, qda, qdda, out) == 0:  # type: ignore[operator]
                return out
        try:  # one state through cffi's buffer, a known variant
            call, args = self._single[variant]
            try:  # three float64 arrays of shape (3,): a memoryview takes nothing else (any strides)
                self._mqa[:] = qa  # type: ignore[index]
                self._mqda[:] = qda  # type: ignore[index]
                self._mqdda[:] = qdda  # type: ignore[index]
            except (TypeError, ValueError):  # three sequences of 3 numbers: numpy converts them
                if not len(qa) == len(qda) == len(qdda) == 3:  # type: ignore[arg-type]
                    raise ValueError from None  # a (1, 3) state is N states: the checked path
                self._qa[...] = qa
                self._qda[...] = qda
                self._qdda[...] = qdda
            if call(*args) == 0:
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
        fast = self._fast_gravity  # as in inverse_dynamics (PD + gravity's call)
        if fast is not None:
            out = np.empty(3)
            if fast(qa, out) == 0:  # type: ignore[operator]
                return out
        try:
            call, args = self._gravity_one
            try:
                self._mqa[:] = qa  # type: ignore[index]
            except (TypeError, ValueError):
                if len(qa) != 3:  # type: ignore[arg-type]
                    raise ValueError from None
                self._qa[...] = qa
            if call(*args) == 0:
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
    params = params if params is not None else load_params()
    key = (fingerprint(params), str(cache_dir))
    if key not in _LOADED:
        path, lib = build(params, cache_dir=cache_dir)
        try:
            _LOADED[key] = CModel(params, path, lib)
        except BuildError:
            if not is_binding_module(path):
                raise
            _LOADED[key] = CModel(params, path, lib, abi=True)  # it does not import here: its C in ABI mode

    return _LOADED[key]
