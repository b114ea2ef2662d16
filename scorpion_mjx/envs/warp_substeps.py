"""Several MuJoCo Warp physics steps in one MJX call.

Through MJX, every ``mjx.step`` on the Warp implementation is one XLA foreign-function call:
JAX hands MuJoCo Warp every array of the model and the data, Warp looks up (or captures) the
CUDA graph of one step for those addresses and launches it. On one H100 the Warp env step's
time per physics step fits 0.81 ms + 0.30 us x num_envs (4,096 to 65,536 envs), while Warp's
own captured step has no such fixed term (``docs/benchmarks.md``): about 0.8 ms per call
whatever the batch, 14 % of a step at 16,384 envs (mujoco-mjx 3.17). The env's control step is
15 such calls. Fused into one, on one H200 with mujoco-mjx 4.1, the env step ran 3.68M physics
steps/s at 16,384 envs against 3.58M with one call per step (+2.7 %), so it is the default on
Warp (``EnvConfig.substep_fusion``). It simulates the same thing: the same states as one call
per step to 1e-6 on the CPU, and within MuJoCo Warp's own run-to-run spread on a GPU
(``tests/test_env_core.py``).

:func:`fused_step` builds ``step_n(m, d)``: the same foreign-function call as MJX's own
``mujoco.mjx.warp.forward.step``, with the same arguments and outputs, whose Warp side runs
``mujoco_warp.step`` ``n`` times, so one call (one captured graph) advances ``n`` physics steps.
It is made from MJX's generated binding itself (``_step_shim`` / ``_step_jax_impl`` of
``mujoco.mjx.warp.forward``; mujoco-mjx 3.17 and 4.1): the two functions are re-bound with ``n``
steps in place of one, nothing of them is copied by hand, so the buffers, their layout and
the batching rule stay MJX's. Where an MJX version lays its binding out differently,
:func:`fused_step` raises a clear error instead of guessing.
"""

from __future__ import annotations

import threading
import types
from collections.abc import Callable
from typing import Any

_LOCK = threading.Lock()
_CACHE: dict[int, Callable[[Any, Any], Any]] = {}


class _RepeatedStep:
    """Stands in for the ``mujoco_warp`` module inside the re-bound shim: ``step`` runs
    ``n`` steps, every other name is the real module's."""

    def __init__(self, module: Any, n: int) -> None:
        self._module = module
        self._n = n

    def __getattr__(self, name: str) -> Any:
        return getattr(self._module, name)

    def step(self, m: Any, d: Any) -> None:
        for _ in range(self._n):
            self._module.step(m, d)


def _rebind(func: types.FunctionType, name: str, **globals_: Any) -> types.FunctionType:
    """``func`` with some of its module globals replaced (same code, defaults, annotations)."""
    scope = dict(func.__globals__)
    scope.update(globals_)
    out = types.FunctionType(func.__code__, scope, name, func.__defaults__, func.__closure__)
    out.__kwdefaults__ = func.__kwdefaults__
    out.__annotations__ = dict(func.__annotations__)
    out.__qualname__ = name
    out.__module__ = __name__
    return out


def fused_step(n: int) -> Callable[[Any, Any], Any]:
    """``step_n(m, d)``: ``n`` MuJoCo Warp physics steps in one MJX foreign-function call.

    ``m`` and ``d`` are MJX's Warp-implementation model and data (``mjx.put_model(...,
    impl="warp")``); ``step_n`` vmaps like ``mjx.step``. ``n == 1`` is MJX's own step.
    """
    if not isinstance(n, int) or n < 1:
        raise ValueError(f"fused_step: n must be a positive int, got {n!r}")
    with _LOCK:
        if n in _CACHE:
            return _CACHE[n]
        import jax
        import mujoco.mjx.third_party.mujoco_warp as mjwarp
        from mujoco.mjx.warp import ffi
        from mujoco.mjx.warp import forward as warp_forward

        if n == 1:
            _CACHE[n] = warp_forward.step
            return warp_forward.step
        shim = getattr(warp_forward, "_step_shim", None)
        inner = getattr(shim, "__wrapped__", None)
        impl = getattr(warp_forward, "_step_jax_impl", None)
        if (
            not isinstance(inner, types.FunctionType)
            or not isinstance(impl, types.FunctionType)
            or "mjwarp" not in inner.__code__.co_names
            or "_step_shim" not in impl.__code__.co_names
        ):
            raise RuntimeError(
                "this mujoco-mjx's Warp binding is not laid out as scorpion_mjx expects "
                "(mujoco.mjx.warp.forward._step_shim calling mjwarp.step, wrapped by "
                "_step_jax_impl, as in mujoco-mjx 3.17 to 4.1): "
                "run with EnvConfig(substep_fusion=1)"
            )
        inner_n = _rebind(inner, f"_step{n}_shim", mjwarp=_RepeatedStep(mjwarp, n))
        shim_n = ffi.format_args_for_warp(inner_n)
        impl_n = _rebind(impl, f"_step{n}_jax_impl", _step_shim=shim_n)

        @jax.custom_batching.custom_vmap
        @ffi.marshal_jax_warp_callable
        def step_n(m: Any, d: Any) -> Any:
            return impl_n(m, d)

        @step_n.def_vmap
        @ffi.marshal_custom_vmap
        def _step_n_vmap(unused_axis_size: int, is_batched: Any, m: Any, d: Any) -> Any:
            return step_n(m, d), is_batched[1]

        _CACHE[n] = step_n
        return step_n
