"""What every benchmark engine shares: records, host facts, the action stream and the starts.

The lowest module of ``scorpion_mjx.bench``: the engines (``engines``, ``pybullet_engine``) and
the stage profilers (``stages``, ``warp_stages``) build on it; it imports none of them.

A case's result is a *record* (a flat dict, :func:`base_record`, with at least
:data:`REQUIRED_FIELDS`). Every engine simulates the same random starts (:func:`start_states`:
``env.reset`` of the waypoint env) under the same action stream (:func:`action_table`).
"""

from __future__ import annotations

import importlib.metadata
import os
import platform
import resource
import sys
import time
from collections.abc import Callable
from datetime import UTC, datetime
from typing import Any

import numpy as np

#: Control steps held in the action table (the stream repeats after this many).
ACTION_PERIOD = 64
#: Distinct per-env action sequences (env i uses sequence i % ACTION_ENVS).
ACTION_ENVS = 256
#: Fields every record has and their types (the JSON schema's required keys, one copy: the
#: engines write them, ``report.validate_record`` checks them).
RECORD_TYPES: dict[str, type] = {
    "engine": str,
    "label": str,
    "status": str,
    "device": str,
    "platform": str,
    "num_envs": int,
    "physics_steps_per_s": float,
    "env_steps_per_s": float,
    "compile_s": float,
    "timestamp": str,
    "host": str,
    "versions": dict,
    "nan_count": int,
    "peak_mem_bytes": int,
    "substeps": int,
    "control_steps": int,
}
#: The numeric fields, null where a case measured nothing (skipped, failed).
NULLABLE_FIELDS: tuple[str, ...] = (
    "physics_steps_per_s",
    "env_steps_per_s",
    "compile_s",
    "nan_count",
    "peak_mem_bytes",
    "substeps",
    "control_steps",
)
REQUIRED_FIELDS: tuple[str, ...] = tuple(RECORD_TYPES)


def log(msg: str) -> None:
    print(msg, flush=True)


# ----------------------------------------------------------------------------------------
# host facts
# ----------------------------------------------------------------------------------------
def cpu_model() -> str:
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.lower().startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine() or "unknown CPU"


def cpu_detail() -> str:
    """Family/model numbers, clock, cache and vector extensions from /proc/cpuinfo (a VM's
    "model name" is often generic; these identify the part)."""
    info: dict[str, str] = {}
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if not line.strip():
                    break  # the first processor is enough
                key, _, val = line.partition(":")
                info[key.strip()] = val.strip()
    except OSError:
        return platform.machine()
    parts = []
    if "cpu family" in info and "model" in info:
        parts.append(f"family {info['cpu family']} model {info['model']}")
    if "cpu MHz" in info:
        parts.append(f"{float(info['cpu MHz']):.0f} MHz")
    if "cache size" in info:
        parts.append(f"cache {info['cache size']}")
    flags = set(info.get("flags", "").split())
    ext = [f for f in ("avx2", "avx512f", "amx_tile") if f in flags]
    if ext:
        parts.append(" ".join(ext))
    return ", ".join(parts) or platform.machine()


def cpu_count() -> int:
    return int(os.cpu_count() or 1)


def cpu_device() -> str:
    return f"{cpu_model()} ({cpu_count()} cores)"


def versions() -> dict[str, str | None]:
    out: dict[str, str | None] = {"python": sys.version.split()[0]}
    for dist in (
        "jax",
        "jaxlib",
        "mujoco",
        "mujoco-mjx",
        "brax",
        "numpy",
        "pybullet",
        "warp-lang",
        "mujoco-warp",
    ):
        try:
            out[dist] = importlib.metadata.version(dist)
        except importlib.metadata.PackageNotFoundError:
            out[dist] = None
    return out


def jax_device() -> tuple[str, str]:
    """(device description, platform) of JAX's default device."""
    import jax

    dev = jax.devices()[0]
    if dev.platform == "cpu":
        return cpu_device(), "cpu"
    n = len(jax.devices())
    kind = str(getattr(dev, "device_kind", dev))
    return (f"{kind}" + (f" (x{n})" if n > 1 else "")), dev.platform


def peak_memory(use_jax: bool) -> tuple[int | None, str]:
    """Peak memory in bytes and what it measures (accelerator pool or host RSS)."""
    if use_jax:
        try:
            import jax

            dev = jax.devices()[0]
            if dev.platform != "cpu":
                stats = dev.memory_stats() or {}
                if "peak_bytes_in_use" in stats:
                    return int(stats["peak_bytes_in_use"]), f"{dev.platform} peak_bytes_in_use"
        except Exception:  # pragma: no cover - depends on the backend
            pass
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    # Linux reports KiB, macOS bytes.
    return int(rss if sys.platform == "darwin" else rss * 1024), "host maxrss"


def is_oom(exc: BaseException) -> bool:
    text = f"{type(exc).__name__}: {exc}".lower()
    return any(
        s in text
        for s in ("resource_exhausted", "out of memory", "outofmemory", "oom", "cuda_error_out")
    )


