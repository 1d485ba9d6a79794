"""Shared test set-up: offscreen rendering on the CPU, a cache of this session's own, and the project root."""

import atexit
import os
import shutil
import tempfile
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "osmesa")
os.environ.setdefault("PYOPENGL_PLATFORM", "osmesa")

# linkforge caches convex hulls and compiled RL scenes under ~/.cache/linkforge. The suite starts from an empty cache,
# as on a fresh machine, so nothing a developer's cache holds can hide a failure, and it never writes into $HOME.
if "LINKFORGE_CACHE" not in os.environ:
    _cache = tempfile.mkdtemp(prefix="linkforge-test-cache-")
    os.environ["LINKFORGE_CACHE"] = _cache
    atexit.register(shutil.rmtree, _cache, ignore_errors=True)

ROOT = Path(__file__).resolve().parents[1]


def sigint_default() -> None:
    """Popen preexec_fn for tests that Ctrl-C a child: a job started in the background (`make test &`) ignores
    SIGINT, and an ignored SIGINT is inherited, so the child would never see the test's Ctrl-C."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_DFL)
