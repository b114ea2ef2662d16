"""The selection protocol shared by the evaluation sweep and training's criterion check.

A checkpoint is *selected* on one seed's starts and *reported* on others that neither training
nor the selection saw. The sweep (``evaluation/sweep.py``) and the check training runs while it
trains (``training/criterion.py``) use the same seeds, the same summary of a result, and the
same protocol key, so either's result for a checkpoint is the other's.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

#: Seeds of the start draws (numpy), distinct from evaluate.py's default seed 0.
SELECT_SEED = 1
REPORT_SEEDS = (2, 3)


#: The per-seed figures a sweep (and a shipped policy's record) keeps of an evaluation report.
SUMMARY_KEYS = (
    "runs",
    "converged",
    "mean_final_error_cm",
    "median_final_error_cm",
    "max_final_error_cm",
    "mean_time_to_margin_s",
    "invalid_physics_runs",
    "seed",
)


def summarize_report(report: dict[str, Any]) -> dict[str, Any]:
    """The :data:`SUMMARY_KEYS` of a ``run_evaluation`` report."""
    return {k: report.get(k) for k in SUMMARY_KEYS}


def sweep_protocol(
    runs: int, steps: int, select_seed: int, model_path: str | os.PathLike | None
) -> dict[str, Any]:
    """What a checkpoint's selection result depends on: the key under which it is reused."""
    from scorpion_mjx.paths import model_digest

    return {
        "runs": runs,
        "steps": steps,
        "select_seed": select_seed,
        "model": str(Path(model_path).resolve()) if model_path else None,
        # the model's contents, so an edited or regenerated model is evaluated again
        "model_sha256": model_digest(model_path),
    }
