"""Scenario regression for CI (``wpgen regress``): metrics of every scenario against committed baselines.

- :mod:`~wpgen.regress.metrics`: the metrics of one stage and the tolerance table (:data:`METRICS`);
- :mod:`~wpgen.regress.baseline`: baseline files, comparison of one metric, ``--update`` diffs;
- :mod:`~wpgen.regress.runner`: the stages of many scenarios on a process pool;
- :mod:`~wpgen.regress.regression`: input checks, the run, the verdicts (:func:`run_regression`);
- :mod:`~wpgen.regress.table`: what is printed.
"""

from wpgen.regress.metrics import METRICS, STAGES, Metric
from wpgen.regress.regression import DEFAULT_BASELINES, DEFAULT_SCENARIOS, RegressionReport, run_regression

__all__ = ["DEFAULT_BASELINES", "DEFAULT_SCENARIOS", "METRICS", "Metric", "RegressionReport", "STAGES", "run_regression"]
