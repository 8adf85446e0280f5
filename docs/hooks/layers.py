"""MkDocs hook: the layer table of the Development page, read from the test that enforces
it (``tests/test_layers.py``: ``LAYERS`` and ``THIRD_PARTY``), so that the page shows the
rule the suite checks.

The marker ``<!-- likeme-layers -->`` becomes a table: layer number, the parts of the
package in it, and what third-party packages a low layer may import.
"""

from __future__ import annotations

import ast
from pathlib import Path

__all__ = ["MARKER", "layers_markdown", "on_page_markdown"]

MARKER = "<!-- likeme-layers -->"
TEST = Path("tests") / "test_layers.py"


def _constants(path: Path) -> dict[str, object]:
    found: dict[str, object] = {}
    for node in ast.parse(path.read_text(encoding="utf-8")).body:
        target: ast.expr
        if isinstance(node, ast.AnnAssign) and node.value is not None:
            target, value = node.target, node.value
        elif isinstance(node, ast.Assign):
            target, value = node.targets[0], node.value
        else:
            continue
        if isinstance(target, ast.Name) and target.id in ("LAYERS", "THIRD_PARTY"):
            found[target.id] = ast.literal_eval(value)
    return found


def layers_markdown(root: Path) -> str:
    """The table of ``LAYERS`` (lowest first) with each low layer's allowed imports."""
    consts = _constants(root / TEST)
    layers: dict[str, int] = consts.get("LAYERS", {})  # type: ignore[assignment]
    third: dict[str, set[str]] = consts.get("THIRD_PARTY", {})  # type: ignore[assignment]
    by_level: dict[int, list[str]] = {}
    for part, level in layers.items():
        by_level.setdefault(level, []).append(part)
    lines = ["| layer | parts | may import besides the standard library and lower layers |",
             "|---|---|---|"]
    for level in sorted(by_level):
        parts = by_level[level]
        allowed = sorted({a for p in parts for a in third.get(p, ())})
        lines.append(f"| {level} | {', '.join(f'`{p}`' for p in parts)} | "
                     f"{', '.join(f'`{a}`' for a in allowed) if allowed else 'anything'} |")
    return "\n".join(lines) + "\n"


def on_page_markdown(markdown: str, page, config, files) -> str:  # noqa: ANN001
    if MARKER not in markdown:
        return markdown
    root = Path(config["config_file_path"]).resolve().parent
    return markdown.replace(MARKER, layers_markdown(root))
