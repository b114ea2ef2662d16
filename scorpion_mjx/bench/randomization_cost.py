"""What drawing the scenarios per episode costs per env step: the same batch stepped through
the training wrappers with and without a randomization, timed alternately after compile.

    python -m scorpion_mjx.bench.randomization_cost --num-envs 32
    python -m scorpion_mjx.bench.randomization_cost --num-envs 8192 --mjx-impl warp --out c.json

A randomized env rebuilds its model fields from the episode's uniforms every step, and the
auto-reset draws a fresh episode for every env on every step (kept where one ended); this
measures what that adds on the device at hand. Runs alternate (nominal, randomized, nominal,
...) so that load from other jobs falls on both alike; every repeat is reported, not only
the best.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path
from typing import Any

# JAX 0.10 on a small CPU deadlocks in batched LAPACK unless NPROC=1 is set before JAX starts
# (DESIGN.md, toolchain facts; it hung here without): CPU hosts only, as bench/__main__ does.
if not any(Path(p).exists() for p in ("/dev/nvidiactl", "/dev/nvidia0", "/dev/kfd")):
    os.environ.setdefault("NPROC", "1")


def _stepper(randomization: str | None, num_envs: int, mjx_impl: str | None) -> list[Any]:
    import jax
    import jax.numpy as jnp

    from scorpion_mjx.envs import EnvConfig, make_env
    from scorpion_mjx.training.runner import _training_wrap_fn

    cfg = EnvConfig() if mjx_impl is None else EnvConfig(mjx_impl=mjx_impl, warp_worlds=num_envs)
    env = make_env("mjx", randomization=randomization, config=cfg)
    wrapped = _training_wrap_fn()(env, episode_length=500)
    state = jax.jit(wrapped.reset)(jax.random.split(jax.random.PRNGKey(0), num_envs))
    step = jax.jit(wrapped.step)
    action = jnp.tile(jnp.array([1.0, -1.0, 0.3]), (num_envs, 1))
    state = step(state, action)
    jax.block_until_ready(state.obs)
    return [step, state, action]


def measure(
    randomization: str, num_envs: int, steps: int, repeats: int, mjx_impl: str | None = None
) -> dict[str, Any]:
    """Env steps/s of every repeat, nominal and randomized, and the device they ran on."""
    import jax

    runs = {"nominal": _stepper(None, num_envs, mjx_impl)}
    runs[randomization] = _stepper(randomization, num_envs, mjx_impl)
    rates: dict[str, list[float]] = {k: [] for k in runs}
    for _ in range(repeats):
        for name, run in runs.items():
            step, state, action = run
            t = time.perf_counter()
            for _ in range(steps):
                state = step(state, action)
            jax.block_until_ready(state.obs)
            rates[name].append(steps * num_envs / (time.perf_counter() - t))
            run[1] = state
    dev = jax.devices()[0]
    return {
        "device": str(getattr(dev, "device_kind", dev)),
        "platform": dev.platform,
        "num_envs": num_envs,
        "steps_per_repeat": steps,
        "mjx_impl": mjx_impl or "jax",
        "env_steps_per_s": rates,
    }


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(
        prog="python -m scorpion_mjx.bench.randomization_cost",
        description="Env steps/s with and without a per-episode randomization (MJX backend).",
    )
    p.add_argument("--num-envs", type=int, default=32, help="batch size (default 32)")
    p.add_argument("--steps", type=int, default=10, help="env steps per timed repeat")
    p.add_argument("--repeats", type=int, default=3, help="timed repeats of each (alternating)")
    p.add_argument("--randomization", default="robust", help="a scenarios.RANDOMIZATIONS name")
    p.add_argument(
        "--mjx-impl", choices=["jax", "warp"], default=None, help="MJX implementation [jax]"
    )
    p.add_argument("--out", default=None, help="also write the record as JSON here")
    a = p.parse_args(argv)
    if min(a.num_envs, a.steps, a.repeats) < 1:
        p.error("--num-envs, --steps and --repeats must be >= 1")
    from scorpion_mjx.scenarios import ScenarioError, get_randomization

    try:
        get_randomization(a.randomization)
    except ScenarioError as exc:
        p.error(str(exc))
    record = measure(a.randomization, a.num_envs, a.steps, a.repeats, a.mjx_impl)
    text = json.dumps(record, indent=2)
    print(text)
    if a.out:
        with open(a.out, "w") as fh:
            fh.write(text + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
