"""Every dotted ``likeme.…`` name the README and the pages show in code resolves: a module
that imports, or an attribute of one (so a moved or renamed module fails here, not in a
reader's hands)."""

from __future__ import annotations

import importlib
import re

from tests.docs.conftest import ROOT

PAGES = [ROOT / "README.md"] + sorted(
    p for p in (ROOT / "docs").rglob("*.md") if "hooks" not in p.parts)
# `likeme.x.y` in inline code, or likeme.x.y at the start of a fenced code word;
# a MODULE:FACTORY robot spec counts by its module
_NAME = re.compile(r"(?<![\w./-])(likeme(?:\.[A-Za-z_]\w*)+)")


def resolves(name: str) -> bool:
    parts = name.split(".")
    for cut in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:cut]))
        except ModuleNotFoundError:
            continue
        try:
            for attr in parts[cut:]:
                obj = getattr(obj, attr)
        except AttributeError:
            return False
        return True
    return False


def test_every_likeme_name_in_the_docs_resolves() -> None:
    missing = []
    for page in PAGES:
        for n, line in enumerate(page.read_text(encoding="utf-8").splitlines(), 1):
            for name in _NAME.findall(line):
                if not resolves(name.rstrip(".")):
                    missing.append(f"{page.relative_to(ROOT)}:{n}: {name}")
    assert missing == []


def test_a_stale_name_is_found() -> None:
    assert resolves("likeme.core.decide") and resolves("likeme.learn")
    assert not resolves("likeme.act_or_ask") and not resolves("likeme.no_such_module.x")
