"""The short fixed-steps walk several closed-loop tests run (two 8 cm steps of 1.3 s, 7 s in all): one text,
named per test, to which a test appends its own sections (``controller:`` ...)."""

from __future__ import annotations


def short_steps(name: str = "short_steps", sensors: str | None = "ideal") -> str:
    """The walk's scenario YAML under ``name``, in the world of ``plant.sensors`` `sensors` (ideal: the tests that
    pin the deterministic loop's figures; None: the iCub's default, icub)."""
    plant = f"plant: {{sensors: {sensors}}}\n" if sensors else ""
    return plant + f"""
name: {name}
robot: icub
duration: 7.0
reference:
  kind: steps
  count: 2
  length: 0.08
  duration: 1.3
  double_support: 0.4
  turn: 0.0
"""
