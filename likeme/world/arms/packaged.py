"""Arm models shipped inside installed packages (the ``arms`` extra), found at run time.

Nothing is downloaded and nothing is copied: the package is located without importing it
(``importlib.util.find_spec``), and its MJCF files are read from where pip put them.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

from likeme.base.extras import MissingExtraError

__all__ = ["package_file", "EXTRA"]

EXTRA = "arms"


def package_file(package: str, relative: str, *, arm: str) -> Path:
    """The file ``relative`` inside installed ``package``; MissingExtraError naming the
    ``arms`` extra when the package (or the file in it) is not there."""
    try:
        spec = importlib.util.find_spec(package)
    except (ImportError, ValueError):
        spec = None
    roots = list(spec.submodule_search_locations or []) if spec is not None else []
    for root in roots:
        path = Path(root) / relative
        if path.is_file():
            return path
    found = "is not installed" if not roots else f"has no {relative}"
    raise MissingExtraError(f"the {arm!r} arm needs {package!r}, which {found}; install the "
                            f"{EXTRA!r} extra: pip install 'likeme[{EXTRA}]'")
