"""A goal network (likeme.io.network) as BIF or XMLBIF 0.3 text, the interchange formats
that pgmpy, pyAgrum, GeNIe, Weka and JavaBayes read (written by likeme.io.formats).

Probabilities are written with 17 significant digits, so a reader gets likeme's doubles
back exactly.
"""

from __future__ import annotations

import re
from itertools import product
from xml.sax.saxutils import escape

import numpy as np

from likeme.core import DataError
from likeme.io.network import Network

__all__ = ["to_bif", "to_xmlbif"]

_BIF_WORD = re.compile(r"[A-Za-z_-][A-Za-z0-9_-]*\Z")  # BIF's WORD token


def _num(p: float) -> str:
    return f"{float(p):.17g}"


def _rows(table: np.ndarray) -> str:
    return ", ".join(_num(p) for p in table)


def _check_words(net: Network) -> None:
    for v in net.variables:
        for name in (v.name, *v.states):
            if not _BIF_WORD.match(name):
                raise DataError(f"{v.name} value {name!r} is not a BIF word (letters, digits, "
                                "'_' and '-', not starting with a digit); use --format xmlbif")


def to_bif(net: Network) -> str:
    """The network as BIF text."""
    _check_words(net)
    out = [f"network {net.name} {{\n}}"]
    for v in net.variables:
        out.append(f"variable {v.name} {{\n  type discrete [ {len(v.states)} ] "
                   f"{{ {', '.join(v.states)} }};\n}}")
    for c in net.cpts:
        if not c.parents:
            out.append(f"probability ( {c.child} ) {{\n  table {_rows(c.table)};\n}}")
            continue
        lines = [f"probability ( {c.child} | {', '.join(c.parents)} ) {{"]
        values = [net.variable(p).states for p in c.parents]
        for idx in product(*(range(len(s)) for s in values)):
            label = ", ".join(values[j][i] for j, i in enumerate(idx))
            lines.append(f"  ({label}) {_rows(c.table[idx])};")
        out.append("\n".join(lines) + "\n}")
    return "\n".join(out) + "\n"


def to_xmlbif(net: Network) -> str:
    """The network as XMLBIF 0.3 text (each TABLE: parent configurations in order, the
    last parent fastest, the child's states fastest of all)."""
    out = ['<?xml version="1.0" encoding="UTF-8"?>', '<BIF VERSION="0.3">', "<NETWORK>",
           f"<NAME>{escape(net.name)}</NAME>"]
    for v in net.variables:
        out.append('<VARIABLE TYPE="nature">')
        out.append(f"  <NAME>{escape(v.name)}</NAME>")
        out += [f"  <OUTCOME>{escape(s)}</OUTCOME>" for s in v.states]
        out.append("</VARIABLE>")
    for c in net.cpts:
        out.append("<DEFINITION>")
        out.append(f"  <FOR>{escape(c.child)}</FOR>")
        out += [f"  <GIVEN>{escape(p)}</GIVEN>" for p in c.parents]
        out.append(f"  <TABLE>{' '.join(_num(p) for p in c.table.ravel())}</TABLE>")
        out.append("</DEFINITION>")
    out += ["</NETWORK>", "</BIF>"]
    return "\n".join(out) + "\n"
