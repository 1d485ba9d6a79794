"""Errors of the sweep package (LinkforgeError: the CLI prints one line and exits 2)."""

from linkforge.errors import LinkforgeError


class SweepError(LinkforgeError, ValueError):
    """A sweep option, config key or grid point is invalid: the message names it and what is valid."""
