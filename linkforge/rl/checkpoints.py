"""A run's files: the run error, the newest checkpoint, and atomic writes (temporary file, fsync, rename), so a
kill never leaves a half-written checkpoint or config. The one module the runner, warm starts, policy loading and
export share, so none of them imports another."""

from __future__ import annotations

import os
from pathlib import Path

import torch

from linkforge.errors import LinkforgeError


class RunError(LinkforgeError):
    """A run directory is missing or does not hold what was asked for."""


def atomic_torch_save(obj, path: Path) -> None:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + f".tmp{os.getpid()}")
    torch.save(obj, tmp)
    with open(tmp, "rb") as fh:
        os.fsync(fh.fileno())
    os.replace(tmp, path)


def atomic_write_text(path: Path, text: str) -> None:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + f".tmp{os.getpid()}")
    tmp.write_text(text)
    os.replace(tmp, path)


def latest_checkpoint(run_dir: Path) -> Path | None:
    ck = Path(run_dir) / "checkpoints"
    files = sorted(ck.glob("model_*.pt"), key=lambda p: int(p.stem.split("_")[1]))
    return files[-1] if files else None
