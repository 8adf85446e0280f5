"""The built site: every internal link, anchor and image resolves; the generated
references hold every command, flag and public module."""

from __future__ import annotations

import argparse
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlsplit

from tests.docs.conftest import ROOT

#: (tag, attribute) pairs that point at another file of the site
LINKS = {("a", "href"), ("img", "src"), ("link", "href"), ("script", "src"),
         ("source", "src")}


class _Page(HTMLParser):
    def __init__(self) -> None:
        super().__init__()
        self.ids: set[str] = set()
        self.refs: list[tuple[str, str]] = []   # (tag, url)

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        for name, value in attrs:
            if name in ("id", "name") and value:
                self.ids.add(value)
            if (tag, name) in LINKS and value is not None:
                self.refs.append((tag, value))


def _parse(path: Path) -> _Page:
    page = _Page()
    page.feed(path.read_text(encoding="utf-8"))
    return page


def _target(site: Path, page: Path, url: str) -> tuple[Path, str] | None:
    parts = urlsplit(url)
    if parts.scheme or parts.netloc or url.startswith(("mailto:", "javascript:")):
        return None
    path = unquote(parts.path)
    if not path:
        return page, parts.fragment
    target = (site / path.lstrip("/")) if path.startswith("/") else (page.parent / path)
    target = target.resolve()
    if target.is_dir():
        target = target / "index.html"
    return target, unquote(parts.fragment)


def _broken(site: Path) -> list[str]:
    pages = {p.resolve(): _parse(p) for p in site.rglob("*.html")}
    broken = []
    for path, page in pages.items():
        where = path.relative_to(site.resolve())
        for tag, url in page.refs:
            found = _target(site, path, url)
            if found is None:
                continue
            target, fragment = found
            if not target.exists():
                broken.append(f"{where}: <{tag}> {url}: no such file")
            elif fragment and target.suffix == ".html":
                ids = pages[target].ids if target in pages else _parse(target).ids
                if fragment not in ids:
                    broken.append(f"{where}: <{tag}> {url}: no anchor #{fragment}")
    return broken


def test_every_internal_link_anchor_and_image_resolves(built_site: Path) -> None:
    assert len(list(built_site.rglob("*.html"))) > 20
    assert _broken(built_site) == []


def test_the_checker_finds_a_broken_link_and_anchor(tmp_path: Path) -> None:
    (tmp_path / "a").mkdir()
    (tmp_path / "a" / "index.html").write_text(
        '<h2 id="here">x</h2><a href="#here">ok</a><a href="../b/">b</a>'
        '<a href="#gone">bad</a><img src="pic.png"><a href="https://example.org/">out</a>')
    (tmp_path / "b").mkdir()
    (tmp_path / "b" / "index.html").write_text('<a href="../a/#nowhere">x</a>')
    assert sorted(_broken(tmp_path)) == [
        "a/index.html: <a> #gone: no anchor #gone",
        "a/index.html: <img> pic.png: no such file",
        "b/index.html: <a> ../a/#nowhere: no anchor #nowhere",
    ]


def test_the_cli_reference_has_every_command_and_flag(built_site: Path) -> None:
    from likeme.cli import build_parser

    text = (built_site / "reference" / "cli" / "index.html").read_text(encoding="utf-8")
    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    for name, parser in sub.choices.items():
        assert f'id="likeme-{name}"' in text, name
        for action in parser._actions:
            if isinstance(action, argparse._HelpAction):
                continue
            for flag in action.option_strings:
                assert f"<code>{flag}</code>" in text, (name, flag)


def test_the_api_reference_has_every_public_module(built_site: Path) -> None:
    import importlib.util
    import sys

    spec = importlib.util.spec_from_file_location("api_hook", ROOT / "docs/hooks/api_reference.py")
    assert spec and spec.loader
    hook = importlib.util.module_from_spec(spec)
    sys.modules["api_hook"] = hook
    spec.loader.exec_module(hook)
    found = hook.public_modules(ROOT)
    assert {"likeme", "likeme.core", "likeme.perception"} <= {n for n, _, _ in found}
    for name, _, _ in found:
        page = built_site / "reference" / "api" / name / "index.html"
        assert page.exists(), name
    where = hook._exports(ROOT / "likeme/core/__init__.py")[1]["decide"]   # decide's module
    page = (built_site / "reference/api" / where / "index.html").read_text("utf-8")
    assert f'id="{where}.decide"' in page
    core = (built_site / "reference/api/likeme.core/index.html").read_text("utf-8")
    assert f'href="../{where}/#{where}.decide"' in core   # the package links to it
