"""The NumPy replay and the training env's C MuJoCo backend simulate the same task.

Both take the task math from task.py and step the same scene; given the same state and action
they must agree to float32 rounding (the env keeps its state in float32 under JAX, the replay
in float64).

Why the engines are compared step by step, re-synced every control step, instead of along one
free trajectory: the scene's Newton solver stops after ``iterations="4"`` (a speed choice, see
DESIGN.md). Where it stops unconverged, the result is not a smooth function of its inputs: on
MuJoCo 4.1.0, float32 rounding of the state (1.5e-7) together with that of the controls
(9e-8) changed qvel by up to 0.12 within one substep (step 7 of the free run this file used to
make, which agreed to 6e-8 for the seven steps before it). Even with both engines in float64
and both starting the solver cold, the observations that differed by 3e-13 at step 19 differed
by 9e-5 at step 24.
A free run therefore tests how often the solver sits on such an edge, not the task math. Fed
bit-identical inputs, one control step of ``mujoco.rollout`` (the env) and of ``mj_step``
(the replay) are bit-identical, so the lockstep below has a float32-sized tolerance and fails
on any difference in substeps, controls, model options, observation, reward or termination.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from scorpion_mjx import task
from scorpion_mjx.paths import scene_path
from scorpion_mjx.replay import ReplayEnv

STANDIN = Path(__file__).parent / "assets" / "standin_scene.xml"
MODEL = scene_path() if scene_path().exists() else STANDIN

#: Action scales that are exact in binary: with actions on a 1/64 grid the controls are then
#: the same in float32 (env) and float64 (replay), so both engines get bit-identical inputs.
EXACT_SCALES = task.TaskConfig(motor_speed_scale=3.5, tail_scale=0.375, tail_offset=-0.125)


def resync_replay(rep: ReplayEnv, pipeline_state) -> None:
    """Let the replay continue from the env's state, with the solver started cold as
    ``mujoco.rollout`` starts it on every control step."""
    rep.data.qpos[:] = np.asarray(pipeline_state.qpos, np.float64)
    rep.data.qvel[:] = np.asarray(pipeline_state.qvel, np.float64)
    rep.data.qacc_warmstart[:] = 0.0


def _grid_actions(n: int, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    a = np.clip(rng.normal(0.3, 0.5, (n, 3)), -1.0, 1.0)
    return (np.round(a * 64.0) / 64.0).astype(np.float32)


#: The task variants the lockstep runs: the paper's observation; the one that reads the cranks'
#: speeds (qvel through each engine's own path); the robust presets' reward terms (the inside
#: bonus and the motor-effort cost, which read the action), started inside their radius.
TASK_VARIANTS = {
    "paper": {},
    "heading_frame_cranks": {"observation": "heading_frame_cranks"},
    "inside_terms": {
        "observation": "heading_frame",
        "reward_inside_bonus": 0.02,
        "reward_inside_action": 0.05,
    },
}


@pytest.fixture(scope="module", params=list(TASK_VARIANTS))
def engines(request):
    """Both engines on one of ``TASK_VARIANTS``."""
    envs = pytest.importorskip("scorpion_mjx.envs", reason="scorpion_mjx.envs needs brax/jax")
    import dataclasses

    import jax

    cfg = dataclasses.replace(EXACT_SCALES, **TASK_VARIANTS[request.param])
    env = envs.make_env(backend="mujoco", task=cfg, model_path=MODEL)
    rep = ReplayEnv(MODEL, task_config=cfg)
    return env, rep, jax.jit(env.reset_to), jax.jit(env.step)


def test_replay_matches_env_mujoco_backend(engines):
    import jax.numpy as jnp

    env, rep, reset_to, step = engines
    assert rep.substeps == env.substeps
    start, yaw, target = (30.0, -20.0), 0.4, (10.0, 5.0)
    inside_terms = bool(rep.cfg.reward_inside_action)
    if inside_terms:  # start 1.5 cm from the waypoint, walking through its 5 cm radius
        target = (31.2, -19.1)
    inside_steps = 0
    st = reset_to(jnp.asarray(start), jnp.asarray(yaw), jnp.asarray(target))
    obs = rep.reset(start_xy_cm=start, yaw=yaw, target_cm=target)
    np.testing.assert_allclose(np.asarray(st.pipeline_state.qpos), rep.data.qpos, atol=1e-6)
    np.testing.assert_allclose(np.asarray(st.obs), obs, atol=1e-5)

    for i, a in enumerate(_grid_actions(30)):
        resync_replay(rep, st.pipeline_state)  # the env's state is float32
        st = step(st, jnp.asarray(a))
        obs, reward, terminated, _ = rep.step(a)
        np.testing.assert_array_equal(np.asarray(st.pipeline_state.ctrl), rep.data.ctrl)
        assert bool(st.done) == terminated, f"step {i}"
        assert not terminated, f"step {i}"
        # atol: the env rounds its state and observation to float32 after every step.
        np.testing.assert_allclose(
            np.asarray(st.pipeline_state.qpos), rep.data.qpos, atol=2e-6, err_msg=f"step {i}"
        )
        np.testing.assert_allclose(np.asarray(st.obs), obs, atol=2e-6, err_msg=f"step {i}")
        assert float(st.reward) == pytest.approx(reward, abs=1e-6), f"step {i}"
        inside_steps += rep.distance_cm() < rep.cfg.reward_inside_cm
    if inside_terms:  # the terms were exercised, not only compared at zero
        assert inside_steps >= 3


def test_controls_match_at_the_papers_scales():
    """At the paper's (inexact) scales both engines map actions to the same controls."""
    envs = pytest.importorskip("scorpion_mjx.envs", reason="scorpion_mjx.envs needs brax/jax")
    import jax.numpy as jnp

    env = envs.make_env(backend="mujoco", model_path=MODEL)
    rep = ReplayEnv(MODEL)
    rng = np.random.default_rng(1)
    actions = np.concatenate(
        [rng.uniform(-1.2, 1.2, (16, 3)), [[np.nan, 1.0, -1.0], [np.inf, -np.inf, 0.0]]]
    ).astype(np.float32)
    for a in actions:
        clean, _ = task.sanitize_action(jnp.asarray(a), jnp)
        rep._apply_controls(a)
        np.testing.assert_allclose(np.asarray(env.controls(clean)), rep.data.ctrl, atol=1e-6)


