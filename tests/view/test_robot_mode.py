"""The robot mode in chromium: a build's whole robot, its overlays, and motor sliders that keep
every loop closed."""

from __future__ import annotations

import math

import numpy as np
import pytest

from linkforge.build import build
from linkforge.design import design
from linkforge.view.browser import wait_for
from linkforge.view.source import resolve
from tests.view._pages import assert_page_ok, save_screenshot


@pytest.fixture(scope="module")
def build_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("view_robot") / "bennett"
    build(design(alpha_deg=30.0), out, formats="mjcf")
    return out


@pytest.fixture
def robot(build_dir, session_of, new_page):
    s = session_of(resolve(build_dir))
    p = new_page()
    p.open(s.url)
    yield s, p
    p.page.close()


def test_robot_page_shows_the_build_with_closed_loops(robot):
    s, page = robot
    v = s.view
    assert_page_ok(page)
    for label in ("collision shapes", "loop-closure frames", "centres of mass", "joint axes"):
        assert page.label(label).count() == 1, label
    assert len(v.scene.frames) == v.m.nbody - 1 and len(v.scene.closure_pairs) == 8
    assert v.gap < 1e-9

    # A motor slider moved in the page drives that leg, and the solver keeps its loop closed.
    qpos0 = v.d.qpos.copy()
    rev = v.revision
    page.set_number("FL motor B (deg)", 25)
    assert wait_for(lambda: v.revision > rev, 10)
    assert math.isclose(v.q["FL"][2], math.radians(25.0), abs_tol=1e-6)
    moved = np.nonzero(~np.isclose(v.d.qpos, qpos0))[0]
    assert len(moved) == 3  # motor B and the two passive joints j2, j4 of that leg
    assert v.gap < 1e-9, v.gap
    assert "largest loop-closure gap" in page.page.inner_text("body")

    # The overlays: collision shapes and closure frames appear when ticked in the page.
    assert not any(h.visible for h in v.scene.layer_nodes["collision"])
    for label in ("collision shapes", "loop-closure frames", "centres of mass", "joint axes"):
        page.control(label).locator("input[type=checkbox]").check()
    assert wait_for(lambda: all(h.visible for h in v.scene.layer_nodes["collision"]), 10)
    assert wait_for(lambda: {"closures", "com", "axes"} <= set(v.scene._overlays), 10)
    page.page.wait_for_timeout(1500)
    assert page.errors == []
    save_screenshot(page, "view_robot.png")


def test_motor_b_gives_way_at_the_contact_sweep_limit(build_dir, session_of):
    v = session_of(resolve(build_dir)).view
    lo, hi = v.theta1_range
    q = v.set_motors("RR", [0.0, 0.0, 10.0])  # far past the loop's range
    assert math.isclose(v.limb.theta1(q), hi, abs_tol=1e-9)
    assert v.gap < 1e-9
