"""The behaviour-cloning term toward the heading controller (``training/controller_loss.py``):
the controller is one code in NumPy and JAX, the penalty is zero for a policy that acts as the
controller inside the radius and counts only samples inside it, the wrapped PPO loss adds it and
its gradient lowers it, and bad options are refused."""

from __future__ import annotations

import math

import numpy as np
import pytest
from ppo_batches import ppo_batch

from scorpion_mjx import task
from scorpion_mjx.evaluation.controllers import HeadingController
from scorpion_mjx.training import controller_loss

CFG = task.TaskConfig(observation="heading_frame")


def _obs(n: int, seed: int = 0, reach_cm: float = 30.0) -> np.ndarray:
    """Heading-frame observations with the waypoint up to ``reach_cm`` away, every bearing."""
    rng = np.random.default_rng(seed)
    r = reach_cm * np.sqrt(rng.uniform(0, 1, n))
    th = rng.uniform(-math.pi, math.pi, n)
    obs = rng.normal(0, 0.3, (n, CFG.observation_size))
    obs[:, 0] = r * np.cos(th) / CFG.obs_position_scale_cm
    obs[:, 1] = r * np.sin(th) / CFG.obs_position_scale_cm
    return obs.astype(np.float32)


def _dist_cm(obs: np.ndarray) -> np.ndarray:
    return np.hypot(obs[:, 0], obs[:, 1]) * CFG.obs_position_scale_cm


@pytest.mark.parametrize("kind", ["heading_frame", "paper", "sincos_yaw"])
def test_the_controller_is_one_code_in_numpy_and_jax(kind):
    import jax.numpy as jnp

    cfg = task.TaskConfig(observation=kind)
    obs = np.random.default_rng(3).normal(0, 0.4, (256, cfg.observation_size))
    ctrl = HeadingController(cfg)
    np.testing.assert_allclose(
        np.asarray(ctrl.actions(jnp.asarray(obs, jnp.float32), jnp)), ctrl(obs), atol=2e-5
    )


def _apply_as(actions_fn):
    """A policy network's apply whose deterministic action is ``actions_fn(obs)``."""
    import jax.numpy as jnp

    def apply(normalizer_params, params, obs):
        del normalizer_params
        a = jnp.clip(actions_fn(obs) + params["bias"], -0.999, 0.999)
        return jnp.concatenate([jnp.arctanh(a), jnp.zeros_like(a)], axis=-1)

    return apply


def test_the_penalty_is_zero_for_the_controller_and_counts_only_samples_inside():
    import jax.numpy as jnp

    ctrl = HeadingController(CFG)
    obs = _obs(512)
    inside = _dist_cm(obs) < 5.0
    assert 0 < inside.sum() < 512
    zero = {"bias": jnp.zeros(3)}
    as_ctrl = _apply_as(lambda o: ctrl.actions(o, jnp))
    pen, share = controller_loss.controller_penalty(as_ctrl, None, zero, obs, ctrl, 5.0)
    assert float(pen) < 1e-6
    np.testing.assert_allclose(float(share), inside.mean(), rtol=1e-6)
    # a policy that differs from the controller only outside the radius costs nothing ...
    far_off = _apply_as(
        lambda o: jnp.where(
            (jnp.hypot(o[:, 0], o[:, 1]) * CFG.obs_position_scale_cm < 5.0)[:, None],
            ctrl.actions(o, jnp),
            0.7,
        )
    )
    pen, _ = controller_loss.controller_penalty(far_off, None, zero, obs, ctrl, 5.0)
    assert float(pen) < 1e-6
    # ... and everywhere it is charged (radius inf): the mean over all samples
    pen_all, share_all = controller_loss.controller_penalty(
        far_off, None, zero, obs, ctrl, math.inf
    )
    want = ((0.7 - ctrl(obs)) ** 2).sum(-1)[~inside].sum() / 512
    np.testing.assert_allclose(float(pen_all), want, rtol=1e-4)
    assert float(share_all) == 1.0
    # a constant bias of b on every action inside: the mean of the squared error is 3 b^2
    # wherever the clip does not bind (the controller stops inside 2.5 cm: labels 0 there)
    still = obs[_dist_cm(obs) < 2.5]
    pen, _ = controller_loss.controller_penalty(
        as_ctrl, None, {"bias": jnp.full(3, 0.1)}, still, ctrl, 2.5
    )
    np.testing.assert_allclose(float(pen), 3 * 0.01, rtol=1e-4)
    # no sample inside: 0, not NaN
    far = obs[_dist_cm(obs) > 10.0]
    pen, share = controller_loss.controller_penalty(far_off, None, zero, far, ctrl, 1.0)
    assert float(pen) == 0.0 and float(share) == 0.0
    # a dict observation (asymmetric actor-critic): the policy's entry is read
    tree = {"state": obs, "privileged_state": obs[:, :3]}
    pen_d, _ = controller_loss.controller_penalty(
        lambda n, p, o: far_off(n, p, o["state"]), None, zero, tree, ctrl, math.inf, "state"
    )
    np.testing.assert_allclose(float(pen_d), float(pen_all), rtol=1e-6)
    with pytest.raises(ValueError, match="without the policy key"):
        controller_loss.controller_penalty(far_off, None, zero, {"x": obs}, ctrl, 5.0, "state")


