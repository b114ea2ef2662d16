"""Start a training run from a policy file (``--init-policy policy.npz``): fine-tuning.

A ``policy.npz`` (``scorpion_mjx.policy``) holds the policy MLP, all of its last layer (the
Gaussian's mean and pre-softplus scale, so the exploration noise the policy had is kept), and
the observation normaliser's mean and std. It holds no value network, so the run starts the
value network fresh (Brax's ``restore_value_fn=False``): the first updates mostly fit the
critic while the clipped PPO objective keeps the policy close to where it started.

The normaliser continues from the file's statistics with the count set to
``metadata["normalizer_count"]`` where the file says, else the policy's training env steps
(``metadata["training_env_steps"]``), else ``DEFAULT_COUNT``: a fine-tune
moves the statistics as slowly as the original run would have, so the inputs the policy sees
do not jump when the new run's first batch arrives.

Everything that must agree is checked before training: observation and action sizes, hidden
sizes, activation, and the observation the policy was trained on (a heading-frame policy is
meaningless under the paper's observation).

One change of observation is bridged: a run whose observation is the policy's with entries
appended (``heading_frame`` -> ``heading_frame_cranks``) starts from the policy with zero weights
on the new entries (normalised at mean 0, std 1), so it begins as exactly the file's policy and
learns what the new entries are worth (:func:`widen_observation`).
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Callable
from typing import Any

import numpy as np

from scorpion_mjx.policy import Policy, PolicyFileError

#: Normaliser count when the policy's metadata does not say how long it trained.
DEFAULT_COUNT = 1_000_000


class InitPolicyError(ValueError):
    """A policy file that cannot start this run (it does not fit the run's config)."""


def check_fits(
    policy: Policy,
    *,
    observation_size: int,
    action_size: int,
    hidden_sizes: tuple[int, ...],
    activation: str,
    observation: str | None,
) -> None:
    """Raise :class:`InitPolicyError` naming every way ``policy`` does not fit the run."""
    problems = []
    if policy.observation_size != observation_size:
        problems.append(
            f"observation size {policy.observation_size}, the run's is {observation_size}"
        )
    if policy.action_size != action_size:
        problems.append(f"action size {policy.action_size}, the run's is {action_size}")
    if tuple(policy.hidden_sizes) != tuple(hidden_sizes):
        problems.append(
            f"hidden sizes {list(policy.hidden_sizes)}, the run's policy network is "
            f"{list(hidden_sizes)} (--policy-hidden-sizes)"
        )
    act = policy.metadata.get("activation", "tanh")
    if act != activation:
        problems.append(f"activation {act}, the run's is {activation} (--activation)")
    trained_on = (policy.task_config or {}).get("observation")
    if observation is not None and trained_on is not None and trained_on != observation:
        problems.append(
            f"trained on observation={trained_on!r}, the run's task has {observation!r} "
            f"(--task observation={trained_on})"
        )
    if problems:
        raise InitPolicyError("--init-policy does not fit this run: " + "; ".join(problems))


def widen_observation(policy: Policy, observation: str | None) -> Policy:
    """``policy`` taking the run's ``observation`` kind, where that kind is the policy's with
    entries appended (``task.observation_fields``); otherwise ``policy`` unchanged.

    The new inputs get zero rows in the first kernel and normaliser mean 0 / std 1, so the
    widened policy's actions equal the file's on every observation
    (tests/test_drive_observation.py)."""
    from scorpion_mjx import task

    trained = dict(policy.task_config or {})
    old = trained.get("observation")
    if observation is None or old is None or old == observation:
        return policy
    try:
        old_cfg = task.TaskConfig.from_dict(trained)
        new_cfg = dataclasses.replace(old_cfg, observation=observation)
    except (TypeError, ValueError):
        return policy
    old_names = [f.name for f in task.observation_fields(old_cfg)]
    new_names = [f.name for f in task.observation_fields(new_cfg)]
    if new_names[: len(old_names)] != old_names or len(new_names) == len(old_names):
        return policy
    if policy.observation_size != len(old_names):
        return policy  # check_fits names the mismatch
    extra = len(new_names) - len(old_names)
    k0 = np.asarray(policy.kernels[0])
    kernels = [np.concatenate([k0, np.zeros((extra, k0.shape[1]), k0.dtype)])]
    kernels += [np.asarray(k) for k in policy.kernels[1:]]
    mean = np.concatenate([np.asarray(policy.obs_mean), np.zeros(extra)])
    std = np.concatenate([np.asarray(policy.obs_std), np.ones(extra)])
    meta = {**policy.metadata, "task_config": new_cfg.to_dict()}
    meta["widened_from_observation"] = old
    if "observation_size" in meta:
        meta["observation_size"] = len(new_names)
    return Policy(kernels, list(policy.biases), mean, std, meta)


def restore_params_from_policy(
    path: str | os.PathLike, log: Callable[[str], None] | None = None, **fits: Any
) -> tuple[Any, Any, None]:
    """Brax's ``restore_params`` tuple (normaliser, policy, None) from a ``policy.npz``;
    ``fits``: the keyword arguments of :func:`check_fits`; ``log`` is told when the policy's
    observation is widened. Pass ``restore_value_fn=False`` to ``ppo.train`` with it."""
    import jax.numpy as jnp
    from brax.training import types as brax_types
    from brax.training.acme import running_statistics, specs

    try:
        policy = Policy.load(path)
    except PolicyFileError as exc:
        raise InitPolicyError(f"--init-policy {path}: {exc}") from exc
    widened = widen_observation(policy, fits.get("observation"))
    if widened is not policy and log is not None:
        log(
            f"its observation widened from {policy.task_config['observation']} to "
            f"{widened.task_config['observation']}: zero weights on the new entries, so the run "
            "starts from the file's actions"
        )
    policy = widened
    check_fits(policy, **fits)
    n_obs = policy.observation_size
    meta = policy.metadata
    count = int(meta.get("normalizer_count") or meta.get("training_env_steps") or DEFAULT_COUNT)
    count = max(1, min(count, 2**32 - 1))
    std = np.asarray(policy.obs_std, dtype=np.float64)
    mean = np.asarray(policy.obs_mean, dtype=np.float64)
    state = running_statistics.init_state(specs.Array((n_obs,), jnp.dtype("float32")))
    dtype = state.mean.dtype
    normalizer = state.replace(
        count=brax_types.UInt64(hi=0, lo=count),
        mean=jnp.asarray(mean, dtype),
        std=jnp.asarray(std, dtype),
        summed_variance=jnp.asarray(std * std * count, dtype),
    )
    layers = {
        f"hidden_{i}": {"kernel": jnp.asarray(k, jnp.float32), "bias": jnp.asarray(b, jnp.float32)}
        for i, (k, b) in enumerate(zip(policy.kernels, policy.biases, strict=True))
    }
    return normalizer, {"params": layers}, None


def with_critic_normaliser(
    normalizer: Any, critic_size: int, *, policy_key: str, critic_key: str
) -> Any:
    """``normalizer`` (a policy file's, from :func:`restore_params_from_policy`) for an
    asymmetric actor-critic run (``EnvConfig.privileged_critic``): Brax then keeps one set of
    running statistics per observation key. The policy's part keeps the file's statistics;
    the critic's starts at mean 0, std 1 with the same count (Brax keeps one count for the
    whole tree), so it moves toward the critic inputs' statistics as the policy's does."""
    import jax.numpy as jnp

    dtype = normalizer.mean.dtype
    count = float(normalizer.count.lo) + float(normalizer.count.hi) * 2.0**32
    zeros = jnp.zeros((critic_size,), dtype)
    ones = jnp.ones((critic_size,), dtype)
    return normalizer.replace(
        mean={policy_key: normalizer.mean, critic_key: zeros},
        std={policy_key: normalizer.std, critic_key: ones},
        summed_variance={policy_key: normalizer.summed_variance, critic_key: ones * count},
    )
