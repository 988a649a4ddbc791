"""Every motion method by name, in the order the comparison tables list them.

Adding a method is one module with a :class:`~prosip.model.methods.base.Method` subclass and
one line below (README, "Adding a method").
"""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType

from prosip.errors import ConfigError
from prosip.model.methods.base import Method
from prosip.model.methods.constant import Constant
from prosip.model.methods.kernel_regression import KernelRegressionMethod
from prosip.model.methods.promp import TimeIndexedProMP
from prosip.model.methods.prosip import Prosip, ProsipVariant

__all__ = ["METHODS", "held_out_methods", "method_named"]


def _by_name(*methods: Method) -> Mapping[str, Method]:
    named = {method.name: method for method in methods}
    if len(named) != len(methods):
        raise ValueError(f"two methods share a name: {[m.name for m in methods]}")
    return MappingProxyType(named)


METHODS: Mapping[str, Method] = _by_name(
    Prosip(),
    ProsipVariant("object", "paper"),
    ProsipVariant("object", "intent"),
    ProsipVariant("tool", "paper"),
    ProsipVariant("tool", "intent"),
    TimeIndexedProMP(),
    KernelRegressionMethod(),
    Constant(),
)
"""The registered methods by name."""


def method_named(name: str) -> Method:
    """The registered method ``name``.

    Raises:
        ConfigError: no method has that name (the message lists them).
    """
    if name not in METHODS:
        raise ConfigError(f"no method {name!r}; the methods are {', '.join(METHODS)}")
    return METHODS[name]


def held_out_methods() -> tuple[Method, ...]:
    """The methods the leave-one-trial-out comparison scores, in registry order."""
    return tuple(method for method in METHODS.values() if method.held_out)
