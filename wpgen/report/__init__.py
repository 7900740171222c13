"""Reports: the HTML page and the figures that reproduce Dafarra et al. 2018 from run folders.

``build_report`` gathers the runs (planning and simulating what is missing or stale), draws the figures
(``figures_walk``, ``figures_tracking``, ``snapshots``), the tables (``tables``, ``paper``) and writes
``index.html`` (``html``, ``templates/index.html.j2``).
"""

from wpgen.report.build import Target, build_report
from wpgen.report.paper import PAPER_SET, paper_targets
from wpgen.report.runs import MODES, Run, Simulation, gather_run

__all__ = ["MODES", "PAPER_SET", "Run", "Simulation", "Target", "build_report", "gather_run", "paper_targets"]
