"""The left-right mirror (``task.mirror_observation`` / ``mirror_action``) and the mirror loss
(``training/mirror_loss.py``): the robot really is mirror-symmetric in C MuJoCo, every
observation kind's signs agree with the observation of the mirrored pose, and the wrapped PPO
loss adds a penalty that is zero for a symmetric network and that its gradient drives down."""

from __future__ import annotations

import math

import numpy as np
import pytest
from markers import needs_scene
from ppo_batches import ppo_batch

from scorpion_mjx import task
from scorpion_mjx.training import mirror_loss


def _mirror_quat(quat: np.ndarray) -> np.ndarray:
    """The orientation mirrored in the world's x-z plane: (w, x, y, z) -> (w, -x, y, -z)."""
    return quat * np.array([1.0, -1.0, 1.0, -1.0])


@pytest.mark.parametrize("kind", task.OBSERVATION_KINDS)
def test_mirror_signs_match_the_observation_of_the_mirrored_pose(kind):
    cfg = task.TaskConfig(observation=kind)
    rng = np.random.default_rng(4)
    pos = rng.uniform(-0.8, 0.8, size=(16, 3))
    quat = rng.normal(size=(16, 4))
    quat /= np.linalg.norm(quat, axis=-1, keepdims=True)
    target = rng.uniform(-60.0, 60.0, size=(16, 2))
    cranks = rng.uniform(-3.5, 3.5, size=(16, 2))
    flip = np.array([1.0, -1.0])
    obs = task.observation(pos, quat, target, cfg, np, crank_speed=cranks)
    mirrored = task.observation(
        pos * [1.0, -1.0, 1.0], _mirror_quat(quat), target * flip, cfg, np, cranks[:, ::-1]
    )
    np.testing.assert_allclose(task.mirror_observation(obs, cfg, np), mirrored, atol=1e-9)
    # a mirror twice is the identity
    np.testing.assert_allclose(
        task.mirror_observation(task.mirror_observation(obs, cfg, np), cfg, np), obs
    )


def test_mirror_action_swaps_the_motors_and_keeps_the_tail():
    a = np.array([[0.3, -0.7, 0.25]])
    np.testing.assert_array_equal(task.mirror_action(a, np), [[-0.7, 0.3, 0.25]])
    with pytest.raises(ValueError, match="2 != 3 actions"):
        task.mirror_action(np.zeros((4, 2)), np)
    with pytest.raises(ValueError, match="5 != 4 entries"):
        task.mirror_observation(np.zeros((4, 5)), task.TaskConfig(observation="heading_frame"), np)


@needs_scene
def test_the_robot_moves_as_its_mirror_image_in_c_mujoco():
    """The premise of the mirror loss: a mirrored start under mirrored actions follows the
    mirrored path (feet, contacts, the four-bar loops and all), in the task's observation too."""
    from scorpion_mjx.replay import ReplayEnv

    cfg = task.TaskConfig(observation="heading_frame_cranks")  # the cranks trade places too
    rng = np.random.default_rng(0)
    actions = np.clip(rng.normal(0.3, 0.6, size=(60, 3)), -1.0, 1.0)
    for i in range(1, len(actions)):  # a smooth command, so the robot walks and turns
        actions[i] = 0.8 * actions[i - 1] + 0.2 * actions[i]

    def run(acts, start_xy, yaw, target):
        env = ReplayEnv(task_config=cfg)
        env.reset(start_xy_cm=start_xy, yaw=yaw, target_cm=target)
        rows = []
        for a in acts:
            obs, _, terminated, _ = env.step(a)
            assert not terminated
            rows.append((*env.base_xy_cm, env.yaw, *obs))
        return np.array(rows)

    path = run(actions, (30.0, 20.0), 0.7, (5.0, 10.0))
    mirrored = run(task.mirror_action(actions, np), (30.0, -20.0), -0.7, (5.0, -10.0))
    assert np.hypot(*(path[-1, :2] - path[0, :2])) > 5.0  # it walked
    np.testing.assert_allclose(mirrored[:, 0], path[:, 0], atol=1e-6)
    np.testing.assert_allclose(mirrored[:, 1], -path[:, 1], atol=1e-6)
    np.testing.assert_allclose(mirrored[:, 2], -path[:, 2], atol=1e-7)
    np.testing.assert_allclose(
        mirrored[:, 3:], task.mirror_observation(path[:, 3:], cfg, np), atol=1e-7
    )


def _logit_fn(symmetric: bool):
    """A policy network's apply (normaliser, params, obs) -> [loc (3), raw scale (3)] that is
    mirror-symmetric by construction, or not."""
    import jax.numpy as jnp

    cfg = task.TaskConfig(observation="heading_frame")

    def h(w, o):
        return jnp.tanh(o @ w)

    def apply(normalizer_params, params, obs):
        del normalizer_params
        m = task.mirror_observation(obs, cfg, jnp)
        left = h(params["w"], obs)
        right = h(params["w"], m) if symmetric else h(params["v"], obs)
        tail = h(params["t"], obs) + h(params["t"], m)
        return jnp.stack([left, right, tail, 0.5 * left, 0.5 * right, tail], axis=-1)

    return apply


def _params(seed: int):
    import jax

    k1, k2, k3 = jax.random.split(jax.random.PRNGKey(seed), 3)
    return {n: jax.random.normal(k, (4,)) for n, k in zip("wvt", (k1, k2, k3), strict=True)}


