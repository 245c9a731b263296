r"""The cache of compiled libraries: :func:`build` generates the C of a parameter set
(:func:`icaro.codegen.emit.generate`) and compiles it with the machine's C compiler
(:mod:`.compiler`: ``$CC``, else ``cc``; :data:`~.compiler.CFLAGS`, and ``-march=native`` where the
compiler takes it: :func:`~.compiler.native_flags`) into a cache folder that icaro owns; what
:func:`icaro.codegen.model.load` binds (its :class:`~icaro.codegen.model.CModel` mirrors
:mod:`icaro.paper`).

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
import hashlib
import io
import json
import os
import shutil
import sys
import sysconfig
import tempfile
from pathlib import Path

import cffi

from .._output import read_marker, recorded_files, rename_no_replace, sha256
from ..errors import OutputError
from ..paper.dynamics import VARIANTS
from ..params import Params
from .emit import Library, generate
from .compiler import BuildError, compile_shared, compiler, library_flags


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


def default_cache_dir() -> Path:
    """Where compiled libraries go unless told: $ICARO_CACHE_DIR, $XDG_CACHE_HOME/icaro, ~/.cache/icaro."""
    if os.environ.get("ICARO_CACHE_DIR"):
        return Path(os.environ["ICARO_CACHE_DIR"])
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "icaro"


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
