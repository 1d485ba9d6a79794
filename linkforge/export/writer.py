"""The one place that puts an output directory on disk: build in a staging sibling, then move.

An interrupted or refused build leaves no half-written directory; an existing directory is
replaced only with force=True, and only when linkforge wrote it (it holds one of the manifests in
OUTPUT_MANIFESTS). Staging folders are named `.<name>.linkforge-staging-<pid>-<random>`; the next
write of the same output removes those whose process is gone (a SIGKILL cannot clean up).
"""

from __future__ import annotations

import contextlib
import json
import os
import re
import shutil
import tempfile
from pathlib import Path

from linkforge.errors import LinkforgeError

STAGING = "linkforge-staging"
MAX_NAME_BYTES = 200  # leaves room for the staging prefix and suffix within NAME_MAX (255)


class OutputExistsError(LinkforgeError):
    pass


class OutputPathError(LinkforgeError):
    """An output path cannot be written (a file, an unwritable parent, a name too long)."""


def read_json_or_none(path: Path):
    """A JSON file's document, or None when it is missing or not JSON (for recognising linkforge's folders)."""
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError):
        return None


def _is_build(d: Path) -> bool:
    doc = read_json_or_none(d / "manifest.json")
    return isinstance(doc, dict) and "linkforge_version" in doc and "files" in doc


def _is_run(d: Path) -> bool:
    doc = read_json_or_none(d / "config.json")
    return isinstance(doc, dict) and isinstance(doc.get("env"), dict) and isinstance(doc.get("train"), dict)


def _is_bench(d: Path) -> bool:
    doc = read_json_or_none(d / "results.json")
    return isinstance(doc, dict) and isinstance(doc.get("meta"), dict) and "linkforge_version" in doc["meta"]


def _is_study(d: Path) -> bool:
    doc = read_json_or_none(d / "study.json")
    return isinstance(doc, dict) and "limbs" in doc and "train" in doc


def _is_export(d: Path) -> bool:
    doc = read_json_or_none(d / "policy.json")
    return isinstance(doc, dict) and "checkpoint" in doc and "num_actions" in doc


# kind -> (the manifest file that marks it, its recogniser)
OUTPUT_MANIFESTS = {
    "build": ("manifest.json", _is_build),
    "run": ("config.json", _is_run),
    "benchmark": ("results.json", _is_bench),
    "study": ("study.json", _is_study),
    "export": ("policy.json", _is_export),
}


def output_kinds(path: Path) -> set[str]:
    """Which linkforge outputs this directory is, by their manifests (an exported policy also holds a
    run's config.json): empty when linkforge did not write it."""
    path = Path(path)
    if not path.is_dir():
        return set()
    return {kind for kind, (_, ok) in OUTPUT_MANIFESTS.items() if ok(path)}


def output_kind(path: Path) -> str | None:
    """The first kind of output_kinds (build, run, benchmark, study, export), or None."""
    kinds = output_kinds(path)
    return next((k for k in OUTPUT_MANIFESTS if k in kinds), None)


def _is_empty_dir(path: Path) -> bool:
    try:
        return path.is_dir() and next(path.iterdir(), None) is None
    except OSError:
        return False


