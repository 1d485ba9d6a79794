"""Errors of the mesher: every refusal names the parameter, its value and what would be valid."""

from linkforge.errors import LinkforgeError


class MeshError(LinkforgeError):
    """A part could not be meshed, or a mesh failed a printability check."""


class UnprintableError(MeshError, ValueError):
    """The design cannot be printed: a dimension contradicts another (thickness vs length, bearing vs boss)."""


class InterferenceError(MeshError, ValueError):
    """Two parts intersect at the home pose."""


class PlateError(MeshError, ValueError):
    """A part does not fit on the print bed in any flat orientation."""
