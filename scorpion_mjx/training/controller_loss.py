"""A behaviour-cloning term toward the heading controller for PPO, near the waypoint.

Why: a policy fitted to the heading controller (training/imitate.py) holds the waypoint in both
engines (PyBullet nominal 24 / 25, start seed 0); after PPO under the scenario draws the holds
are made of small corrective commands, tuned to C MuJoCo, and PyBullet moves the robot
differently under them: 19-23 / 25 over five such policies, each failure a drift over the
waypoint and a walk away from it once it lies behind (docs/training.md, "Standing still at the
waypoint"). The controller stops inside 2.5 cm whatever the bearing. This term keeps what the
imitation had where it matters, and leaves PPO free everywhere else. Measured (C MuJoCo
backend, 2-core CPU, 2026-12-22): at 10 within 5 cm, training seeds 1 and 2 each reached 24 / 25
nominal in PyBullet, at 1, 22 / 25 (docs/training.md, "Behaviour cloning toward the heading
controller inside the margin").

What: the policy loss gets ``coefficient * sum(mask * ||tanh(loc(s)) - c(s)||^2) / sum(mask)``
over the batch, where ``loc`` is the policy network's Gaussian mean (its deterministic action
before the tanh), ``c`` the heading controller's action on the same observation
(``evaluation.controllers.HeadingController.actions`` in ``jax.numpy``, the one controller the
evaluation runs) and ``mask`` 1 where the waypoint is within ``radius_cm`` of the base (read
from the observation, as the controller reads it). A batch with no sample inside adds 0.

``installed`` swaps the wrapped loss into Brax's PPO for the length of one ``ppo.train`` call
and puts the original back (training/loss_terms.py; it nests with the mirror loss).
"""

from __future__ import annotations

import contextlib
import functools
import math
from collections.abc import Iterator
from typing import Any

from scorpion_mjx import task
from scorpion_mjx.training.loss_terms import policy_observation, ppo_loss_wrapped

#: The metric the wrapped loss adds to Brax's training metrics (logged as training/<name>).
METRIC = "controller_loss"
#: The share of the batch's samples inside the radius (training/controller_inside_share).
INSIDE_METRIC = "controller_inside_share"


def check_options(coefficient: float, radius_cm: float) -> None:
    """Refuse weights and radii the loss cannot use (raises ValueError naming the option)."""
    if not (math.isfinite(coefficient) and coefficient >= 0):
        raise ValueError(f"controller_loss={coefficient!r} must be finite and >= 0")
    if not (radius_cm > 0):  # inf is allowed: everywhere
        raise ValueError(f"controller_loss_radius_cm={radius_cm!r} must be > 0 (inf = everywhere)")


def controller_penalty(
    policy_apply: Any,
    normalizer_params: Any,
    policy_params: Any,
    observation: Any,
    controller: Any,
    radius_cm: float,
    policy_obs_key: str | None = None,
) -> tuple[Any, Any]:
    """(penalty, share of samples inside ``radius_cm``) as the module describes."""
    import jax.numpy as jnp

    obs = policy_observation(observation, policy_obs_key, "controller loss")
    logits = policy_apply(normalizer_params, policy_params, observation)
    action_size = logits.shape[-1] // 2
    label = controller.actions(obs, jnp)
    if label.shape[-1] != action_size:
        raise ValueError(
            f"controller loss: the controller gives {label.shape[-1]} actions, "
            f"the policy {action_size}"
        )
    fwd, left = controller.target_in_heading_frame(obs, jnp)
    mask = (jnp.hypot(fwd, left) < radius_cm).astype(logits.dtype)
    diff = jnp.tanh(logits[..., :action_size]) - label
    per_sample = (diff * diff).sum(axis=-1)
    inside = mask.sum()
    penalty = (mask * per_sample).sum() / jnp.maximum(inside, 1.0)
    return penalty, inside / mask.size


def _wrapped_loss(original: Any, coefficient: float, controller: Any, radius_cm: float, key):
    @functools.wraps(original)
    def loss(params, normalizer_params, data, rng, ppo_network, **kwargs):
        total, metrics = original(params, normalizer_params, data, rng, ppo_network, **kwargs)
        penalty, share = controller_penalty(
            ppo_network.policy_network.apply,
            normalizer_params,
            params.policy,
            data.observation,
            controller,
            radius_cm,
            key,
        )
        total = total + coefficient * penalty
        return total, {**metrics, "total_loss": total, METRIC: penalty, INSIDE_METRIC: share}

    return loss


@contextlib.contextmanager
def installed(
    coefficient: float,
    cfg: task.TaskConfig,
    radius_cm: float = 5.0,
    policy_obs_key: str | None = None,
) -> Iterator[None]:
    """Within the block, Brax's PPO loss carries the controller term (nothing where
    coefficient is 0). The original loss is restored on the way out, also on an exception."""
    check_options(coefficient, radius_cm)
    if coefficient == 0:
        yield
        return
    from scorpion_mjx.evaluation.controllers import HeadingController

    controller = HeadingController(cfg)
    with ppo_loss_wrapped(
        lambda original: _wrapped_loss(original, coefficient, controller, radius_cm, policy_obs_key)
    ):
        yield
