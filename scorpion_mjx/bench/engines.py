"""Benchmark engines: one function per engine that measures one (engine, num_envs) case.

Every engine simulates the project's scorpion scene (``models/mjcf/scene.xml``; PyBullet loads
``models/urdf/scorpion.urdf``) from the same random starts (``env.reset`` of the waypoint env)
under the same action stream (``common.action_table``: seeded policy actions in [-1, 1]^3,
held for each 0.1 s control step and mapped to actuator controls by the env's own
``controls``, i.e. ``task.action_to_controls``).

A case returns a *record* (a flat dict, see ``common.base_record``). Rates exclude compilation:
JAX engines are compiled ahead of time (``jit(...).lower(...).compile()``, timed as
``compile_s``), then run once to warm up, then timed over repeated calls until ``min_time_s``
has passed (or the warm-up call itself, if it already took that long).

Engines (``ENGINES``):

``mjx``        the real env step, ``jax.vmap(env.step)`` in a ``lax.scan`` over control steps
``mjx-raw``    physics only: ``jax.vmap`` of the env's substep scan of ``mjx.step``
``mujoco``     C MuJoCo: ``mujoco.rollout`` of the whole batch per control step (the env's
               C backend), on all cores and on one core
``mujoco-env`` the real env step on the C MuJoCo backend (one ``pure_callback`` per step)
``pybullet``   PyBullet, one env per process (no batched stepping) - ``pybullet_engine``
``warp``       the env step on MJX's Warp implementation (MuJoCo Warp; CUDA GPUs)
``warp-raw``   physics only on MuJoCo Warp
``ppo``        the whole Brax PPO training loop (``scorpion_mjx.training.runner``)
"""

from __future__ import annotations

import importlib.util
import os
import sys
import tempfile
import time
import traceback
from typing import Any

import numpy as np

from scorpion_mjx.bench.common import (
    action_table,
    actions_at,
    base_record,
    control_table,
    cpu_count,
    is_oom,
    jax_device,
    log,
    make_bench_env,
    peak_memory,
    start_states,
    timed_calls,
    variant_tags,
)

#: All engine names, in the order they run.
ENGINES: tuple[str, ...] = (
    "mjx",
    "mjx-raw",
    "mujoco",
    "mujoco-env",
    "pybullet",
    "warp",
    "warp-raw",
    "ppo",
)
JAX_ENGINES = ("mjx", "mjx-raw", "warp", "warp-raw", "mujoco-env", "ppo")


def _fill_rates(rec: dict[str, Any], steps: int, seconds: float, num_envs: int) -> None:
    rec["timed_control_steps"] = int(steps)
    rec["run_s"] = float(seconds)
    seconds = max(seconds, 1e-9)
    rec["env_steps_per_s"] = num_envs * steps / seconds
    rec["physics_steps_per_s"] = num_envs * steps * rec["substeps"] / seconds


# ----------------------------------------------------------------------------------------
# JAX engines: mjx, mjx-raw, warp, warp-raw, mujoco-env
# ----------------------------------------------------------------------------------------
def _note_env_config(
    rec: dict[str, Any], env_config: dict[str, Any] | None, model_path: str | None = None
) -> None:
    """Record simulation overrides and a non-default model, and name them in the label, so
    variants stay apart in one report."""
    rec["env_config"] = dict(env_config or {})
    rec["model_path"] = str(model_path) if model_path else None
    tags = variant_tags(env_config, model_path)
    if tags:
        rec["label"] += f" [{tags}]"