def check_output_dir(out: Path, force: bool = False, kinds=None, what: str = "out", into: bool = False) -> Path:
    """Refuse, before any expensive work, an output directory that cannot or may not be written.

    kinds: the linkforge outputs that may be replaced (default: any). into: the command writes into
    an existing output of one of `kinds` (a run, an export) instead of replacing it.
    Returns the absolute path.
    """
    kinds = tuple(kinds or OUTPUT_MANIFESTS)
    out = Path(out).expanduser().absolute()
    label = f"{what} = {str(out)!r}"
    if len(out.name.encode()) > MAX_NAME_BYTES:
        raise OutputPathError(f"{what} name is {len(out.name.encode())} bytes long: it must be at most "
                              f"{MAX_NAME_BYTES} bytes")
    if any(len(p.encode()) > 255 for p in out.parts):
        raise OutputPathError(f"{label} has a path component longer than 255 bytes")
    if out.exists() or out.is_symlink():
        if not out.is_dir():
            raise OutputPathError(f"{label} is a file, not a directory: choose another {what}")
        if not _is_empty_dir(out):
            names = f"linkforge {kinds[0]}" if len(kinds) == 1 else "linkforge"
            if not output_kinds(out) & set(kinds):
                raise OutputExistsError(
                    f"{label} already exists and holds files linkforge did not write (no {names} manifest): "
                    f"refusing to touch it; choose a new or empty directory")
            if not force and not into:
                raise OutputExistsError(f"{label} already exists: pass --force to replace it")
            if not into:
                cwd = Path.cwd().absolute()
                if cwd == out or out in cwd.parents:
                    raise OutputExistsError(f"{label} is the current directory or holds it: refusing to replace it; "
                                            "run from elsewhere")
        why = unwritable(out)
        if why:
            raise OutputPathError(f"{label} is not writable ({why})")
    anc = out.parent
    while not anc.exists():
        if anc.is_symlink() or anc == anc.parent:
            break
        anc = anc.parent
    if anc.exists() and not anc.is_dir():
        raise OutputPathError(f"{label} cannot be created: {str(anc)!r} is a file, not a directory")
    why = unwritable(anc)
    if why:
        raise OutputPathError(f"{label} cannot be written: {str(anc)!r} is not writable ({why})")
    return out


def unwritable(folder: Path) -> str | None:
    """Why nothing can be created in `folder`, or None: a real probe (a folder made and removed),
    since permission bits do not tell for root, read-only mounts or /sys."""
    try:
        probe = tempfile.mkdtemp(prefix=f".{STAGING}-probe-", dir=folder)
    except OSError as exc:
        return exc.strerror or type(exc).__name__
    os.rmdir(probe)
    return None


def nearest_existing(path: Path) -> Path:
    """The path itself or its nearest existing ancestor."""
    anc = Path(path).absolute()
    while not anc.exists() and anc != anc.parent:
        anc = anc.parent
    return anc


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def clean_stale_staging(out: Path) -> list[Path]:
    """Remove the staging and half-replaced siblings of `out` left by linkforge processes that died."""
    out = Path(out).absolute()
    parent = out.parent
    if not parent.is_dir():
        return []
    esc = re.escape(out.name)
    ours = re.compile(rf"^\.{esc}\.(?:{STAGING}|old)-(\d+)(?:-[A-Za-z0-9_]+)?$")
    legacy = re.compile(rf"^\.{esc}\.tmp-[A-Za-z0-9_]{{8}}$")  # linkforge <= 0.x: mkdtemp without a pid
    removed = []
    for p in parent.iterdir():
        m = ours.match(p.name)
        if (m and not _pid_alive(int(m.group(1)))) or (legacy.match(p.name) and p.is_dir()):
            if p.is_dir() and not p.is_symlink():
                shutil.rmtree(p, ignore_errors=True)
                removed.append(p)
    return removed


def staging_dir(out: Path) -> Path:
    """A fresh staging folder next to `out` (same filesystem, so the final move is a rename)."""
    out = Path(out).absolute()
    out.parent.mkdir(parents=True, exist_ok=True)
    return Path(tempfile.mkdtemp(prefix=f".{out.name}.{STAGING}-{os.getpid()}-", dir=out.parent))


@contextlib.contextmanager
def atomic_output_dir(out: Path, force: bool = False, kinds=None):
    """Yield a staging directory; on success it becomes `out`.

    An existing non-empty `out` is replaced only with force, and only when it is a linkforge output
    of `kinds` (default: any); an empty directory is replaced.
    """
    out = check_output_dir(out, force=force, kinds=kinds)
    clean_stale_staging(out)
    tmp = staging_dir(out)
    try:
        yield tmp
        if out.exists():
            check_output_dir(out, force=force, kinds=kinds)  # still ours after the work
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
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.{STAGING}-{os.getpid()}-", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data.encode() if isinstance(data, str) else data)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise
