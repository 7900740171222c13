"""index.html of a report: the sections, read top to bottom, rendered by the jinja2 template
``templates/index.html.j2`` (styles inline; figures, stills and videos are files beside it)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from wpgen.report.figure import Figure
from wpgen.report.tables import Table


@dataclass(frozen=True)
class Group:
    """The figures of one run in a section, shown side by side with the other runs'."""

    label: str
    figures: tuple[Figure, ...]
    notes: tuple[str, ...] = ()


@dataclass(frozen=True)
class Section:
    """One section of the report: a title, what it shows, the runs' figures side by side, tables and notes."""

    anchor: str
    title: str
    intro: str
    groups: tuple[Group, ...] = ()
    tables: tuple[Table, ...] = ()
    notes: tuple[str, ...] = field(default=())


def render_index(title: str, summary: dict[str, Any], sections: list[Section]) -> str:
    """The HTML text of index.html."""
    import jinja2

    env = jinja2.Environment(loader=jinja2.PackageLoader("wpgen.report", "templates"),
                             autoescape=jinja2.select_autoescape(["html", "j2"]), trim_blocks=True, lstrip_blocks=True,
                             undefined=jinja2.StrictUndefined)
    return env.get_template("index.html.j2").render(title=title, summary=summary, sections=sections)


__all__ = ["Group", "Section", "render_index"]
