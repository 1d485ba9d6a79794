"""One error family. The CLI turns any LinkforgeError into one stderr line and exit code 2."""


class LinkforgeError(Exception):
    """Base class of every error linkforge raises on purpose."""


class DesignError(LinkforgeError, ValueError):
    """A design parameter is invalid: the message names it, its value and the valid range."""


class SingularityError(LinkforgeError, ValueError):
    """The requested configuration is singular (the solution is not locally unique)."""


class UnreachableError(LinkforgeError, ValueError):
    """A foot target lies outside the limb's workspace."""


class MissingDependencyError(LinkforgeError, ImportError):
    """An optional backend is not installed; the message holds the command that installs it."""


def require(module: str, install: str):
    """Import an optional heavy backend or fail with the command that installs it."""
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise MissingDependencyError(f"{module} is not installed: run `{install}`") from exc
