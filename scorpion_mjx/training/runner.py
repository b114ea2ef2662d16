"""Run Brax PPO on the scorpion env: run directory, checkpoints, resume, export, evaluation.

``run_training(cfg)`` does one run:

1. ``brax_compat.apply()``; pick the devices (all local ones, Brax pmaps over them; a GPU is
   used whenever JAX sees one) and validate the batch layout against their count.
2. Create ``runs/<name>-<timestamp>/`` with ``config.json`` (the full config in effect, the
   task config, the device and library versions, the derived step layout).
3. ``brax.training.agents.ppo.train`` with the paper's 128-64 tanh networks; at every eval
   ``policy_params_fn`` writes a crash-safe checkpoint (``checkpoints.py``) and
   ``progress_fn`` prints a line, appends ``progress.csv`` and TensorBoard scalars.
4. At the end: ``learning_curve.png``, ``policy.npz`` (NumPy policy), and
   ``scorpion_mjx.evaluation.run_evaluation`` on it when that module exists.

Resume (``resume=RUN_DIR``) loads the newest good checkpoint (skipping damaged ones, saying
so), restores normaliser + policy + value parameters through ``ppo.train(restore_params=...)``
and trains the remaining env steps; steps, checkpoints, CSV rows and TensorBoard scalars carry
on from the checkpoint's step count. Brax's ``ppo.train`` cannot take an optimizer state, so
Adam's moment estimates restart (a brief warm-up, not a restart of learning).
"""

from __future__ import annotations

import dataclasses
import functools
import json
import math
import os
import platform
import sys
import time
import traceback
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path
from typing import Any

from scorpion_mjx.training.presets import IMITATE, TrainConfig

CONFIG_NAME = "config.json"
POLICY_NAME = "policy.npz"
#: Where ``--init-policy imitate`` keeps the imitation the run started from.
IMITATION_POLICY_NAME = "imitation_policy.npz"


@dataclass
class TrainResult:
    run_dir: Path
    env_steps: int
    policy_path: Path | None
    params: Any
    rows: list[dict[str, Any]]
    timings: dict[str, float]
    evaluation: Any = None


class StopTraining(Exception):  # noqa: N818 - a control-flow signal, not an error
    """Raise from an ``on_eval`` callback to stop a run after its latest checkpoint."""


class WallBudgetReached(StopTraining):
    """Raised at an eval when ``max_wall_s`` would be overrun; the run ends as if finished."""


class CriterionReached(WallBudgetReached):
    """Raised at an eval once a checkpoint met the paper's criterion (``stop_at_criterion``);
    the run ends as if finished, with that checkpoint as its policy."""


# ----------------------------------------------------------------------------------------
# environment
# ----------------------------------------------------------------------------------------
def make_task(cfg: TrainConfig):
    """The run's task config (``TrainConfig.task_config``)."""
    return cfg.task_config()


def make_training_env(cfg: TrainConfig, task: Any, *, nominal: bool = False) -> Any:
    """The env ``cfg`` trains on; ``nominal`` leaves its randomization out (the eval env)."""
    if cfg.env == "pointmass":
        from scorpion_mjx.training.pointmass import PointMassEnv

        return PointMassEnv(task)
    try:
        from scorpion_mjx.envs import EnvConfig, make_env
    except ImportError as exc:
        raise RuntimeError(
            "scorpion_mjx.envs is not available (the scorpion env); use --env pointmass to "
            f"exercise the training stack without it ({exc})"
        ) from exc
    env_cfg = EnvConfig.from_dict(resolved_env_config(cfg))
    if nominal:  # the task's own starts for Brax's evals
        env_cfg = dataclasses.replace(env_cfg, near_start_share=0.0)
    if env_cfg.mjx_impl == "warp" and "warp_worlds" not in (cfg.env_config or {}):
        # Warp's contact buffer is shared by the batch: size it for the larger of the
        # training and evaluation batches.
        env_cfg = dataclasses.replace(env_cfg, warp_worlds=max(cfg.num_envs, cfg.num_eval_envs))
    return make_env(
        backend=cfg.backend,
        task=task,
        config=env_cfg,
        model_path=cfg.model_path,
        randomization=None if nominal else cfg.randomization,
    )


def randomization_record(cfg: TrainConfig) -> dict[str, Any] | None:
    """The run's randomization in full (every item's scenario, ranges, share of episodes):
    config.json and the policy's metadata keep it, so a run can be repeated even if the named
    definition changes later."""
    if cfg.randomization is None:
        return None
    from scorpion_mjx.scenarios import get_randomization

    return get_randomization(cfg.randomization).describe()


