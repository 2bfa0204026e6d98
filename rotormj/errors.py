"""Error types.  Every error names the offending item (key path, FRF row, DOF label)."""


class RotormjError(Exception):
    """Base class: a user-facing error with a clear message (CLI exit code 2)."""


class CaseError(RotormjError, ValueError):
    """A malformed case file or case object; the message starts with the key path."""

    def __init__(self, path: str, problem: str):
        self.path = path
        self.problem = problem
        super().__init__(f"{path}: {problem}" if path else problem)


class FRFError(RotormjError, ValueError):
    """Bad FRF data: names the file line / record / DOF pair."""


class DOFError(RotormjError, KeyError):
    """An unknown DOF label."""

    def __str__(self):  # KeyError quotes its message; we want plain text
        return str(self.args[0]) if self.args else ""


class FitError(RotormjError, ValueError):
    """Data that no chain can represent (names the mode and its frequency)."""


class SimulationError(RotormjError, RuntimeError):
    """A simulation that diverged or could not run."""


class PlausibilityWarning(UserWarning):
    """A value far outside machine practice, most likely a unit slip (warned, not refused)."""
