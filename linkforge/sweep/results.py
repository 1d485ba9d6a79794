"""The sweep's table: one row per design, its design parameters as columns, then its metrics; results.csv and
results.json (both written atomically, rewritten as trials finish).

Columns, in order:
- design: `type, alpha_deg, beta_deg, a, b, motor` (degrees, metres, the limb servo), then `paper` (bennett, planar or
  spherical when the design is that paper preset, else empty) and `status` (ok, failed, or pending while it runs);
- per command (`forward_0.8`, `sideways_0.5`, ...): `_speed` with `_speed_lo`/`_speed_hi` (m/s along the command,
  mean and 95% t interval over the robots that did not fall), `_cot` with `_cot_lo`/`_cot_hi` (Cost-of-Transport),
  `_falls` (fraction of robots that fell);
- with the traverse: `traverse_<direction>_completion`, `_cot` (+ `_lo`, `_hi`), `_speed` (+ `_lo`, `_hi`);
- training: `iterations` (of the evaluated checkpoint), `walked`, `walked_at`, `walk_speed`, `walk_falls` (the last
  walking check: the one that walked, or the final one), `train_wall_s`;
- bookkeeping: `wall_s` (the trial's), `attempts`, `node_id` (the Ray node of the attempt that finished), `trial`
  (its folder under trials/), `error` (the last attempt's, for a failed row).
"""

from __future__ import annotations

import csv
import io
import json

from linkforge.sweep.grid import DESIGN_COLUMNS
from linkforge.sweep.metrics import command_key

TRAINING = ("iterations", "walked", "walked_at", "walk_speed", "walk_falls", "train_wall_s")
BOOKKEEPING = ("wall_s", "attempts", "node_id", "trial", "error")


def command_keys(cfg: dict) -> list[str]:
    e = cfg["evaluate"]
    return [command_key(d, v) for d in e["directions"] for v in e["speeds"]]


def metric_columns(cfg: dict) -> list[str]:
    cols = []
    for k in command_keys(cfg):
        cols += [f"{k}_speed", f"{k}_speed_lo", f"{k}_speed_hi", f"{k}_cot", f"{k}_cot_lo", f"{k}_cot_hi",
                 f"{k}_falls"]
    if cfg["traverse"]["enabled"]:
        for d in cfg["traverse"]["directions"]:
            t = f"traverse_{d}"
            cols += [f"{t}_completion", f"{t}_cot", f"{t}_cot_lo", f"{t}_cot_hi", f"{t}_speed", f"{t}_speed_lo",
                     f"{t}_speed_hi"]
    return cols


def columns(cfg: dict) -> list[str]:
    return [*DESIGN_COLUMNS, "paper", "status", *metric_columns(cfg), *TRAINING, *BOOKKEEPING]


def row(cfg: dict, spec: dict, record: dict | None) -> dict:
    """The row of one design: its parameters, and its record's metrics (empty while pending)."""
    r = {**spec["params"], "paper": spec["paper"], "status": (record or {}).get("status", "pending"),
         "trial": spec["id"], "role": spec["role"], "label": spec["label"]}
    if record is None:
        return r
    r["attempts"] = len(record.get("attempts", []))
    r["error"] = record.get("error")
    if record["status"] != "ok":
        return r
    for k, m in (record.get("metrics") or {}).items():
        for q in ("speed", "cot"):
            est = m.get(q) or {}
            r[f"{k}_{q}"], r[f"{k}_{q}_lo"], r[f"{k}_{q}_hi"] = est.get("mean"), est.get("lo"), est.get("hi")
        r[f"{k}_falls"] = m.get("falls")
    for d, m in (record.get("traverse") or {}).items():
        t = f"traverse_{d}"
        r[f"{t}_completion"] = m.get("completion")
        for q in ("cot", "speed"):
            est = m.get(q) or {}
            r[f"{t}_{q}"], r[f"{t}_{q}_lo"], r[f"{t}_{q}_hi"] = est.get("mean"), est.get("lo"), est.get("hi")
    tr = record.get("training") or {}
    checks = tr.get("walk_checks") or []
    last = next((c for c in checks if c.get("walks")), checks[-1] if checks else {})
    r.update({"iterations": tr.get("iterations"), "walked": tr.get("walked"), "walked_at": tr.get("walked_at"),
              "walk_speed": last.get("forward_speed"), "walk_falls": last.get("fall_fraction"),
              "train_wall_s": tr.get("train_wall_s"), "wall_s": record.get("wall_s"), "node_id": record.get("node_id")})
    return r


def _cell(v):
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return f"{v:.6g}"
    return v


def csv_text(cfg: dict, rows: list[dict]) -> str:
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=columns(cfg), lineterminator="\n", extrasaction="ignore")
    w.writeheader()
    for r in rows:
        w.writerow({k: _cell(v) for k, v in r.items()})
    return buf.getvalue()


def write_results(out, cfg: dict, specs: list[dict], records: dict, meta: dict) -> list[dict]:
    """DIR/results.csv and DIR/results.json from the plan and the records so far; returns the rows."""
    from linkforge.bench.aggregate import nan_to_none
    from linkforge.export.writer import write_atomic

    rows = [row(cfg, s, records.get(s["id"])) for s in specs]
    write_atomic(out / "results.csv", csv_text(cfg, rows))
    doc = {"meta": meta, "config": cfg, "columns": columns(cfg), "rows": rows,
           "trials": {s["id"]: records.get(s["id"]) for s in specs}}
    write_atomic(out / "results.json", json.dumps(nan_to_none(doc), indent=1) + "\n")
    return rows
