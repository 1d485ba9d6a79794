"""The conformance report: Markdown for people, JSON for machines."""

from __future__ import annotations

import json
import math

from linkforge.check.registry import CheckRow


def _fmt(v) -> str:
    if isinstance(v, float):
        if not math.isfinite(v):
            return str(v)
        return f"{v:.3g}" if v != 0 else "0"
    return "-" if v is None else str(v)


def markdown(rows: list[CheckRow], title: str = "linkforge check") -> str:
    bad = sum(r.passed is False for r in rows)
    lines = [f"# {title}", "", f"{len(rows)} figures, {bad} out of bounds.", "",
             "| simulator | model | limb | metric | value | bound | unit | result | note |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        res = {True: "pass", False: "**FAIL**", None: "-"}[r.passed]
        bound = f"{r.op} {_fmt(r.bound)}" if r.bound is not None else "-"
        lines.append(f"| {r.simulator} | {r.model} | {r.limb} | {r.metric} | {_fmt(r.value)} | {bound} | "
                     f"{r.unit} | {res} | {r.note} |")
    return "\n".join(lines) + "\n"


def to_json(rows: list[CheckRow], build_dir: str) -> str:
    doc = {"build_dir": build_dir, "passed": not any(r.passed is False for r in rows),
           "rows": [r.to_dict() for r in rows]}
    return json.dumps(doc, indent=2)