def _training_wrap_fn(on_env_steps: Any = None):
    """Brax ``wrap_env_fn``: a ``final_distance_cm`` metric, and restarts from fresh random starts.

    The metric is the distance at an episode's last step (time limit or termination) and 0
    before it, so the evaluator's per-episode sum is the final distance. ``on_env_steps(n)``,
    if given, is called on the host after every batched step of ``n`` envs (one
    ``jax.debug.callback`` without operands: ``live_progress.LiveProgress.add``).
    """
    import jax
    import jax.numpy as jnp
    from brax.envs.base import Wrapper
    from brax.envs.wrappers import training as brax_training

    try:
        from scorpion_mjx.envs.scorpion_nav import ScorpionNav
    except ImportError:  # the training stack also runs on the pointmass env alone
        ScorpionNav = ()  # noqa: N806  (isinstance(x, ()) is always False)

    class FinalDistanceWrapper(Wrapper):
        def __init__(self, env: Any, episode_length: int):
            super().__init__(env)
            self._episode_length = episode_length

        def reset(self, rng):
            state = self.env.reset(rng)
            if "distance_cm" in state.metrics:
                state.metrics["final_distance_cm"] = jnp.zeros_like(state.metrics["distance_cm"])
            return state

        def step(self, state, action):
            steps_before = state.info.get("steps")
            nstate = self.env.step(state, action)
            if "distance_cm" in nstate.metrics and steps_before is not None:
                last = (steps_before + 1 >= self._episode_length) | (nstate.done > 0)
                nstate.metrics["final_distance_cm"] = jnp.where(
                    last, nstate.metrics["distance_cm"], 0.0
                )
            return nstate

    class ResamplingAutoResetWrapper(Wrapper):
        """Brax's AutoResetWrapper restarts a finished env from the start it was first given,
        so training would only ever see ``num_envs`` starts. This one restarts it from a new
        draw of the task's start distribution (the env's own ``reset``), keeping the paper's
        "uniform random position and yaw" for every episode.

        It also sets ``info["time_out"]`` (1 on a step that ends an episode by its time limit,
        else 0: EpisodeWrapper's ``truncation``), the key Brax PPO's ``bootstrap_on_timeout``
        reads."""

        def reset(self, rng):
            state = self.env.reset(rng)
            state.info["reset_rng"] = jax.vmap(lambda k: jax.random.fold_in(k, 0x5EED))(rng)
            state.info["time_out"] = jnp.zeros_like(state.done)
            return state

        def step(self, state, action):
            if "steps" in state.info:
                steps = state.info["steps"]
                state.info.update(steps=jnp.where(state.done, jnp.zeros_like(steps), steps))
            state = state.replace(done=jnp.zeros_like(state.done))
            state = self.env.step(state, action)
            split = jax.vmap(jax.random.split)(state.info["reset_rng"])
            base = self.env.unwrapped
            if isinstance(base, ScorpionNav):
                # Only pipeline_state, obs and target_cm of the fresh draw are used: the
                # scorpion env gives them without a forward pass (see ScorpionNav.reset).
                fresh = jax.vmap(lambda k: base.reset(k, forward=False))(split[:, 1])
            else:
                fresh = self.env.reset(split[:, 1])
            state.info["reset_rng"] = split[:, 0]

            def where_done(x, y):
                done = state.done
                if done.shape:
                    done = jnp.reshape(done, [x.shape[0]] + [1] * (len(x.shape) - 1))
                return jnp.where(done, x, y)

            physics = getattr(base, "physics", None)
            if physics is not None:
                # The physics' own per-env merge: MuJoCo Warp data keeps contact and
                # constraint buffers shared by the batch, which a leaf-by-leaf merge breaks.
                pipeline_state = jax.vmap(physics.where)(
                    state.done > 0, fresh.pipeline_state, state.pipeline_state
                )
            else:
                pipeline_state = jax.tree.map(
                    where_done, fresh.pipeline_state, state.pipeline_state
                )
            info = dict(state.info)
            info["time_out"] = jnp.asarray(info["truncation"], state.done.dtype)
            if "target_cm" in info:
                info["target_cm"] = where_done(fresh.info["target_cm"], info["target_cm"])
            if "scenario" in info:  # a scenario's per-env state restarts with the episode
                info["scenario"] = jax.tree.map(
                    where_done, fresh.info["scenario"], info["scenario"]
                )
            obs = jax.tree.map(where_done, fresh.obs, state.obs)  # a dict with a critic's part
            if on_env_steps is not None:
                jax.debug.callback(functools.partial(on_env_steps, int(state.done.shape[0])))
            return state.replace(pipeline_state=pipeline_state, obs=obs, info=info)

    def wrap(env, episode_length=1000, action_repeat=1, randomization_fn=None):
        env = FinalDistanceWrapper(env, episode_length)
        if randomization_fn is None:
            env = brax_training.VmapWrapper(env)
        else:
            env = brax_training.DomainRandomizationVmapWrapper(env, randomization_fn)
        env = brax_training.EpisodeWrapper(env, episode_length, action_repeat)
        return ResamplingAutoResetWrapper(env)

    return wrap


