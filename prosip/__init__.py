"""ProSIP: Probabilistic Surface Interaction Primitives.

Learning surface-interaction skills (edge cleaning with a sponge) from tracked human
demonstrations, after the ProSIP paper. Each package is a layer and imports only the ones below
it (``make lint`` checks it): ``errors``, ``settings`` < ``geometry`` < ``tables`` (contracts)
< ``io`` (file formats) < ``project`` (the dataset folder) < ``robot`` < ``dataset`` (Section IV),
``model`` (Section V), ``sim`` < ``synth`` (the demo world), ``viz`` < ``cli``.
"""

from prosip.errors import ProsipError

__version__ = "0.1.0"

__all__ = ["ProsipError", "__version__"]
