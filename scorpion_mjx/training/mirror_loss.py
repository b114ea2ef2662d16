"""A left-right mirror loss for PPO: a policy that answers a mirrored state with the mirrored
action uses both motors alike.

Why: the robust policies trained so far walk on one motor (waypoint 20 cm ahead: the shipped
policy commands (M_L, M_R) = (0.14, 0.82), the ``robust_faults`` fine-tune (0.78, 0.06);
docs/training.md), so a weak motor on the side they lean on stops them. The robot and the task
are mirror-symmetric (``scorpion_mjx.task.mirror_observation``), so the optimal policy can be
too. Following Yu, Turk and Liu, "Learning Symmetric and Low-Energy Locomotion" (SIGGRAPH 2018),
the policy loss gets ``coefficient * mean ||f(M_o s) - M_a f(s)||^2`` over the batch, where ``f``
is the policy network's output (the Gaussian's mean and raw scale, before the tanh), ``M_o`` the
observation mirror and ``M_a`` the action mirror (the motors trade places). The network keeps its
shape and its file format: the symmetry is learned, not built in, and ``mirror_asymmetry``
measures how far a trained policy is from it.

``installed`` swaps the wrapped loss into Brax's PPO for the length of one ``ppo.train`` call
and puts the original back (training/loss_terms.py).
"""

from __future__ import annotations

import contextlib
import functools
import math
from collections.abc import Iterator
from typing import Any

import numpy as np

from scorpion_mjx import task
from scorpion_mjx.training.loss_terms import policy_observation, ppo_loss_wrapped

#: The metric the wrapped loss adds to Brax's training metrics (logged as training/<name>).
METRIC = "mirror_loss"


def _logit_order(action_size: int) -> np.ndarray:
    """Index order that mirrors a logit vector [loc (action_size), raw scale (action_size)]."""
    order = np.asarray(task.MIRROR_ACTION_ORDER)
    if action_size != order.size:
        raise ValueError(f"mirror loss: action size {action_size} != {order.size}")
    return np.concatenate([order, order + action_size])


def mirror_observation_tree(obs: Any, cfg: task.TaskConfig, policy_obs_key: str | None) -> Any:
    """The policy's part of ``obs`` mirrored (``task.mirror_observation``); a dict observation
    (an asymmetric actor-critic) keeps its other entries, which the policy does not read."""
    import jax.numpy as jnp

    mirrored = task.mirror_observation(
        policy_observation(obs, policy_obs_key, "mirror loss"), cfg, jnp
    )
    return {**obs, policy_obs_key: mirrored} if isinstance(obs, dict) else mirrored


def mirror_penalty(
    policy_apply: Any,
    normalizer_params: Any,
    policy_params: Any,
    observation: Any,
    cfg: task.TaskConfig,
    policy_obs_key: str | None = None,
) -> Any:
    """``mean over samples of sum over logits (f(M_o s) - M_a f(s))^2`` (see the module)."""
    logits = policy_apply(normalizer_params, policy_params, observation)
    mirrored = policy_apply(
        normalizer_params, policy_params, mirror_observation_tree(observation, cfg, policy_obs_key)
    )
    order = _logit_order(logits.shape[-1] // 2)
    diff = mirrored - logits[..., order]
    return (diff * diff).sum(axis=-1).mean()


def _wrapped_loss(original: Any, coefficient: float, cfg: task.TaskConfig, key: str | None):
    @functools.wraps(original)
    def loss(params, normalizer_params, data, rng, ppo_network, **kwargs):
        total, metrics = original(params, normalizer_params, data, rng, ppo_network, **kwargs)
        penalty = mirror_penalty(
            ppo_network.policy_network.apply,
            normalizer_params,
            params.policy,
            data.observation,
            cfg,
            key,
        )
        total = total + coefficient * penalty
        return total, {**metrics, "total_loss": total, METRIC: penalty}

    return loss


@contextlib.contextmanager
def installed(
    coefficient: float, cfg: task.TaskConfig, policy_obs_key: str | None = None
) -> Iterator[None]:
    """Within the block, Brax's PPO loss carries the mirror term (nothing where coefficient
    is 0). The original loss is restored on the way out, also on an exception."""
    if not (math.isfinite(coefficient) and coefficient >= 0):
        raise ValueError(f"mirror loss coefficient must be finite and >= 0, got {coefficient!r}")
    if coefficient == 0:
        yield
        return
    with ppo_loss_wrapped(
        lambda original: _wrapped_loss(original, coefficient, cfg, policy_obs_key)
    ):
        yield


def mirror_asymmetry(policy: Any, observations: np.ndarray, cfg: task.TaskConfig) -> float:
    """RMS of ``policy(M_o s) - M_a policy(s)`` (deterministic actions in [-1, 1]) over
    ``observations``: 0 for a mirror-symmetric policy. ``policy`` maps a batch (N, obs) to
    actions (N, 3), as a ``scorpion_mjx.policy.Policy`` does."""
    obs = np.asarray(observations, dtype=np.float64)
    a = np.asarray(policy(obs), dtype=np.float64)
    m = np.asarray(policy(task.mirror_observation(obs, cfg, np)), dtype=np.float64)
    d = m - task.mirror_action(a, np)
    return float(np.sqrt(np.mean(d * d)))
