"""What the extra terms of PPO's loss share (training/mirror_loss.py, controller_loss.py).

Brax 0.14's ``ppo.train`` builds its loss from ``brax.training.agents.ppo.losses
.compute_ppo_loss`` when it is called, so a term is added by swapping in a wrapped loss for the
length of one ``ppo.train`` call; the swaps nest.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Iterator
from typing import Any


@contextlib.contextmanager
def ppo_loss_wrapped(wrap: Callable[[Any], Any]) -> Iterator[None]:
    """Within the block Brax's PPO loss is ``wrap(original)``; the original is put back on the
    way out, also on an exception."""
    from brax.training.agents.ppo import losses as ppo_losses

    original = ppo_losses.compute_ppo_loss
    ppo_losses.compute_ppo_loss = wrap(original)
    try:
        yield
    finally:
        ppo_losses.compute_ppo_loss = original


def policy_observation(obs: Any, policy_obs_key: str | None, term: str) -> Any:
    """The policy's part of ``obs``: a dict observation (an asymmetric actor-critic) must hold
    ``policy_obs_key``; ``term`` names the loss term in the error."""
    if isinstance(obs, dict):
        if policy_obs_key is None or policy_obs_key not in obs:
            raise ValueError(f"{term}: dict observation without the policy key {policy_obs_key!r}")
        return obs[policy_obs_key]
    return obs
