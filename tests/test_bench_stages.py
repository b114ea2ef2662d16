"""The stage profiler times the real pipeline: its stages, applied in order, are ``mjx.step``."""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from mujoco import mjx

from scorpion_mjx.bench import engines as E
from scorpion_mjx.bench import stages

pytestmark = pytest.mark.timeout(600)


def test_stages_in_order_are_one_mjx_step():
    env = E.make_bench_env("mjx")
    mx = env.physics.model
    state = env.reset(jax.random.PRNGKey(0))
    d = state.pipeline_state.replace(
        qvel=jnp.asarray(np.random.default_rng(0).normal(0, 0.3, env.mj_model.nv), jnp.float32),
        ctrl=jnp.asarray(env.controls(jnp.array([1.0, -0.5, 0.3])), jnp.float32),
    )
    fns = stages.stage_functions(env.mj_model)
    assert list(fns) == list(stages.STAGES)

    def staged(d):
        for name in stages.STAGES:
            d = fns[name](mx, d)
        return d

    a = jax.jit(staged)(d)
    b = jax.jit(mjx.step, static_argnums=())(mx, d)
    for field in ("qpos", "qvel", "qacc", "qfrc_constraint"):
        np.testing.assert_allclose(
            np.asarray(getattr(a, field)), np.asarray(getattr(b, field)), rtol=1e-5, atol=1e-5
        )


def test_format_record_sorts_by_cost():
    rec = {
        "device": "cpu",
        "num_envs": 8,
        "repeats": 3,
        "model": {"nv": 45},
        "stages": [
            {"stage": "kinematics", "ms_per_step": 1.0, "share_of_sum": 0.25},
            {"stage": "solve", "ms_per_step": 3.0, "share_of_sum": 0.75},
        ],
        "sum_of_stages_ms": 4.0,
        "full_step_ms": 3.5,
        "physics_steps_per_s": 2286.0,
    }
    text = stages.format_record(rec)
    assert text.index("solve") < text.index("kinematics")
    assert "75.0%" in text and "2,286 physics steps/s" in text


@pytest.mark.parametrize(
    "argv", [["--num-envs", "0"], ["--repeats", "0"], ["--env-config", "integrator=rk5"]]
)
def test_cli_rejects_bad_arguments(argv, capsys):
    with pytest.raises(SystemExit) as exc:
        stages.main(argv)
    assert exc.value.code == 2
