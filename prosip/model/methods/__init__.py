"""The motion methods: one protocol (:mod:`~prosip.model.methods.base`), one module a method,
and the registry by name (:mod:`~prosip.model.methods.registry`) that ``prosip generate``, the
leave-one-trial-out comparison and the workflow iterate over.

Modules: ``base`` (what a method is), ``prosip`` (ProSIP and its variants), ``promp`` (the
time-indexed ProMP), ``kernel_regression``, ``constant``, ``registry``.
"""

from prosip.model.methods.base import (
    FeaturesTable,
    GeneratedMotion,
    Generator,
    Method,
    MethodSettings,
    SubModelFiles,
)
from prosip.model.methods.registry import METHODS, held_out_methods, method_named

__all__ = [
    "METHODS",
    "FeaturesTable",
    "GeneratedMotion",
    "Generator",
    "Method",
    "MethodSettings",
    "SubModelFiles",
    "held_out_methods",
    "method_named",
]
