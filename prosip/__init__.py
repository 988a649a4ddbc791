"""ProSIP: Probabilistic Surface Interaction Primitives.

Learning surface-interaction skills (edge cleaning with a sponge) from tracked human
demonstrations, after the ProSIP paper. The package is layered: ``geometry`` (poses, meshes,
curvature) < ``dataset`` (Section IV: filtering, transformation, segmentation, projection,
features) < ``model`` (Section V) < ``robot`` < ``sim`` < ``viz``; ``synth`` builds the demo world,
``io`` reads and writes every file, ``cli`` ties them to the Snakemake workflow.
"""

from prosip.errors import ProsipError

__version__ = "0.1.0"

__all__ = ["ProsipError", "__version__"]
