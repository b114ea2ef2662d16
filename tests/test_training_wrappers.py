"""The training wrapper restarts finished episodes from fresh random starts."""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np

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
