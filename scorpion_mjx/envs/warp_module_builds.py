"""Build the Warp modules a function launches in parallel, with other threads' loads held.

Warp builds a module (codegen, then NVRTC) when a kernel of it is first launched, so a MuJoCo
Warp step from cold caches builds its ~40 CUDA modules one after another: ~26 s on one H100's
host (2026-12-22, mujoco-mjx 4.2.0, warp-lang 1.20.1). Warp itself can build modules from
several threads (``wp.force_load(max_workers=...)``: codegen under its lock, the compiler
outside it), but it only knows the modules already defined, and MuJoCo Warp defines most of its
kernels while it runs (closures specialised to the model, the sizes and the options).

:class:`ModuleBuilds` finds them with a *dry run*: it calls the function once with
``Module.load`` answering ``None`` to every launch made from that thread, which makes
``wp.launch`` return without launching (Warp's own early return for a module that did not
load), and records each ``(module, device, block_dim)`` asked for, in order. Loads made on the
way for other reasons (an occupancy query that needs the binary) are real. It then builds the
recorded modules in a thread pool.

While it works, a load from any other thread (the JAX program's first MuJoCo Warp call) waits
until the pool is done, then loads as it would have. It waits for all of it, not just for its
own module: a module rebuilt under a CUDA graph the JAX program has captured (a generic
kernel's new overload changes the module's hash) unloads the old binary, which breaks the
graph. When only the module's own build was awaited, one of three runs on one H100
(2026-12-22) failed with "Graph creation error: invalid argument", most likely so (not
proven). Once the pool is done the program is the only thread that touches Warp.

The patch of ``Module.load`` is installed for the warm-up only and removed after it; it never
changes what a launch computes: a thread other than the dry run's gets the original load, at
most later.
"""

from __future__ import annotations

import sys
import threading
import time
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from typing import Any

#: The longest another thread waits for the pool; past it that thread, and every later load,
#: goes on without waiting (a stuck warm-up costs this once, not once per module).
WAIT_LIMIT_S = 300.0


class ModuleBuilds:
    """Record a function's module loads in a dry run, build them in parallel, make others wait.

    ``module_cls`` is Warp's ``Module`` class (a stand-in in tests); use as a context manager
    (``with ModuleBuilds(cls) as builds: builds.dry_run(fn); builds.build(workers)``).
    """

    def __init__(self, module_cls: Any, wait_limit_s: float = WAIT_LIMIT_S) -> None:
        self._cls = module_cls
        self.wait_limit_s = float(wait_limit_s)
        #: True once a load stopped waiting for a pool that had not finished in time.
        self.gave_up = False
        self._orig = module_cls.__dict__["load"]
        self._owner: int | None = None
        self._dry_thread: int | None = None
        self._seen: set[tuple[int, str, Any]] = set()
        #: ``(module, device, block_dim)`` the dry run's launches asked for, first-asked order.
        self.recorded: list[tuple[Any, Any, Any]] = []
        self._done = threading.Event()
        self.errors: list[str] = []
        #: ``(module name, seconds)`` of each module the pool loaded, in finishing order.
        self.built: list[tuple[str, float]] = []
        self.build_s: float | None = None
        self.waits = 0
        self.waited_s = 0.0
        self._lock = threading.Lock()

    # --- the patch --------------------------------------------------------------------------
    def __enter__(self) -> ModuleBuilds:
        builds = self
        self._owner = threading.get_ident()

        def load(module: Any, device: Any, block_dim: Any = None, *args: Any, **kwargs: Any):
            tid = threading.get_ident()
            if tid == builds._dry_thread and sys._getframe(1).f_code.co_name == "launch":
                builds.add(module, device, block_dim)
                return None
            if tid != builds._owner and not builds._done.is_set() and not builds.gave_up:
                t = time.monotonic()
                if not builds._done.wait(builds.wait_limit_s):
                    builds.gave_up = True
                with builds._lock:
                    builds.waits += 1
                    builds.waited_s += time.monotonic() - t
            return builds._orig(module, device, block_dim, *args, **kwargs)

        self._cls.load = load
        return self

    def __exit__(self, *exc: Any) -> None:
        self._cls.load = self._orig
        self._done.set()

    # --- the two phases ---------------------------------------------------------------------
    def dry_run(self, fn: Callable[[], Any]) -> int:
        """Call ``fn`` with this thread's launches skipped and recorded; the number recorded."""
        self._dry_thread = threading.get_ident()
        try:
            fn()
        finally:
            self._dry_thread = None
        return len(self.recorded)

    def add(self, module: Any, device: Any, block_dim: Any = None) -> None:
        """Record ``module`` for the build, once per (module, device, block_dim): what the dry
        run's launches ask for, and any a launch it cannot see will load."""
        key = (id(module), str(device), block_dim)
        if key not in self._seen:
            self._seen.add(key)
            self.recorded.append((module, device, block_dim))

    def build(self, workers: int) -> None:
        """Build every recorded module on ``workers`` threads, in the order first asked for;
        errors are kept, not raised (the module then builds, or fails, at its launch as it
        would have anyway)."""
        by_module: dict[int, list[tuple[Any, Any, Any]]] = {}
        for item in self.recorded:
            by_module.setdefault(id(item[0]), []).append(item)
        t = time.monotonic()

        def one(items: list[tuple[Any, Any, Any]]) -> None:
            try:
                for module, device, block_dim in items:
                    t_one = time.monotonic()
                    self._orig(module, device, block_dim)
                    with self._lock:
                        self.built.append((getattr(module, "name", "?"), time.monotonic() - t_one))
            except Exception as exc:  # noqa: BLE001 - reported; the launch retries it
                with self._lock:
                    self.errors.append(f"{getattr(items[0][0], 'name', '?')}: {exc}")

        with ThreadPoolExecutor(max_workers=max(1, workers), thread_name_prefix="warp-build") as ex:
            list(ex.map(one, by_module.values()))
        self.build_s = time.monotonic() - t

    @property
    def modules(self) -> int:
        return len({id(m) for m, _, _ in self.recorded})
