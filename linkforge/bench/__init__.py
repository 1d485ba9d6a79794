"""The paper's comparison: the traverse course, energy and Cost-of-Transport, aggregation with
confidence intervals, plots like the paper's Fig. 4, the side-by-side report and the resumable
study pipeline.

Heavy dependencies (mujoco, torch, matplotlib) are imported inside the functions that use them.
"""

from linkforge.bench.errors import BenchError, PolicyNotFoundError, StudyError

__all__ = ["BenchError", "PolicyNotFoundError", "StudyError"]
