"""The one place that puts an output directory on disk: build in a temporary sibling, then move.

An interrupted or refused build leaves no half-written directory; an existing directory is
replaced only with force=True.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from pathlib import Path

from linkforge.errors import LinkforgeError


class OutputExistsError(LinkforgeError):
    pass


@contextlib.contextmanager
def atomic_output_dir(out: Path, force: bool = False):
    """Yield a temporary directory; on success it becomes `out` (replacing it only with force)."""
    out = Path(out).absolute()
    if out.exists() and not force:
        raise OutputExistsError(f"out = {str(out)!r} already exists: pass --force to replace it")
    if out.exists() and not out.is_dir():
        raise OutputExistsError(f"out = {str(out)!r} is a file, not a directory")
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.tmp-", dir=out.parent))
    try:
        yield tmp
        if out.exists():
            old = out.with_name(f".{out.name}.old-{os.getpid()}")
            os.replace(out, old)
            os.replace(tmp, out)
            shutil.rmtree(old, ignore_errors=True)
        else:
            os.replace(tmp, out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


def sha256_file(path: Path) -> str:
    """sha256 of a file's bytes, read in 1 MiB chunks."""
    import hashlib

    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def write_atomic(path: Path, data: bytes | str) -> None:
    """Write one file atomically (temporary file in the same directory, then rename)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data.encode() if isinstance(data, str) else data)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise
