"""One report figure: a matplotlib figure saved beside index.html as PNG and SVG, deterministically.

The same run gives byte-identical files: the Agg backend, fixed sizes and DPI, a fixed SVG hash salt,
text kept as text in the SVG and no dates or software versions in the metadata.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402

DPI = 100
"""Resolution of the PNG files [px per inch]."""

WIDTH = 8.0
"""Width of every plot [in]: 800 px in the PNG."""

STYLE: dict[Any, Any] = {
    "svg.hashsalt": "wpgen-report",
    "svg.fonttype": "none",
    "font.size": 9.0,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "legend.fontsize": 8.0,
    "legend.framealpha": 0.85,
    "figure.dpi": DPI,
    "savefig.dpi": DPI,
    "path.simplify": True,
}
"""matplotlib settings of every report figure."""

COLORS = {"planned": "#444444", "position": "#1f77b4", "open-loop": "#ff7f0e", "torque": "#2ca02c",
          "left": "#1f77b4", "right": "#d62728", "polygon": "#9ecae1", "limit": "#7f7f7f"}
"""Colours by meaning, the same in every figure."""


@dataclass(frozen=True)
class Figure:
    """A figure written into the report folder.

    Attributes:
        stem: File name without extension; the files are ``<stem>.png`` and ``<stem>.svg``
            (stills: only ``<stem>.png``; videos: ``<stem>.mp4``).
        title: Short title shown above it.
        caption: One line saying what to see.
        kind: "plot", "still" or "video".
    """

    stem: str
    title: str
    caption: str
    kind: str = "plot"

    @property
    def files(self) -> tuple[str, ...]:
        return {"plot": (f"{self.stem}.png", f"{self.stem}.svg"), "still": (f"{self.stem}.png",),
                "video": (f"{self.stem}.mp4",)}[self.kind]


def new_figure(rows: int, height_per_row: float = 2.2, *, sharex: bool = True, columns: int = 1):
    """A figure of `rows` x `columns` axes, WIDTH wide, with the report's style."""
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(rows, columns, figsize=(WIDTH, height_per_row * rows + 0.6), sharex=sharex,
                                 squeeze=False, layout="constrained")
    return fig, axes


def legend_above(fig, axes) -> None:
    """One legend above the plots with every labelled line of `axes` (once per label)."""
    seen: dict[str, object] = {}
    for ax in axes.flat:
        for handle, label in zip(*ax.get_legend_handles_labels()):
            seen.setdefault(label, handle)
    if seen:
        fig.legend(list(seen.values()), list(seen.keys()), loc="outside upper center", ncols=min(3, len(seen)),
                   fontsize=STYLE["legend.fontsize"], frameon=False)


def save(fig, folder: Path, stem: str, title: str, caption: str) -> Figure:
    """Write `fig` as ``<stem>.png`` and ``<stem>.svg`` into `folder` and close it."""
    with plt.rc_context(STYLE):
        fig.savefig(Path(folder) / f"{stem}.png", format="png", metadata={"Software": None})
        fig.savefig(Path(folder) / f"{stem}.svg", format="svg", metadata={"Date": None, "Creator": None})
    plt.close(fig)
    return Figure(stem, title, caption)


__all__ = ["COLORS", "DPI", "Figure", "STYLE", "WIDTH", "legend_above", "new_figure", "save"]
