"""Built-in datasets shipped with likeme (read through importlib.resources)."""

from __future__ import annotations

from importlib import resources

__all__ = ["DATASETS", "dataset_text", "dataset_info"]

DATASETS: dict[str, str] = {
    "gambit": "gambit.csv",  # the paper's Gambit robot counts; attribution in data/gambit.md
}


def dataset_text(name: str) -> str:
    """The content of built-in dataset ``name`` (a counts CSV)."""
    return resources.files("likeme").joinpath("data", DATASETS[name]).read_text(encoding="utf-8")


def dataset_info(name: str) -> str:
    """The dataset's description and attribution (markdown)."""
    stem = DATASETS[name].rsplit(".", 1)[0]
    return resources.files("likeme").joinpath("data", stem + ".md").read_text(encoding="utf-8")
