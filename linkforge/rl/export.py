"""`linkforge export-policy`: the trained actor (observation normalizer included) as TorchScript and ONNX.

Both take one tensor `obs` (N, obs_dim), the env's "policy" observation group, and return the
deterministic actions (N, num_actions). config.json (the training config) is written beside them,
so `load_policy` and `linkforge play` accept the exported folder directly; weights.pt (actor and
critic, no optimizer) lets `linkforge train --init-from` continue from it.
"""

from __future__ import annotations

import json
import logging
from pathlib import Path

import torch

from linkforge.rl.policy import _resolve, actor_from_checkpoint
from linkforge.rl.runner import RunError, atomic_torch_save, atomic_write_text

log = logging.getLogger(__name__)


def export_policy(run, out=None, onnx: bool = False) -> list[Path]:
    kind, file, _ = _resolve(Path(run))
    if kind != "ckpt":
        raise RunError(f"run = {str(run)!r} is already an exported policy (policy.pt); give a run directory or checkpoint")
    d = torch.load(file, map_location="cpu", weights_only=False)
    actor = actor_from_checkpoint(d)
    out = Path(out) if out is not None else (Path(run) if Path(run).is_dir() else Path(run).parent) / "exported"
    out.mkdir(parents=True, exist_ok=True)
    written = []
    jit = torch.jit.script(actor.as_jit().to("cpu"))
    tmp = out / "policy.pt.tmp"
    jit.save(str(tmp))
    tmp.replace(out / "policy.pt")
    written.append(out / "policy.pt")
    if onnx:
        m = actor.as_onnx(verbose=False).to("cpu")
        m.eval()
        target = out / "policy.onnx"
        torch.onnx.export(m, m.get_dummy_inputs(), str(target), export_params=True, opset_version=18,
                          input_names=m.input_names, output_names=m.output_names,
                          dynamic_axes={"obs": {0: "batch"}, "actions": {0: "batch"}}, dynamo=False)
        written.append(target)
    from linkforge.rl.warmstart import WEIGHTS, weights_only

    atomic_torch_save(weights_only(d), out / WEIGHTS)  # actor + critic, for `linkforge train --init-from`
    written.append(out / WEIGHTS)
    cfg = dict(d["env_cfg"])
    cfg["env"] = dict(cfg["env"], nthread=0)  # the deployed config uses all cores
    atomic_write_text(out / "config.json", json.dumps(cfg, indent=1) + "\n")
    written.append(out / "config.json")
    meta = {"checkpoint": str(file), "iteration": int(d["iter"]), "obs_dim": int(d["obs_dim"]),
            "num_actions": int(d["num_actions"]), "total_steps": int(d.get("total_steps", 0)),
            "wall_s": float(d.get("wall", 0.0)),
            "inputs": "obs (N, obs_dim): the env's 'policy' observation group", "outputs": "actions (N, num_actions)"}
    atomic_write_text(out / "policy.json", json.dumps(meta, indent=1) + "\n")
    written.append(out / "policy.json")
    return written
