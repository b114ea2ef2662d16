"""Which MJX implementation a training run steps, when its config does not say.

MuJoCo Warp (``mjx_impl="warp"``) trained the ``fast`` preset at 192-197k env steps/s on one
H100 / H200, 4.5x the JAX implementation's 42.6k (docs/results.md), so it is the default where it
runs: a CUDA device that JAX uses, NVIDIA Warp installed (``pip install -e ".[gpu]"``), one
device. Several devices keep the JAX implementation: Brax pmaps the training step over them and
Warp under ``pmap`` has not been measured here. Everywhere else it is the JAX implementation
(MuJoCo Warp on a CPU is far slower than the C MuJoCo backend the CPU presets use).
"""

from __future__ import annotations

import importlib.util
from typing import Any

IMPLS = ("jax", "warp")


def warp_installed() -> bool:
    return importlib.util.find_spec("warp") is not None


def choose_mjx_impl(
    env_config: dict[str, Any] | None,
    *,
    platform: str,
    device_count: int,
    warp_available: bool | None = None,
) -> tuple[str, str]:
    """(implementation, why) for a run on ``device_count`` devices of ``platform``."""
    env_config = env_config or {}
    if "mjx_impl" in env_config:
        return str(env_config["mjx_impl"]), "set in env_config"
    if warp_available is None:
        warp_available = warp_installed()
    if platform != "gpu":
        return "jax", f"MuJoCo Warp is the default only on a CUDA GPU (JAX platform: {platform})"
    if not warp_available:
        return "jax", (
            "NVIDIA Warp is not installed; pip install -e '.[gpu]' for MuJoCo Warp "
            "(4.5x the JAX implementation's training speed on one H100)"
        )
    if device_count > 1:
        return "jax", f"{device_count} devices: MuJoCo Warp under pmap is not measured here"
    return "warp", "CUDA GPU and NVIDIA Warp installed"
