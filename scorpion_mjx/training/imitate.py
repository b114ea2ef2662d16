"""A policy file that imitates a controller (behaviour cloning), to start PPO from it.

Why: the hand-written heading controller (``evaluation.controllers.HeadingController``) reaches
>= 24 / 25 in 19 of the 20 scenario rows, the faults included (a weak motor, a lost foot, a dead
band), where every policy PPO has found on a CPU stops short under those faults
(docs/training.md). A network that acts like the controller, fine-tuned under the scenario draws
(``train.py --init-policy``), starts from that robustness instead of from a gait that leans on
one motor.

How: the controller drives C MuJoCo (``replay.ReplayEnv``) from random starts in a list of
scenarios; with probability ``perturb_p`` per step the executed action gets Gaussian noise, so the
data covers states off the controller's own path (recovering from a push, as DAgger's data
does), while the label is always the controller's clean action. An MLP of the policy's shape
(``tanh(mean)`` of Brax's ``tanh_normal`` head) is fitted to the labels by Adam; the head's
scale part is set to a constant exploration noise. The result is an ordinary ``policy.npz``.

    python -m scorpion_mjx.training.imitate --out runs/bc/policy.npz
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from scorpion_mjx import task

#: Scenarios the controller is recorded in by default: the nominal floor and the faults and
#: terrains under which PPO's policies stop short (every one of them a preset or parameterised
#: name of ``scorpion_mjx.scenarios``).
DEFAULT_SCENARIOS: tuple[str, ...] = (
    "nominal",
    "weak_motor_left",
    "weak_motor:side=right:factor=0.5",
    "lost_foot_left1",
    "lost_foot:legs=right_leg1",
    "deadband",
    "slope_up",
    "steps",
)
#: Hidden-layer activations ``fit`` can train (and ``scorpion_mjx.policy`` runs).
_ACTIVATIONS: tuple[str, ...] = ("tanh", "relu", "swish")
#: Labels are clipped to this before ``arctanh`` (the controller's actions reach +-1 exactly).
LABEL_CLIP = 0.98


@dataclasses.dataclass(frozen=True)
class ImitationConfig:
    """What to record and how to fit; defaults give ~48k samples and a 128-64 tanh policy."""

    observation: str = "heading_frame"
    scenarios: tuple[str, ...] = DEFAULT_SCENARIOS
    runs_per_scenario: int = 12
    steps: int = 500
    perturb_p: float = 0.3
    perturb_sigma: float = 0.5
    hidden_sizes: tuple[int, ...] = (128, 64)
    activation: str = "tanh"
    fit_steps: int = 3000
    batch_size: int = 2048
    learning_rate: float = 3e-3
    #: The exploration scale the file's Gaussian head starts with (std of the pre-tanh action).
    exploration_std: float = 0.2
    #: How many samples the file's observation statistics stand for in a fine-tune
    #: (``metadata["normalizer_count"]``, training/init_policy.py). The network was fitted to
    #: inputs normalised by the recorded data's statistics; PPO's running statistics, started at
    #: a small count, move to the draws' wider spread within the first update and so change the
    #: inputs under the unchanged network (measured 2026-12-18: 0 / 25 after 0.66M env steps with
    #: kernels moved by at most 0.04). A large count keeps them where the fit put them.
    normalizer_count: int = 100_000_000
    seed: int = 0

    def __post_init__(self) -> None:
        problems = []
        if self.observation not in task.OBSERVATION_KINDS:
            problems.append(f"observation={self.observation!r} not in {task.OBSERVATION_KINDS}")
        for name in ("runs_per_scenario", "steps", "fit_steps", "batch_size", "normalizer_count"):
            if getattr(self, name) <= 0:
                problems.append(f"{name}={getattr(self, name)} must be positive")
        if not self.scenarios:
            problems.append("scenarios must not be empty")
        if self.activation not in _ACTIVATIONS:
            problems.append(f"activation={self.activation!r} not in {_ACTIVATIONS}")
        if not 0.0 <= self.perturb_p <= 1.0:
            problems.append(f"perturb_p={self.perturb_p} must be in [0, 1]")
        if not (self.exploration_std > 0.001 and math.isfinite(self.exploration_std)):
            problems.append(f"exploration_std={self.exploration_std} must be > 0.001")
        if problems:
            raise ValueError("invalid ImitationConfig: " + "; ".join(problems))


def record(cfg: ImitationConfig, log: Any = None) -> tuple[np.ndarray, np.ndarray]:
    """(observations, the controller's actions) along perturbed controller rollouts."""
    from scorpion_mjx.evaluation.controllers import HeadingController
    from scorpion_mjx.replay import ReplayEnv

    task_cfg = task.TaskConfig(observation=cfg.observation)
    controller = HeadingController(task_cfg)
    rng = np.random.default_rng(cfg.seed)
    obs_rows, act_rows = [], []
    for name in cfg.scenarios:
        env = ReplayEnv(task_config=task_cfg, scenario=name)
        t0 = time.perf_counter()
        for _ in range(cfg.runs_per_scenario):
            xy, yaw = ReplayEnv.draw_start(rng, task_cfg)
            obs = env.reset(start_xy_cm=xy, yaw=yaw, target_cm=np.zeros(2))
            for _ in range(cfg.steps):
                label = np.asarray(controller(obs), np.float64)
                obs_rows.append(obs)
                act_rows.append(label)
                act = label
                if rng.uniform() < cfg.perturb_p:
                    act = np.clip(label + rng.normal(0.0, cfg.perturb_sigma, label.shape), -1, 1)
                obs, _, terminated, _ = env.step(act)
                if terminated:
                    break
        if log is not None:
            log(f"recorded {name}: {cfg.runs_per_scenario} runs in {time.perf_counter() - t0:.1f}s")
    return np.asarray(obs_rows, np.float64), np.asarray(act_rows, np.float64)


def fit(obs: np.ndarray, actions: np.ndarray, cfg: ImitationConfig) -> tuple[Any, float]:
    """A ``scorpion_mjx.policy.Policy`` whose ``tanh(mean)`` fits ``actions``; and its RMS
    error on the data."""
    import jax
    import jax.numpy as jnp
    import optax
    from brax.training.networks import ACTIVATION

    from scorpion_mjx.export.checkpoint import policy_from_params

    if obs.ndim != 2 or actions.ndim != 2 or len(obs) != len(actions) or not len(obs):
        raise ValueError(f"fit: obs {obs.shape} and actions {actions.shape} do not pair up")
    if not (np.isfinite(obs).all() and np.isfinite(actions).all()):
        raise ValueError("fit: the data holds non-finite values")
    n_act = actions.shape[1]
    mean = obs.mean(axis=0)
    std = np.maximum(obs.std(axis=0), 1e-3)
    x = jnp.asarray((obs - mean) / std, jnp.float32)
    y = jnp.asarray(np.clip(actions, -LABEL_CLIP, LABEL_CLIP), jnp.float32)
    sizes = [obs.shape[1], *cfg.hidden_sizes, n_act]
    key = jax.random.PRNGKey(cfg.seed)
    params = []
    for a, b in zip(sizes[:-1], sizes[1:], strict=True):
        key, sub = jax.random.split(key)
        params.append((jax.random.normal(sub, (a, b)) * math.sqrt(1.0 / a), jnp.zeros(b)))
    act_fn = ACTIVATION[cfg.activation]  # the mapping train.py's networks use

    def forward(p, h):
        for i, (w, b) in enumerate(p):
            h = h @ w + b
            if i < len(p) - 1:
                h = act_fn(h)
        return jnp.tanh(h)

    def loss(p, xb, yb):
        d = forward(p, xb) - yb
        return jnp.mean(d * d)

    opt = optax.adam(cfg.learning_rate)
    state = opt.init(params)

    @jax.jit
    def update(p, s, k):
        idx = jax.random.randint(k, (cfg.batch_size,), 0, x.shape[0])
        g = jax.grad(loss)(p, x[idx], y[idx])
        upd, s = opt.update(g, s, p)
        return optax.apply_updates(p, upd), s

    for _ in range(cfg.fit_steps):
        key, sub = jax.random.split(key)
        params, state = update(params, state, sub)
    rms = float(jnp.sqrt(loss(params, x, y)))
    # Brax's head: [loc (n_act), raw scale (n_act)], scale = softplus(raw) + 0.001.
    raw = math.log(math.expm1(cfg.exploration_std - 0.001))
    layers = {f"hidden_{i}": {"kernel": w, "bias": b} for i, (w, b) in enumerate(params)}
    last = layers[f"hidden_{len(params) - 1}"]
    last["kernel"] = np.concatenate([last["kernel"], np.zeros_like(last["kernel"])], axis=1)
    last["bias"] = np.concatenate([last["bias"], np.full(n_act, raw)])
    policy = policy_from_params(
        ({"mean": mean, "std": std}, {"params": layers}, None),
        activation=cfg.activation,
        normalize_observations=True,
        task_config=task.TaskConfig(observation=cfg.observation).to_dict(),
        env_steps=0,  # no reinforcement learning yet
        extra_metadata={
            # the normaliser count a fine-tune continues from (training/init_policy.py)
            "normalizer_count": int(cfg.normalizer_count),
            "imitated": {
                "controller": "heading",
                "samples": int(len(obs)),
                "rms_error": rms,
                "config": {
                    k: list(v) if isinstance(v, tuple) else v
                    for k, v in dataclasses.asdict(cfg).items()
                },
            },
        },
    )
    return policy, rms


def write_imitation(cfg: ImitationConfig, out: str | Path, log: Any = None) -> tuple[Any, float]:
    """Record, fit and save to ``out``: what ``main`` and ``train.py --init-policy imitate``
    (training/runner.py) both run. Returns the policy and its RMS action error."""
    t0 = time.perf_counter()
    obs, actions = record(cfg, log)
    if log is not None:
        log(f"{len(obs):,} samples in {time.perf_counter() - t0:.1f}s; fitting ...")
    policy, rms = fit(obs, actions, cfg)
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    policy.save(out)
    if log is not None:
        log(
            f"wrote {out}: RMS action error {rms:.3f} on the data ({time.perf_counter() - t0:.1f}s)"
        )
    return policy, rms


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(
        prog="python -m scorpion_mjx.training.imitate",
        description="Write a policy.npz that imitates the heading controller (a start for "
        "train.py --init-policy).",
    )
    p.add_argument("--out", required=True, help="policy file to write")
    p.add_argument("--observation", default=ImitationConfig.observation)
    p.add_argument(
        "--scenarios",
        default=",".join(DEFAULT_SCENARIOS),
        help="comma-separated scenario names to record the controller in",
    )
    p.add_argument("--runs-per-scenario", type=int, default=ImitationConfig.runs_per_scenario)
    p.add_argument("--steps", type=int, default=ImitationConfig.steps)
    p.add_argument("--fit-steps", type=int, default=ImitationConfig.fit_steps)
    p.add_argument("--exploration-std", type=float, default=ImitationConfig.exploration_std)
    p.add_argument("--seed", type=int, default=ImitationConfig.seed)
    a = p.parse_args(argv)
    try:
        cfg = ImitationConfig(
            observation=a.observation,
            scenarios=tuple(s for s in a.scenarios.split(",") if s),
            runs_per_scenario=a.runs_per_scenario,
            steps=a.steps,
            fit_steps=a.fit_steps,
            exploration_std=a.exploration_std,
            seed=a.seed,
        )
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2

    def log(msg: str) -> None:
        print(msg, flush=True)

    policy, rms = write_imitation(cfg, a.out, log)
    samples = policy.metadata["imitated"]["samples"]
    log(json.dumps({"samples": samples, "rms_error": rms}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
