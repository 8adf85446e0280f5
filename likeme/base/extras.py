"""Optional dependencies: import one, or say in one line which extra installs it."""

from __future__ import annotations

import importlib
from types import ModuleType

from likeme.base.errors import LikemeError

__all__ = ["MissingExtraError", "require"]


class MissingExtraError(LikemeError, ImportError):
    """An optional dependency is not installed; the message names the extra to install."""


def require(module: str, *, extra: str, what: str) -> ModuleType:
    """``module`` imported, or MissingExtraError naming ``what`` needs it and the extra
    (``pip install 'likeme[extra]'``) that brings it."""
    try:
        return importlib.import_module(module)
    except ImportError as exc:
        missing = exc.name or module
        raise MissingExtraError(
            f"{what} needs {missing!r}, which is not installed; install the {extra!r} extra: "
            f"pip install 'likeme[{extra}]'") from None
