"""The stage profiler times the real pipeline: its stages, applied in order, are ``mjx.step``."""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from markers import needs_warp
from mujoco import mjx

from scorpion_mjx.bench import common, stages
from scorpion_mjx.bench import engines as E

pytestmark = pytest.mark.timeout(600)


def test_stages_in_order_are_one_mjx_step():
    env = common.make_bench_env("mjx")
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


# --- MuJoCo Warp scope profile (scorpion_mjx.bench.warp_stages) ---------------------------
def test_warp_trace_is_flattened_in_pipeline_order_and_averaged_over_launches():
    from scorpion_mjx.bench import warp_stages

    one = {"forward": ((2.0,), {"solve": ((0.5, 0.7), {})}), "implicit": ((0.1,), {})}
    two = {"forward": ((4.0,), {"solve": ((0.5, 0.3), {})}), "implicit": ((0.3,), {})}
    trace = warp_stages.merge_traces(warp_stages.merge_traces({}, one), two)
    rows = warp_stages.flatten_trace(trace, steps=2)
    assert [r["stage"] for r in rows] == ["forward", "forward/solve", "implicit"]
    assert [r["depth"] for r in rows] == [0, 1, 0]
    assert rows[0]["ms_per_step"] == pytest.approx(3.0)
    assert rows[1]["ms_per_step"] == pytest.approx(1.0)  # two solves per step, 2.0 ms / 2
    assert rows[1]["calls_per_step"] == pytest.approx(2.0)
    assert rows[2]["ms_per_step"] == pytest.approx(0.2)


def test_warp_profile_without_warp_is_a_clear_cli_error(monkeypatch, capsys):
    monkeypatch.setattr(E, "unavailable", lambda engine, *a: "no warp here")
    with pytest.raises(SystemExit) as exc:
        stages.main(["--impl", "warp", "--num-envs", "4"])
    assert exc.value.code == 2
    assert "no warp here" in capsys.readouterr().err


@needs_warp
def test_warp_profile_refuses_a_device_without_cuda_events(capsys):
    import warp as wp

    wp.init()
    if wp.get_device().is_cuda:
        pytest.skip("a CUDA device is here: the profile runs")
    assert stages.main(["--impl", "warp", "--num-envs", "4"]) == 2
    assert "CUDA events" in capsys.readouterr().err


@needs_warp
def test_warp_batch_steps_as_the_env_physics_does():
    """The profile steps MuJoCo Warp's own data built from env states; one physics step of it
    must be the env's physics step on MJX's Warp implementation from the same states."""
    import warp as wp
    from mujoco.mjx.third_party import mujoco_warp as mjw

    from scorpion_mjx.bench import warp_stages

    n = 4
    env = common.make_bench_env("mjx", None, mjx_impl="warp", warp_worlds=n)
    states = warp_stages.warm_states(env, n, seed=3, control_steps=1)
    _, m, d = warp_stages.warp_batch(env, states)
    for _ in range(env.substeps):
        mjw.step(m, d)
    wp.synchronize()

    ps = common.walked_states(env, n, seed=3, control_steps=1).pipeline_state
    expected = jax.jit(jax.vmap(env.physics.step))(ps, ps.ctrl)
    np.testing.assert_allclose(d.qpos.numpy(), np.asarray(expected.qpos), atol=2e-4)
    np.testing.assert_allclose(d.qvel.numpy(), np.asarray(expected.qvel), atol=2e-2)


def _warp_stage_record() -> dict:
    return {
        "engine": "warp-stages",
        "device": "NVIDIA H100 80GB HBM3",
        "num_envs": 16384,
        "env_config": {},
        "model": {"nv": 45, "neq": 20, "iterations": 4, "ls_iterations": 4, "is_sparse": True},
        "warp_sizes": {"naconmax": 311296, "njmax": 141},
        "nacon": 60000,
        "nefc_mean": 77.5,
        "stages": [
            {"stage": "forward", "depth": 0, "ms_per_step": 4.0, "share_of_step": 0.8},
            {"stage": "forward/solve", "depth": 1, "ms_per_step": 3.0, "share_of_step": 0.6},
            {"stage": "implicit", "depth": 0, "ms_per_step": 1.0, "share_of_step": 0.2},
        ],
        "traced_step_ms": 5.0,
        "full_step_ms": 4.8,
        "physics_steps_per_s": 3413333.0,
    }


def test_warp_stage_records_render_as_their_own_indented_table():
    from scorpion_mjx.bench import report, warp_stages

    rec = _warp_stage_record()
    page = report.render_markdown([], None, [rec])
    assert "## Where a MuJoCo Warp step spends its time" in page
    assert "## Where an MJX step spends its time" not in page  # no JAX records given
    assert "| &nbsp;&nbsp;&nbsp;&nbsp;solve | 3.000 (60%) |" in page
    assert "3,413,333 physics steps/s" in page
    text = warp_stages.format_record(rec)
    assert text.index("forward") < text.index("solve") < text.index("implicit")
    assert "rows per world 77.5" in text
