"""Where a MuJoCo Warp physics step spends its time (``stages --impl warp``).

MuJoCo Warp is the fast implementation here, so the stage shares that say what to fix next
are its own, not MJX-JAX's. MuJoCo Warp wraps its pipeline functions (``forward``,
``fwd_position``, ``collision``, ``solve``, ...) in ``event_scope``: under an ``EventTracer``
each records a CUDA event before and after it, also inside a captured CUDA graph. This module
captures one ``mujoco_warp.step`` of a batch of real scorpion states (the env's random starts
walked a few control steps under the benchmark's action stream, so feet are on the floor and
the loops are loaded) with the tracer on, launches the graph repeatedly and averages the
events; the full step is timed separately, from a capture without events, by wall clock.

Events need a CUDA device: on a CPU :func:`profile_warp_stages` raises ``RuntimeError``.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from scorpion_mjx.bench import common
from scorpion_mjx.envs.physics_mjx import warp_iteration_budget_bits, warp_ready_model


def flatten_trace(trace: dict, steps: int, prefix: str = "", depth: int = 0) -> list[dict]:
    """MuJoCo Warp's event trace (``{name: (elapsed_ms per call, sub_trace)}``, summed over
    ``steps`` launches) as rows in pipeline order: ``stage`` is the path of nested scopes
    (``forward/fwd_position/collision``), ``ms_per_step`` the mean time per batch step,
    ``calls_per_step`` how often the scope ran in one step."""
    rows: list[dict] = []
    for name, (events, sub) in trace.items():
        path = f"{prefix}{name}"
        rows.append(
            {
                "stage": path,
                "depth": depth,
                "ms_per_step": float(np.sum(events)) / steps,
                "calls_per_step": len(events) / steps,
            }
        )
        rows += flatten_trace(sub, steps, prefix=path + "/", depth=depth + 1)
    return rows


def merge_traces(a: dict, b: dict) -> dict:
    """Two traces of the same captured step as one: the elapsed times of each scope joined."""
    if not a:
        return b
    out = {}
    for name, (events, sub) in b.items():
        prev_events, prev_sub = a.get(name, ((), {}))
        out[name] = (tuple(prev_events) + tuple(events), merge_traces(prev_sub, sub))
    return out


def warm_states(env: Any, num_envs: int, seed: int, control_steps: int) -> dict[str, np.ndarray]:
    """qpos, qvel, ctrl (and act) of ``num_envs`` env starts walked ``control_steps`` steps
    under the benchmark's action stream, on MJX's Warp implementation (the env's own step)."""
    d = common.walked_states(env, num_envs, seed, control_steps).pipeline_state
    out = {k: np.asarray(getattr(d, k)) for k in ("qpos", "qvel", "ctrl", "act")}
    if not (np.isfinite(out["qpos"]).all() and np.isfinite(out["qvel"]).all()):
        raise RuntimeError("the warm-up rollout went non-finite; nothing to profile")
    return out


def warp_batch(env: Any, states: dict[str, np.ndarray]) -> tuple[Any, Any, Any]:
    """(MjModel, MuJoCo Warp Model, Data) of the env's model with ``states`` (one world per
    row), the buffers sized as the env sizes them; what MJX's Warp implementation steps,
    without JAX around it."""
    from mujoco.mjx.third_party import mujoco_warp as mjw

    mj_model = warp_ready_model(env.physics.mj_model)
    m = mjw.put_model(mj_model)
    m.opt.warn_overflow = int(m.opt.warn_overflow) & ~warp_iteration_budget_bits()
    d = mjw.make_data(mj_model, nworld=len(states["qpos"]), **env.physics.warp_sizes)
    for key, value in states.items():
        if value.size:
            getattr(d, key).assign(value.astype(np.float32))
    return mj_model, m, d


def profile_warp_stages(
    num_envs: int,
    launches: int = 50,
    warm_control_steps: int = 5,
    seed: int = 0,
    min_time_s: float = 1.0,
    model_path: str | None = None,
    env_config: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """Per-scope and full-step time of a batch of ``num_envs`` MuJoCo Warp physics steps."""
    import warp as wp
    from mujoco.mjx.third_party import mujoco_warp as mjw
    from mujoco.mjx.third_party.mujoco_warp._src import warp_util

    wp.init()
    device = wp.get_device()
    if not device.is_cuda:
        raise RuntimeError(
            f"the Warp stage profile times CUDA events; Warp's device here is {device} "
            "(run it on a CUDA GPU, or profile MJX-JAX with --impl jax)"
        )
    cfg = {"mjx_impl": "warp", "warp_worlds": num_envs, **(env_config or {})}
    env = common.make_bench_env("mjx", model_path, **cfg)
    sizes = dict(env.physics.warp_sizes)
    states = warm_states(env, num_envs, seed, warm_control_steps)

    mj_model, m, d = warp_batch(env, states)

    rec: dict[str, Any] = common.base_record("warp-stages", "MuJoCo Warp step stages", num_envs)
    rec["device"], rec["platform"] = common.jax_device()
    rec["env_config"] = dict(env_config or {})
    rec["model_path"] = str(model_path) if model_path else None
    rec["warp_sizes"] = sizes
    rec["model"] = {
        "nv": int(mj_model.nv),
        "neq": int(mj_model.neq),
        "iterations": int(mj_model.opt.iterations),
        "ls_iterations": int(mj_model.opt.ls_iterations),
        "tolerance": float(mj_model.opt.tolerance),
        "is_sparse": bool(m.is_sparse),
    }

    # the full step, timed by wall clock from a capture without events
    t = time.perf_counter()
    with wp.ScopedCapture() as capture:
        mjw.step(m, d)
    rec["compile_s"] = time.perf_counter() - t
    wp.capture_launch(capture.graph)
    wp.synchronize()
    n, total = 0, 0.0
    while total < min_time_s:
        t = time.perf_counter()
        for _ in range(launches):
            wp.capture_launch(capture.graph)
        wp.synchronize()
        total += time.perf_counter() - t
        n += launches
    rec["full_step_ms"] = 1e3 * total / n
    rec["physics_steps_per_s"] = num_envs * n / total

    # the same step with its scopes' events, launched and read one step at a time
    trace: dict = {}
    with warp_util.EventTracer(enabled=True) as tracer:
        with wp.ScopedCapture() as traced:
            mjw.step(m, d)
        for _ in range(launches):
            wp.capture_launch(traced.graph)
            wp.synchronize()
            trace = merge_traces(trace, tracer.trace())
    rows = flatten_trace(trace, launches)
    top = sum(r["ms_per_step"] for r in rows if r["depth"] == 0)
    for r in rows:
        r["share_of_step"] = r["ms_per_step"] / top if top > 0 else None
    rec["traced_step_ms"] = top
    rec["stages"] = rows
    qpos, qvel = d.qpos.numpy(), d.qvel.numpy()
    rec["nan_count"] = int(np.sum(~(np.isfinite(qpos).all(-1) & np.isfinite(qvel).all(-1))))
    rec["nacon"] = int(d.nacon.numpy()[0])
    rec["nefc_mean"] = float(np.mean(d.nefc.numpy()))
    return rec


def format_record(rec: dict[str, Any], max_depth: int = 3) -> str:
    """The record as an indented plain-text tree (scopes in pipeline order)."""
    m = rec["model"]
    lines = [
        f"{rec['device']}, {rec['num_envs']:,} worlds; "
        + ", ".join(f"{k}={v}" for k, v in m.items())
        + f"; buffers {rec['warp_sizes']}; contacts in use {rec['nacon']:,}, "
        f"rows per world {rec['nefc_mean']:.1f}",
        f"{'scope':44s} {'ms/step':>9s} {'share':>7s}",
    ]
    for r in rec["stages"]:
        if r["depth"] > max_depth:
            continue
        name = "  " * r["depth"] + r["stage"].rsplit("/", 1)[-1]
        share = r["share_of_step"]
        lines.append(
            f"{name:44s} {r['ms_per_step']:9.3f} "
            + (f"{100 * share:6.1f}%" if share is not None else "      -")
        )
    lines.append(f"{'sum of top-level scopes (traced)':44s} {rec['traced_step_ms']:9.3f}")
    lines.append(
        f"{'full step (untraced graph)':44s} {rec['full_step_ms']:9.3f}   "
        f"({rec['physics_steps_per_s']:,.0f} physics steps/s)"
    )
    return "\n".join(lines)


def markdown(records: list[dict[str, Any]], max_depth: int = 3) -> str:
    """Warp scope profiles side by side as one markdown table (ms per batch step and share of
    the traced step), scopes to ``max_depth`` in the first record's pipeline order."""
    if not records:
        return ""
    heads, cells = [], []
    order: list[str] = []
    for r in records:
        variant = common.variant_tags(r.get("env_config"), r.get("model_path"))
        m = r["model"]
        heads.append(
            f"{r['device']}, {r['num_envs']:,} worlds, {m['iterations']}/{m['ls_iterations']} it"
            + (f" [{variant}]" if variant else "")
        )
        by_name = {s["stage"]: s for s in r["stages"] if s["depth"] <= max_depth}
        order += [name for name in by_name if name not in order]
        cells.append(by_name)
    lines = ["| scope | " + " | ".join(heads) + " |", "|---|" + "---|" * len(records)]
    for name in order:
        depth = name.count("/")
        label = "&nbsp;&nbsp;" * 2 * depth + name.rsplit("/", 1)[-1]
        row = []
        for by_name in cells:
            s = by_name.get(name)
            share = s and s.get("share_of_step")
            row.append(
                "-"
                if s is None
                else f"{s['ms_per_step']:.3f}" + (f" ({100 * share:.0f}%)" if share else "")
            )
        lines.append(f"| {label} | " + " | ".join(row) + " |")
    lines.append(
        "| **full step, untraced** | "
        + " | ".join(
            f"**{r['full_step_ms']:.3f}** ({r['physics_steps_per_s']:,.0f} physics steps/s)"
            for r in records
        )
        + " |"
    )
    return "\n".join(lines)
