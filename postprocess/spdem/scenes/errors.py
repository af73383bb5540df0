"""The one error type of the scene renderer: it names the parameter that is wrong."""

from __future__ import annotations


class SceneError(ValueError):
    """Bad scene input; ``param`` is the parameter (or scene/file) at fault."""

    def __init__(self, param: str, message: str) -> None:
        self.param = param
        super().__init__(f"parameter '{param}': {message}")
