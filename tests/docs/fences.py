"""The documentation's code examples, found and run as a reader would run them.

The convention, for README.md and every page under docs/:

- ```python blocks of one page run in order in one namespace, in a temporary working
  directory (the checkout's ``examples/`` folder is linked into it);
- ```bash blocks run through a real shell (``bash -e``) in the same directory, with the
  ``likeme`` command on PATH; a page's python and bash blocks run in document order;
- a ```console-output block right after a python or bash block is what it prints: each of
  its lines must appear in the output, in order (``...`` inside a line matches anything);
- ```text, ```toml, ```json and the rest are not run;
- ``<!-- test: slow -->`` anywhere in a page marks the page's test ``slow``.

Fences are found with markdown-it-py, the CommonMark parser.
"""

from __future__ import annotations

import contextlib
import io
import os
import re
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

from markdown_it import MarkdownIt

__all__ = ["Block", "RUN", "blocks", "is_slow", "run_page", "match_output"]

#: the fence languages that run
RUN = ("python", "bash")
#: the fence language that states a block's output
OUTPUT = "console-output"
SLOW = "<!-- test: slow -->"
#: [s] one shell block that runs longer than this has hung
SHELL_TIMEOUT = 600
ROOT = Path(__file__).resolve().parents[2]


@dataclass(frozen=True)
class Block:
    lang: str
    source: str
    line: int              # 1-based line of the opening fence
    expect: str | None     # the console-output block that follows, if any


def blocks(text: str) -> list[Block]:
    """The page's runnable blocks, each with the output block that follows it."""
    fences = [t for t in MarkdownIt("commonmark").parse(text) if t.type == "fence"]
    found: list[Block] = []
    for i, tok in enumerate(fences):
        lang = tok.info.split()[0] if tok.info.strip() else ""
        if lang not in RUN:
            continue
        nxt = fences[i + 1] if i + 1 < len(fences) else None
        expect = None
        if nxt is not None and nxt.info.split()[:1] == [OUTPUT] and tok.map and nxt.map:
            between = text.splitlines()[tok.map[1]:nxt.map[0]]
            if not any(line.strip() for line in between):
                expect = nxt.content
        found.append(Block(lang, tok.content, (tok.map[0] + 1) if tok.map else 0, expect))
    return found


def is_slow(text: str) -> bool:
    return SLOW in text


def match_output(output: str, expect: str) -> str | None:
    """None when every line of ``expect`` appears in ``output`` in order; else the first
    expected line that does not."""
    lines = [" ".join(line.split()) for line in output.splitlines()]
    at = 0
    for want in (" ".join(w.split()) for w in expect.splitlines()):
        if not want:
            continue
        pattern = re.compile(".*".join(re.escape(part.strip()) for part in want.split("...")))
        while at < len(lines) and not pattern.search(lines[at]):
            at += 1
        if at == len(lines):
            return want
        at += 1
    return None


def _env() -> dict[str, str]:
    env = dict(os.environ)
    env["PATH"] = os.pathsep.join([str(Path(sys.executable).parent), env.get("PATH", "")])
    env["PYTHONPATH"] = os.pathsep.join(
        p for p in (str(ROOT), env.get("PYTHONPATH", "")) if p)
    env.setdefault("MUJOCO_GL", "egl")
    return env


def _run_python(block: Block, namespace: dict, where: str) -> str:
    out = io.StringIO()
    code = compile(block.source, where, "exec")
    with contextlib.redirect_stdout(out):
        exec(code, namespace)  # noqa: S102 - running the documentation is the point
    return out.getvalue()


def _run_bash(block: Block, cwd: Path, where: str) -> str:
    done = subprocess.run(["bash", "-e", "-c", block.source], cwd=cwd, env=_env(),
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          timeout=SHELL_TIMEOUT)
    output = done.stdout
    if done.returncode:
        raise AssertionError(f"{where}: exit status {done.returncode}\n{block.source}\n"
                             f"--- output ---\n{output[-4000:]}")
    return output


def run_page(page: Path, workdir: Path) -> int:
    """Run every example of ``page`` in ``workdir``; the number of blocks run."""
    text = page.read_text(encoding="utf-8")
    (workdir / "examples").symlink_to(ROOT / "examples")
    namespace: dict = {"__name__": "__docs__"}
    rel = page.relative_to(ROOT) if page.is_relative_to(ROOT) else page
    found = blocks(text)
    old = Path.cwd()
    os.chdir(workdir)
    sys.path.insert(0, str(workdir))
    try:
        for block in found:
            where = f"{rel}:{block.line}"
            if block.lang == "python":
                output = _run_python(block, namespace, where)
            else:
                output = _run_bash(block, workdir, where)
            if block.expect is not None:
                missing = match_output(output, block.expect)
                assert missing is None, (f"{where}: the output lacks {missing!r}\n"
                                         f"--- output ---\n{output[-4000:]}")
    finally:
        sys.path.remove(str(workdir))
        os.chdir(old)
    return len(found)