def lr_schedule_kwargs(desired_kl: float | None) -> dict[str, Any]:
    """Brax ``ppo.train`` arguments of the learning-rate schedule: none for the fixed rate,
    its adaptive-KL schedule aiming at ``desired_kl`` otherwise (``TrainConfig.desired_kl``)."""
    if desired_kl is None:
        return {}
    return {"learning_rate_schedule": "ADAPTIVE_KL", "desired_kl": float(desired_kl)}


def _fit_restored_normaliser(
    restore_params: Any, obs_size: Any, *, from_file: bool, source: Any
) -> Any:
    """``restore_params`` with a normaliser that fits the env's observation: a policy file's
    gains the critic's part under ``privileged_critic``; a checkpoint of the other kind (one
    trained with the critic's observation resumed without it, or the reverse) is refused."""
    if restore_params is None:
        return None
    normalizer = restore_params[0]
    mean = normalizer["mean"] if isinstance(normalizer, dict) else normalizer.mean
    wants_dict = isinstance(obs_size, dict)
    if wants_dict and from_file:
        from scorpion_mjx.envs.config import CRITIC_OBS_KEY, POLICY_OBS_KEY
        from scorpion_mjx.training.init_policy import with_critic_normaliser

        normalizer = with_critic_normaliser(
            normalizer,
            obs_size[CRITIC_OBS_KEY][0],
            policy_key=POLICY_OBS_KEY,
            critic_key=CRITIC_OBS_KEY,
        )
        return (normalizer, *restore_params[1:])
    if wants_dict != isinstance(mean, dict):
        with_critic = "with" if isinstance(mean, dict) else "without"
        now = "on" if wants_dict else "off"
        raise ValueError(
            f"--resume {source}: its checkpoint was trained {with_critic} the critic's own "
            f"observation, and privileged_critic is {now} now; resume it with the setting it "
            "was trained with (its config.json, env_config)"
        )
    return restore_params


# ----------------------------------------------------------------------------------------
# run directory
# ----------------------------------------------------------------------------------------
def new_run_dir(cfg: TrainConfig) -> Path:
    stamp = datetime.now().strftime("%Y%m%d-%H%M%S")
    name = cfg.name or cfg.preset
    path = Path(cfg.runs_root) / f"{name}-{stamp}"
    i = 1
    while path.exists():
        i += 1
        path = Path(cfg.runs_root) / f"{name}-{stamp}-{i}"
    return path


def load_run_config(run_dir: str | os.PathLike) -> tuple[TrainConfig, dict[str, Any]]:
    path = Path(run_dir) / CONFIG_NAME
    if not path.is_file():
        raise FileNotFoundError(f"{run_dir}: no {CONFIG_NAME}; is this a training run directory?")
    data = json.loads(path.read_text())
    return TrainConfig.from_dict(data["train"]), data


def device_info() -> dict[str, Any]:
    import jax

    devs = jax.local_devices()
    return {
        "platform": devs[0].platform,
        "local_device_count": len(devs),
        "devices": [str(getattr(d, "device_kind", d)) for d in devs],
        "host": platform.node(),
        "python": sys.version.split()[0],
    }


def mjx_impl_choice(cfg: TrainConfig) -> tuple[str, str]:
    """(MJX implementation, why) a scorpion run on the MJX backend steps (impl_choice.py)."""
    import jax

    from scorpion_mjx.training.impl_choice import choose_mjx_impl

    n_dev = jax.local_device_count()
    if cfg.max_devices:
        n_dev = min(n_dev, cfg.max_devices)
    return choose_mjx_impl(
        cfg.env_config,
        platform=jax.default_backend(),
        device_count=n_dev * jax.process_count(),
    )


def resolved_env_config(cfg: TrainConfig) -> dict[str, Any]:
    """``cfg.env_config`` with the MJX implementation filled in where the config leaves it."""
    env_config = dict(cfg.env_config or {})
    if cfg.env == "scorpion" and cfg.backend == "mjx" and "mjx_impl" not in env_config:
        env_config["mjx_impl"] = mjx_impl_choice(cfg)[0]
    return env_config


