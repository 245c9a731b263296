"""The compiled library of a parameter set in Python: :class:`CModel`, whose methods mirror
:mod:`icaro.paper` (the same arguments, units, shapes and errors), over the cffi binding module the
cache holds (:mod:`.build`) or, where it does not import, the plain shared library in cffi's ABI
mode; :func:`load` builds (once per machine) and binds (once per process)."""

from __future__ import annotations

import importlib.util
import os
from pathlib import Path

import cffi
import numpy as np

from .._arrays import as_motion, as_states, same_shape
from ..errors import IcaroError, InputError, ReachError
from ..paper.dynamics import VARIANTS, Forces
from ..paper.kinematics import check_reach
from ..paper.regressor import N_STANDARD
from ..params import Params, load_params
from .emit import RETURN_CODES, Library, fingerprint
from .build import _suffix, build, is_binding_module
from .compiler import BuildError


_CODES = {value: name for name, value, _ in RETURN_CODES}
"""Return code -> its name (the suffix of the C macro)."""


def _import_extension(path: Path, name: str):  # noqa: ANN202 (a module)
    """The extension module ``name`` of the file ``path`` (not put in ``sys.modules``)."""
    spec = importlib.util.spec_from_file_location(name, path)
    try:
        module = importlib.util.module_from_spec(spec)  # type: ignore[arg-type]
        spec.loader.exec_module(module)  # type: ignore[union-attr]
    except (ImportError, OSError) as exc:
        raise BuildError(f"codegen: cannot load {path} ({exc})") from None
    return module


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
