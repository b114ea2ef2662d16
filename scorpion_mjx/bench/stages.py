"""``python -m scorpion_mjx.bench.stages``: where an MJX physics step spends its time.

The rollout benchmark says how fast a step is; this says why. It runs the pipeline of
``mjx.step`` (JAX implementation) stage by stage on a batch of real scorpion states (random
starts walked for a few control steps under the benchmark's action stream, so feet are on the
floor and the loops are loaded), and times each stage alone: ``jax.vmap`` of the stage, applied
``--repeats`` times in a ``lax.scan`` (as the env's substep scan applies ``mjx.step``),
compiled ahead of time and timed over repeated calls. The stage times are measured
separately, so their sum differs from the timed full step by what XLA fuses across stage
boundaries; the report prints both.

    python -m scorpion_mjx.bench.stages --num-envs 16384 --out stages.json
    python -m scorpion_mjx.bench.stages --num-envs 16384 --env-config ls_iterations=8

``--impl warp`` profiles MuJoCo Warp instead, from the CUDA events of its own pipeline
scopes (:mod:`scorpion_mjx.bench.warp_stages`; CUDA GPUs only):

    python -m scorpion_mjx.bench.stages --impl warp --num-envs 16384 --out warp-stages.json
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from scorpion_mjx.bench import common, engines
from scorpion_mjx.bench.options import add_simulation_arguments, parse_env_config

#: The stages of ``mjx.forward`` + the integrator, in pipeline order, by the MJX function names.
STAGES: tuple[str, ...] = (
    "kinematics",
    "com_pos",
    "crb",
    "factor_m",
    "collision",
    "make_constraint",
    "transmission",
    "com_vel",
    "passive",
    "rne",
    "fwd_actuation",
    "fwd_acceleration",
    "solve",
    "integrate",
)


def stage_functions(m: Any) -> dict[str, Callable[[Any, Any], Any]]:
    """``name -> f(model, data) -> data`` for each of :data:`STAGES` (MJX's own functions)."""
    import mujoco
    from mujoco.mjx._src import (
        collision_driver,
        constraint,
        forward,
        passive,
        smooth,
        solver,
    )

    def com_vel(mx: Any, d: Any) -> Any:
        # fwd_velocity's own prologue, then com_vel (the actuator velocities rne/passive use).
        d = d.tree_replace(
            {
                "_impl.actuator_velocity": d._impl.actuator_moment @ d.qvel,
                "_impl.ten_velocity": d._impl.ten_J @ d.qvel,
            }
        )
        return smooth.com_vel(mx, d)

    integrators = {
        mujoco.mjtIntegrator.mjINT_EULER: forward.euler,
        mujoco.mjtIntegrator.mjINT_IMPLICITFAST: forward.implicit,
        mujoco.mjtIntegrator.mjINT_RK4: forward.rungekutta4,
    }
    return {
        "kinematics": smooth.kinematics,
        "com_pos": smooth.com_pos,
        "crb": smooth.crb,
        "factor_m": smooth.factor_m,
        "collision": collision_driver.collision,
        "make_constraint": constraint.make_constraint,
        "transmission": smooth.transmission,
        "com_vel": com_vel,
        "passive": passive.passive,
        "rne": smooth.rne,
        "fwd_actuation": forward.fwd_actuation,
        "fwd_acceleration": forward.fwd_acceleration,
        "solve": solver.solve,
        "integrate": integrators[int(m.opt.integrator)],
    }


def _time_call(call: Callable[[], Any], min_time_s: float) -> float:
    """Seconds per call: one warm-up call, then the best of calls until ``min_time_s``."""
    import jax

    jax.block_until_ready(call())
    best, total = float("inf"), 0.0
    while total < min_time_s:
        t = time.perf_counter()
        jax.block_until_ready(call())
        dt = time.perf_counter() - t
        best, total = min(best, dt), total + dt
    return best


def profile_stages(
    num_envs: int,
    repeats: int = 15,
    warm_control_steps: int = 5,
    seed: int = 0,
    min_time_s: float = 1.0,
    model_path: str | None = None,
    env_config: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """Per-stage and full-step time of a batch of ``num_envs`` MJX physics steps."""
    import jax
    from mujoco import mjx

    env = common.make_bench_env("mjx", model_path, **(env_config or {}))
    mx = env.physics.model
    d = common.walked_states(env, num_envs, seed, warm_control_steps).pipeline_state
    jax.block_until_ready(d)

    def repeated(fn: Callable[[Any, Any], Any]) -> Callable[[Any], Any]:
        vfn = jax.vmap(fn, in_axes=(None, 0))

        def body(c: Any, _: Any) -> tuple[Any, None]:
            # The barrier keeps XLA from seeing the fields a stage passes through unchanged as
            # loop-invariant and hoisting the whole stage out of the scan (it did: timed without
            # it, the stages summed to a fifth of the full step).
            return jax.lax.optimization_barrier(vfn(mx, c)), None

        def run(d: Any) -> Any:
            out, _ = jax.lax.scan(body, d, None, length=repeats)
            return out

        return run

    rec: dict[str, Any] = common.base_record("mjx-stages", "MJX step stages", num_envs)
    rec["device"], rec["platform"] = common.jax_device()
    rec["env_config"] = dict(env_config or {})
    rec["model_path"] = str(model_path) if model_path else None
    rec["repeats"] = repeats
    m = env.mj_model
    rec["model"] = {
        "nv": int(m.nv),
        "nbody": int(m.nbody),
        "tree_depth": _tree_depth(m),
        "neq": int(m.neq),
        "ncon_slots": int(d._impl.contact.dist.shape[-1]),
        "nefc": int(d._impl.efc_J.shape[-2]),
        "iterations": int(m.opt.iterations),
        "ls_iterations": int(m.opt.ls_iterations),
        "integrator": str(mujoco_enum_name(m.opt.integrator, "mjtIntegrator")),
        "jacobian": str(mujoco_enum_name(m.opt.jacobian, "mjtJacobian")),
    }

    stages: list[dict[str, Any]] = []
    fns = stage_functions(m)
    x = d
    for name in STAGES:
        fn = fns[name]
        t = time.perf_counter()
        compiled = jax.jit(repeated(fn)).lower(x).compile()
        compile_s = time.perf_counter() - t
        seconds = _time_call(lambda c=compiled, a=x: c(a), min_time_s)
        stages.append(
            {"stage": name, "ms_per_step": 1e3 * seconds / repeats, "compile_s": compile_s}
        )
        common.log(
            f"  {name:17s} {1e3 * seconds / repeats:8.3f} ms/step (compile {compile_s:.1f}s)"
        )
        x = jax.jit(jax.vmap(fn, in_axes=(None, 0)))(mx, x)  # the next stage's input

    t = time.perf_counter()
    compiled = jax.jit(repeated(mjx.step)).lower(d).compile()
    rec["compile_s"] = time.perf_counter() - t
    seconds = _time_call(lambda: compiled(d), min_time_s)
    rec["full_step_ms"] = 1e3 * seconds / repeats
    rec["sum_of_stages_ms"] = sum(s["ms_per_step"] for s in stages)
    rec["physics_steps_per_s"] = num_envs * repeats / seconds
    for s in stages:
        s["share_of_sum"] = s["ms_per_step"] / rec["sum_of_stages_ms"]
    rec["stages"] = stages
    return rec


def _tree_depth(m: Any) -> int:
    depth = [0] * m.nbody
    for b in range(1, m.nbody):
        depth[b] = depth[int(m.body_parentid[b])] + 1
    return max(depth)


def mujoco_enum_name(value: Any, enum: str) -> str:
    import mujoco

    name = getattr(mujoco, enum)(int(value)).name
    return name.split("_", 1)[1].lower()


def format_record(rec: dict[str, Any]) -> str:
    """The record as a plain-text table, stages sorted by cost."""
    lines = [
        f"{rec['device']}, {rec['num_envs']:,} envs, {rec['repeats']} steps per call; model "
        + ", ".join(f"{k}={v}" for k, v in rec["model"].items()),
        f"{'stage':17s} {'ms/step':>9s} {'share':>7s}",
    ]
    for s in sorted(rec["stages"], key=lambda s: -s["ms_per_step"]):
        lines.append(f"{s['stage']:17s} {s['ms_per_step']:9.3f} {100 * s['share_of_sum']:6.1f}%")
    lines.append(f"{'sum of stages':17s} {rec['sum_of_stages_ms']:9.3f}")
    lines.append(
        f"{'full mjx.step':17s} {rec['full_step_ms']:9.3f}   "
        f"({rec['physics_steps_per_s']:,.0f} physics steps/s)"
    )
    return "\n".join(lines)


def markdown(records: list[dict[str, Any]]) -> str:
    """Stage profiles side by side as one markdown table (ms per batch step), for the docs."""
    if not records:
        return ""
    heads = []
    for r in records:
        variant = common.variant_tags(r.get("env_config"), r.get("model_path"))
        m = r["model"]
        heads.append(
            f"{r['device']}, {r['num_envs']:,} envs, depth {m['tree_depth']}, "
            f"{m['iterations']}/{m['ls_iterations']} it" + (f" [{variant}]" if variant else "")
        )
    lines = [
        "| stage | " + " | ".join(heads) + " |",
        "|---|" + "---|" * len(records),
    ]
    for name in STAGES:
        cells = []
        for r in records:
            s = next((x for x in r["stages"] if x["stage"] == name), None)
            cells.append(
                "-" if s is None else f"{s['ms_per_step']:.3f} ({100 * s['share_of_sum']:.0f}%)"
            )
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    lines.append(
        "| sum of stages | " + " | ".join(f"{r['sum_of_stages_ms']:.3f}" for r in records) + " |"
    )
    lines.append(
        "| **full `mjx.step`** | "
        + " | ".join(
            f"**{r['full_step_ms']:.3f}** ({r['physics_steps_per_s']:,.0f} physics steps/s)"
            for r in records
        )
        + " |"
    )
    return "\n".join(lines)


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="python -m scorpion_mjx.bench.stages",
        description=__doc__.split("\n\n")[1],
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    ap.add_argument("--num-envs", type=int, default=None, help="batch (GPU 16384, CPU 32)")
    ap.add_argument(
        "--impl",
        choices=("jax", "warp"),
        default="jax",
        help="MJX-JAX stages timed one by one (jax), or MuJoCo Warp's scope events (warp, CUDA)",
    )
    ap.add_argument("--repeats", type=int, default=15, help="steps per timed call (15)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--min-time", type=float, default=1.0, help="seconds timed per stage")
    add_simulation_arguments(ap)
    ap.add_argument("--note", default=None, help="free text stored in the record")
    ap.add_argument("--out", default=None, help="write the record as JSON here")
    return ap


def main(argv: list[str] | None = None) -> int:
    ap = build_parser()
    args = ap.parse_args(argv)
    try:
        env_config = parse_env_config(args.env_config)
    except ValueError as exc:
        ap.error(str(exc))
    if args.num_envs is not None and args.num_envs < 1:
        ap.error("--num-envs must be >= 1")
    if args.repeats < 1:
        ap.error("--repeats must be >= 1")
    import jax

    gpu = jax.devices()[0].platform != "cpu"
    num_envs = args.num_envs or (16384 if gpu else 32)
    common = dict(
        seed=args.seed, min_time_s=args.min_time, model_path=args.model, env_config=env_config
    )
    if args.impl == "warp":
        from scorpion_mjx.bench import warp_stages

        why = engines.unavailable("warp")
        if why:
            ap.error(why)
        try:
            rec = warp_stages.profile_warp_stages(num_envs, launches=args.repeats, **common)
        except RuntimeError as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 2
        text = warp_stages.format_record(rec)
    else:
        rec = profile_stages(num_envs, repeats=args.repeats, **common)
        text = format_record(rec)
    rec["note"] = args.note
    print(text)
    if args.out:
        Path(args.out).parent.mkdir(parents=True, exist_ok=True)
        Path(args.out).write_text(json.dumps(rec, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
