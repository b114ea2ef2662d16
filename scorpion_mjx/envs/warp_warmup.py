"""Build MuJoCo Warp's CUDA modules in the background while JAX compiles the training step.

From cold caches, one ``python train.py`` on an H200 (2026-12-17, mujoco-mjx 4.1.0, warp-lang
1.20.1) spent 49-53 s tracing and compiling the PPO training step in XLA and then, at the
step's first launch, 45-47 s building MuJoCo Warp's 54 CUDA modules one after another: two
independent pieces of host-side work, run back to back. :func:`start` steps one world of the
same model with MuJoCo Warp directly (no JAX) in a daemon thread, so its modules are built, and
written to Warp's kernel cache, while the main thread traces and compiles; when the JAX program
first launches a kernel its module is already loaded or cached. Warp builds modules from
several threads safely (codegen under its own lock, one build directory per thread), so a
module the JAX program needs before the thread reaches it is simply built there.

Nothing here changes what is simulated: the thread's world is a scratch copy.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from typing import Any


class WarpWarmup:
    """A background MuJoCo Warp step of one world; ``join()`` waits and re-raises nothing."""

    def __init__(
        self,
        mj_model: Any,
        warp_sizes: dict[str, int] | None,
        log: Callable,
        device: str = "cuda:0",
    ) -> None:
        self._mj_model = mj_model
        self._device = device
        self._sizes = dict(warp_sizes or {})
        self._log = log
        self.seconds: float | None = None
        self.error: str | None = None
        self._thread = threading.Thread(target=self._run, name="warp-warmup", daemon=True)

    def start(self) -> WarpWarmup:
        self._thread.start()
        return self

    def _run(self) -> None:
        t0 = time.monotonic()
        try:
            import warp as wp
            from mujoco.mjx.third_party import mujoco_warp as mjw

            from scorpion_mjx.envs.physics_mjx import warp_ready_model

            mj_model = warp_ready_model(self._mj_model)
            njmax = self._sizes.get("njmax")
            naconmax = self._sizes.get("naconmax")
            per_world = max(1, (naconmax or 1) // max(1, self._sizes.get("worlds", 1)))
            with wp.ScopedDevice(self._device):
                m = mjw.put_model(mj_model)
                kw: dict[str, int] = {"nworld": 1, "naconmax": per_world}
                if njmax:
                    kw["njmax"] = njmax
                d = mjw.make_data(mj_model, **kw)
                mjw.step(m, d)
                wp.synchronize_device(self._device)
            self.seconds = time.monotonic() - t0
        except Exception as exc:  # noqa: BLE001 - a failed warm-up only loses its head start
            self.error = f"{type(exc).__name__}: {exc}"

    def join(self, timeout: float | None = None) -> None:
        self._thread.join(timeout)

    def describe(self) -> str:
        if self.error:
            return f"MuJoCo Warp warm-up failed ({self.error}); its modules build on first use"
        if self.seconds is None:
            return "MuJoCo Warp warm-up still running"
        return f"MuJoCo Warp modules built in the background in {self.seconds:.1f}s"


def start(physics: Any, log: Callable[[str], None] = print) -> WarpWarmup | None:
    """Start warming up ``physics`` (an ``MjxPhysics`` on MuJoCo Warp on a CUDA device)."""
    if getattr(physics, "impl", None) != "warp":
        return None
    try:
        import warp as wp

        if not wp.is_cuda_available():
            return None
    except Exception:  # noqa: BLE001 - no Warp, no warm-up
        return None
    sizes = dict(physics.warp_sizes or {})
    sizes["worlds"] = int(physics.warp_worlds)
    return WarpWarmup(physics.mj_model, sizes, log).start()
