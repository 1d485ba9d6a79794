"""MuJoCo Warp (on the CPU) against native MuJoCo: two worlds, same model, same start, same torques."""

import numpy as np
import pytest
import torch

from linkforge.rl.backends.mujoco_cpu import MujocoCPU
from linkforge.rl.scene import load_scene, robot_xml_path
from linkforge.terrain import flat_terrain


@pytest.mark.slow
def test_warp_matches_native_two_worlds(robot_cache):
    pytest.importorskip("mujoco_warp")
    from linkforge.rl.backends.warp import WarpBackend

    m, info, _ = load_scene(robot_xml_path("bennett", "closed", robot_cache), flat_terrain())
    native = MujocoCPU([m], 2, nthread=1)
    warp = WarpBackend([m], 2, device="cpu")
    ids = torch.arange(2)
    qpos = torch.as_tensor(np.stack([info.home_qpos, info.home_qpos]))
    qpos[:, 2] += torch.tensor([0.06, 0.08], dtype=torch.float64)  # two different drops
    qvel = torch.zeros(2, m.nv, dtype=torch.float64)
    qvel[1, 0] = 0.2
    native.set_state(ids, qpos, qvel)
    warp.set_state(ids, qpos, qvel)
    g = torch.Generator().manual_seed(0)
    qi, vi = torch.as_tensor(info.act_qpos), torch.as_tensor(info.act_dof)
    target = 0.2 * torch.randn(2, m.nu, generator=g, dtype=torch.float64)
    early = None
    for k in range(60):  # 0.3 s: falling, landing and pushing with PD torques
        tau = (20.0 * (target - native.qpos[:, qi]) - 0.5 * native.qvel[:, vi]).clamp(-3, 3)
        native.step(tau)
        warp.step(tau.to(torch.float32))
        if k == 9:
            early = (warp.qpos.double() - native.qpos).abs()
    assert not warp.unstable().any() and not native.unstable().any()
    # the first 50 ms (in the air: PD torques, loop closures): float32 Warp and float64 MuJoCo agree closely
    assert early[:, 7:].max() < 5e-3, early
    # after landing the two drift apart (float32, different contact ordering), but only a little
    dpos = (warp.qpos.double() - native.qpos).abs()
    assert dpos[:, :3].max() < 1e-2, dpos[:, :3]
    assert dpos[:, 7:].max() < 0.15
    # and the two worlds stayed different (the batch is not one world copied)
    assert (native.qpos[0, 2] - native.qpos[1, 2]).abs() > 1e-4 or (native.qpos[0, 0] - native.qpos[1, 0]).abs() > 1e-4
    native.close()


@pytest.mark.slow
def test_warp_collides_the_course_pieces_as_native(robot_cache):
    """The course is boxes where it is planar and a heightfield on the rough block: a limp robot dropped
    on the flat block's box and one dropped on the rough heightfield land where native MuJoCo lands them."""
    pytest.importorskip("mujoco_warp")
    from linkforge.rl.backends.warp import WarpBackend
    from linkforge.terrain import build

    m, info, _ = load_scene(robot_xml_path("bennett", "closed", robot_cache), build("course", direction="forward"))
    assert m.nhfield == 1 and m.ngeom > 5
    native = MujocoCPU([m], 2, nthread=1)
    warp = WarpBackend([m], 2, device="cpu")
    ids = torch.arange(2)
    qpos = torch.as_tensor(np.stack([info.home_qpos, info.home_qpos]))
    qpos[1, 0], qpos[1, 2] = 19.0, qpos[1, 2] + 0.7  # above the rough block's up-ramp
    qvel = torch.zeros(2, m.nv, dtype=torch.float64)
    native.set_state(ids, qpos, qvel)
    warp.set_state(ids, qpos, qvel)
    tau = torch.zeros(2, m.nu, dtype=torch.float64)
    for _ in range(100):  # 0.5 s: falling and settling
        native.step(tau)
        warp.step(tau.to(torch.float32))
    assert not warp.unstable().any() and not native.unstable().any()
    assert float(native.qpos[1, 2]) > 0.3  # it rests on the ramp, not fallen through to z = 0
    assert (warp.qpos[:, :3].double() - native.qpos[:, :3]).abs().max() < 1e-2
    native.close()
