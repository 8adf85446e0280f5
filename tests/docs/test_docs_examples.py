"""Every Python and shell example in README.md and docs/ runs, and prints what it shows."""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.docs.fences import blocks, is_slow, match_output, run_page

ROOT = Path(__file__).resolve().parents[2]
PAGES = [ROOT / "README.md"] + sorted(
    p for p in (ROOT / "docs").rglob("*.md") if "hooks" not in p.parts)


def _param(page: Path):  # noqa: ANN202
    marks = [pytest.mark.slow] if is_slow(page.read_text(encoding="utf-8")) else []
    return pytest.param(page, id=str(page.relative_to(ROOT)), marks=marks)


@pytest.mark.parametrize("page", [_param(p) for p in PAGES if blocks(p.read_text("utf-8"))])
def test_page_examples_run(page: Path, tmp_path: Path) -> None:
    assert run_page(page, tmp_path) > 0


def test_blocks_follow_the_convention() -> None:
    text = ("```python\nx = 1\n```\n\n```console-output\n1\n```\n\n```text\nnot run\n```\n"
            "```bash\necho hi\n```\n")
    found = blocks(text)
    assert [(b.lang, b.line, b.expect) for b in found] == [
        ("python", 1, "1\n"), ("bash", 12, None)]
    assert is_slow("a\n<!-- test: slow -->\n") and not is_slow("a")


def test_output_must_match_in_order() -> None:
    assert match_output("a\nb  c\nd\n", "b c\nd") is None
    assert match_output("P = 0.4000 (tau 0.5)\n", "P = ... (tau 0.5)") is None
    assert match_output("a\nb\n", "b\na") == "a"
    assert match_output("a\n", "z") == "z"


def test_a_stale_example_fails(tmp_path: Path) -> None:
    page = tmp_path / "page.md"
    page.write_text("```python\nimport likeme\nlikeme.act_or_ask\n```\n", encoding="utf-8")
    work = tmp_path / "work"
    work.mkdir()
    with pytest.raises(AttributeError):
        run_page(page, work)
    page.write_text("```bash\nlikeme no-such-command\n```\n", encoding="utf-8")
    other = tmp_path / "other"
    other.mkdir()
    with pytest.raises(AssertionError, match="exit status 2"):
        run_page(page, other)
