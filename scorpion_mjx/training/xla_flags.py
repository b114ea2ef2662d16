"""XLA settings of a training run, set before JAX starts its backend (``train.py`` does).

GPU autotuning off by default (``--xla_gpu_autotune_level=0``): XLA times candidate kernels of
every matrix product and fusion while it compiles, which pays for large models; the PPO networks
here are two layers of 128 and 64 units, and compile time is the largest cost of a fast GPU run
(docs/results.md gives the measured effect on compile time and training speed).
``SCORPION_MJX_XLA_AUTOTUNE=1`` keeps XLA's default, as does an autotune level already in
``XLA_FLAGS``. No effect on a CPU.
"""

from __future__ import annotations

import os
from collections.abc import MutableMapping

AUTOTUNE_FLAG = "--xla_gpu_autotune_level"


def apply_training_defaults(environ: MutableMapping[str, str] = os.environ) -> str:
    """Set the defaults in ``environ`` where the user has not; return what was done."""
    flags = environ.get("XLA_FLAGS", "")
    if AUTOTUNE_FLAG in flags:
        return f"XLA autotuning as XLA_FLAGS sets it ({flags.strip()})"
    if environ.get("SCORPION_MJX_XLA_AUTOTUNE", "").strip().lower() in ("1", "on", "true", "yes"):
        return "XLA autotuning on (SCORPION_MJX_XLA_AUTOTUNE)"
    environ["XLA_FLAGS"] = (flags + f" {AUTOTUNE_FLAG}=0").strip()
    return f"XLA GPU autotuning off ({AUTOTUNE_FLAG}=0; SCORPION_MJX_XLA_AUTOTUNE=1 keeps it)"