def run_jax_rollout(
    engine: str,
    num_envs: int,
    control_steps: int,
    seed: int = 0,
    min_time_s: float = 2.0,
    threads: int | None = None,
    model_path: str | None = None,
    env_config: dict[str, Any] | None = None,
) -> dict[str, Any]:
    import jax
    import jax.numpy as jnp

    raw = engine.endswith("-raw")
    impl = "warp" if engine.startswith("warp") else "jax"
    backend = "mujoco" if engine == "mujoco-env" else "mjx"
    label = {
        "mjx": "MJX env step",
        "mjx-raw": "MJX raw physics",
        "warp": "MuJoCo Warp env step",
        "warp-raw": "MuJoCo Warp raw physics",
        "mujoco-env": "env step on C MuJoCo",
    }[engine]
    rec = base_record(engine, label, num_envs)
    if backend == "mujoco":
        threads = int(threads or cpu_count())
        rec["threads"] = threads
        rec["label"] = f"{label}, {threads} thread" + ("s" if threads > 1 else "")
    else:
        rec["device"], rec["platform"] = jax_device()
    rec["mjx_impl"] = impl if backend == "mjx" else None
    _note_env_config(rec, env_config, model_path)

    t0 = time.perf_counter()
    cfg: dict[str, Any] = {"mjx_impl": impl} if backend == "mjx" else {"nthread": threads}
    cfg.update(env_config or {})
    if impl == "warp":
        # MuJoCo Warp has one contact buffer for the whole batch: size it for num_envs worlds.
        cfg.setdefault("warp_worlds", num_envs)
    env = make_bench_env(backend, model_path, **cfg)
    if impl == "warp":
        rec["warp_sizes"] = env.physics.warp_sizes
        rec["substep_fusion"] = env.physics.fusion  # the value used (the default resolves)
    rec["substeps"] = env.substeps
    rec["control_steps"] = control_steps
    state = start_states(env, num_envs, seed)
    jax.block_until_ready(state)
    table = jnp.asarray(action_table(seed))
    idx = jnp.arange(num_envs) % table.shape[1]
    rec["setup_s"] = time.perf_counter() - t0

    if raw:
        ctrl_table = jax.vmap(jax.vmap(env.controls))(table)
        carry0 = state.pipeline_state
        vstep = jax.vmap(env.physics.step)

        def one(c: Any, t: Any) -> tuple[Any, Any]:
            return vstep(c, ctrl_table[t % table.shape[0]][idx]), jnp.zeros((), jnp.float32)

    else:
        carry0 = state
        vstep = jax.vmap(env.step)

        def one(c: Any, t: Any) -> tuple[Any, Any]:
            s = vstep(c, table[t % table.shape[0]][idx])
            return s, jnp.sum(s.metrics["invalid"])

    def rollout(carry: Any, t0: Any) -> tuple[Any, Any]:
        def body(c: Any, i: Any) -> tuple[Any, None]:
            s, inv = c
            s, n = one(s, t0 + i)
            return (s, inv + n), None

        (s, inv), _ = jax.lax.scan(
            body, (carry, jnp.zeros((), jnp.float32)), jnp.arange(control_steps)
        )
        return s, inv

    donate = (0,) if jax.devices()[0].platform != "cpu" else ()
    t = time.perf_counter()
    compiled = jax.jit(rollout, donate_argnums=donate).lower(carry0, jnp.int32(0)).compile()
    rec["compile_s"] = time.perf_counter() - t
    log(f"  compiled in {rec['compile_s']:.1f}s")

    holder: dict[str, Any] = {"c": carry0, "t": 0}
    invalid: list[float] = []  # the env's invalid-state resets, per call

    def call() -> None:
        c, inv = compiled(holder["c"], jnp.int32(holder["t"]))
        jax.block_until_ready(c)
        holder["c"] = c
        holder["t"] += control_steps
        invalid.append(float(inv))

    t = time.perf_counter()
    call()
    rec["warmup_s"] = time.perf_counter() - t
    log(f"  warm-up call ({control_steps} control steps) {rec['warmup_s']:.2f}s")
    # A long warm-up of an XLA engine is a compile-free measurement (compiled ahead above). Not
    # on MuJoCo Warp: its first call also loads Warp's modules and captures the CUDA graph (on
    # a fresh H200 it took 5.0 s, a rate of 982k physics steps/s against 3.68M in later calls).
    warm = None if impl == "warp" else rec["warmup_s"]
    calls, seconds = timed_calls(call, min_time_s, warm)
    rec["timed_calls"] = calls
    _fill_rates(rec, calls * control_steps, seconds, num_envs)
    final = holder["c"] if raw else holder["c"].pipeline_state
    qpos, qvel = np.asarray(final.qpos), np.asarray(final.qvel)
    bad = ~(np.isfinite(qpos).all(axis=-1) & np.isfinite(qvel).all(axis=-1))
    rec["nan_count"] = int(bad.sum())
    rec["invalid_count"] = None if raw else int(sum(invalid[-calls:]))  # the timed calls
    rec["peak_mem_bytes"], rec["peak_mem_kind"] = peak_memory(use_jax=True)
    return rec


