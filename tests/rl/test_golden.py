"""The env's MDP against golden figures from the code before its terms were declared
(tests/rl/golden/make_golden.py): same observations, per-term and total rewards, terminations,
time-outs, resets and curriculum levels for the same actions, robot by robot and step by step."""

from pathlib import Path

import numpy as np
import pytest

from tests.rl.golden.cases import CASES, record

GOLDEN = Path(__file__).parent / "golden" / "golden.npz"
EXACT = ("dones", "time_outs", "terminated", "levels", "term_names")


@pytest.fixture(scope="module")
def golden():
    with np.load(GOLDEN) as d:
        return {k: d[k] for k in d.files}


def test_golden_covers_every_case(golden):
    assert {k.split("/")[0] for k in golden} == set(CASES)
    assert GOLDEN.stat().st_size < 1 << 20


@pytest.mark.parametrize("case", sorted(CASES))
def test_same_run_as_golden(case, golden, robot_cache):
    got = record(case, robot_cache)
    for field, have in got.items():
        want = golden[f"{case}/{field}"]
        assert have.shape == want.shape, (field, have.shape, want.shape)
        if field in EXACT:
            np.testing.assert_array_equal(have, want, err_msg=field)
        else:
            np.testing.assert_allclose(have, want, rtol=1e-5, atol=1e-5, err_msg=field)
