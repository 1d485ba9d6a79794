"""Reinforcement learning on the true closed-loop mechanism: rsl_rl VecEnv, physics backends
(MuJoCo on the CPU, MuJoCo Warp on a GPU), the MDP as declared terms (mdp/), runner, play and export.

Heavy modules (torch, mujoco, rsl_rl, warp) are imported by the submodules that use them.
"""
