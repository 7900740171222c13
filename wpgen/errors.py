"""Exception hierarchy of wpgen.

Every error a user can provoke derives from :class:`WpgenError`; the CLI turns
it into one clear message and an exit code (2 for bad input, 1 for a failed
computation), never a traceback. Subclasses carry the data that explains the
failure (file, field, time, stage, quantity).
"""

from __future__ import annotations


class WpgenError(Exception):
    """Root of all wpgen errors."""

    exit_code: int = 1


class InputError(WpgenError):
    """Bad input from the user: exit code 2, nothing is written."""

    exit_code = 2


class ScenarioError(InputError):
    """A scenario file that breaks the format of CONTRACT.md.

    Args:
        path: The scenario file.
        field: Dotted path of the offending field ("reference.keyframes.1.t"), or "" for the file.
        message: What is expected.
        line: 1-based YAML line of the field, where known.
    """

    def __init__(self, path: str, field: str, message: str, line: int | None = None) -> None:
        self.path = str(path)
        self.field = field
        self.message = message
        self.line = line
        where = self.path + (f":{line}" if line else "")
        what = f"field '{field}': " if field else ""
        super().__init__(f"{where}: {what}{message}")


class UnknownRobotError(InputError):
    """A robot name without a folder under models/; lists the valid ones."""

    def __init__(self, name: str, available: list[str]) -> None:
        self.name = name
        self.available = list(available)
        super().__init__(f"unknown robot '{name}'; available: {', '.join(sorted(available)) or '(none)'}")


class RunFolderError(InputError):
    """A run folder that is missing or does not hold what a command needs."""


class ModelError(WpgenError):
    """The robot model (URDF, robot.yaml, MJCF) is inconsistent or incomplete."""


class InfeasibleError(WpgenError):
    """A stage could not meet its constraints.

    Args:
        stage: "planner", "mpc", "ik", ...
        t: Time of the failure [s].
        quantity: What failed, with its value ("ZMP slack 4.1 mm").
    """

    def __init__(self, stage: str, t: float, quantity: str) -> None:
        self.stage = stage
        self.t = float(t)
        self.quantity = quantity
        super().__init__(f"{stage} at t={t:.2f} s: {quantity}")


class SolverError(InfeasibleError):
    """A numerical solver failed (status not solved) and no fallback succeeded."""


class Terminated(BaseException):
    """The process received SIGTERM (exit code 143).

    The CLI's handler raises it in the main thread, so that, like Ctrl-C's
    KeyboardInterrupt, it unwinds through the cleanups (a temporary run folder
    is removed, a previous run stays in place). A BaseException, so that no
    ``except Exception`` swallows it.
    """

    exit_code = 143


class RobotDescriptionError(ModelError, InputError):
    """A robot.yaml that names what its URDF lacks (a joint, link or geometry) or is malformed: exit code 2.

    A :class:`ModelError` (the robot model is inconsistent) that is also bad input: the user's description file.
    """