def describe_physics(cfg: TrainConfig) -> str:
    """The env and physics a run steps, as its log's devices line states them.

    On the MJX backend the implementation (JAX or MuJoCo Warp) is named too, with why it was
    chosen: it is what a log reader compares runs by, and the preset name hides it."""
    text = f"env={cfg.env} backend={cfg.backend}"
    if cfg.env == "scorpion" and cfg.backend == "mjx":
        impl, why = mjx_impl_choice(cfg)
        text += f" mjx_impl={impl} ({why})"
    return text


def steps_layout(cfg: TrainConfig) -> dict[str, int]:
    """Env steps per update and per eval interval as Brax will run them, and the total."""
    per_update = cfg.env_steps_per_update()
    intervals = cfg.num_evals - 1
    updates_per_eval = math.ceil(cfg.num_timesteps / (intervals * per_update))
    per_eval = updates_per_eval * per_update
    return {
        "env_steps_per_update": per_update,
        "updates_per_eval": updates_per_eval,
        "env_steps_per_eval": per_eval,
        "total_env_steps": intervals * per_eval,
    }


# ----------------------------------------------------------------------------------------
# evaluation hook
# ----------------------------------------------------------------------------------------
def maybe_run_evaluation(policy_path: Path, run_dir: Path, cfg: TrainConfig, log) -> Any:
    try:
        from scorpion_mjx.evaluation import run_evaluation
    except ImportError:
        log("(scorpion_mjx.evaluation not available: skipping the paper evaluation)")
        return None
    if cfg.env != "scorpion":
        log("(pointmass run: skipping the paper evaluation)")
        return None
    out_dir = run_dir / "evaluation"
    kwargs: dict[str, Any] = {"out_dir": out_dir}
    if cfg.model_path is not None:
        kwargs["model_path"] = cfg.model_path
    log(f"evaluating {policy_path} with scorpion_mjx.evaluation (the paper's protocol) ...")
    try:
        report = run_evaluation(str(policy_path), **kwargs)
    except Exception:  # the run's results are saved; report and carry on
        log("evaluation failed:\n" + traceback.format_exc())
        return None
    if isinstance(report, dict) and "runs" in report:
        log(
            f"evaluation: {report.get('converged')}/{report.get('runs')} converged, mean final "
            f"error {report.get('mean_final_error_cm', float('nan')):.1f} cm -> {out_dir}"
        )
    return report


