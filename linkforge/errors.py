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


def interruption_in(exc: BaseException) -> BaseException | None:
    """The Ctrl-C or SIGTERM exception hidden in `exc`'s chain (its causes and contexts), or None.

    A signal handler's exception (KeyboardInterrupt, the CLI's Terminated: BaseExceptions that are not
    Exceptions) raised while extension code runs comes back as that code's own error: an ImportError
    "initialization failed" from a module being imported, a SystemError from Ray, an error that wraps
    either (`require`'s MissingDependencyError). The chain still holds the interruption. A context
    hidden on purpose (`raise ... from None`) is not followed.
    """
    seen, e = set(), exc
    while e is not None and id(e) not in seen:
        seen.add(id(e))
        if not isinstance(e, Exception):
            return e
        e = e.__cause__ if e.__cause__ is not None else (None if e.__suppress_context__ else e.__context__)
    return None


def reraise_interruption(exc: BaseException) -> None:
    """Raise the interruption hidden in `exc` (see `interruption_in`) as itself; return if there is none."""
    inner = interruption_in(exc)
    if inner is not None:
        raise inner from None
