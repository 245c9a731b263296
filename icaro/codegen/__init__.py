"""The paper's model as generated C: a self-contained C99 library of one parameter set, and its Python binding.

Needs CasADi (the extra ``codegen``) and a C compiler; ``icaro.paper`` never imports this package.

- :mod:`.trace`: the model's own single-state code (:mod:`icaro.paper`) run on CasADi symbols,
  one expression graph per generated function (the regressor as the exact derivative ∂τ/∂π);
- :mod:`.emit`: the graphs written as C99 (a header and a source, libm only), with the reach and
  finiteness checks reported by return codes, batch entry points and the operation counts;
- :mod:`.build`: compiling into icaro's cache and the cffi binding, :func:`load` -> :class:`CModel`;
- :mod:`.bench`: the C timing harness behind the ``codegen_*`` figures of ``icaro bench``.

``icaro codegen [--params FILE] --out DIR [--build]`` writes the library to a folder.
"""

from .build import build
from .compiler import BuildError
from .model import CModel, load
from .emit import RETURN_CODES, Library, generate

__all__ = ["RETURN_CODES", "BuildError", "CModel", "Library", "build", "generate", "load"]