# ----------------------------------------------------------------------------------------
# C MuJoCo: mujoco.rollout through the env's C backend
# ----------------------------------------------------------------------------------------
def run_mujoco(
    num_envs: int,
    control_steps: int,
    seed: int = 0,
    min_time_s: float = 2.0,
    threads: int | None = None,
    model_path: str | None = None,
    env_config: dict[str, Any] | None = None,
) -> dict[str, Any]:
    threads = int(threads or cpu_count())
    label = f"C MuJoCo rollout, {threads} thread" + ("s" if threads > 1 else "")
    rec = base_record("mujoco", label, num_envs, threads=threads)
    _note_env_config(rec, env_config, model_path)
    t0 = time.perf_counter()
    env = make_bench_env("mujoco", model_path, nthread=threads, **(env_config or {}))
    phys = env.physics
    rec["substeps"] = env.substeps
    rec["control_steps"] = control_steps
    states = np.asarray(start_states(env, num_envs, seed).pipeline_state.physics, np.float64)
    ctrl_table = control_table(env, seed)
    rec["setup_s"] = time.perf_counter() - t0

    holder = {"s": states, "t": 0}

    def call() -> None:
        s = holder["s"]
        for _ in range(control_steps):
            s = phys.rollout(s, actions_at(ctrl_table, holder["t"], num_envs))
            holder["t"] += 1
        holder["s"] = s

    t = time.perf_counter()
    call()
    rec["warmup_s"] = time.perf_counter() - t
    log(f"  warm-up call ({control_steps} control steps) {rec['warmup_s']:.2f}s")
    calls, seconds = timed_calls(call, min_time_s, rec["warmup_s"])
    rec["timed_calls"] = calls
    _fill_rates(rec, calls * control_steps, seconds, num_envs)
    final = holder["s"]
    lay = phys.layout
    ok = np.isfinite(final[:, lay.qpos]).all(axis=-1) & np.isfinite(final[:, lay.qvel]).all(-1)
    rec["nan_count"] = int((~ok).sum())
    rec["peak_mem_bytes"], rec["peak_mem_kind"] = peak_memory(use_jax=False)
    phys.close()
    return rec


