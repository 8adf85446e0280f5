"""MkDocs hook: the API reference, generated from the package itself.

Every public module of ``likeme`` (no part of its name starts with ``_``, it declares
``__all__``; the ``likeme.commands`` modules are the CLI and have their own page) gets a
page ``reference/api/<module>.md`` rendered by mkdocstrings, and a package's page lists
the names it exports with a link to where each is defined. The modules are found by
walking the source tree, so moving or adding a module needs no change here.

The nav entry whose value is ``reference/api/index.md`` becomes a section holding the
index and one sub-section per package.
"""

from __future__ import annotations

import ast
from pathlib import Path

from mkdocs.structure.files import File

__all__ = ["API_INDEX", "public_modules", "on_config", "on_files"]

API_INDEX = "reference/api/index.md"
PACKAGE = "likeme"
SKIP = ("likeme.commands",)
_FOUND: list[tuple[str, Path, bool]] = []


def _exports(path: Path) -> tuple[list[str], dict[str, str], str]:
    """(``__all__``, name -> module it is imported from, first docstring line)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    names: list[str] = []
    origin: dict[str, str] = {}
    for node in tree.body:
        if isinstance(node, ast.Assign) and any(
                getattr(t, "id", None) == "__all__" for t in node.targets):
            try:
                names = [str(n) for n in ast.literal_eval(node.value)]
            except ValueError:
                names = []
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            for alias in node.names:
                origin[alias.asname or alias.name] = node.module
    doc = (ast.get_docstring(tree) or "").strip().split("\n\n")[0]
    return names, origin, " ".join(doc.split())


def public_modules(root: Path) -> list[tuple[str, Path, bool]]:
    """(dotted name, file, is a package) for every public module under ``root/likeme``."""
    found = []
    for path in sorted((root / PACKAGE).rglob("*.py")):
        rel = path.relative_to(root).with_suffix("")
        parts = list(rel.parts)
        is_pkg = parts[-1] == "__init__"
        if is_pkg:
            parts = parts[:-1]
        name = ".".join(parts)
        if any(p.startswith("_") for p in parts) or name.startswith(SKIP):
            continue
        if not _exports(path)[0]:
            continue
        found.append((name, path, is_pkg))
    return found


def _page(name: str, path: Path, is_pkg: bool, modules: set[str]) -> str:
    names, origin, _ = _exports(path)
    if not is_pkg:
        return f"# `{name}`\n\n::: {name}\n    options:\n      show_root_heading: false\n"
    lines = [f"# `{name}`", "", f"::: {name}", "    options:", "      show_root_heading: false",
             "      members: false", "", "Public names (import them from here):", ""]
    for n in names:
        where = origin.get(n)
        if where in modules and where != name:
            lines.append(f"- [`{n}`][{where}.{n}] (defined in [`{where}`][{where}])")
        else:
            lines.append(f"- `{n}`")
    return "\n".join(lines) + "\n"


def _index(found: list[tuple[str, Path, bool]]) -> str:
    lines = ["# API reference", "",
             "Generated from the docstrings of every public module of `likeme` "
             "(a module that declares `__all__`). Import a name from its package when "
             "the package exports it; the command line is in [the CLI reference](../cli.md).",
             "", "| module | what it is |", "|---|---|"]
    for name, path, _ in found:
        doc = _exports(path)[2].replace("|", "\\|")
        lines.append(f"| [`{name}`]({name}.md) | {doc} |")
    return "\n".join(lines) + "\n"


def _root(config) -> Path:  # noqa: ANN001
    return Path(config["config_file_path"]).resolve().parent


def _nav(found: list[tuple[str, Path, bool]]) -> list:
    groups: dict[str, list] = {}
    for name, _, _ in found:
        parts = name.split(".")
        group = ".".join(parts[:2]) if len(parts) > 1 else PACKAGE
        groups.setdefault(group, []).append({name: f"reference/api/{name}.md"})
    return [API_INDEX] + [{g: items} if len(items) > 1 else items[0]
                          for g, items in groups.items()]


def _replace(nav: list, found: list) -> bool:
    for i, item in enumerate(nav):
        if isinstance(item, dict):
            for key, value in item.items():
                if value == API_INDEX:
                    nav[i] = {key: _nav(found)}
                    return True
                if isinstance(value, list) and _replace(value, found):
                    return True
    return False


def on_config(config):  # noqa: ANN001, ANN201
    found = public_modules(_root(config))
    _FOUND[:] = found
    if config["nav"]:
        _replace(config["nav"], found)
    return config


def on_files(files, config):  # noqa: ANN001, ANN201
    found = _FOUND
    modules = {name for name, _, _ in found}
    files.append(File.generated(config, API_INDEX, content=_index(found)))
    for name, path, is_pkg in found:
        files.append(File.generated(config, f"reference/api/{name}.md",
                                    content=_page(name, path, is_pkg, modules)))
    return files
