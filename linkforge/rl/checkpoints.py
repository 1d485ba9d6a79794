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
    def write(tmp: Path) -> None:
        torch.save(obj, tmp)
        with open(tmp, "rb") as fh:
            os.fsync(fh.fileno())

    _atomic(Path(path), write)


def atomic_write_text(path: Path, text: str) -> None:
    _atomic(Path(path), lambda tmp: tmp.write_text(text))


def _atomic(path: Path, write) -> None:
    """write(tmp) into a temporary file beside `path`, then rename it into place; an exception on the way
    (a SIGTERM, which the CLI raises in the main thread, or a full disk) removes the temporary file."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + f".tmp{os.getpid()}")
    try:
        write(tmp)
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def latest_checkpoint(run_dir: Path) -> Path | None:
    ck = Path(run_dir) / "checkpoints"
    files = sorted(ck.glob("model_*.pt"), key=lambda p: int(p.stem.split("_")[1]))
    return files[-1] if files else None
