"""The several-bodies comparison written out: ``arms.json``, ``arms.md``, ``arms.html``
and ``fig5-arms.png`` (see ``likeme.experiments.arms``)."""

from __future__ import annotations

import html
import json
from pathlib import Path
from typing import Any

import cv2
import numpy as np

from likeme.base.errors import DataError
from likeme.base.files import write_atomic
from likeme.experiments.table1 import APPROACHES

__all__ = ["write_arms", "arms_markdown", "side_by_side"]

WHITE = 255        # padding of figures of different heights
TITLE_HEIGHT = 40  # [px] the band above each figure with its arm's name


def _choice(c: dict[str, Any]) -> str:
    act = c["action"] or "nothing"
    return f"ask ({act}, {c['reason']})" if c["ask"] else f"{act} ({c['p_success']:.2f})"


def _rate(v: float | None) -> str:
    return "–" if v is None else f"{v:.2f}"


def arms_markdown(rows: list[dict[str, Any]], arms: list[str], *, tau: float,
                  tables: dict[str, str]) -> str:
    """The comparison as Markdown: the decisions, the executed success, each Table I."""
    lines = [f"# One person, several bodies (tau = {tau})", "",
             "Each arm's decision for the same demonstration (its action with the predicted "
             "success, or ask with the action it would have taken and why); **differ**: "
             "the bodies decide differently.", "",
             "| kind | demonstration | " + " | ".join(arms) + " | differ |",
             "|---|---|" + "---|" * len(arms) + "---|"]
    for r in rows:
        cells = [_choice(r["arms"][a]) for a in arms]
        lines.append(f"| {r['kind']} | {r['initial']} → {r['final']} | " + " | ".join(cells)
                     + f" | {'**yes**' if r['differ'] else ''} |")
    lines += ["", "Executed success per arm (mean over the demonstration motions): "
              + " / ".join(APPROACHES) + ".", "",
              "| kind | demonstration | " + " | ".join(arms) + " |",
              "|---|---|" + "---|" * len(arms)]
    for r in rows:
        cells = [" / ".join(_rate(r["arms"][a]["executed"][k]) for k in APPROACHES)
                 for a in arms]
        lines.append(f"| {r['kind']} | {r['initial']} → {r['final']} | "
                     + " | ".join(cells) + " |")
    for arm in arms:
        lines += ["", f"## {arm}", "", tables[arm].replace("# Table I", "### Table I", 1)]
    return "\n".join(lines).rstrip() + "\n"


def side_by_side(images: list[Path], path: Path, *, titles: list[str]) -> Path:
    """The PNG figures ``images`` in one row, each under its title (shorter ones padded
    white), at ``path``."""
    read = []
    for p in images:
        im = cv2.imread(str(p), cv2.IMREAD_COLOR)
        if im is None:
            raise DataError(f"{p}: cannot read the figure")
        read.append(im)
    height = max(im.shape[0] for im in read)
    padded = []
    for im, title in zip(read, titles, strict=True):
        band = np.full((TITLE_HEIGHT, im.shape[1], 3), WHITE, dtype=np.uint8)
        cv2.putText(band, title, (10, TITLE_HEIGHT - 12), cv2.FONT_HERSHEY_SIMPLEX, 1.0,
                    (0, 0, 0), 2, cv2.LINE_AA)
        padded.append(np.vstack([band, np.pad(im, ((0, height - im.shape[0]), (0, 0), (0, 0)),
                                              constant_values=WHITE)]))
    ok, png = cv2.imencode(".png", np.hstack(padded))
    if not ok:
        raise DataError(f"{path}: OpenCV could not encode the figure")
    write_atomic(path, png.tobytes())
    return path


def _html(markdown_tables: str, arms: list[str]) -> str:
    links = " · ".join(f'<a href="{html.escape(a)}/report.html">{html.escape(a)}</a>'
                       for a in arms)
    return ("<!doctype html><meta charset='utf-8'><title>One person, several bodies</title>"
            "<style>body{font-family:sans-serif;max-width:80em;margin:auto}"
            "pre{white-space:pre-wrap}</style>"
            f"<h1>One person, several bodies</h1><p>Each arm's own report: {links}</p>"
            "<h2>The self-models (Fig. 5 per arm)</h2>"
            "<img src='fig5-arms.png' style='max-width:100%'>"
            f"<h2>Decisions and executed success</h2><pre>{html.escape(markdown_tables)}</pre>")


def write_arms(out: Path, *, runs: dict[str, Any], rows: list[dict[str, Any]],
               tau: float) -> dict[str, Path]:
    """Write the comparison files into ``out``; returns name -> path."""
    arms = list(runs)
    tables = {a: (out / a / "table1.md").read_text(encoding="utf-8") for a in arms}
    md = arms_markdown(rows, arms, tau=tau, tables=tables)
    files = {"arms.json": out / "arms.json", "arms.md": out / "arms.md",
             "arms.html": out / "arms.html"}
    data = {"tau": tau, "arms": arms, "rows": rows,
            "table1": {a: json.loads((out / a / "table1.json").read_text(encoding="utf-8"))
                       for a in arms}}
    write_atomic(files["arms.json"], json.dumps(data, indent=1) + "\n")
    write_atomic(files["arms.md"], md)
    files["fig5-arms.png"] = side_by_side([runs[a].files["fig5"] for a in arms],
                                          out / "fig5-arms.png", titles=arms)
    write_atomic(files["arms.html"], _html(md, arms))
    return files
