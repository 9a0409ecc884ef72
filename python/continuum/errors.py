"""The exceptions of the continuum module; each carries the message the CLI prints."""
import re

__all__ = ["ContinuumError", "ConfigError", "GenerateError", "UnfitError", "NoSafePlanError",
           "LaunchError"]


class ContinuumError(Exception):
    """Base of every error the continuum module raises."""

    def __init__(self, message):
        super().__init__(message)
        self.message = message


class ConfigError(ContinuumError, ValueError):
    """A team or mission configuration the tools refuse (they exit 2).

    `message` is the loader's "file:line:column: key.path: what"; `file`, `line`
    and `column` are parsed from it (None where the loader has no position).
    """

    _WHERE = re.compile(r"^(?P<file>[^:\n]+):(?P<line>\d+):(?P<column>\d+): ")

    def __init__(self, message):
        super().__init__(message)
        m = self._WHERE.match(message)
        self.file = m.group("file") if m else None
        self.line = int(m.group("line")) if m else None
        self.column = int(m.group("column")) if m else None


class GenerateError(ContinuumError, ValueError):
    """A team that cannot be generated (continuum-team exits 2); `agent` names the
    follower concerned, 0 for none."""

    def __init__(self, message, agent=0):
        super().__init__(message)
        self.agent = agent


class UnfitError(GenerateError):
    """A local-mode team whose propagated bound does not fit Theorem 1 (continuum-team exits 1)."""


class NoSafePlanError(ContinuumError):
    """continuum.design found no safe plan (continuum-plan design exits 1); `report` is
    the `continuum-plan design --json` object."""

    def __init__(self, message, report=None):
        super().__init__(message)
        self.report = report


class LaunchError(ContinuumError, RuntimeError):
    """A flight that did not start or did not end (continuum-launch exits 2 or 4).

    `message` holds the launcher's lines ("continuum-launch: ..."), `exit_status`
    the CLI's exit status, `outcome` its --json outcome (None when nothing was
    started), `agents` the ids of the agents that did not start or match, and
    `result` the --json object when there is one.
    """

    def __init__(self, message, exit_status=4, outcome=None, agents=(), result=None, output=""):
        super().__init__(message)
        self.exit_status = exit_status
        self.outcome = outcome
        self.agents = list(agents)
        self.result = result
        self.output = output
