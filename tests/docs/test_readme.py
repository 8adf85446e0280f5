"""The README stays a short entry: at most 10 KB, the two commands, links that resolve."""

from __future__ import annotations

import re

from tests.docs.conftest import ROOT

#: [bytes] the README is an entry, the site is the manual
MAX_README = 10 * 1024

README = ROOT / "README.md"


def test_readme_is_short_and_names_the_two_commands() -> None:
    text = README.read_text(encoding="utf-8")
    assert len(text.encode()) <= MAX_README
    assert "make demo" in text and "make test" in text
    assert not re.search(r"\bround \d", text, re.I), "history belongs in commits"


def test_readme_links_and_pictures_resolve() -> None:
    text = README.read_text(encoding="utf-8")
    targets = re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", text)
    assert targets
    for target in targets:
        if "://" in target:
            continue
        assert (ROOT / target).exists(), target
