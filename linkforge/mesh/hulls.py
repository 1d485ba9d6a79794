"""coacd convex decomposition of part meshes, cached on disk by a hash of the mesh and settings.

The cache key is sha256 over the mesh's vertices and faces (float64 / int64 bytes), the coacd
settings and coacd's version, so that a second identical build never runs coacd again.
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
import trimesh

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class HullSettings:
    threshold: float = 0.05  # coacd concavity threshold
    max_convex_hull: int = 8  # at most this many hulls per part (-1: no limit)
    preprocess_mode: str = "off"  # the parts are already manifold; coacd's "auto" check can abort on them
    preprocess_resolution: int = 30
    resolution: int = 1000  # coacd sampling resolution
    mcts_iterations: int = 60
    mcts_max_depth: int = 2
    mcts_nodes: int = 12
    seed: int = 0


def default_cache_dir() -> Path:
    base = os.environ.get("LINKFORGE_CACHE") or os.path.join(os.path.expanduser("~"), ".cache", "linkforge")
    return Path(base)


def mesh_key(mesh: trimesh.Trimesh, settings: HullSettings) -> str:
    h = hashlib.sha256()
    h.update(np.ascontiguousarray(mesh.vertices, dtype=np.float64).tobytes())
    h.update(np.ascontiguousarray(mesh.faces, dtype=np.int64).tobytes())
    h.update(json.dumps(asdict(settings), sort_keys=True).encode())
    h.update(_coacd_version().encode())
    return h.hexdigest()


def _coacd_version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("coacd")
    except PackageNotFoundError:  # pragma: no cover
        return "unknown"


class HullCache:
    """Hulls on disk under <cache_dir>/coacd/<key>.npz; counts hits and misses for the tests."""

    def __init__(self, cache_dir: Path | None = None, settings: HullSettings | None = None):
        self.dir = Path(cache_dir if cache_dir is not None else default_cache_dir()) / "coacd"
        self.settings = settings or HullSettings()
        self.hits = 0
        self.misses = 0

    def hulls(self, mesh: trimesh.Trimesh) -> list[trimesh.Trimesh]:
        key = mesh_key(mesh, self.settings)
        path = self.dir / f"{key}.npz"
        if path.exists():
            try:
                hulls = _load(path)
                self.hits += 1
                return hulls
            except (OSError, ValueError, KeyError):  # a damaged entry is recomputed
                log.warning("coacd cache entry %s is unreadable; recomputing", path.name)
        self.misses += 1
        hulls = run_coacd(mesh, self.settings)
        _save(path, hulls)
        return hulls


def run_coacd(mesh: trimesh.Trimesh, s: HullSettings) -> list[trimesh.Trimesh]:
    import coacd

    coacd.set_log_level("error")
    m = coacd.Mesh(np.asarray(mesh.vertices, float), np.asarray(mesh.faces, np.int32))
    parts = coacd.run_coacd(
        m, threshold=s.threshold, max_convex_hull=s.max_convex_hull, preprocess_mode=s.preprocess_mode,
        preprocess_resolution=s.preprocess_resolution, resolution=s.resolution,
        mcts_iterations=s.mcts_iterations, mcts_max_depth=s.mcts_max_depth, mcts_nodes=s.mcts_nodes,
        seed=s.seed,
    )
    out = []
    for v, f in parts:
        h = trimesh.Trimesh(np.asarray(v, float), np.asarray(f, np.int64), process=True)
        out.append(h.convex_hull)
    return out


def _save(path: Path, hulls: list[trimesh.Trimesh]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    arrays = {}
    for i, h in enumerate(hulls):
        arrays[f"v{i}"] = np.asarray(h.vertices, float)
        arrays[f"f{i}"] = np.asarray(h.faces, np.int64)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    with open(tmp, "wb") as fh:
        np.savez(fh, n=np.array(len(hulls)), **arrays)
    os.replace(tmp, path)


def _load(path: Path) -> list[trimesh.Trimesh]:
    with np.load(path) as z:
        n = int(z["n"])
        return [trimesh.Trimesh(z[f"v{i}"], z[f"f{i}"], process=False) for i in range(n)]
