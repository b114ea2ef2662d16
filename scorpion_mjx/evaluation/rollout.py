"""What an evaluation engine returns, shared by the C MuJoCo and the MJX engines.

A lower module than both engines and the protocols, so each imports it and none imports another.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any

import numpy as np

Controller = Callable[[np.ndarray], np.ndarray]


@dataclasses.dataclass
class Rollout:
    """Recorded traces of a batch of runs; sample 0 is the start, sample k follows step k.

    Samples after an invalid-physics termination are NaN.
    """

    t_s: np.ndarray  # (T+1,)
    xy_cm: np.ndarray  # (n, T+1, 2)
    yaw: np.ndarray  # (n, T+1)
    dist_cm: np.ndarray  # (n, T+1)
    target_cm: np.ndarray  # (T+1, 2): the target each sample is measured against
    terminated_step: list[int | None]
    timing: dict[str, float] = dataclasses.field(default_factory=dict)
    #: Per run, what the engine measures beyond the task (PyBullet: loop gaps); may be empty.
    run_stats: list[dict[str, Any]] = dataclasses.field(default_factory=list)


def sample_targets(targets: np.ndarray) -> np.ndarray:
    """Target per recorded sample, from the target per control step (T, 2)."""
    return np.concatenate([targets[:1], targets], axis=0)