def timed_calls(
    call: Callable[[], Any], min_time_s: float, warmup_s: float | None = None
) -> tuple[int, float]:
    """(calls, seconds) a case's rate is measured over, the one timing rule of every engine.

    The warm-up call itself (``warmup_s``, already made) when it lasted ``min_time_s``: a long
    warm-up is a measurement in its own right (JAX engines are compiled ahead). Otherwise
    ``call()`` repeated until ``min_time_s`` has passed. ``warmup_s=None`` never counts the
    warm-up (MuJoCo Warp: its first call also loads modules and captures the CUDA graph)."""
    if warmup_s is not None and warmup_s >= min_time_s:
        return 1, warmup_s
    calls, total = 0, 0.0
    while calls == 0 or total < min_time_s:
        t = time.perf_counter()
        call()
        total += time.perf_counter() - t
        calls += 1
    return calls, total


def _loadavg() -> float | None:
    try:
        return round(os.getloadavg()[0], 2)
    except OSError:
        return None


def base_record(engine: str, label: str, num_envs: int, **extra: Any) -> dict[str, Any]:
    rec: dict[str, Any] = {
        "engine": engine,
        "label": label,
        "status": "ok",
        "message": "",
        "device": cpu_device(),
        "platform": "cpu",
        "cpu_model": cpu_model(),
        "cpu_count": cpu_count(),
        "cpu_detail": cpu_detail(),
        "num_envs": int(num_envs),
        "substeps": None,
        "control_steps": None,
        "timed_calls": 0,
        "timed_control_steps": 0,
        "env_steps_per_s": None,
        "physics_steps_per_s": None,
        "compile_s": 0.0,
        "setup_s": None,
        "warmup_s": None,
        "run_s": None,
        "peak_mem_bytes": None,
        "peak_mem_kind": None,
        "nan_count": None,
        "invalid_count": None,
        "threads": None,
        "timestamp": datetime.now(UTC).isoformat(timespec="seconds"),
        "host": platform.node(),
        "nproc_env": os.environ.get("NPROC"),
        # XLA compiler flags in effect (e.g. --xla_gpu_triton_gemm_any=true): they change speed
        "xla_flags": os.environ.get("XLA_FLAGS"),
        "loadavg_1m": _loadavg(),
        "versions": versions(),
    }
    rec.update(extra)
    return rec


# ----------------------------------------------------------------------------------------
# the shared action stream and env
# ----------------------------------------------------------------------------------------
def action_table(seed: int = 0) -> np.ndarray:
    """(ACTION_PERIOD, ACTION_ENVS, 3) policy actions in [-1, 1]; env i, control step t uses
    ``table[t % ACTION_PERIOD, i % ACTION_ENVS]``. Motors are biased forward (the robot walks
    and turns rather than jitters in place); the tail sweeps its range."""
    rng = np.random.default_rng(seed)
    a = rng.uniform(-1.0, 1.0, size=(ACTION_PERIOD, ACTION_ENVS, 3))
    a[..., :2] = np.clip(0.5 + 0.5 * a[..., :2], -1.0, 1.0)
    return a.astype(np.float32)


def actions_at(table: Any, t: Any, num_envs: int, xp: Any = np) -> Any:
    idx = xp.arange(num_envs) % table.shape[1]
    return table[t % table.shape[0]][idx]


def make_bench_env(backend: str, model_path: str | None = None, **env_config: Any):
    from scorpion_mjx.envs import EnvConfig, make_env

    return make_env(backend=backend, config=EnvConfig(**env_config), model_path=model_path)


def start_states(env: Any, num_envs: int, seed: int) -> Any:
    """``jax.vmap(env.reset)`` of ``num_envs`` keys from ``seed`` (the same starts everywhere)."""
    import jax

    keys = jax.random.split(jax.random.PRNGKey(seed), num_envs)
    return jax.jit(jax.vmap(env.reset))(keys)


def walked_states(env: Any, num_envs: int, seed: int, control_steps: int) -> Any:
    """:func:`start_states` walked ``control_steps`` env steps under the action stream (so feet
    are on the floor and the loops are loaded): the batch the stage profiles time."""
    import jax
    import jax.numpy as jnp

    state = start_states(env, num_envs, seed)
    table = jnp.asarray(action_table(seed))
    vstep = jax.jit(jax.vmap(env.step))
    for t in range(control_steps):
        state = vstep(state, actions_at(table, t, num_envs, jnp))
    return state


def control_table(env: Any, seed: int) -> np.ndarray:
    """The action table mapped to full actuator control vectors by ``env.controls``."""
    import jax
    import jax.numpy as jnp

    table = jnp.asarray(action_table(seed))
    return np.asarray(jax.jit(jax.vmap(jax.vmap(env.controls)))(table), dtype=np.float64)


def variant_tags(env_config: dict[str, Any] | None, model_path: str | None = None) -> str:
    """``"model=PATH, key=value, ..."`` naming a run's non-default model and simulation
    overrides ("" for none): the one spelling of a variant in labels and report headers."""
    tags = [f"{k}={v}" for k, v in sorted((env_config or {}).items())]
    if model_path:
        tags.insert(0, f"model={model_path}")
    return ", ".join(tags)
