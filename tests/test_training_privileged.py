"""The asymmetric actor-critic (``EnvConfig.privileged_critic``): the critic's observation is
the clean, drawn world; the policy's is the task's alone, so exports and the shipped format do
not change; resuming across the setting is refused with a reason."""

from __future__ import annotations

import math

import numpy as np
import pytest
from markers import needs_scene
from tiny_runs import tiny_run_config

from scorpion_mjx import task as task_math
from scorpion_mjx.envs.config import CRITIC_OBS_KEY, POLICY_OBS_KEY, EnvConfig
from scorpion_mjx.training.presets import get_preset

SHIPPED = "models/policies/scorpion_ppo.npz"


def test_the_setting_is_off_by_default_and_round_trips():
    assert EnvConfig().privileged_critic is False
    cfg = EnvConfig.from_dict({"privileged_critic": True})
    assert EnvConfig.from_dict(cfg.to_dict()) == cfg


@needs_scene
def test_critic_sees_the_true_pose_velocities_time_and_draw():
    """C MuJoCo backend under the robust draws (observation noise among them): the policy's
    part is the noisy observation, the critic's starts with the noise-free one computed from
    the true pose, then the base velocities, the episode time and the episode's uniforms."""
    import jax
    import jax.numpy as jnp

    from scorpion_mjx.envs import make_env

    env = make_env(
        "mujoco",
        config=EnvConfig(privileged_critic=True),
        randomization="robust_climbable",
    )
    n = env.task.observation_size
    drawn = env.randomization.size
    assert env.observation_size == {POLICY_OBS_KEY: (n,), CRITIC_OBS_KEY: (n + 7 + drawn,)}
    reset, step = jax.jit(jax.vmap(env.reset)), jax.jit(jax.vmap(env.step))
    state = reset(jax.random.split(jax.random.PRNGKey(3), 6))
    for _ in range(3):
        state = step(state, jnp.tile(jnp.array([0.8, -0.4, 0.0]), (6, 1)))
    obs, critic = np.asarray(state.obs[POLICY_OBS_KEY]), np.asarray(state.obs[CRITIC_OBS_KEY])
    assert obs.shape == (6, n) and critic.shape == (6, n + 7 + drawn)
    pos, quat = env.base_pose(state.pipeline_state)
    clean = task_math.observation(
        np.asarray(pos), np.asarray(quat), np.asarray(state.info["target_cm"]), env.task, np
    )
    np.testing.assert_allclose(critic[:, :n], clean, atol=1e-5)
    assert np.abs(obs - clean).max() > 1e-3  # the policy's part is noisy: the draws act
    vadr = env._vadr
    qvel = np.asarray(state.pipeline_state.qvel)[:, vadr : vadr + 6]
    np.testing.assert_allclose(critic[:, n : n + 6], qvel, atol=1e-6)
    np.testing.assert_allclose(critic[:, n + 6], 3 / env.task.episode_steps, atol=1e-7)
    np.testing.assert_allclose(critic[:, n + 7 :], np.asarray(state.info["scenario"]["u"]))


@needs_scene
def test_nominal_env_critic_has_no_draw_and_a_plain_env_no_dict():
    import jax

    from scorpion_mjx.envs import make_env

    plain = make_env("mujoco")
    assert plain.observation_size == plain.task.observation_size
    env = make_env("mujoco", config=EnvConfig(privileged_critic=True))
    n = env.task.observation_size
    state = jax.jit(env.reset)(jax.random.PRNGKey(0))
    assert state.obs[CRITIC_OBS_KEY].shape == (n + 7,)
    np.testing.assert_allclose(state.obs[CRITIC_OBS_KEY][:n], state.obs[POLICY_OBS_KEY])
    moved = env.set_target(state, (10.0, -5.0))
    np.testing.assert_allclose(moved.obs[CRITIC_OBS_KEY][:n], moved.obs[POLICY_OBS_KEY])
    assert not np.allclose(moved.obs[POLICY_OBS_KEY], state.obs[POLICY_OBS_KEY])


def test_a_normaliser_without_the_policys_key_is_refused():
    from scorpion_mjx.export.checkpoint import _policy_part
    from scorpion_mjx.policy import PolicyFileError

    with pytest.raises(PolicyFileError, match="none of them 'state'"):
        _policy_part({"mean": {"other": np.zeros(4)}, "std": {"other": np.ones(4)}})


def _tiny(tmp_path, **changes):
    """The robust preset on C MuJoCo with the critic's observation, cut to a tiny run."""
    critic = {"backend": "mujoco", "env_config": {"privileged_critic": True}}
    return tiny_run_config(get_preset("robust"), tmp_path, **{**critic, **changes})


@needs_scene
@pytest.mark.slow
def test_tiny_asymmetric_runs_export_the_policy_alone_and_refuse_a_mixed_resume(tmp_path):
    """From scratch and from the shipped policy (its normaliser gains the critic's part): PPO
    runs, the exported policy reads the task's observation only, the checkpoint exports the
    same policy; resuming it without the critic's observation is refused, with it continues."""
    from scorpion_mjx.export.checkpoint import policy_from_checkpoint
    from scorpion_mjx.policy import Policy
    from scorpion_mjx.training.runner import run_training

    shipped = Policy.load(SHIPPED)
    n = shipped.observation_size
    # with the controller term (training/controller_loss.py) on the dict observation, everywhere
    scratch = run_training(
        _tiny(tmp_path, controller_loss=1.0, controller_loss_radius_cm=math.inf),
        run_dir=tmp_path / "scratch",
    )
    assert scratch.env_steps == 80
    pol = Policy.load(scratch.policy_path)
    assert pol.observation_size == n
    ckpt = policy_from_checkpoint(tmp_path / "scratch")
    np.testing.assert_allclose(ckpt.obs_mean, pol.obs_mean)
    np.testing.assert_allclose(ckpt.kernels[0], pol.kernels[0])

    tuned = run_training(_tiny(tmp_path, init_policy=SHIPPED), run_dir=tmp_path / "tuned")
    pol = Policy.load(tuned.policy_path)
    assert pol.observation_size == n
    # the file's statistics, moved by 80 env steps against its millions: barely
    np.testing.assert_allclose(pol.obs_mean, shipped.obs_mean, atol=1e-3)

    off = _tiny(tmp_path, num_timesteps=160, env_config={"privileged_critic": False})
    with pytest.raises(ValueError, match="trained with the critic's own observation"):
        run_training(off, resume=tmp_path / "scratch")
    resumed = run_training(_tiny(tmp_path, num_timesteps=160), resume=tmp_path / "scratch")
    assert resumed.env_steps == 160
    assert Policy.load(resumed.policy_path).observation_size == n
