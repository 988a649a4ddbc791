"""The ProSIP model (paper Section V): RBF features, EM training, conditioning, aggregation.

Modules: ``config`` (settings), ``data`` (feature table to arrays), ``basis`` (RBFs),
``latent`` (layout of z), ``linalg`` (SPD helpers), ``em`` (E/M steps, likelihood, NIW prior,
schedule), ``prosip`` (the N + 1 sub-models), ``record`` (the sub-model file format),
``conditioning`` (eqs. 9-10), ``aggregation`` (eq. 12), ``baselines`` (time-indexed ProMP,
kernel regression, the constant), ``evaluation`` (held-out scores and their settings),
``methods`` (every motion method behind one protocol, registered by name), ``held_out`` (the
leave-one-trial-out comparison of the registered methods).
"""

from prosip.model.aggregation import Motion, generate
from prosip.model.config import ModelConfig
from prosip.model.prosip import ProSIPModel, SubModel, train

__all__ = ["ModelConfig", "Motion", "ProSIPModel", "SubModel", "generate", "train"]
