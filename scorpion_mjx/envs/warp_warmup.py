"""Build MuJoCo Warp's CUDA modules in the background while JAX compiles the training step.

From cold caches, one ``python train.py`` on an H200 (2026-12-17, mujoco-mjx 4.1.0, warp-lang
1.20.1) spent 49-53 s tracing and compiling the PPO training step in XLA and then, at the
step's first launch, 45-47 s building MuJoCo Warp's 54 CUDA modules one after another: two
independent pieces of host-side work, run back to back. :func:`start` builds them in a daemon
thread while the main thread traces and compiles.

A first version (2026-12-17) stepped one world in the thread, so the modules were built one at
a time, in the order the JAX program builds them too: on one H100 (2026-12-22) the thread and
the main thread each built the same 26 modules, ~26 s of serial work on the critical path
either way. Now the thread finds the step's modules in a dry run and builds them on a pool of
threads, and the JAX program's first MuJoCo Warp load waits for the pool
(:mod:`scorpion_mjx.envs.warp_module_builds`); a module the dry run missed builds at its first
launch, in the main thread, as before. The thread launches nothing and frees its scratch
worlds before the program may go on, so no Warp work of its overlaps the program's CUDA
graphs. The worlds are sized as the physics' (``nworld``, contact and row capacities), since
MuJoCo Warp picks some kernels' launch shapes from the batch size.

``SCORPION_MJX_WARP_WARMUP`` picks the mode: ``parallel`` (the default), ``step`` (the
2026-12-17 version: one step of one world in the thread, modules built as it reaches them,
while the program builds them too) or ``off``.

Nothing here changes what is simulated: the thread's worlds are a scratch copy.
"""

from __future__ import annotations

import functools
import os
import threading
import time
from collections.abc import Callable
from typing import Any


class WarpWarmup:
    """A background build of MuJoCo Warp's modules for a model; ``join()`` re-raises nothing."""

    def __init__(
        self,
        mj_model: Any,
        warp_sizes: dict[str, int] | None,
        log: Callable,
        device: str = "cuda:0",
        workers: int | None = None,
        mode: str = "parallel",
        options: dict[str, Any] | None = None,
    ) -> None:
        if mode not in WARMUP_MODES or mode == "off":
            raise ValueError(f"warm-up mode must be 'parallel' or 'step', got {mode!r}")
        self.mode = mode
        self._mj_model = mj_model
        self._device = device
        self._sizes = dict(warp_sizes or {})
        self._options = dict(options or {})
        self._log = log
        self.workers = build_workers() if workers is None else max(1, int(workers))
        self.seconds: float | None = None
        self.error: str | None = None
        #: The parallel build (a ``ModuleBuilds``) once it ran.
        self.builds: Any = None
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
            from scorpion_mjx.envs.warp_module_builds import ModuleBuilds

            mj_model = warp_ready_model(self._mj_model)
            if self.mode == "step":
                self._one_step(wp, mjw, mj_model)
            else:
                kw: dict[str, int] = {"nworld": max(1, int(self._sizes.get("worlds", 1)))}
                for name in ("naconmax", "njmax", "naccdmax"):
                    if self._sizes.get(name):
                        kw[name] = int(self._sizes[name])
                with wp.ScopedDevice(self._device), ModuleBuilds(_warp_module_class()) as builds:
                    self.builds = builds
                    scratch = [self._put_model(mjw, mj_model), mjw.make_data(mj_model, **kw)]
                    builds.dry_run(functools.partial(mjw.step, *scratch))
                    ffi = _ffi_module(wp)
                    if ffi is not None:  # MJX's own kernels, loaded at its first Warp call
                        device = wp.get_device(self._device)
                        builds.add(ffi, device, _resolve_block_dim(device))
                    builds.build(self.workers)
                    scratch.clear()  # freed while the program still waits
            self.seconds = time.monotonic() - t0
        except Exception as exc:  # noqa: BLE001 - a failed warm-up only loses its head start
            self.error = f"{type(exc).__name__}: {exc}"

    def _put_model(self, mjw: Any, mj_model: Any) -> Any:
        """MuJoCo Warp's model with the physics' own scalar options: MuJoCo Warp specialises
        kernels to them (the solver's to ``warn_overflow``, which the physics narrows)."""
        m = mjw.put_model(mj_model)
        for name, value in self._options.items():
            old = getattr(m.opt, name, None)
            if type(old) in (bool, int, float):
                setattr(m.opt, name, type(old)(value))
        return m

    def _one_step(self, wp: Any, mjw: Any, mj_model: Any) -> None:
        """The 2026-12-17 warm-up: step one world, building modules as the step reaches them."""
        per_world = max(
            1, (self._sizes.get("naconmax") or 1) // max(1, self._sizes.get("worlds", 1))
        )
        with wp.ScopedDevice(self._device):
            m = mjw.put_model(mj_model)
            kw: dict[str, int] = {"nworld": 1, "naconmax": per_world}
            if self._sizes.get("njmax"):
                kw["njmax"] = int(self._sizes["njmax"])
            mjw.step(m, mjw.make_data(mj_model, **kw))
            wp.synchronize_device(self._device)

    def join(self, timeout: float | None = None) -> None:
        self._thread.join(timeout)

    def summary(self) -> dict[str, Any]:
        """What the warm-up did, for the run's timings.json."""
        b = self.builds
        return {
            "mode": self.mode,
            "workers": self.workers,
            "modules_found": None if b is None else b.modules,
            # the pool's own timings: its first lines print before the run's compile log
            # starts reading Warp's output, so compile_log.json lists only the later ones
            "modules_built": None if b is None else [[n, round(t, 3)] for n, t in b.built],
            "build_s": None if b is None else b.build_s,
            "seconds": self.seconds,
            "loads_waited": None if b is None else b.waits,
            "waited_s": None if b is None else b.waited_s,
            "build_errors": [] if b is None else list(b.errors),
            "error": self.error,
        }

    def describe(self) -> str:
        if self.error:
            return f"MuJoCo Warp warm-up failed ({self.error}); its modules build on first use"
        if self.seconds is None:
            return "MuJoCo Warp warm-up still running"
        b = self.builds
        if b is None:
            return f"MuJoCo Warp modules built in the background in {self.seconds:.1f}s (one step)"
        text = (
            f"MuJoCo Warp modules built in the background in {self.seconds:.1f}s: "
            f"{b.modules} found by a dry run, built on {self.workers} threads in "
            f"{b.build_s:.1f}s; the JAX program waited {b.waited_s:.1f}s for {b.waits} of them"
        )
        if b.errors:
            text += f"; {len(b.errors)} failed there (built at their launch): {b.errors[0]}"
        return text


