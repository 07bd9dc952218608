"""Errors that reach the user as one clear message instead of a traceback."""

__all__ = ["CaseError", "OutputError", "InstabilityError", "RunInterrupted"]


class CaseError(ValueError):
    """A case file or command-line override is invalid. The message names the key, value and expectation."""


class OutputError(RuntimeError):
    """The output folder cannot be used (exists with another run, unwritable, disk full)."""


class InstabilityError(RuntimeError):
    """The run blew up: non-finite or runaway velocities. The message says when and where."""


class RunInterrupted(Exception):
    """A run stopped by Ctrl-C or SIGTERM after writing its checkpoint; the message says how to resume."""
