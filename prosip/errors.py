"""The one exception hierarchy of prosip.

Every message says what was wrong, where (file, row, column, vertex, path index) and what is
valid, so that a user can fix the input without reading the code.
"""

from __future__ import annotations

from pathlib import Path

__all__ = [
    "ConfigError",
    "InputFormatError",
    "MeshError",
    "ModelError",
    "OutputError",
    "ProsipError",
    "ReachError",
    "SchemaError",
    "SettingError",
    "SimulationError",
    "TimingError",
]


class ProsipError(Exception):
    """Base class of every error prosip raises on bad input or an impossible request.

    Args:
        message: what is wrong and what would be valid.
        path: the file the fault is in, if any.
        row: the 1-based line (or table row) of the fault in that file, if known.
    """

    def __init__(self, message: str, *, path: str | Path | None = None, row: int | None = None):
        self.message = message
        self.path = None if path is None else Path(path)
        self.row = row
        super().__init__(self._format())

    def located(self, path: str | Path) -> ProsipError:
        """This error naming ``path`` as the file it is in, unless it already names one."""
        if self.path is not None:
            return self
        # __new__ and the attributes, not copy.copy: subclasses' __init__ take other arguments
        located = type(self).__new__(type(self))
        located.__dict__.update(self.__dict__)
        located.path = Path(path)
        located.args = (located._format(),)
        return located

    def _format(self) -> str:
        where = ""
        if self.path is not None:
            where = f"{self.path}"
            if self.row is not None:
                where += f", row {self.row}"
            where += ": "
        return where + self.message


class InputFormatError(ProsipError):
    """A tracking export or table does not have the expected layout or content."""


class SchemaError(InputFormatError):
    """A table's stored schema is not the one its reader expects: another table kind, another
    schema version, or a column of another type or unit."""


class MeshError(ProsipError):
    """A mesh is empty, non-finite or otherwise unusable."""


class ConfigError(ProsipError):
    """A configuration or dataset description is invalid."""


class SettingError(ConfigError):
    """A setting has a wrong type or value, or is unknown.

    Args:
        key: the setting's name (``cutoff_hz``; ``""`` for the settings as a whole).
        problem: what is wrong with it and what is valid (``is nan; it must be finite``).
        owner: where the settings are (``filter``, ``simulation.scene``); the message is
            ``<owner>.<key> <problem>``.
    """

    def __init__(self, key: str, problem: str, *, owner: str = ""):
        self.key = key
        self.problem = problem
        self.owner = owner
        super().__init__(f"{'.'.join(part for part in (owner, key) if part)} {problem}")


class ModelError(ProsipError):
    """A model cannot be trained, conditioned or loaded."""


class ReachError(ProsipError):
    """A pose cannot be reached."""


class TimingError(ProsipError):
    """No timing of a path exists within the robot's limits."""


class SimulationError(ProsipError):
    """A simulation cannot be run, or its run is not a result (it went unstable)."""


class OutputError(ProsipError):
    """An output cannot be written (a read-only folder, a parent that is a file, a full disk)."""
