"""The smallest training config that still runs Brax PPO end to end (4 envs, 80 env steps), for
tests of the training wiring; shared so that every such test stays as small as the others."""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any


def tiny_run_config(base: Any, tmp_path: Path, **changes: Any) -> Any:
    """``base`` (a ``TrainConfig``) cut to 4 envs and 80 env steps in 2 evals, with no
    criterion check, final evaluation, compile cache, live progress or start policy (the
    robust presets' imitation takes ~90 s); ``changes`` on top."""
    values = dict(
        num_envs=4,
        batch_size=4,
        num_minibatches=2,
        unroll_length=5,
        num_timesteps=80,
        num_evals=2,
        criterion_check=False,
        evaluate=False,
        compile_cache="off",
        progress_every_s=None,
        runs_root=str(tmp_path),
        init_policy=None,
    )
    return dataclasses.replace(base, **{**values, **changes})
