"""Errors of the benchmark package (all LinkforgeError, so the CLI prints one line, exit 2)."""

from linkforge.errors import LinkforgeError


class BenchError(LinkforgeError, ValueError):
    """A benchmark argument is invalid: the message names it, its value and what is valid."""


class PolicyNotFoundError(LinkforgeError, FileNotFoundError):
    """A policy path does not exist or holds no policy."""


class StudyError(LinkforgeError):
    """A study stage could not run (its message names the stage)."""
