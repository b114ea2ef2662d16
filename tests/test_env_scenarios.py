"""Scenarios in the JAX env: the control and sensing path in JAX matches the NumPy replay's,
episode fields reach the MJX model, and the C backend refuses what it cannot do.

The C MuJoCo backend of the JAX env (one ``jax.pure_callback`` per step) is used for the
control path: its JIT compile takes seconds, where MJX's takes minutes on a CPU.
"""

from __future__ import annotations

import numpy as np
import pytest

from scorpion_mjx import scenarios as sc
from scorpion_mjx import task
from scorpion_mjx.paths import scene_path
from scorpion_mjx.replay import ReplayEnv

pytestmark = pytest.mark.skipif(not scene_path().exists(), reason="needs the scorpion scene")
envs = pytest.importorskip("scorpion_mjx.envs", reason="scorpion_mjx.envs needs brax/jax")

SCENARIO = (
    sc.ActionLatency(steps=1)
    + sc.MotorDeadband(side="right", rad_s=2.0)
    + sc.Backlash(side="left", play_deg=8.0)
    + sc.TailStuck(angle_rad=0.1)
)
ACTIONS = np.array(
    [[0.5, 0.5, 0.0], [1.0, 0.25, 0.5], [-1.0, 1.0, -0.5], [-0.5, -1.0, 1.0], [0.75, 0.5, 0.0]],
    np.float32,
)


@pytest.fixture(scope="module")
def c_env():
    return envs.make_env(backend="mujoco", scenario=SCENARIO)


def test_control_path_in_jax_matches_the_replay(c_env):
    import jax
    import jax.numpy as jnp

    state = c_env.reset_to(jnp.array([20.0, -30.0]), 0.4)
    carry = state.info["scenario"]["carry"]
    assert set(carry["latency"]) == {"queue"} and set(carry["backlash"]) == {"sign", "left"}
    step = jax.jit(c_env.step)
    rep = ReplayEnv(scenario=SCENARIO)
    rep.reset(start_xy_cm=(20.0, -30.0), yaw=0.4)
    for a in ACTIONS:
        state = step(state, jnp.asarray(a))
        rep.step(a.astype(np.float64))
        ctrl = np.asarray(state.pipeline_state.ctrl)[c_env._policy_ids]
        np.testing.assert_allclose(ctrl, rep.data.ctrl[rep.policy_ctrl_ids], atol=1e-5)
    np.testing.assert_allclose(ctrl[2], 0.1, atol=1e-6)  # the tail stuck


def test_noise_needs_a_key_and_is_reproducible():
    import jax
    import jax.numpy as jnp

    env = envs.make_env(backend="mujoco", scenario=sc.ObservationNoise(sigma=0.05))
    plain = envs.make_env(backend="mujoco")
    s1 = env.reset(jax.random.PRNGKey(3))
    s2 = env.reset(jax.random.PRNGKey(3))
    p = plain.reset(jax.random.PRNGKey(3))
    np.testing.assert_array_equal(np.asarray(s1.obs), np.asarray(s2.obs))
    err = np.asarray(s1.obs) - np.asarray(p.obs)
    assert 0 < np.abs(err).max() < 0.3
    a = jnp.zeros(3)
    n1, n2 = jax.jit(env.step)(s1, a), jax.jit(plain.step)(p, a)
    np.testing.assert_allclose(
        np.asarray(n1.metrics["distance_cm"]), np.asarray(n2.metrics["distance_cm"]), rtol=1e-6
    )
    assert not np.allclose(np.asarray(n1.obs), np.asarray(n2.obs))


def test_nominal_env_has_no_scenario_state():
    import jax

    env = envs.make_env(backend="mujoco")
    assert "scenario" not in env.reset(jax.random.PRNGKey(0)).info


def test_c_backend_refuses_per_episode_fields_and_per_env_models():
    with pytest.raises(ValueError, match="sets model fields per episode"):
        envs.make_env(backend="mujoco", scenario=sc.Slope(frame="target"))
    env = envs.make_env(backend="mujoco", scenario=sc.Slope(frame="world", degrees=10.0))
    np.testing.assert_allclose(np.linalg.norm(env.mj_model.opt.gravity), 9.81, rtol=1e-12)
    assert env.mj_model.opt.gravity[2] == pytest.approx(-9.81 * np.cos(np.radians(10.0)))
    with pytest.raises(ValueError, match="need backend='mjx'"):
        env.sys = env.mj_model


def test_episode_fields_for_mjx_follow_the_start():
    """The slope towards the waypoint: gravity computed per start in JAX equals the replay's."""
    import jax.numpy as jnp
    from mujoco import mjx

    s = sc.Slope(degrees=12.0, direction="across", frame="target")
    m = sc.load_mj_model(scene_path(), s)
    robot = sc.RobotIndex.of(m)
    start = sc.EpisodeStart(
        yaw=jnp.array(0.3), xy_cm=jnp.array([40.0, -70.0]), target_cm=jnp.array([-10.0, 5.0])
    )
    upd = sc.episode_updates(mjx.put_model(m), s, start, robot)
    rep = ReplayEnv(scenario=s)
    rep.reset(start_xy_cm=(40.0, -70.0), yaw=0.3, target_cm=(-10.0, 5.0))
    np.testing.assert_allclose(np.asarray(upd["opt.gravity"]), rep.model.opt.gravity, rtol=1e-5)
    neutral = task.action_to_controls(np.zeros(3), task.TaskConfig(), np)
    assert neutral.shape == (3,)


@pytest.mark.slow
def test_brax_domain_randomization_wrapper_steps_one_model_per_env():
    """Brax's DomainRandomizationVmapWrapper (what ppo.train(randomization_fn=...) builds) sets
    the env's sys per env: two envs with friction 0.2 and 1.5 step different physics."""
    import jax
    import jax.numpy as jnp
    from brax.envs.wrappers import training as brax_training

    env = envs.make_env(backend="mjx")
    robot = sc.RobotIndex.of(env.mj_model)
    spec = (sc.Uniform(sc.Friction(), {"mu": (0.2, 1.5)}),)
    fn = sc.randomization_fn(spec, robot)
    keys = jax.random.split(jax.random.PRNGKey(0), 2)
    wrapped = brax_training.DomainRandomizationVmapWrapper(env, lambda sys: fn(sys, rng=keys))
    state = jax.jit(wrapped.reset)(jax.random.split(jax.random.PRNGKey(1), 2))
    step = jax.jit(wrapped.step)
    for _ in range(3):
        state = step(state, jnp.tile(jnp.array([1.0, -1.0, 0.0]), (2, 1)))
    mu = np.asarray(wrapped._sys_v.geom_friction[:, robot.floor_geoms[0], 0])
    assert mu[0] != mu[1]
    assert np.all(np.isfinite(np.asarray(state.pipeline_state.qpos)))
