"""What a term is: a function registered under its name with what it reads from the config.

Every part of the MDP (rewards, observations, terminations, events, curriculum) is a list of terms.
A term function is registered once, with its declaration beside it (`Registry.register`): the config
keys it takes as parameters (dotted paths into the training config, e.g. "rewards.tracking_sigma")
and, for the kinds that have them, when it is active, its scale and noise keys, its event mode. The
env's managers (one per kind, in this package) build their term lists from the config at start-up,
so a term that is off (a reward of weight 0, an event whose switch is off) is never called.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any

from linkforge.rl.config import ConfigError


def lookup(cfg: Mapping, path: str) -> Any:
    """The value at a dotted path of the config ("rewards.tracking_sigma")."""
    node: Any = cfg
    for part in path.split("."):
        if not isinstance(node, Mapping) or part not in node:
            raise ConfigError(f"config key {path!r} is missing: a term reads it")
        node = node[part]
    return node


def resolve_params(cfg: Mapping, paths: tuple[str, ...]) -> dict[str, Any]:
    """A term's parameters by their last path component: ("rewards.tracking_sigma",) -> {"tracking_sigma": v}."""
    return {p.rsplit(".", 1)[-1]: lookup(cfg, p) for p in paths}


@dataclass(frozen=True)
class Declared:
    """A registered term function and its declaration (`meta` holds the kind's own fields)."""

    name: str
    func: Callable
    params: tuple[str, ...] = ()
    when: Callable[[Any], bool] | None = None  # called with the env at start-up: is the term on?
    meta: Mapping[str, Any] = field(default_factory=dict)

    def active(self, env) -> bool:
        return True if self.when is None else bool(self.when(env))


class Registry:
    """Term declarations of one kind, by name, in registration order."""

    def __init__(self, kind: str):
        self.kind = kind
        self._items: dict[str, Declared] = {}

    def register(self, params: tuple[str, ...] = (), when=None, **meta):
        """Decorator: register the function under its own name."""
        def deco(func: Callable) -> Callable:
            if func.__name__ in self._items:
                raise ValueError(f"{self.kind} term {func.__name__!r} is registered twice")
            self._items[func.__name__] = Declared(func.__name__, func, tuple(params), when, dict(meta))
            return func
        return deco

    def __getitem__(self, name: str) -> Declared:
        try:
            return self._items[name]
        except KeyError:
            raise ConfigError(f"{self.kind} term = {name!r} is unknown: valid terms are "
                              f"{', '.join(self._items)}") from None

    def __contains__(self, name: str) -> bool:
        return name in self._items

    def __iter__(self) -> Iterator[Declared]:
        return iter(list(self._items.values()))

    def names(self) -> tuple[str, ...]:
        return tuple(self._items)
