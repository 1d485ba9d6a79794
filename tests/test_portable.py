"""What ships holds on another machine and without the tracker: no committed file names an absolute
path of a machine (a home, the temporary folder, the work tree) and no text file cites a tracker entry
by its number; reports name files relative to their folder (linkforge.paths)."""

from __future__ import annotations

import re
import subprocess

import pytest

from tests.conftest import ROOT

# an absolute path of one machine: the start of a path (not a URL's or a relative path's middle)
# into a home, the temporary folder or a work tree
MACHINE_PATH = re.compile(rb"(?<![\w.~:/-])/(?:work|tmp|root|home|Users|private/var|var/folders)/[\w.~-]")
# a tracker entry: the word issue (or issues) and a number, or a hash and a number standing alone in prose
# (a colour such as #444444 has more digits; an anchor or an HTML entity has a letter or & before it)
TRACKER = re.compile(r"\bissues?[\s-]+#?\d+\b|(?<![\w&#/\"'=-])#\d{1,4}(?![\w-])", re.IGNORECASE)

# files another change is rewriting now: they still cite tracker numbers and are cleaned with it (none left)
PENDING_TRACKER: set[str] = set()


def committed() -> list[str]:
    try:
        out = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, capture_output=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        pytest.skip("not a git checkout: the committed files are unknown")
    return [p for p in out.decode().split("\0") if p and (ROOT / p).is_file()]


def _text(data: bytes) -> str | None:
    if b"\0" in data[:8192]:
        return None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        return None


def test_the_patterns_find_what_they_guard_and_pass_what_is_legitimate():
    for bad in ["policy `" + "/wo" + "rk/runs/x/model.pt`", "out = '" + "/tm" + "p/lf-1/case0'", "/ho" + "me/me/x"]:
        assert MACHINE_PATH.search(bad.encode()), bad
    for ok in ["https://example.org/home/page", "runs/study/train/x.pt", "../train/x.pt", "~/linkforge"]:
        assert not MACHINE_PATH.search(ok.encode()), ok
    for bad in ["as iss" + "ue 17 asked", "(Iss" + "ue 11's targets)", "see #" + "12 for", "iss" + "ues 5, 17", "The iss" + "ue-11 target"]:
        assert TRACKER.search(bad), bad
    for ok in ['color="#444444"', "an issue that", "4R linkage", "[link](#the-course)", "&#39;", "x = 1  # 12 robots"]:
        assert not TRACKER.search(ok), ok


def test_no_committed_file_names_an_absolute_path_of_a_machine():
    found = []
    for p in committed():
        m = MACHINE_PATH.search((ROOT / p).read_bytes())  # pickles and archives too
        if m:
            found.append(f"{p}: {m.group().decode(errors='replace')}")
    assert not found, "machine paths in committed files:\n" + "\n".join(found[:30])


def test_no_committed_text_cites_a_tracker_entry_by_number():
    found, pending = [], set()
    for p in committed():
        text = _text((ROOT / p).read_bytes())
        if text is None:
            continue
        for n, line in enumerate(text.splitlines(), 1):
            m = TRACKER.search(line)
            if m:
                if p in PENDING_TRACKER:
                    pending.add(p)
                else:
                    found.append(f"{p}:{n}: {line.strip()[:120]}")
    assert not found, "tracker numbers (say the property instead):\n" + "\n".join(found[:30])
    # a pending file cleaned (or moved) leaves the list: the exception does not outlive its reason
    assert pending == {p for p in PENDING_TRACKER if (ROOT / p).exists()}, \
        f"no longer cite a tracker number, drop from PENDING_TRACKER: {sorted(PENDING_TRACKER - pending)}"