# ----------------------------------------------------------------------------------------
# Brax PPO: the whole training loop
# ----------------------------------------------------------------------------------------
def ppo_config(
    num_envs: int, backend: str, updates: int = 4, preset: str | None = None, seed: int = 0
):
    """A short ``TrainConfig``: the preset's layout scaled to ``num_envs``, ``updates`` PPO
    updates in two eval intervals (the first eval is at step 0 and only compiles)."""
    from scorpion_mjx.training.presets import get_preset

    preset = preset or ("paper" if backend == "mjx" else "cpu")
    base = get_preset(preset)
    seqs = base.batch_size * base.num_minibatches
    per_env = max(seqs // base.num_envs, 1)  # unrolls each env contributes per update
    total_seqs = per_env * num_envs
    num_minibatches = base.num_minibatches
    while num_minibatches > 1 and total_seqs % num_minibatches:
        num_minibatches //= 2
    batch_size = max(total_seqs // num_minibatches, 1)
    updates = max(int(updates), 2)
    cfg = base.replace(
        backend=backend,
        num_envs=int(num_envs),
        batch_size=batch_size,
        num_minibatches=num_minibatches,
        num_evals=3,
        num_eval_envs=min(base.num_eval_envs, 16),
        evaluate=False,
        seed=seed,
        preset=f"bench-{preset}",
        name="bench",
    )
    return cfg.replace(num_timesteps=updates * cfg.env_steps_per_update())


def run_ppo(
    num_envs: int,
    backend: str | None = None,
    updates: int = 4,
    seed: int = 0,
    model_path: str | None = None,
    env_config: dict[str, Any] | None = None,
) -> dict[str, Any]:
    import io

    import jax

    from scorpion_mjx.envs import load_model, substeps_for
    from scorpion_mjx.task import TaskConfig
    from scorpion_mjx.training.runner import run_training

    platform_ = jax.devices()[0].platform
    backend = backend or ("mjx" if platform_ != "cpu" else "mujoco")
    label = f"Brax PPO training ({backend} backend)"
    overrides = dict(env_config or {})  # named in the label; mjx_impl is in it already
    if backend == "warp":  # the mjx env backend on MJX's Warp implementation
        backend, label = "mjx", "Brax PPO training (MuJoCo Warp)"
        env_config = {**(env_config or {}), "mjx_impl": "warp"}
    cfg = ppo_config(num_envs, backend, updates=updates, seed=seed)
    if model_path is not None:
        cfg = cfg.replace(model_path=str(model_path))
    if env_config:
        cfg = cfg.replace(env_config={**cfg.env_config, **env_config})
    rec = base_record("ppo", label, num_envs)
    _note_env_config(rec, overrides, model_path)
    if backend == "mjx":
        rec["device"], rec["platform"] = jax_device()
    else:
        rec["threads"] = cpu_count()
    from scorpion_mjx.envs import EnvConfig

    rec["substeps"] = substeps_for(load_model(cfg.model_path, EnvConfig()), TaskConfig())
    rec["control_steps"] = cfg.unroll_length
    rec["ppo"] = {
        "backend": backend,
        "num_envs": cfg.num_envs,
        "unroll_length": cfg.unroll_length,
        "batch_size": cfg.batch_size,
        "num_minibatches": cfg.num_minibatches,
        "num_updates_per_batch": cfg.num_updates_per_batch,
        "num_timesteps": cfg.num_timesteps,
        "env_steps_per_update": cfg.env_steps_per_update(),
    }
    log(
        f"  PPO: {cfg.num_envs} envs, unroll {cfg.unroll_length}, batch {cfg.batch_size} x "
        f"{cfg.num_minibatches}, {cfg.num_timesteps:,} env steps"
    )

    class Tee(io.TextIOBase):
        def write(self, s: str) -> int:
            for line in s.splitlines():
                if line.strip():
                    log("  ppo| " + line)
            return len(s)

    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="scorpion-bench-ppo-") as tmp:
        result = run_training(cfg, run_dir=os.path.join(tmp, "run"), stream=Tee())
    wall = time.perf_counter() - t0
    tm = result.timings
    rec["compile_s"] = float(tm.get("compile_s", 0.0))
    rec["setup_s"] = float(tm.get("first_eval_s", 0.0))
    rec["run_s"] = float(tm.get("train_s", 0.0))
    rec["wall_s"] = wall
    rec["eval_s"] = float(tm.get("eval_s", 0.0))
    sps = float(tm.get("env_steps_per_s", 0.0))
    rec["env_steps_per_s"] = sps
    rec["physics_steps_per_s"] = sps * rec["substeps"]
    rec["timed_control_steps"] = int(result.env_steps) // max(num_envs, 1)  # per env
    rec["total_env_steps"] = int(result.env_steps)
    finite = all(
        bool(np.all(np.isfinite(np.asarray(x)))) for x in jax.tree_util.tree_leaves(result.params)
    )
    rec["nan_count"] = 0 if finite else 1
    rec["peak_mem_bytes"], rec["peak_mem_kind"] = peak_memory(use_jax=backend == "mjx")
    if sps <= 0:
        rec["status"] = "error"
        rec["message"] = "training reported no env steps/s (too short a run?)"
    return rec


# ----------------------------------------------------------------------------------------
# dispatch
# ----------------------------------------------------------------------------------------
def unavailable(engine: str, ppo_backend: str | None = None) -> str | None:
    """Why ``engine`` cannot run here (None if it can); ``ppo`` with ``ppo_backend="warp"``
    needs what the Warp engines need."""
    if engine == "pybullet" and importlib.util.find_spec("pybullet") is None:
        return "pybullet is not installed (pip install pybullet, or the [bullet] extra)"
    if engine.startswith("warp") or (engine == "ppo" and ppo_backend == "warp"):
        if importlib.util.find_spec("warp") is None:
            return (
                "MuJoCo Warp needs NVIDIA Warp (pip install warp-lang, or the [warp] extra); "
                "it is fast on CUDA GPUs and runs, slowly, on a CPU"
            )
    return None


#: ``EnvConfig`` fields that only MuJoCo Warp reads: a case of another engine runs without them
#: (and its record and label do not name them).
WARP_ONLY_ENV_CONFIG: tuple[str, ...] = ("warp_naconmax", "warp_njmax", "substep_fusion")


def run_case(case: dict[str, Any]) -> dict[str, Any]:
    """Run one case (a dict: engine, num_envs, control_steps, seed, min_time_s, threads,
    model_path, ppo_*); never raises: failures come back as records with a status."""
    engine = case["engine"]
    n = int(case["num_envs"])
    env_config = dict(case.get("env_config") or {})
    runs_warp = engine in ("warp", "warp-raw") or (
        engine == "ppo" and case.get("ppo_backend") == "warp"
    )
    dropped = sorted(k for k in env_config if k in WARP_ONLY_ENV_CONFIG) if not runs_warp else []
    for key in dropped:  # so that one run can time Warp variants beside C MuJoCo and MJX-JAX
        log(f"  [{engine}] --env-config {key}={env_config.pop(key)} concerns MuJoCo Warp only")
    common = dict(
        seed=int(case.get("seed", 0)),
        min_time_s=float(case.get("min_time_s", 2.0)),
        model_path=case.get("model_path"),
        env_config=env_config,
    )
    try:
        why = unavailable(engine, case.get("ppo_backend"))
        if why:
            return base_record(engine, engine, n, status="skipped", message=why)
        cs = int(case.get("control_steps", 2))
        if engine in ("mjx", "mjx-raw", "warp", "warp-raw", "mujoco-env"):
            return run_jax_rollout(engine, n, cs, threads=case.get("threads"), **common)
        if engine == "mujoco":
            return run_mujoco(n, cs, threads=case.get("threads"), **common)
        if engine == "pybullet":
            from scorpion_mjx.bench.pybullet_engine import run_pybullet

            if common.pop("env_config"):
                return base_record(
                    engine, engine, n, status="skipped",
                    message="--env-config sets MuJoCo solver options; PyBullet has its own",
                )  # fmt: skip
            return run_pybullet(n, cs, **common)
        if engine == "ppo":
            return run_ppo(
                n,
                backend=case.get("ppo_backend"),
                updates=int(case.get("ppo_updates", 4)),
                seed=common["seed"],
                model_path=common["model_path"],
                env_config=common["env_config"],
            )
        raise ValueError(f"unknown engine {engine!r}; expected one of {ENGINES}")
    except BaseException as exc:  # noqa: BLE001 - every failure becomes a record
        if isinstance(exc, KeyboardInterrupt):
            raise
        status = "oom" if is_oom(exc) else "error"
        msg = f"{type(exc).__name__}: {exc}"
        log(f"  {status}: {msg.splitlines()[0][:300]}")
        if status == "error":
            log(traceback.format_exc(limit=8))
        rec = base_record(engine, engine, n, status=status, message=msg[:2000])
        if engine in ("mjx", "mjx-raw", "warp", "warp-raw", "ppo") and "jax" in sys.modules:
            try:
                rec["device"], rec["platform"] = jax_device()
            except Exception:  # noqa: BLE001
                pass
        rec["control_steps"] = case.get("control_steps")
        return rec
