"""The report's "Put it where I put it" section, from ``likeme reproduce --continuous``.

``continuous_html`` renders the experiment's summary (``continuous.json``: the final
position errors per method, predicted vs executed success per (kind, motion), the ECE
and the learning curve) with its two figures, expected beside the page
(``continuous_reliability.png``, ``continuous_learning.png``). ``section_if_ran`` gives
that section when an output folder holds the experiment's results, for ``report.html``.
"""

from __future__ import annotations

import html
import json
from pathlib import Path
from typing import Any

__all__ = ["cells_chance", "continuous_html", "section_if_ran", "RESULTS"]

#: The experiment's summary in its output folder.
RESULTS = "continuous.json"

_METHODS = {"continuous": "continuous model (GP self-model, goal a point)",
            "region": "region model (the count model's best action for the region)",
            "copy": "trajectory copying (the seen displacement repeated)"}


def _esc(x: Any) -> str:
    return html.escape(str(x), quote=False)


def continuous_html(s: dict[str, Any]) -> str:
    """The section's HTML for the summary ``s`` (``continuous.json``)."""
    rows = "".join(
        f"<tr><td>{_esc(r['kind'])}</td><td>{_esc(r['motion'])}</td>"
        f"<td>{_esc(_METHODS.get(r['method'], r['method']))}</td><td>{r['median_cm']:.2f}</td>"
        f"<td>{r['p90_cm']:.2f}</td><td>{r['success']:.2f}</td>"
        f"<td>{'' if r['help'] is None else format(r['help'], '.2f')}</td></tr>"
        for r in s["rows"])
    cells = "".join(
        f"<tr><td>{_esc(c['kind'])}</td><td>{_esc(c['motion'])}</td><td>{c['predicted']:.3f}"
        f"</td><td>{c['executed']:.3f}</td><td>{c['se']:.3f}</td>"
        f"<td>{'yes' if c['within_2se'] else '<b>no</b>'}</td></tr>" for c in s["cells"])
    beats = s.get("beats_both", {})
    curve = s.get("learning_curve") or []
    learning = ("" if not curve else
                "<h3>Learning curve</h3><img src=continuous_learning.png><table><tr><th>"
                "exploration trials per cell</th><th>median error [cm]</th></tr>"
                + "".join(f"<tr><td>{c['trials']}</td><td>{c['median_cm']:.2f}</td></tr>"
                          for c in curve) + "</table>")
    within = sum(c["within_2se"] for c in s["cells"])
    return (
        f"<h2>Put it where I put it</h2><p class=note>{s['demos']} seeded demonstrations "
        f"per kind and motion (robot: {_esc(s['robot'])}, seed {s['seed']}): the human puts "
        "the object at a random spot of a reachable region; the robot imitates from its own "
        f"start, after {s['trials']} exploration trials per (kind, start state, action). "
        f"Error: the true final position's distance from where the human put it; success: "
        f"within {s['tolerance'] * 100:g} cm; help: the continuous model would have asked "
        f"(tau {s['tau']}).</p><table><tr><th>kind</th><th>motion</th><th>method</th>"
        "<th>median error [cm]</th><th>90th pct [cm]</th><th>success</th><th>help</th></tr>"
        f"{rows}</table><p>The continuous model has the lowest median error in "
        f"{sum(beats.values())} of {len(beats)} (kind, motion) cells.</p>"
        "<h3>Predicted vs executed success</h3><img src=continuous_reliability.png>"
        "<table><tr><th>kind</th><th>motion</th><th>predicted</th><th>executed</th>"
        f"<th>s.e.</th><th>within 2 s.e.</th></tr>{cells}</table><p>Within two standard "
        f"errors in {within} of {len(s['cells'])} cells{_esc(cells_chance(s))}; expected "
        f"calibration error {s['ece']:.4f} ({len(s['bins'])} bins){_floor(s)}.</p>{learning}")


def cells_chance(s: dict[str, Any]) -> str:
    """The sentence's end on the cells a calibrated predictor has within ("" for a
    summary written before it was reported)."""
    c = s.get("cells_within_chance")
    if c is None:
        return ""
    return (f" (a perfectly calibrated predictor making these predictions has every cell "
            f"within with probability {c['every']:.2f}, and {c['expected']:.1f} within on "
            f"average)")


def _floor(s: dict[str, Any]) -> str:
    f = s.get("ece_floor")
    if not f:
        return ""
    return (f"; a perfectly calibrated predictor making these predictions has ECE "
            f"{f['mean']:.4f} on average (95 %: {f['upper']:.4f}), and one at least "
            f"{s['ece']:.4f} in a share {f['p_value']:.3f} of draws")


def section_if_ran(out: str | Path) -> str | None:
    """The section when ``out`` holds the experiment's ``continuous.json``; else None."""
    path = Path(out) / RESULTS
    if not path.is_file():
        return None
    return continuous_html(json.loads(path.read_text(encoding="utf-8")))
