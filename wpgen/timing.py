"""Per-module wall-clock timings, summarised as count / p50 / p95 / max in [ms]."""

from __future__ import annotations

from collections import defaultdict

import numpy as np


class Timings:
    """Collects durations per module name; ``summary()`` gives the meta.json ``timings`` block."""

    def __init__(self) -> None:
        self._samples: dict[str, list[float]] = defaultdict(list)

    def add(self, module: str, seconds: float) -> None:
        self._samples[module].append(seconds)

    def merge(self, other: "Timings") -> None:
        for key, values in other._samples.items():
            self._samples[key].extend(values)

    def summary(self) -> dict[str, dict[str, float]]:
        """{module: {count, p50, p95, max, total}} with times in [ms]."""
        out: dict[str, dict[str, float]] = {}
        for key, values in self._samples.items():
            ms = np.asarray(values, dtype=float) * 1e3
            out[key] = {
                "count": int(ms.size),
                "p50": float(np.percentile(ms, 50)) if ms.size else 0.0,
                "p95": float(np.percentile(ms, 95)) if ms.size else 0.0,
                "max": float(ms.max()) if ms.size else 0.0,
                "total": float(ms.sum()),
            }
        return out


__all__ = ["Timings"]
