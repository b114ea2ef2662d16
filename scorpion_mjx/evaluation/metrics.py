"""The paper's waypoint-tracking metrics, computed from recorded distance traces.

A run *converges* when its distance to the waypoint stays within ``margin_cm`` over the last
``window_s`` seconds (default 10 s = the last 100 control steps of 0.1 s). Runs that end on
invalid physics never converge; their final error is the last finite distance.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

#: The paper's convergence margin: a run converges within this distance of the waypoint (cm).
MARGIN_CM = 5.0
#: ... staying inside it over this last stretch of the run (s).
WINDOW_S = 10.0


def _finite_or_none(x: float) -> float | None:
    return float(x) if x is not None and math.isfinite(float(x)) else None


def window_steps(window_s: float, control_dt: float) -> int:
    return max(1, int(round(window_s / control_dt)))


def run_metrics(
    dist_cm: np.ndarray,
    control_dt: float,
    margin_cm: float,
    window_s: float = WINDOW_S,
) -> dict[str, Any]:
    """Metrics of one run from its distance trace ``dist_cm`` (steps + 1,), sample 0 = start.

    Samples after an invalid-physics termination are NaN.
    """
    dist = np.asarray(dist_cm, dtype=np.float64)
    finite = np.isfinite(dist)
    invalid = not bool(finite.all())
    valid = dist[finite] if finite.any() else np.array([np.nan])
    win = window_steps(window_s, control_dt)
    tail = dist[-win:]
    converged = (not invalid) and len(dist) > win and bool(np.all(tail <= margin_cm))
    reached = np.flatnonzero(finite & (dist <= margin_cm))
    first_reach = float(reached[0] * control_dt) if reached.size else None
    # Time the run entered the margin for good (start of its final stay inside), if converged.
    settle = None
    if converged:
        outside = np.flatnonzero(~(dist <= margin_cm))
        settle = float((outside[-1] + 1) * control_dt) if outside.size else 0.0
    return {
        "converged": converged,
        "invalid_physics": invalid,
        "steps": int(len(dist) - 1),
        "initial_error_cm": _finite_or_none(dist[0]),
        "final_error_cm": _finite_or_none(valid[-1]),
        "min_error_cm": _finite_or_none(np.nanmin(valid)),
        "max_error_last_window_cm": _finite_or_none(np.nanmax(tail))
        if np.isfinite(tail).any()
        else None,
        "time_to_margin_s": first_reach,
        "settling_time_s": settle,
    }


def _stat(values: list[float | None], fn: Any) -> float | None:
    v = [x for x in values if x is not None]
    return float(fn(v)) if v else None


def summarize(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """Protocol summary from per-run metric rows."""
    n = len(rows)
    conv = sum(1 for r in rows if r["converged"])
    final = [r["final_error_cm"] for r in rows]
    ttm = [r["time_to_margin_s"] for r in rows]
    return {
        "runs": n,
        "converged": conv,
        "failure_rate": (n - conv) / n if n else None,
        "invalid_physics_runs": sum(1 for r in rows if r["invalid_physics"]),
        "mean_final_error_cm": _stat(final, np.mean),
        "median_final_error_cm": _stat(final, np.median),
        "max_final_error_cm": _stat(final, np.max),
        "reached_margin_runs": sum(1 for t in ttm if t is not None),
        "mean_time_to_margin_s": _stat(ttm, np.mean),
        "median_time_to_margin_s": _stat(ttm, np.median),
        "max_time_to_margin_s": _stat(ttm, np.max),
    }
