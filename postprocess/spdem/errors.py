"""Error type raised for bad input files (missing, empty, malformed, missing columns).

Every reader in spdem raises :class:`SpdemInputError` with a message that names the
file and, where it applies, the column, so the command line can print it as one line
and exit with code 2.
"""

from __future__ import annotations

from os import PathLike

__all__ = ["SpdemInputError"]


class SpdemInputError(ValueError):
    """Bad input: missing or empty file, no frames or tables, or a missing column.

    Attributes
    ----------
    path:
        The file the problem is in (``None`` if not tied to a file).
    column:
        The column that was asked for and is absent (``None`` if not a column problem).
    """

    def __init__(
        self,
        message: str,
        path: str | PathLike[str] | None = None,
        column: str | None = None,
    ) -> None:
        self.path = None if path is None else str(path)
        self.column = column
        prefix = f"{self.path}: " if self.path is not None else ""
        super().__init__(prefix + message)
