"""A Transition batch as Brax's PPO loss reads it, for tests of terms added to that loss
(training/mirror_loss.py, training/controller_loss.py); shared so both build it alike."""

from __future__ import annotations

from typing import Any


def ppo_batch(action_size: int, observation: Any, seed: int = 7) -> Any:
    """A well-formed random Transition batch [n, t] around ``observation`` (n, t, obs_size):
    tanh-normal actions with zero log-probabilities, random rewards, no truncation; the next
    observation is the observation."""
    import jax
    import jax.numpy as jnp
    from brax.training import types

    n, t = observation.shape[:2]
    keys = jax.random.split(jax.random.PRNGKey(seed), 2)
    raw = jax.random.normal(keys[0], (n, t, action_size))
    extras = {
        "state_extras": {"truncation": jnp.zeros((n, t))},
        "policy_extras": {
            "raw_action": raw,
            "log_prob": jnp.zeros((n, t)),
            "distribution_params": jnp.zeros((n, t, 2 * action_size)),
        },
    }
    return types.Transition(
        observation=observation,
        action=jnp.tanh(raw),
        reward=jax.random.normal(keys[1], (n, t)),
        discount=jnp.ones((n, t)),
        next_observation=observation,
        extras=extras,
    )
