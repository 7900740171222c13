"""Parameter sweeps on Dask distributed (issue 12): ``wpgen sweep SPEC.yaml``.

- :mod:`~wpgen.sweep.spec`: the sweep file and its validation (file, field and line);
- :mod:`~wpgen.sweep.paths`: override paths (``planner.t_min``, ``pushes[0].force[1]``);
- :mod:`~wpgen.sweep.variants`: the variants, each a checked scenario with a stable id;
- :mod:`~wpgen.sweep.metrics`: what is collected per mode;
- :mod:`~wpgen.sweep.task`: one variant on a worker;
- :mod:`~wpgen.sweep.bisect`: threshold search over one parameter;
- :mod:`~wpgen.sweep.store`: the sweep folder (one atomic file per variant, results.parquet);
- :mod:`~wpgen.sweep.runner`: the Dask client loop;
- :mod:`~wpgen.sweep.figures`: ``wpgen report DIR`` of a sweep folder.
"""

from wpgen.sweep.runner import SweepSummary, run_sweep
from wpgen.sweep.spec import SweepSpec, load_sweep
from wpgen.sweep.store import is_sweep_folder

__all__ = ["SweepSpec", "SweepSummary", "is_sweep_folder", "load_sweep", "run_sweep"]
