"""Exporters registered by name, so that `--formats` and the tests iterate one registry.

An exporter is `fn(ctx: BuildContext, out: Path) -> list[Path]`; it reads `ctx.model` (the
intermediate robot model) or, for print files, `ctx.parts`, and writes only under `out`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from linkforge.errors import LinkforgeError


@dataclass(frozen=True)
class Exporter:
    name: str
    fn: Callable
    description: str
    default: bool = True  # part of a build without --formats


EXPORTERS: dict[str, Exporter] = {}


def register(name: str, description: str, default: bool = True):
    def deco(fn):
        EXPORTERS[name] = Exporter(name, fn, description, default)
        return fn

    return deco


def load_all() -> dict[str, Exporter]:
    """Import every exporter module (each registers itself) and return the registry."""
    import importlib
    import pkgutil

    import linkforge.export as pkg

    for mod in pkgutil.iter_modules(pkg.__path__):
        if mod.name not in ("registry", "writer"):
            importlib.import_module(f"linkforge.export.{mod.name}")
    return EXPORTERS


def parse_formats(text: str | None) -> list[str]:
    reg = load_all()
    if not text:
        return [n for n, e in reg.items() if e.default]
    names = [s.strip() for s in text.split(",") if s.strip()]
    if "all" in names:
        return list(reg)
    unknown = [n for n in names if n not in reg]
    if unknown:
        raise LinkforgeError(f"formats = {unknown[0]!r} is unknown: choose from {', '.join(reg)} (or all)")
    return names