WARMUP_MODES = ("parallel", "step", "off")


def warmup_mode() -> str:
    """``SCORPION_MJX_WARP_WARMUP`` (default ``parallel``), checked."""
    mode = os.environ.get("SCORPION_MJX_WARP_WARMUP", "parallel").strip().lower() or "parallel"
    if mode not in WARMUP_MODES:
        raise ValueError(
            f"SCORPION_MJX_WARP_WARMUP must be one of {', '.join(WARMUP_MODES)}, got {mode!r}"
        )
    return mode


def build_workers() -> int:
    """Threads for the parallel build: ``SCORPION_MJX_WARP_BUILD_WORKERS``, else the CPU count
    less two (the main thread traces and compiles JAX meanwhile), at least 2."""
    value = os.environ.get("SCORPION_MJX_WARP_BUILD_WORKERS")
    if value:
        try:
            return max(1, int(value))
        except ValueError:
            raise ValueError(
                f"SCORPION_MJX_WARP_BUILD_WORKERS must be a whole number, got {value!r}"
            ) from None
    return max(2, (os.cpu_count() or 2) - 2)


def _ffi_module(wp: Any) -> Any:
    """The Warp module of MJX's FFI glue (None where this MJX has none)."""
    try:
        import mujoco.mjx.warp.ffi  # noqa: F401 - registers its kernels with Warp

        return wp.get_module("mujoco.mjx.warp.ffi")
    except Exception:  # noqa: BLE001 - only a head start is lost
        return None


def _resolve_block_dim(device: Any) -> Any:
    """The block size Warp's JAX FFI loads its module with (its default for the device)."""
    from warp._src.context import _resolve_launch_block_dim

    return _resolve_launch_block_dim(device, None)


def _warp_module_class() -> Any:
    """Warp's ``Module``, whose loader :class:`ModuleBuilds` patches; checked, so a Warp that
    moved it fails the warm-up with a message instead of patching the wrong thing."""
    from warp._src import context

    cls = getattr(context, "Module", None)
    if cls is None or "load" not in vars(cls):
        raise RuntimeError("this warp-lang has no warp._src.context.Module.load to build from")
    return cls


def start(physics: Any, log: Callable[[str], None] = print) -> WarpWarmup | None:
    """Start warming up ``physics`` (an ``MjxPhysics`` on MuJoCo Warp on a CUDA device)."""
    if getattr(physics, "impl", None) != "warp":
        return None
    mode = warmup_mode()
    if mode == "off":
        return None
    try:
        import warp as wp

        if not wp.is_cuda_available():
            return None
    except Exception:  # noqa: BLE001 - no Warp, no warm-up
        return None
    sizes = dict(physics.warp_sizes or {})
    sizes["worlds"] = int(physics.warp_worlds)
    options = scalar_options(
        getattr(getattr(getattr(physics, "model", None), "opt", None), "_impl", None)
    )
    return WarpWarmup(physics.mj_model, sizes, log, mode=mode, options=options).start()


def scalar_options(opt_impl: Any) -> dict[str, Any]:
    """The plain-number fields of an MJX model's MuJoCo Warp options (``model.opt._impl``)."""
    import dataclasses

    import numpy as np

    if opt_impl is None or not dataclasses.is_dataclass(opt_impl):
        return {}
    out = {}
    for f in dataclasses.fields(opt_impl):
        value = getattr(opt_impl, f.name)
        if isinstance(value, bool | int | float | np.integer | np.floating) and not hasattr(
            value, "name"
        ):
            out[f.name] = value.item() if isinstance(value, np.generic) else value
    return out
