"""Energy and Cost-of-Transport on a hand-made run with known torques and velocities."""

import numpy as np
import pytest

from linkforge.bench.energy import G, binned, cost_of_transport, mechanical_energy, per_block, step_energy
from linkforge.bench.errors import BenchError


def test_energy_is_sum_of_abs_power():
    dt = 0.02
    tau = np.array([[[1.0, -2.0, 0.5]], [[-1.0, 2.0, 0.0]]])  # (T=2, N=1, M=3)
    qd = np.array([[[3.0, 1.0, -4.0]], [[3.0, -1.0, 9.0]]])
    # |3| + |-2| + |-2| = 7 then |-3| + |-2| + 0 = 5
    np.testing.assert_allclose(step_energy(tau, qd, dt), [[7 * dt], [5 * dt]])
    np.testing.assert_allclose(mechanical_energy(tau, qd, dt), [12 * dt])
    # negative work counts: the motors pay for braking too
    assert mechanical_energy(-tau, qd, dt) == pytest.approx(mechanical_energy(tau, qd, dt))


def test_cot_on_constant_power_walk():
    # 12 motors at 2 N m and 1.5 rad/s each: 36 W; 3 kg robot walking 0.5 m/s for 10 s (5 m)
    dt, T = 0.01, 1000
    tau = np.full((T, 1, 12), 2.0)
    qd = np.full((T, 1, 12), 1.5) * np.where(np.arange(T) % 2, 1, -1)[:, None, None]
    E = mechanical_energy(tau, qd, dt)[0]
    assert E == pytest.approx(360.0)
    assert cost_of_transport(E, 3.0, 5.0) == pytest.approx(360.0 / (3.0 * G * 5.0))
    # P / (m g v) is the same number
    assert cost_of_transport(E, 3.0, 5.0) == pytest.approx(36.0 / (3.0 * G * 0.5))
    assert np.isnan(cost_of_transport(1.0, 3.0, 0.0))
    with pytest.raises(BenchError):
        cost_of_transport(1.0, 0.0, 1.0)


def test_per_block_split():
    dt = 0.1
    edges = np.array([0.0, 1.0, 2.0, 3.0])
    # robot 0 walks 0.1 m per step, 1 J per step, crosses all three blocks in 30 steps;
    # robot 1 walks 0.05 m per step, 2 J per step, reaches 1.5 m and stops (falls) at step 30.
    T = 40
    t = np.arange(1, T + 1)
    prog = np.stack([0.1 * t - 1e-9, np.minimum(0.05 * t, 1.5) - 1e-9], axis=1)
    e = np.stack([np.ones(T), 2 * np.ones(T)], axis=1)
    alive = np.stack([prog[:, 0] < 3.0, t <= 30], axis=1)
    r = per_block(prog, e, edges, dt, alive)
    np.testing.assert_allclose(r["time"][0], [1.0, 1.0, 1.0])
    np.testing.assert_allclose(r["energy"][0], [10.0, 10.0, 10.0])
    np.testing.assert_allclose(r["distance"][0], [1.0, 1.0, 1.0], atol=1e-6)
    np.testing.assert_allclose(r["speed"][0], [1.0, 1.0, 1.0], atol=1e-5)
    np.testing.assert_allclose(r["time"][1], [2.0, 1.0, 0.0])
    np.testing.assert_allclose(r["energy"][1], [40.0, 20.0, 0.0])
    np.testing.assert_allclose(r["distance"][1], [1.0, 0.5, 0.0], atol=1e-6)
    assert np.isnan(r["speed"][1, 2])


def test_binned_mean_and_sum():
    prog = np.array([[0.1], [0.4], [0.6], [0.9], [1.2]])
    val = np.array([[1.0], [3.0], [5.0], [7.0], [100.0]])
    edges = np.array([0.0, 0.5, 1.0, 1.5])
    np.testing.assert_allclose(binned(prog, val, edges)[0], [2.0, 6.0, 100.0])
    s = binned(prog, val, edges, reduce="sum")[0]
    np.testing.assert_allclose(s[:2], [4.0, 12.0])
    assert np.isnan(s[2])  # the last bin was not crossed
