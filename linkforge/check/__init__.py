"""`linkforge check`: load the built models in every available simulator and measure them against
the analytic solver (see registry.py for the checker interface)."""

from linkforge.check.registry import CHECKERS, CheckRow, register_checker, register_viewer, run_checks

__all__ = ["CHECKERS", "CheckRow", "register_checker", "register_viewer", "run_checks"]