# ----------------------------------------------------------------------------------------
# training
# ----------------------------------------------------------------------------------------
def run_training(
    cfg: TrainConfig,
    *,
    run_dir: str | os.PathLike | None = None,
    resume: str | os.PathLike | None = None,
    env: Any = None,
    on_eval: Any = None,
    stream: Any = None,
) -> TrainResult:
    """Train one run (or continue one with ``resume``); see the module docstring.

    ``env`` overrides the env built from ``cfg`` (tests pass their own). ``on_eval(step,
    row, metrics)`` is called after each eval's checkpoint and log line; raising
    ``StopTraining`` there ends the run cleanly (the checkpoint is on disk).
    """
    import jax
    from brax.training.agents.ppo import checkpoint as ppo_checkpoint
    from brax.training.agents.ppo import networks as ppo_networks
    from brax.training.agents.ppo import train as ppo
    from brax.training.networks import ACTIVATION

    from scorpion_mjx.export import library_versions, policy_from_params
    from scorpion_mjx.training import brax_compat, compile_cache, controller_loss, mirror_loss
    from scorpion_mjx.training.checkpoints import (
        CHECKPOINTS_SUBDIR,
        CheckpointError,
        resolve_checkpoint,
        save_checkpoint,
    )
    from scorpion_mjx.training.compile_log import FIRST_EPOCH_END, TRAINING_START, CompileLog
    from scorpion_mjx.training.criterion import CriterionSpec, CriterionWatcher, process_age_s
    from scorpion_mjx.training.live_progress import LiveProgress
    from scorpion_mjx.training.progress import CompileTimer, ProgressLogger, plot_learning_curve

    brax_compat.apply()
    stream = stream or sys.stdout

    def log(msg: str) -> None:
        print(msg, file=stream, flush=True)

    t_start = time.monotonic()
    cache_dir, cache_why = compile_cache.enable(cfg.compile_cache)
    n_dev = jax.local_device_count()
    if cfg.max_devices:
        n_dev = min(n_dev, cfg.max_devices)
    n_proc, proc_id = jax.process_count(), jax.process_index()
    # Brax splits num_envs and batch_size over every device of every process.
    cfg.validate(device_count=n_dev * n_proc)
    if proc_id != 0:
        # Brax evaluates, logs and checkpoints on process 0 only; the others train in step
        # with it, read a resumed run's checkpoint, and write nothing into the run directory.
        stream = open(os.devnull, "w")  # noqa: SIM115 - lives as long as the run
        cfg = cfg.replace(evaluate=False)
    task = make_task(cfg)

    # --- run directory, resume point -----------------------------------------------------
    offset, restore_params, layout = 0, None, steps_layout(cfg)
    if resume is not None:
        run_dir = Path(resume).resolve()
        try:
            _, saved = load_run_config(run_dir)
            per_eval = int(saved.get("layout", {}).get("env_steps_per_eval", 0))
        except FileNotFoundError:
            per_eval = 0
        try:
            ckpt = resolve_checkpoint(run_dir)
        except CheckpointError as exc:
            if "no checkpoints" not in str(exc):
                raise
            log(f"{run_dir}: no checkpoint yet; starting this run from scratch")
        else:
            offset, restore_params = ckpt.step, ckpt.params
            log(f"resuming {run_dir} from checkpoint {ckpt.path.name} ({offset:,} env steps)")
        per_update = layout["env_steps_per_update"]
        if per_eval and per_eval % per_update == 0:
            layout["env_steps_per_eval"] = per_eval
            layout["updates_per_eval"] = per_eval // per_update

    def start_from(path: str | os.PathLike) -> Any:
        """A fine-tune's start: policy and normaliser from the file, a fresh value network."""
        from scorpion_mjx.training.init_policy import restore_params_from_policy

        log(f"starting the policy from {path} (the value network starts fresh)")
        return restore_params_from_policy(
            path,
            log=log,
            observation_size=task.observation_size,
            action_size=task.action_size,
            hidden_sizes=tuple(cfg.policy_hidden_sizes),
            activation=cfg.activation,
            observation=task.observation,
        )

    restore_value_fn = True
    if restore_params is None and cfg.init_policy not in (None, IMITATE):
        # before the run directory exists: a file that does not fit the run leaves nothing
        restore_params, restore_value_fn = start_from(cfg.init_policy), False
    # absolute: Orbax refuses relative checkpoint paths
    run_dir = (Path(run_dir) if run_dir is not None else new_run_dir(cfg)).resolve()
    if proc_id != 0:
        import tempfile

        run_dir = Path(tempfile.mkdtemp(prefix=f"scorpion-mjx-process{proc_id}-"))
    if resume is None and (run_dir / CHECKPOINTS_SUBDIR).is_dir():
        raise FileExistsError(
            f"{run_dir} already holds a run's checkpoints: continue it with --resume {run_dir} "
            "or choose another --run-dir"
        )
    run_dir.mkdir(parents=True, exist_ok=True)
    if restore_params is None and cfg.init_policy == IMITATE:
        # the start is fitted here, to the heading controller, and kept in the run directory;
        # with imitate's own seed, so that the run's seed varies PPO alone
        from scorpion_mjx.training.imitate import ImitationConfig, write_imitation

        path = run_dir / IMITATION_POLICY_NAME
        log(f"imitating the heading controller (training/imitate.py) into {path}")
        write_imitation(ImitationConfig(observation=task.observation), path, log)
        restore_params, restore_value_fn = start_from(path), False

    per_eval = layout["env_steps_per_eval"]
    remaining = cfg.num_timesteps - offset
    intervals_left = max(math.ceil(remaining / per_eval), 0)
    total_target = offset + intervals_left * per_eval
    layout["total_env_steps"] = total_target

    record = {
        "train": cfg.to_dict(),
        "task": task.to_dict(),
        "layout": layout,
        "devices": {**device_info(), "used": n_dev, "processes": n_proc},
        "versions": library_versions(),
        "argv": sys.argv,
        "created": datetime.now().isoformat(timespec="seconds"),
        "resumed_from_step": offset or None,
        "compile_cache": str(cache_dir) if cache_dir else None,
    }
    if cfg.env == "scorpion" and cfg.backend == "mjx":
        impl, why = mjx_impl_choice(cfg)
        record["mjx_impl"] = {"impl": impl, "why": why}
    record["randomization"] = randomization_record(cfg)
    (run_dir / CONFIG_NAME).write_text(json.dumps(record, indent=2, default=str))
    dev = record["devices"]
    log(f"run dir: {run_dir}")
    log(
        "compilation cache: "
        + (f"{cache_dir} ({cache_why}; --compile-cache off to disable)" if cache_dir else cache_why)
    )
    log(
        f"devices: {n_dev} x {dev['platform']} ({', '.join(sorted(set(dev['devices'])))}); "
        + describe_physics(cfg)
    )
    log(
        f"layout: {cfg.num_envs} envs, unroll {cfg.unroll_length}, batch {cfg.batch_size} x "
        f"{cfg.num_minibatches} minibatches, {cfg.num_updates_per_batch} epochs -> "
        f"{layout['env_steps_per_update']:,} env steps/update, {per_eval:,} per eval; "
        f"target {total_target:,} env steps"
    )
    if record["randomization"] is not None:
        log(
            f"randomization: {cfg.randomization} ({record['randomization']['summary']}), drawn "
            "per training episode; Brax's evals nominal"
        )

    # --- env and networks ------------------------------------------------------------------
    eval_env = None
    if env is None:
        env = make_training_env(cfg, task)
        near_starts = (cfg.env_config or {}).get("near_start_share", 0.0)
        if (cfg.randomization is not None or near_starts) and cfg.run_evals:
            # Brax's evals measure the nominal task (the paper's, from its starts); the
            # scenarios' own table is evaluate.py --scenarios. (Brax would randomize them too
            # under randomization_fn.)
            eval_env = make_training_env(cfg, task, nominal=True)
    if os.environ.get("SCORPION_MJX_XLA_NOTE") and jax.default_backend() == "gpu":
        log(os.environ["SCORPION_MJX_XLA_NOTE"])
    from scorpion_mjx.envs import warp_warmup

    warmup = warp_warmup.start(getattr(getattr(env, "unwrapped", env), "physics", None), log)
    if warmup is not None:
        log("MuJoCo Warp: building its CUDA modules in a background thread while JAX compiles")
    obs_size = env.observation_size
    obs_keys = {}
    if isinstance(obs_size, dict):
        # an asymmetric actor-critic (EnvConfig.privileged_critic): the value network reads
        # the critic's part, the policy (and so the exported policy.npz) the task's
        from scorpion_mjx.envs.config import CRITIC_OBS_KEY, POLICY_OBS_KEY

        obs_keys = {"policy_obs_key": POLICY_OBS_KEY, "value_obs_key": CRITIC_OBS_KEY}
        log(
            f"critic observation: {obs_size[CRITIC_OBS_KEY][0]} entries (privileged_critic: "
            "the clean observation, base velocities, episode time"
            + (", the episode's draw" if cfg.randomization is not None else "")
            + f"); the policy's: {obs_size[POLICY_OBS_KEY][0]}"
        )
    if cfg.mirror_loss:
        log(
            f"mirror loss: {cfg.mirror_loss:g} x mean squared difference of the policy's output "
            "on a state and its left-right mirror (training/mirror_loss.py)"
        )
    if cfg.controller_loss:
        r = cfg.controller_loss_radius_cm
        where = "everywhere" if math.isinf(r) else f"where the waypoint is within {r:g} cm"
        log(
            f"controller loss: {cfg.controller_loss:g} x mean squared difference between the "
            f"policy's deterministic action and the heading controller's, {where} "
            "(training/controller_loss.py)"
        )
    restore_params = _fit_restored_normaliser(
        restore_params, obs_size, from_file=not restore_value_fn, source=resume
    )
    policy_obs_size = obs_size[POLICY_OBS_KEY][0] if obs_keys else obs_size
    if policy_obs_size != task.observation_size:
        raise ValueError(
            f"env observation size {policy_obs_size} != task's {task.observation_size}"
        )
    network_factory = functools.partial(
        ppo_networks.make_ppo_networks,
        policy_hidden_layer_sizes=tuple(cfg.policy_hidden_sizes),
        value_hidden_layer_sizes=tuple(cfg.value_hidden_sizes),
        activation=ACTIVATION[cfg.activation],
        **obs_keys,
    )
    network_config = ppo_checkpoint.network_config(
        observation_size=obs_size,
        action_size=env.action_size,
        normalize_observations=cfg.normalize_observations,
        network_factory=network_factory,
    )
    ckpt_meta = {
        "task_config": task.to_dict(),
        "seed": cfg.seed,
        "versions": record["versions"],
        "train": cfg.to_dict(),
        "env_steps_per_eval": per_eval,
        "randomization": record["randomization"],
    }
    ckpt_root = run_dir / CHECKPOINTS_SUBDIR

    def to_policy(params: Any, step: int) -> Any:
        """The run's NumPy policy of ``params`` (the final export and the criterion check)."""
        return policy_from_params(
            params,
            activation=cfg.activation,
            normalize_observations=cfg.normalize_observations,
            task_config=task.to_dict(),
            env_steps=step,
            extra_metadata={
                "seed": cfg.seed,
                "run_dir": str(run_dir),
                "preset": cfg.preset,
                "env": cfg.env,
                "backend": cfg.backend,
                "randomized": cfg.randomization is not None,
                "randomization": randomization_record(cfg),
            },
        )

    watcher = None
    if cfg.criterion_check and proc_id == 0:
        watcher = CriterionWatcher(
            run_dir, task, to_policy, model_path=cfg.model_path, workers=cfg.criterion_workers,
            spec=CriterionSpec(confirm_seeds=tuple(cfg.criterion_confirm_seeds)), log=log,
        )  # fmt: skip
        log(
            f"criterion check: each checkpoint, {watcher.spec.runs} random starts x "
            f"{watcher.spec.steps} steps on seed {watcher.seed}"
            + "".join(f", then seed {s}" for s in watcher.spec.confirm_seeds)
            + f" in C MuJoCo, {watcher.workers} worker processes"
            + ("; the run stops at the first that meets it" if cfg.stop_at_criterion else "")
        )
    timing_marks: dict[str, float] = {}

    timer = CompileTimer()
    logger = ProgressLogger(
        run_dir,
        total_steps=total_target,
        step_offset=offset,
        num_evals=intervals_left + 1,
        compile_timer=timer,
        stream=stream,
    )
    last_saved = {"step": offset}
    live = None
    if cfg.progress_every_s and proc_id == 0 and jax.default_backend() == "cpu":
        # Lines between evals (see live_progress): CPU only, where the callback is cheap.
        live = LiveProgress(
            total_target,
            every_s=cfg.progress_every_s,
            emit=log,
            eval_estimate_s=lambda k: k * logger.eval_s / max(logger.calls, 1),
        )

    compile_log = CompileLog()

    def policy_params_fn(step, make_policy, params):
        del make_policy
        if step <= 0:
            compile_log.mark(TRAINING_START)
            logger.mark_training_start()
            if live is not None:
                # The first interval starts here: Brax calls progress_fn(0) only after an
                # initial eval, which it skips with run_evals=False.
                live.start_interval(offset, min(offset + per_eval, total_target))
            return
        compile_log.mark(FIRST_EPOCH_END)
        if live is not None:
            live.end_interval()
        logger.mark_epoch_end()
        gstep = offset + int(step)
        timing_marks.setdefault("first_epoch_end_process_s", process_age_s())
        save_checkpoint(
            ckpt_root, gstep, params, network_config, {**ckpt_meta, "process_s": process_age_s()}
        )
        last_saved["step"] = gstep
        if watcher is not None:
            watcher.offer(gstep, params)

    def progress_fn(step, metrics):
        row = logger(step, dict(metrics))
        if on_eval is not None:
            on_eval(offset + int(step), row, metrics)
        if watcher is not None and watcher.hit is not None and cfg.stop_at_criterion:
            hit = watcher.hit
            raise CriterionReached(
                f"checkpoint {hit['step']:,} met the criterion ({hit['converged']}/"
                f"{hit['runs']} on seed {watcher.seed}), written {hit['process_s']:.1f}s after "
                "the process started"
            )
        if cfg.max_wall_s is not None and int(step) > 0:
            next_s = logger.estimate_s(per_eval, 1)  # one more interval and its eval
            used = time.monotonic() - t_start
            if used + next_s > cfg.max_wall_s:
                raise WallBudgetReached(
                    f"wall budget: {used:.0f}s used, another interval takes ~{next_s:.0f}s, "
                    f"budget {cfg.max_wall_s:.0f}s"
                )
        if live is not None:
            gstep = offset + int(step)
            live.start_interval(gstep, min(gstep + per_eval, total_target))

    result_params, stopped = None, False
    final_policy_step = None
    if intervals_left == 0:
        log(f"nothing to train: {offset:,} env steps done, target {cfg.num_timesteps:,}")
        result_params = restore_params
    else:
        train_kwargs = dict(
            environment=env,
            num_timesteps=intervals_left * per_eval,
            num_evals=intervals_left + 1,
            episode_length=task.episode_steps,
            num_envs=cfg.num_envs,
            unroll_length=cfg.unroll_length,
            batch_size=cfg.batch_size,
            num_minibatches=cfg.num_minibatches,
            num_updates_per_batch=cfg.num_updates_per_batch,
            learning_rate=cfg.learning_rate,
            **lr_schedule_kwargs(cfg.desired_kl),
            entropy_cost=cfg.entropy_cost,
            discounting=cfg.discounting,
            gae_lambda=cfg.gae_lambda,
            clipping_epsilon=cfg.clipping_epsilon,
            reward_scaling=cfg.reward_scaling,
            normalize_observations=cfg.normalize_observations,
            max_grad_norm=cfg.max_grad_norm,
            bootstrap_on_timeout=cfg.bootstrap_on_timeout,
            network_factory=network_factory,
            # A resumed segment must not replay the first segment's random streams.
            seed=(cfg.seed + offset) % (2**31 - 1),
            num_eval_envs=cfg.num_eval_envs,
            deterministic_eval=cfg.deterministic_eval,
            max_devices_per_host=cfg.max_devices,
            wrap_env_fn=_training_wrap_fn(live.add if live is not None else None),
            progress_fn=progress_fn,
            policy_params_fn=policy_params_fn,
            restore_params=restore_params,
            restore_value_fn=restore_value_fn,
            run_evals=cfg.run_evals,
            eval_env=eval_env,
        )
        try:
            mirror = mirror_loss.installed(cfg.mirror_loss, task, obs_keys.get("policy_obs_key"))
            to_controller = controller_loss.installed(
                cfg.controller_loss,
                task,
                cfg.controller_loss_radius_cm,
                obs_keys.get("policy_obs_key"),
            )
            with timer, compile_log, mirror, to_controller:
                _, result_params, _ = ppo.train(**train_kwargs)
        except CriterionReached as exc:
            log(f"ending at {last_saved['step']:,} env steps: {exc}")
            result_params = resolve_checkpoint(ckpt_root / f"{watcher.hit['step']:012d}").params
            final_policy_step = watcher.hit["step"]
        except WallBudgetReached as exc:
            # A planned end: finish like a completed run (export, evaluation).
            log(f"ending at {last_saved['step']:,} env steps: {exc}")
            result_params = resolve_checkpoint(run_dir).params
        except StopTraining as exc:
            stopped = True
            log(
                f"stopped after the eval at {last_saved['step']:,} env steps ({exc}); "
                f"continue with --resume {run_dir}"
            )
        finally:
            logger.close()
            log(compile_log.describe())
            compile_log.write(run_dir / "compile_log.json")

    if warmup is not None:
        log(warmup.describe())
    if watcher is not None:
        if watcher.hit is None and not stopped:
            # the last checkpoint's check may still be running: give it a minute
            watcher.wait_idle(timeout=60)
        watcher.close()
    wall = time.monotonic() - t_start
    timings = {
        "wall_s": wall,
        "process_s": process_age_s(),
        "compile_s": timer.total_s,
        # setup before training: to the step-0 eval's end, or (Brax evals off) to the loop's start
        "first_eval_s": logger.first_call_s or 0.0,
        "train_s": logger.train_s,
        "eval_s": logger.eval_s,
        "env_steps_per_s": (logger.trained_steps / logger.train_s) if logger.train_s else 0.0,
    }
    if warmup is not None:
        timings["warp_warmup"] = warmup.summary()
    final_step = last_saved["step"]
    log(
        f"done: {final_step:,} env steps in {wall:.1f}s wall — compile {timer.total_s:.1f}s, "
        f"training {logger.train_s:.1f}s ({timings['env_steps_per_s']:,.0f} env steps/s), "
        f"evals {logger.eval_s:.1f}s"
    )
    png = plot_learning_curve(run_dir)
    if png:
        log(f"learning curve: {png}")

    policy_path = None
    evaluation = None
    if result_params is None and stopped:
        try:
            result_params = resolve_checkpoint(run_dir).params
        except CheckpointError:
            result_params = None
    if watcher is not None:
        hit = watcher.hit
        timings["time_to_criterion_s"] = hit["process_s"] if hit else None
        timings["env_steps_to_criterion"] = hit["step"] if hit else None
        if hit:
            log(
                f"criterion met by the checkpoint at {hit['step']:,} env steps, "
                f"{hit['process_s']:.1f}s after the process started"
            )
        else:
            log("criterion not met by any checkpoint checked")
    if result_params is not None:
        policy = to_policy(result_params, final_policy_step or final_step)
        policy_path = run_dir / POLICY_NAME
        policy.save(policy_path)
        log(f"policy: {policy_path}")
        if cfg.evaluate and not stopped:
            evaluation = maybe_run_evaluation(policy_path, run_dir, cfg, log)
    (run_dir / "timings.json").write_text(
        json.dumps({**timings, "env_steps": final_step}, indent=2)
    )
    return TrainResult(
        run_dir=run_dir,
        env_steps=final_step,
        policy_path=policy_path,
        params=result_params,
        rows=logger.rows,
        timings=timings,
        evaluation=evaluation,
    )
