"""The ``heading_frame_cranks`` observation (the heading frame and the two cranks' speeds): it
shows a fault the pose does not, and a policy trained without it starts a run with it as itself
(``training/init_policy.widen_observation``)."""

from __future__ import annotations

import numpy as np
import pytest
from markers import needs_scene

from scorpion_mjx import task
from scorpion_mjx.policy import Policy
from scorpion_mjx.training.init_policy import (
    InitPolicyError,
    restore_params_from_policy,
    widen_observation,
)

SHIPPED = "models/policies/scorpion_ppo.npz"
CRANKS = task.TaskConfig(observation="heading_frame_cranks")


@needs_scene
def test_the_cranks_show_a_weak_motor_and_a_dead_band():
    """Under the same command the weak left crank turns at half the right's speed, and a
    command inside the dead band leaves both cranks still: what the pose alone cannot show."""
    from scorpion_mjx.replay import ReplayEnv

    def cranks_after(scenario, action, steps=5):
        env = ReplayEnv(task_config=CRANKS, scenario=scenario)
        env.reset(start_xy_cm=(0.0, 50.0), yaw=0.0)
        for _ in range(steps):
            obs, *_ = env.step(action)
        return obs[4:]

    nominal = cranks_after("nominal", (1.0, 1.0, 0.0))
    np.testing.assert_allclose(nominal, [1.0, 1.0], atol=0.05)
    weak = cranks_after("weak_motor_left", (1.0, 1.0, 0.0))
    assert weak[0] == pytest.approx(0.5, abs=0.05) and weak[1] == pytest.approx(1.0, abs=0.05)
    small = cranks_after("nominal", (0.2, 0.2, 0.0))
    np.testing.assert_allclose(small, [0.2, 0.2], atol=0.05)
    banded = cranks_after("deadband:side=both:rad_s=1.0", (0.2, 0.2, 0.0))
    np.testing.assert_allclose(banded, [0.0, 0.0], atol=0.02)


def test_a_heading_frame_policy_widened_to_the_cranks_acts_as_before():
    """Zero weights on the new entries: the same actions whatever the cranks read."""
    base = Policy.load(SHIPPED)
    assert base.task_config["observation"] == "heading_frame"
    wide = widen_observation(base, "heading_frame_cranks")
    assert wide.observation_size == base.observation_size + 2
    assert wide.task_config["observation"] == "heading_frame_cranks"
    assert wide.metadata["widened_from_observation"] == "heading_frame"
    rng = np.random.default_rng(1)
    obs = rng.normal(size=(64, base.observation_size))
    cranks = rng.uniform(-1.0, 1.0, size=(64, 2))
    np.testing.assert_array_equal(wide(np.concatenate([obs, cranks], axis=1)), base(obs))
    # the same kind, or one that does not extend the file's, leaves the policy as it is
    assert widen_observation(base, "heading_frame") is base
    assert widen_observation(base, "paper") is base


def test_restoring_a_widened_policy_and_refusing_an_unrelated_observation():
    fits = dict(action_size=3, hidden_sizes=(128, 64), activation="tanh")
    normalizer, params, _ = restore_params_from_policy(
        SHIPPED, observation_size=6, observation="heading_frame_cranks", **fits
    )
    assert params["params"]["hidden_0"]["kernel"].shape == (6, 128)
    np.testing.assert_array_equal(np.asarray(params["params"]["hidden_0"]["kernel"])[4:], 0.0)
    np.testing.assert_allclose(np.asarray(normalizer.mean)[4:], 0.0)
    np.testing.assert_allclose(np.asarray(normalizer.std)[4:], 1.0)
    with pytest.raises(InitPolicyError, match="trained on observation='heading_frame'"):
        restore_params_from_policy(SHIPPED, observation_size=6, observation="sincos_yaw", **fits)
