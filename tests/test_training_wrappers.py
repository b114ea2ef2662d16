"""The training wrapper restarts finished episodes from fresh random starts."""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from markers import needs_warp

from scorpion_mjx.training.pointmass import PointMassEnv
from scorpion_mjx.training.runner import _training_wrap_fn


def test_finished_envs_restart_from_new_random_starts():
    env = _training_wrap_fn()(PointMassEnv(), episode_length=3)
    state = jax.jit(env.reset)(jax.random.split(jax.random.PRNGKey(0), 8))
    first = np.asarray(state.pipeline_state)
    step = jax.jit(env.step)
    starts = [first]
    for _ in range(3):  # episodes end on the third step, then restart
        state = step(state, jnp.zeros((8, 3)))
    starts.append(np.asarray(state.pipeline_state))
    for _ in range(3):
        state = step(state, jnp.zeros((8, 3)))
    starts.append(np.asarray(state.pipeline_state))
    # zero actions do not move the point mass, so any change is a restart; every restart is new
    assert not np.allclose(starts[0], starts[1]) and not np.allclose(starts[1], starts[2])
    assert np.all(np.abs(starts[1][:, :2]) <= 1.0)
    # as in Brax: the finishing step reports done; the step counter restarts on the next step
    assert np.all(np.asarray(state.done) == 1) and np.all(np.asarray(state.info["steps"]) == 3)
    # the final-distance metric is reported on the last step of an episode only
    assert np.all(np.asarray(state.metrics["final_distance_cm"]) > 0)
    # a time-limit end is flagged for Brax PPO's bootstrap_on_timeout, and only that step
    assert np.all(np.asarray(state.info["time_out"]) == 1)
    state = step(state, jnp.zeros((8, 3)))
    assert np.all(np.asarray(state.info["time_out"]) == 0) and np.all(np.asarray(state.done) == 0)


def test_time_out_is_zero_at_reset_and_on_termination():
    """A termination at the time limit's step is not a time-out: it must not be bootstrapped."""
    from brax.envs.base import Wrapper

    class TerminatesEveryStep(Wrapper):
        def step(self, state, action):
            nstate = self.env.step(state, action)
            return nstate.replace(done=jnp.ones_like(nstate.done))

    for env_cls, expected in ((PointMassEnv, 1), (lambda: TerminatesEveryStep(PointMassEnv()), 0)):
        env = _training_wrap_fn()(env_cls(), episode_length=1)
        state = jax.jit(env.reset)(jax.random.split(jax.random.PRNGKey(1), 4))
        np.testing.assert_array_equal(np.asarray(state.info["time_out"]), 0)
        state = jax.jit(env.step)(state, jnp.zeros((4, 3)))
        np.testing.assert_array_equal(np.asarray(state.done), 1)
        np.testing.assert_array_equal(np.asarray(state.info["time_out"]), expected)


@pytest.mark.parametrize(
    "impl",
    [
        "jax",
        pytest.param("warp", marks=needs_warp),
    ],
)
def test_scorpion_restarts_merge_physics_per_env(impl):
    """On the scorpion env the restart merges physics states through the physics' own
    ``where``: the finished env gets the fresh start, the others keep going, and MuJoCo Warp's
    batch-wide contact buffer stays one buffer (a leaf-by-leaf merge would break it)."""
    from scorpion_mjx.envs import EnvConfig, make_env

    n = 2
    base = make_env("mjx", config=EnvConfig(mjx_impl=impl, warp_worlds=n))
    env = _training_wrap_fn()(base, episode_length=2)
    state = jax.jit(env.reset)(jax.random.split(jax.random.PRNGKey(3), n))
    step = jax.jit(env.step)
    walk = jnp.tile(jnp.array([[1.0, 0.0, 0.0]]), (n, 1))
    state = step(state, walk)
    before = np.asarray(state.pipeline_state.qpos)
    # hold env 1's episode clock back a step: on the next step only env 0 reaches the limit
    state.info["steps"] = state.info["steps"].at[1].set(0)
    state = step(state, walk)
    qpos = np.asarray(state.pipeline_state.qpos)
    np.testing.assert_array_equal(np.asarray(state.done), [1, 0])
    assert np.all(np.isfinite(qpos))
    moved = np.linalg.norm(qpos[:, :2] - before[:, :2], axis=1)
    assert moved[0] > 0.05, moved  # restarted from a fresh random start (about 1 m away)
    assert moved[1] < 0.05, moved  # kept walking: one 0.1 s control step
    state = step(state, walk)
    assert np.all(np.isfinite(np.asarray(state.obs)))
    if impl == "warp":
        naconmax = base.physics.warp_sizes["naconmax"]
        assert state.pipeline_state._impl.contact__dist.shape == (naconmax,)