def test_installed_loss_adds_the_penalty_its_gradient_lowers_it_and_is_put_back():
    """On Brax's real PPO networks and loss: within ``installed`` the loss is the original plus
    coefficient x penalty (and the metrics report it); gradient steps lower the penalty; it nests
    with the mirror loss; the original is restored after the block, also after an exception."""
    import jax
    import jax.numpy as jnp
    from brax.training.acme import running_statistics, specs
    from brax.training.agents.ppo import losses as ppo_losses
    from brax.training.agents.ppo import networks as ppo_networks

    from scorpion_mjx.training import mirror_loss

    size = CFG.observation_size
    net = ppo_networks.make_ppo_networks(size, 3, policy_hidden_layer_sizes=(16,))
    normalizer = running_statistics.init_state(specs.Array((size,), np.float32))
    params = ppo_losses.PPONetworkParams(
        policy=net.policy_network.init(jax.random.PRNGKey(0)),
        value=net.value_network.init(jax.random.PRNGKey(1)),
    )
    obs = _obs(256, seed=1, reach_cm=4.0)  # the term on those within 2.5 cm: labels 0
    data = ppo_batch(3, jnp.asarray(obs).reshape(64, 4, size))
    original = ppo_losses.compute_ppo_loss
    base, _ = original(params, normalizer, data, jax.random.PRNGKey(2), net)
    ctrl = HeadingController(CFG)

    def penalty(p):
        flat = data.observation.reshape(-1, size)
        return controller_loss.controller_penalty(
            net.policy_network.apply, normalizer, p, flat, ctrl, 2.5
        )[0]

    with controller_loss.installed(2.0, CFG, 2.5):
        wrapped = ppo_losses.compute_ppo_loss
        assert wrapped is not original
        total, metrics = wrapped(params, normalizer, data, jax.random.PRNGKey(2), net)
        start = float(metrics[controller_loss.METRIC])
        assert start > 1e-3
        assert 0 < float(metrics[controller_loss.INSIDE_METRIC]) < 1
        np.testing.assert_allclose(float(total), float(base) + 2.0 * start, rtol=1e-5)
        np.testing.assert_allclose(start, float(penalty(params.policy)), rtol=1e-5)

        def loss(p):
            return wrapped(p, normalizer, data, jax.random.PRNGKey(2), net)[0]

        grad_fn = jax.jit(jax.grad(loss))
        for _ in range(30):
            g = grad_fn(params)
            params = jax.tree_util.tree_map(lambda x, d: x - 0.05 * d, params, g)
        assert float(penalty(params.policy)) < 0.5 * start
        with mirror_loss.installed(1.0, CFG):  # nests: both terms in the metrics
            _, both = ppo_losses.compute_ppo_loss(
                params, normalizer, data, jax.random.PRNGKey(2), net
            )
            assert controller_loss.METRIC in both and mirror_loss.METRIC in both
        assert ppo_losses.compute_ppo_loss is wrapped
    assert ppo_losses.compute_ppo_loss is original

    with pytest.raises(RuntimeError, match="inside"):
        with controller_loss.installed(1.0, CFG):
            raise RuntimeError("inside")
    assert ppo_losses.compute_ppo_loss is original
    with controller_loss.installed(0.0, CFG):
        assert ppo_losses.compute_ppo_loss is original


@pytest.mark.parametrize(
    "option, bad",
    [
        ("controller_loss", -1.0),
        ("controller_loss", math.nan),
        ("controller_loss", math.inf),
        ("controller_loss_radius_cm", 0.0),
        ("controller_loss_radius_cm", -2.0),
        ("controller_loss_radius_cm", math.nan),
    ],
)
def test_bad_options_are_refused(option, bad):
    from scorpion_mjx.training.presets import get_preset

    good = {"controller_loss": 1.0, "controller_loss_radius_cm": 5.0}
    with pytest.raises(ValueError, match=f"{option}="):
        with controller_loss.installed(
            **{"coefficient": good["controller_loss"], "radius_cm": 5.0}
            | ({"coefficient": bad} if option == "controller_loss" else {"radius_cm": bad}),
            cfg=CFG,
        ):
            pass
    with pytest.raises(ValueError, match=f"{option}="):
        get_preset("smoke").replace(**(good | {option: bad})).validate()


def test_the_controller_term_needs_the_scorpion():
    from scorpion_mjx.training.presets import get_preset

    with pytest.raises(ValueError, match="controller_loss needs env=scorpion"):
        get_preset("smoke").replace(env="pointmass", controller_loss=1.0).validate()
    get_preset("smoke").replace(controller_loss=1.0, controller_loss_radius_cm=math.inf).validate()
