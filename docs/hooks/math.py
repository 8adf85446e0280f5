"""MkDocs hook: LaTeX to MathML at build time (latex2mathml), so that equations need no
JavaScript and no network: browsers render MathML themselves.

``$$ ... $$`` on lines of their own is a displayed equation; ``\\( ... \\)`` is inline.
Fenced code is left alone.
"""

from __future__ import annotations

import re

from latex2mathml.converter import convert

__all__ = ["render", "on_page_markdown"]

_FENCE = re.compile(r"^(`{3,}|~{3,}).*?^\1[ \t]*$", re.M | re.S)
_BLOCK = re.compile(r"^[ \t]*\$\$\s*\n(.+?)\n[ \t]*\$\$[ \t]*$", re.M | re.S)
_INLINE = re.compile(r"\\\((.+?)\\\)")


def _math(latex: str, display: str) -> str:
    return convert(" ".join(latex.split()), display=display)


def _prose(text: str) -> str:
    text = _BLOCK.sub(lambda m: '\n<div class="math">' + _math(m.group(1), "block")
                      + "</div>\n", text)
    # in a span: Python-Markdown takes a line that starts with <math> for an HTML block
    return _INLINE.sub(lambda m: '<span class="math">' + _math(m.group(1), "inline")
                       + "</span>", text)


def render(markdown: str) -> str:
    """``markdown`` with its equations as MathML."""
    out, at = [], 0
    for m in _FENCE.finditer(markdown):
        out += [_prose(markdown[at:m.start()]), m.group(0)]
        at = m.end()
    out.append(_prose(markdown[at:]))
    return "".join(out)


def on_page_markdown(markdown: str, page, config, files) -> str:  # noqa: ANN001
    return render(markdown)
