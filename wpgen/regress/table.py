"""The tables `wpgen regress` prints (rich): one row per scenario, then the metrics that moved.

stdout: the tables, notes and a one-line summary. stderr: one line per problem, naming the scenario,
the stage and the metric (what fails the run).
"""

from __future__ import annotations

from rich.console import Console
from rich.markup import escape
from rich.table import Table

from wpgen.regress.baseline import Check
from wpgen.regress.metrics import METRICS, format_value
from wpgen.regress.regression import RegressionReport, ScenarioReport

_VERDICT_STYLE = {"ok": "green", "regressed": "bold red", "missing": "bold red", "improved": "cyan", "new": "yellow"}


def _stage_cell(report: ScenarioReport, stage: str) -> str:
    outcome = report.outcomes.get(stage)
    if outcome is None:
        return ""
    if outcome.status == "unavailable":
        return "[dim]n/a[/]"
    if outcome.status == "failed":
        return "[bold red]failed[/]"
    if outcome.metrics.get("fell"):
        return f"[bold red]fell[/] {outcome.wall_time:.1f} s"
    if outcome.metrics.get("lost"):
        return f"[bold red]lost[/] {outcome.wall_time:.1f} s"
    return f"ok {outcome.wall_time:.1f} s"


def _result_cell(report: ScenarioReport, update: bool) -> str:
    if report.failed:
        return f"[bold red]FAIL[/] ({len(report.problems)})"
    if update:
        return "written" if report.written else "kept"
    better = len(report.improvements())
    return "[green]pass[/]" + (f" ({better} better)" if better else "")


def _tolerance(check: Check) -> str:
    metric = METRICS[check.stage][check.metric]
    return metric.tolerance_text()


def scenario_table(report: RegressionReport) -> Table:
    table = Table(title="wpgen regress" + (" --update" if report.update else ""), title_justify="left")
    table.add_column("scenario")
    for stage in report.stages:
        table.add_column(stage)
    table.add_column("metrics", justify="right")
    table.add_column("result")
    for s in report.scenarios:
        checked = str(len(s.checks)) if not report.update else str(sum(len(d.changes) for d in s.diffs)) + " changed"
        table.add_row(escape(s.name), *(_stage_cell(s, stage) for stage in report.stages), checked,
                      _result_cell(s, report.update))
    return table


def checks_table(report: RegressionReport, show_all: bool) -> Table | None:
    rows = [(s.name, c) for s in report.scenarios for c in s.checks if show_all or c.verdict != "ok"]
    if not rows:
        return None
    table = Table(title="metrics" if show_all else "metrics beyond their tolerance", title_justify="left")
    for column in ("scenario", "metric", "baseline", "now", "tolerance", "verdict"):
        table.add_column(column, justify="right" if column in ("baseline", "now") else "left")
    for name, c in rows:
        table.add_row(escape(name), c.key, format_value(c.baseline, c.unit), format_value(c.now, c.unit),
                      _tolerance(c), f"[{_VERDICT_STYLE[c.verdict]}]{c.verdict}[/]")
    return table


def changes_table(report: RegressionReport, show_all: bool) -> tuple[Table | None, int]:
    """What --update changed (old -> new per metric); timings only with `show_all` (they change every run)."""
    table = Table(title="baseline changes (old -> new)", title_justify="left")
    for column in ("scenario", "stage / metric", "old", "new"):
        table.add_column(column, justify="right" if column in ("old", "new") else "left")
    rows = hidden = 0
    for s in report.scenarios:
        for diff in s.diffs:
            if diff.old_status != diff.new_status:
                table.add_row(escape(s.name), diff.stage, diff.old_status or "(none)", diff.new_status or "(none)")
                rows += 1
                if diff.old_status != "ok":
                    continue  # a new stage: its metrics are all new, the status row says so
            for change in diff.changes:
                if change.timing and not show_all:
                    hidden += 1
                    continue
                table.add_row(escape(s.name), change.key, format_value(change.old, change.unit),
                              format_value(change.new, change.unit))
                rows += 1
    return (table if rows else None), hidden


def print_report(report: RegressionReport, out: Console, err: Console, *, show_all: bool = False) -> None:
    """The tables on `out`, one line per problem on `err`, then the summary on `out`."""
    out.print(scenario_table(report))
    if report.update:
        table, hidden = changes_table(report, show_all)
        if table is not None:
            out.print(table)
        elif not report.problems():
            out.print("no metric changed")
        if hidden:
            out.print(f"({hidden} timing figures refreshed; --all lists them)")
    else:
        table = checks_table(report, show_all)
        if table is not None:
            out.print(table)
    better = sum(len(s.improvements()) for s in report.scenarios)
    if better:
        out.print(f"note: better than the baseline beyond the tolerance: {better} metric(s) (verdict improved); "
                  "record with `wpgen regress --update`", soft_wrap=True)
    for s in report.scenarios:
        for note in s.notes:
            out.print(f"note: {escape(s.name)}: {escape(note)}", soft_wrap=True)
    for problem in report.problems():
        err.print(f"[bold red]FAIL[/] {escape(problem)}", soft_wrap=True)
    n = len(report.scenarios)
    failed = sum(s.failed for s in report.scenarios)
    if report.update:
        written = [s for s in report.scenarios if s.written]
        verdict = f"{len(written)} of {n} baselines written to {escape(str(report.baselines))}"
        if failed:
            verdict += f"; {failed} scenarios with problems (see above)"
    else:
        checks = sum(len(s.checks) for s in report.scenarios)
        verdict = (f"{failed} of {n} scenarios FAILED" if failed else f"all {n} scenarios pass") + f" ({checks} metrics)"
    out.print(f"regress: {verdict} in {report.wall_time:.1f} s on {report.jobs} jobs", soft_wrap=True)


__all__ = ["changes_table", "checks_table", "print_report", "scenario_table"]