X64_LOCKSTEP = """
import jax
jax.config.update("jax_enable_x64", True)
import sys
import jax.numpy as jnp, numpy as np
from scorpion_mjx import envs
from scorpion_mjx.replay import ReplayEnv
sys.path.insert(0, {tests!r})
from test_replay_vs_env import resync_replay
model = {model!r}
env = envs.make_env(backend="mujoco", model_path=model)
rep = ReplayEnv(model)
st = jax.jit(env.reset_to)(jnp.asarray((30.0, -20.0)), jnp.asarray(0.4), jnp.asarray((10.0, 5.0)))
rep.reset(start_xy_cm=(30.0, -20.0), yaw=0.4, target_cm=(10.0, 5.0))
step = jax.jit(env.step)
worst = 0.0
for a in np.random.default_rng(0).uniform(-1, 1, (5, 3)):
    resync_replay(rep, st.pipeline_state)
    st = step(st, jnp.asarray(a))
    obs, reward, _, _ = rep.step(a)
    worst = max(worst, float(np.abs(np.asarray(st.obs) - obs).max()))
print(st.obs.dtype, st.pipeline_state.physics.dtype, worst)
"""


def test_x64_env_keeps_float64_and_matches_the_replay():
    """With x64 enabled globally the C MuJoCo env keeps its state in float64 end to end (the
    callback's result included), so it agrees with the float64 replay to 1e-12."""
    pytest.importorskip("scorpion_mjx.envs", reason="scorpion_mjx.envs needs brax/jax")
    import subprocess
    import sys

    out = subprocess.run(
        [
            sys.executable,
            "-c",
            X64_LOCKSTEP.format(model=str(MODEL), tests=str(Path(__file__).parent)),
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert out.returncode == 0, out.stderr[-3000:]
    obs_dtype, state_dtype, worst = out.stdout.split()[-3:]
    assert (obs_dtype, state_dtype) == ("float64", "float64")
    assert float(worst) < 1e-12  # 2.2e-16 measured (mujoco 4.1.0, 2-core VM)
