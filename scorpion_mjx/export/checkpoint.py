"""Turn Brax PPO parameters or checkpoints into a NumPy ``policy.npz`` (see ``policy.py``).

``export_checkpoint(CHECKPOINT_OR_RUN_DIR, out)`` is what ``python train.py --export`` runs;
``policy_from_params`` is what training calls at the end. Needs JAX/Brax only to read orbax
checkpoints; the resulting file needs NumPy alone.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import numpy as np

from scorpion_mjx.policy import Policy, PolicyFileError


def library_versions() -> dict[str, str]:
    """Versions of the libraries a policy was trained with (``"unknown"`` where missing).

    scorpion_mjx's own comes from the package, so a source tree run without installing it
    (as on the GPU machine) records it too.
    """
    from importlib import metadata

    import scorpion_mjx

    out = {"scorpion_mjx": scorpion_mjx.__version__}
    for name in ("brax", "jax", "jaxlib", "mujoco", "mujoco-mjx", "numpy", "warp-lang"):
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = "unknown"
    return out


def _get(tree: Any, key: str) -> Any:
    if isinstance(tree, dict):
        return tree[key]
    return getattr(tree, key)


def _policy_part(normalizer: Any) -> Any:
    """The policy's statistics of a normaliser: an asymmetric actor-critic's keeps one set per
    observation key (``EnvConfig.privileged_critic``), of which the policy reads one."""
    mean = _get(normalizer, "mean")
    if not isinstance(mean, dict):
        return normalizer
    from scorpion_mjx.envs.config import POLICY_OBS_KEY

    if POLICY_OBS_KEY not in mean:
        raise PolicyFileError(
            f"normaliser has observation keys {sorted(mean)}, none of them {POLICY_OBS_KEY!r}"
        )
    return {k: _get(normalizer, k)[POLICY_OBS_KEY] for k in ("mean", "std")}


def policy_from_params(
    params: Any,
    *,
    activation: str,
    normalize_observations: bool,
    task_config: dict[str, Any] | None = None,
    env_steps: int | None = None,
    extra_metadata: dict[str, Any] | None = None,
) -> Policy:
    """Build a ``Policy`` from Brax's ``(normaliser, policy, value)`` parameter tuple.

    ``normalize_observations=False`` writes mean 0 / std 1: Brax keeps updating the running
    statistics even when the network does not use them, so they must not be exported then.
    """
    normalizer, policy_params = params[0], params[1]
    normalizer = _policy_part(normalizer)
    layers = policy_params["params"] if "params" in policy_params else policy_params
    names = sorted((k for k in layers if k.startswith("hidden_")), key=lambda k: int(k[7:]))
    if not names or names != [f"hidden_{i}" for i in range(len(names))]:
        raise PolicyFileError(f"unexpected policy parameter layout: {sorted(layers)}")
    kernels = [np.asarray(layers[n]["kernel"], dtype=np.float64) for n in names]
    biases = [np.asarray(layers[n]["bias"], dtype=np.float64) for n in names]
    obs_size = kernels[0].shape[0]
    if normalize_observations:
        mean = np.asarray(_get(normalizer, "mean"), dtype=np.float64).reshape(obs_size)
        std = np.asarray(_get(normalizer, "std"), dtype=np.float64).reshape(obs_size)
    else:
        mean, std = np.zeros(obs_size), np.ones(obs_size)
    meta: dict[str, Any] = {
        "activation": activation,
        "observation_size": int(obs_size),
        "action_size": int(kernels[-1].shape[1] // 2),
        "hidden_sizes": [int(k.shape[1]) for k in kernels[:-1]],
        "distribution": "tanh_normal",
        "normalize_observations": bool(normalize_observations),
        "versions": library_versions(),
    }
    if task_config is not None:
        meta["task_config"] = dict(task_config)
    if env_steps is not None:
        meta["training_env_steps"] = int(env_steps)
    meta.update(extra_metadata or {})
    return Policy(kernels=kernels, biases=biases, obs_mean=mean, obs_std=std, metadata=meta)


def _task_config_for(ckpt_path: Path, meta: dict[str, Any]) -> dict[str, Any] | None:
    if "task_config" in meta:
        return meta["task_config"]
    for cand in (ckpt_path.parent.parent / "config.json", ckpt_path.parent / "config.json"):
        if cand.is_file():
            try:
                return json.loads(cand.read_text()).get("task")
            except json.JSONDecodeError:
                return None
    return None


def policy_from_checkpoint(source: str | os.PathLike) -> Policy:
    """The ``Policy`` of a checkpoint dir, or of the newest good checkpoint of a run dir."""
    from scorpion_mjx.training.checkpoints import resolve_checkpoint

    ckpt = resolve_checkpoint(source)
    kwargs = ckpt.network_config.get("network_factory_kwargs", {})
    dist = kwargs.get("distribution_type", "tanh_normal")
    if dist != "tanh_normal":
        raise PolicyFileError(f"{ckpt.path}: distribution {dist!r}; only tanh_normal exports")
    return policy_from_params(
        ckpt.params,
        activation=str(kwargs.get("activation", "swish")),
        normalize_observations=bool(ckpt.network_config.get("normalize_observations", False)),
        task_config=_task_config_for(ckpt.path, ckpt.meta),
        env_steps=ckpt.step,
        extra_metadata={
            "source_checkpoint": str(ckpt.path),
            "seed": ckpt.meta.get("seed"),
            "trained_with": ckpt.meta.get("versions"),
            # checkpoints written before randomized training existed have neither key
            "randomized": bool((ckpt.meta.get("train") or {}).get("randomization")),
            "randomization": ckpt.meta.get("randomization"),
        },
    )


def export_checkpoint(source: str | os.PathLike, out: str | os.PathLike) -> Policy:
    """Write ``out`` (policy.npz) from a checkpoint dir or the newest good one of a run dir."""
    policy_from_checkpoint(source).save(out)
    return Policy.load(out)
