"""The formats a model's goal network (likeme.io.network) is written in, by name: each a
writer of the Network as text and the file suffixes that imply it. ``likeme export
--format`` offers exactly these; a new format is its writer module and one entry here.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from likeme.base.errors import UnknownNameError
from likeme.base.files import write_atomic
from likeme.core import DataError, Model
from likeme.io.bif import to_bif, to_xmlbif
from likeme.io.network import Network, model_network

__all__ = ["NetworkFormat", "NETWORK_FORMATS", "BIF_FORMATS", "network_text", "format_for",
           "export_network"]


@dataclass(frozen=True)
class NetworkFormat:
    """A network file format: ``write`` gives the text of a Network; ``suffixes``: the
    file name endings that imply it (lower case, with the dot)."""

    write: Callable[[Network], str]
    suffixes: tuple[str, ...]


#: name -> format, the default (``network_text``'s) first.
NETWORK_FORMATS: dict[str, NetworkFormat] = {
    "bif": NetworkFormat(to_bif, (".bif",)),
    "xmlbif": NetworkFormat(to_xmlbif, (".xml", ".xmlbif", ".bifxml")),
}
#: The names, in order (``likeme export --format``'s choices).
BIF_FORMATS = tuple(NETWORK_FORMATS)
_SUFFIXES = {s: name for name, f in NETWORK_FORMATS.items() for s in f.suffixes}


def network_text(model: Model, *, fmt: str = BIF_FORMATS[0]) -> str:
    """``model``'s goal network as text in ``fmt`` (one of NETWORK_FORMATS)."""
    if fmt not in NETWORK_FORMATS:
        raise UnknownNameError("format", fmt, BIF_FORMATS)
    return NETWORK_FORMATS[fmt].write(model_network(model))


def format_for(path: str | Path) -> str:
    """The format a file name implies (its suffix, as NETWORK_FORMATS list them)."""
    suffix = Path(path).suffix.lower()
    if suffix not in _SUFFIXES:
        raise DataError(f"{path}: cannot tell the format from {suffix or '(no suffix)'!r}; "
                        f"give --format ({', '.join(BIF_FORMATS)}) or a suffix: "
                        f"{', '.join(_SUFFIXES)}")
    return _SUFFIXES[suffix]


def export_network(model: Model, path: str | Path, *, fmt: str | None = None) -> Path:
    """Write ``model``'s goal network to ``path`` atomically; ``fmt`` defaults to the one the
    suffix implies."""
    text = network_text(model, fmt=fmt or format_for(path))
    return write_atomic(path, text, what="network")
