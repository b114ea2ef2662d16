"""XLA settings of a training run, set before JAX starts its backend (``train.py`` does).

XLA's GPU autotuning times candidate kernels of every matrix product and fusion while it
compiles, which pays for large models; the PPO networks here are two layers of 128 and 64
units, and compiling the training step is the largest fixed cost of a fast GPU run (47 s of XLA
compile of 146 s to the criterion on one H200, 2026-12-17, docs/results.md). Whether turning it
off (``--xla_gpu_autotune_level=0``) shortens that compile without slowing training has not been
measured on a GPU yet (``docs/gpu/fast_default.sh`` does), so it is opt-in:
``SCORPION_MJX_XLA_AUTOTUNE=0``. An autotune level already in ``XLA_FLAGS`` is left as it is.
No effect on a CPU.
"""

from __future__ import annotations

import os
from collections.abc import MutableMapping

AUTOTUNE_FLAG = "--xla_gpu_autotune_level"


def apply_training_defaults(environ: MutableMapping[str, str] = os.environ) -> str:
    """Apply ``SCORPION_MJX_XLA_AUTOTUNE`` to ``XLA_FLAGS`` in ``environ``; return what was done."""
    flags = environ.get("XLA_FLAGS", "")
    if AUTOTUNE_FLAG in flags:
        return f"XLA autotuning as XLA_FLAGS sets it ({flags.strip()})"
    if environ.get("SCORPION_MJX_XLA_AUTOTUNE", "").strip().lower() in ("0", "off", "false", "no"):
        environ["XLA_FLAGS"] = (flags + f" {AUTOTUNE_FLAG}=0").strip()
        return f"XLA GPU autotuning off ({AUTOTUNE_FLAG}=0, SCORPION_MJX_XLA_AUTOTUNE)"
    return "XLA GPU autotuning on (XLA's default; SCORPION_MJX_XLA_AUTOTUNE=0 turns it off)"