def test_the_penalty_is_zero_for_a_symmetric_network_and_positive_otherwise():
    import jax

    cfg = task.TaskConfig(observation="heading_frame")
    obs = jax.random.normal(jax.random.PRNGKey(1), (32, 4))
    params = _params(0)
    sym = mirror_loss.mirror_penalty(_logit_fn(True), None, params, obs, cfg)
    asym = mirror_loss.mirror_penalty(_logit_fn(False), None, params, obs, cfg)
    assert float(sym) < 1e-10
    assert float(asym) > 1e-2
    # a dict observation (asymmetric actor-critic): only the policy's part is mirrored
    tree = mirror_loss.mirror_observation_tree(
        {"state": obs, "privileged_state": obs[:, :3]}, cfg, "state"
    )
    np.testing.assert_allclose(tree["state"], task.mirror_observation(np.asarray(obs), cfg, np))
    np.testing.assert_array_equal(tree["privileged_state"], obs[:, :3])
    with pytest.raises(ValueError, match="without the policy key"):
        mirror_loss.mirror_observation_tree({"other": obs}, cfg, "state")


def test_installed_loss_adds_the_penalty_its_gradient_lowers_it_and_is_put_back():
    """On Brax's real PPO networks and loss: within ``installed`` the loss is the original plus
    coefficient x penalty (reported as a metric); gradient steps on it lower the penalty; the
    original is restored after the block, also after an exception."""
    import jax
    from brax.training.acme import running_statistics, specs
    from brax.training.agents.ppo import losses as ppo_losses
    from brax.training.agents.ppo import networks as ppo_networks

    cfg = task.TaskConfig(observation="heading_frame")
    net = ppo_networks.make_ppo_networks(4, 3, policy_hidden_layer_sizes=(16,))
    normalizer = running_statistics.init_state(specs.Array((4,), np.float32))
    params = ppo_losses.PPONetworkParams(
        policy=net.policy_network.init(jax.random.PRNGKey(0)),
        value=net.value_network.init(jax.random.PRNGKey(1)),
    )
    obs = jax.random.normal(jax.random.PRNGKey(8), (8, 5, 4))
    data = ppo_batch(3, obs)
    original = ppo_losses.compute_ppo_loss
    base, _ = original(params, normalizer, data, jax.random.PRNGKey(2), net)

    def penalty(p):
        obs = data.observation.reshape(-1, 4)
        return mirror_loss.mirror_penalty(net.policy_network.apply, normalizer, p, obs, cfg)

    with mirror_loss.installed(2.0, cfg):
        wrapped = ppo_losses.compute_ppo_loss
        assert wrapped is not original
        total, metrics = wrapped(params, normalizer, data, jax.random.PRNGKey(2), net)
        start = float(metrics[mirror_loss.METRIC])
        assert start > 1e-4  # a fresh network is not symmetric
        np.testing.assert_allclose(float(total), float(base) + 2.0 * start, rtol=1e-5)
        np.testing.assert_allclose(start, float(penalty(params.policy)), rtol=1e-5)

        def loss(p):
            return wrapped(p, normalizer, data, jax.random.PRNGKey(2), net)[0]

        grad_fn = jax.jit(jax.grad(loss))
        for _ in range(20):
            g = grad_fn(params)
            params = jax.tree_util.tree_map(lambda x, d: x - 0.05 * d, params, g)
        assert float(penalty(params.policy)) < 0.5 * start
    assert ppo_losses.compute_ppo_loss is original

    with pytest.raises(RuntimeError, match="inside"):
        with mirror_loss.installed(1.0, cfg):
            raise RuntimeError("inside")
    assert ppo_losses.compute_ppo_loss is original
    with mirror_loss.installed(0.0, cfg):
        assert ppo_losses.compute_ppo_loss is original


@pytest.mark.parametrize("bad", [-1.0, math.nan, math.inf])
def test_bad_coefficients_are_refused(bad):
    from scorpion_mjx.training.presets import get_preset

    with pytest.raises(ValueError, match="finite and >= 0"):
        with mirror_loss.installed(bad, task.TaskConfig()):
            pass
    with pytest.raises(ValueError, match="mirror_loss="):
        get_preset("smoke").replace(mirror_loss=bad).validate()


def test_the_mirror_needs_the_scorpion():
    from scorpion_mjx.training.presets import get_preset

    with pytest.raises(ValueError, match="mirror_loss needs env=scorpion"):
        get_preset("smoke").replace(env="pointmass", mirror_loss=1.0).validate()
    get_preset("smoke").replace(mirror_loss=1.0).validate()
    assert get_preset("robust").mirror_loss == 0.0  # off unless asked for


def test_mirror_asymmetry_of_numpy_policies():
    cfg = task.TaskConfig(observation="heading_frame")
    obs = np.random.default_rng(2).normal(size=(64, 4))
    w = np.array([0.3, 0.9, -0.2, 0.4])

    def symmetric(o):
        m = task.mirror_observation(o, cfg, np)
        return np.tanh(np.stack([o @ w, m @ w, o @ w + m @ w], axis=-1))

    def one_sided(o):
        return np.tanh(np.stack([o @ w, 0.0 * o[:, 0], 0.0 * o[:, 0]], axis=-1))

    assert mirror_loss.mirror_asymmetry(symmetric, obs, cfg) < 1e-12
    assert mirror_loss.mirror_asymmetry(one_sided, obs, cfg) > 0.1
