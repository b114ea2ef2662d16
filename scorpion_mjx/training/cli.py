"""Command line of ``train.py``: every ``TrainConfig`` field is an option.

Examples::

    python train.py --preset smoke                       # CI-sized run, C MuJoCo backend
    python train.py --preset cpu --seed 3                # ~1 h on 2 CPU cores
    python train.py --preset paper                       # full run on a GPU (MJX backend)
    python train.py --preset fast                        # paper + heading-frame observation
    python train.py --preset robust                      # fast + scenarios drawn per episode
    python train.py --preset smoke --num-timesteps 200000 --num-envs 32 --run-dir runs/try1
    python train.py --resume runs/smoke-20250101-120000  # continue from its latest checkpoint
    python train.py --export runs/smoke-20250101-120000 --out policy.npz
    python train.py --export runs/smoke-20250101-120000 --format onnx --out policy.onnx
    python train.py --preset paper --print-config        # show the config in effect, exit
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import sys
import types
import typing
from typing import Any

from scorpion_mjx.training.presets import PRESETS, TrainConfig, get_preset

HELP = {
    "backend": "physics backend: mjx (pure JAX, for GPUs) or mujoco (C MuJoCo via one "
    "callback per batch, for CPUs)",
    "env": "scorpion (scorpion_mjx.envs) or pointmass (tiny pure-JAX test env)",
    "model_path": "MJCF scene to load (default: the committed models/mjcf/scene.xml)",
    "task": "override a scorpion_mjx.task.TaskConfig field, KEY=VALUE (JSON value), repeatable, "
    "e.g. --task observation=sincos_yaw --task episode_steps=500",
    "env_config": "override a scorpion_mjx.envs.EnvConfig field, KEY=VALUE (JSON value), "
    "repeatable",
    "num_timesteps": "total env steps to train (rounded up to whole eval intervals)",
    "num_envs": "parallel environments (must divide by the device count)",
    "unroll_length": "env steps per PPO sequence",
    "batch_size": "sequences per SGD minibatch (batch_size*num_minibatches must be a multiple "
    "of num_envs)",
    "num_minibatches": "SGD minibatches per epoch",
    "num_updates_per_batch": "PPO epochs over each collected batch",
    "num_evals": "evals (and checkpoints) including the one before training",
    "num_eval_envs": "episodes per eval",
    "learning_rate": "Adam learning rate (paper: 1e-3)",
    "desired_kl": "adapt the learning rate to keep the policy KL per update near this value "
    "(Brax's ADAPTIVE_KL schedule; 'none' = the fixed rate, the paper's)",
    "entropy_cost": "entropy coefficient (paper: 5e-4)",
    "discounting": "discount factor (paper: 0.99)",
    "gae_lambda": "GAE lambda",
    "clipping_epsilon": "PPO ratio clipping",
    "reward_scaling": "reward multiplier inside PPO's loss",
    "normalize_observations": "running mean/std observation normaliser (exported with the policy)",
    "max_grad_norm": "global gradient-norm clip ('none' to disable)",
    "bootstrap_on_timeout": "bootstrap the value at time-limit ends",
    "deterministic_eval": "evaluate the deterministic policy (tanh of the mean)",
    "run_evals": "run Brax's MJX evals at each eval interval (off: checkpoints and training "
    "metrics only)",
    "randomization": "scenarios drawn afresh every training episode: default, sensing, robust, "
    "robust_climbable, robust_faults or robust_terrain (scorpion_mjx.scenarios.RANDOMIZATIONS; "
    "'none' = nominal)",
    "criterion_check": "check each checkpoint with the paper's protocol (25 starts, C MuJoCo, "
    "the sweep's selection seed) on the host CPU while training goes on",
    "stop_at_criterion": "end the run at the first checkpoint that meets the criterion",
    "criterion_workers": "worker processes of the criterion check ('none' = half the cores, "
    "at most 8)",
    "criterion_confirm_seeds": "further start seeds a checkpoint must pass too before it counts "
    "as meeting the criterion, comma-separated (never the report seeds 2, 3; '' = none)",
    "compile_cache": "JAX persistent compilation cache: auto (~/.cache/scorpion_mjx/jax), off, "
    "or a directory",
    "policy_hidden_sizes": "policy MLP hidden sizes, comma-separated (paper: 128,64)",
    "value_hidden_sizes": "value MLP hidden sizes, comma-separated (paper: 128,64)",
    "activation": "hidden-layer activation (paper: tanh)",
    "init_policy": "start from this policy.npz (policy and observation normaliser; the value "
    "network starts fresh): fine-tune e.g. the shipped policy ('none' = a fresh policy; "
    "'imitate' = first fit one to the heading controller, ~90 s on 2 CPU cores)",
    "mirror_loss": "weight of the left-right mirror loss on the policy (0 = the paper's PPO; "
    "e.g. 1: the policy learns to answer a mirrored state with the mirrored action)",
    "controller_loss": "weight of a behaviour-cloning term toward the heading controller near "
    "the waypoint (0 = the paper's PPO; training/controller_loss.py)",
    "controller_loss_radius_cm": "the controller term applies where the waypoint is within this "
    "many cm (default 5; inf = everywhere)",
    "seed": "random seed",
    "max_devices": "use at most this many local devices ('none' = all)",
    "runs_root": "parent directory of run directories",
    "name": "run name (default: the preset's); the run dir is RUNS_ROOT/NAME-TIMESTAMP",
    "max_wall_s": "wall-clock budget in seconds, compile included: end at the last eval that "
    "fits it, then export and evaluate as usual ('none' = no limit)",
    "progress_every_s": "seconds between progress lines inside an eval interval (env steps/s, "
    "ETA), when JAX runs on the CPU ('none' = lines at evals only)",
    "evaluate": "run scorpion_mjx.evaluation on the exported policy at the end (if present)",
}
_SKIP = {"preset"}


def _flag(name: str) -> str:
    return "--" + name.replace("_", "-")


def _base_type(tp: Any) -> tuple[Any, bool]:
    """(underlying type, optional?) of a field annotation."""
    origin = typing.get_origin(tp)
    if origin in (typing.Union, types.UnionType):
        args = [a for a in typing.get_args(tp) if a is not type(None)]
        return args[0], True
    return tp, False


def _parse_kv(text: str) -> tuple[str, Any]:
    if "=" not in text:
        raise argparse.ArgumentTypeError(f"expected KEY=VALUE, got {text!r}")
    key, val = text.split("=", 1)
    try:
        return key.strip(), json.loads(val)
    except json.JSONDecodeError:
        return key.strip(), val


def _optional(conv):
    def parse(text: str):
        return None if text.lower() in ("none", "null") else conv(text)

    parse.__name__ = getattr(conv, "__name__", "value")
    return parse


def _int_tuple(text: str) -> tuple[int, ...]:
    try:
        return tuple(int(x) for x in text.split(",") if x.strip())
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected comma-separated ints, got {text!r}") from None


def _preset_values(name: str) -> str:
    vals = []
    for p, cfg in PRESETS.items():
        v = getattr(cfg, name)
        if isinstance(v, tuple):
            v = ",".join(map(str, v))
        vals.append(f"{p}: {v}")
    uniq = {v.split(": ", 1)[1] for v in vals}
    return f"default {uniq.pop()}" if len(uniq) == 1 else "; ".join(vals)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="train.py",
        description="Train the scorpion waypoint policy with Brax PPO (MJX or C MuJoCo "
        "physics). Start from a preset and override any value.",
        epilog=__doc__.split("Examples::", 1)[1] if __doc__ else None,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    mode = parser.add_argument_group("what to do")
    mode.add_argument(
        "--preset",
        choices=sorted(PRESETS),
        default=None,
        help="starting configuration (default: fast when JAX sees a GPU/TPU, else cpu; see "
        "scorpion_mjx/training/presets.py for why each value)",
    )
    mode.add_argument(
        "--run-dir",
        default=None,
        help="run directory to create/use (default: RUNS_ROOT/NAME-TIMESTAMP)",
    )
    mode.add_argument(
        "--resume",
        metavar="RUN_DIR",
        default=None,
        help="continue RUN_DIR from its newest good checkpoint, with its saved "
        "config (options given here override it, e.g. a larger --num-timesteps)",
    )
    mode.add_argument(
        "--export",
        metavar="CHECKPOINT_OR_RUN_DIR",
        default=None,
        help="write the policy of a checkpoint (or a run's newest good one) and exit: a NumPy "
        "policy.npz, or with --format an ONNX model or a C99 header (docs/export.md)",
    )
    mode.add_argument(
        "--format",
        choices=["npz", "onnx", "c"],
        default=None,
        help="file format for --export: npz (NumPy Policy), onnx (needs the onnx package) or c "
        "(C99 header) [npz]",
    )
    mode.add_argument(
        "--out",
        default=None,
        help="output path for --export (default: policy.npz, .onnx or .h in the run directory, "
        "or in the current one)",
    )
    mode.add_argument(
        "--print-config", action="store_true", help="print the config in effect as JSON and exit"
    )
    multi = parser.add_argument_group(
        "multi-host (jax.distributed; run the same command on every host, each with its own "
        "--process-id; Brax PPO spans all their devices, process 0 logs and checkpoints)"
    )
    multi.add_argument(
        "--coordinator-address", metavar="HOST:PORT", default=None,
        help="address of process 0, reachable from every host",
    )  # fmt: skip
    multi.add_argument("--num-processes", type=int, default=None, help="processes in all")
    multi.add_argument("--process-id", type=int, default=None, help="this process, 0..N-1")
    multi.add_argument(
        "--distributed", action="store_true",
        help="let JAX detect the cluster (SLURM, Open MPI, Cloud TPU) instead",
    )  # fmt: skip

    grp = parser.add_argument_group("training options (preset values in brackets)")
    hints = typing.get_type_hints(TrainConfig)
    for f in dataclasses.fields(TrainConfig):
        if f.name in _SKIP:
            continue
        tp, optional = _base_type(hints[f.name])
        help_text = f"{HELP.get(f.name, f.name)} [{_preset_values(f.name)}]"
        kw: dict[str, Any] = {"dest": f.name, "default": argparse.SUPPRESS, "help": help_text}
        if tp is bool:
            grp.add_argument(_flag(f.name), action=argparse.BooleanOptionalAction, **kw)
            continue
        if typing.get_origin(tp) is dict or tp is dict:
            grp.add_argument(
                _flag(f.name), type=_parse_kv, action="append", metavar="KEY=VALUE", **kw
            )
            continue
        if typing.get_origin(tp) is tuple:
            conv = _int_tuple
            kw["metavar"] = "N,N"
        elif tp in (int, float, str):
            conv = tp
        else:  # pragma: no cover
            raise TypeError(f"no CLI parser for {f.name}: {tp}")
        if f.name == "backend":
            kw["choices"] = ["mjx", "mujoco"]
        if f.name == "env":
            kw["choices"] = ["scorpion", "pointmass"]
        if f.name == "activation":
            kw["choices"] = ["tanh", "relu", "swish", "silu", "elu"]
        grp.add_argument(_flag(f.name), type=_optional(conv) if optional else conv, **kw)
    return parser


def config_from_args(args: argparse.Namespace) -> TrainConfig:
    """Preset (or the resumed run's saved config) with the options given on the line."""
    overrides = {
        f.name: getattr(args, f.name)
        for f in dataclasses.fields(TrainConfig)
        if f.name not in _SKIP and hasattr(args, f.name)
    }
    if args.resume:
        from scorpion_mjx.training.runner import load_run_config

        base, _ = load_run_config(args.resume)
        if args.preset:
            print(
                f"note: --preset {args.preset} ignored with --resume (the run's saved config "
                "is used)",
                file=sys.stderr,
            )
    else:
        base = get_preset(args.preset or default_preset())
    for key in ("task", "env_config"):
        if key in overrides:
            overrides[key] = {**getattr(base, key), **dict(overrides[key])}
    return base.replace(**overrides)


def default_preset() -> str:
    """``fast`` (MJX) where JAX has an accelerator, else ``cpu`` (C MuJoCo).

    ``fast`` is the preset measured to reach the paper's criterion on one GPU in minutes (all
    three training seeds); ``paper`` (the paper's observation) stays a ``--preset`` away. MJX
    on a CPU is 30-100x slower than C MuJoCo, so the CPU preset is the one that trains there.
    """
    import jax

    choice = "fast" if jax.default_backend() != "cpu" else "cpu"
    print(
        f"preset: {choice} (JAX backend {jax.default_backend()}; --preset to choose)",
        file=sys.stderr,
    )
    return choice


def _export(src: str, out: str | None, fmt: str) -> int:
    """``--export``: the checkpoint's policy as ``fmt`` (npz, onnx or c)."""
    from scorpion_mjx.export import ExportError, export_policy, policy_from_checkpoint
    from scorpion_mjx.export.formats import SUFFIXES, check_out_path
    from scorpion_mjx.policy import Policy, PolicyFileError
    from scorpion_mjx.training.checkpoints import CheckpointError

    if out is None:
        name = "policy" + SUFFIXES[fmt]
        out = os.path.join(src, name) if os.path.isfile(os.path.join(src, "config.json")) else name
    try:
        check_out_path(out)  # before the checkpoint is read: fail fast
        policy = policy_from_checkpoint(src)
        export_policy(policy, out, fmt)
        if fmt == "npz":
            policy = Policy.load(out)  # what users will load: read it back once
    except (CheckpointError, PolicyFileError, ExportError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(
        f"wrote {out} ({fmt}): obs {policy.observation_size} -> action {policy.action_size}, "
        f"hidden {list(policy.hidden_sizes)}, "
        f"{policy.metadata.get('training_env_steps', '?')} training env steps"
    )
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    from scorpion_mjx.training.xla_flags import apply_training_defaults

    # before anything starts JAX's backend (choosing the default preset does)
    os.environ["SCORPION_MJX_XLA_NOTE"] = apply_training_defaults()
    if args.export:
        return _export(args.export, args.out, args.format or "npz")
    if args.format is not None:
        print("error: --format goes with --export", file=sys.stderr)
        return 2
    from scorpion_mjx.training.distributed import ClusterSpec, initialize

    cluster = ClusterSpec(
        coordinator_address=args.coordinator_address,
        num_processes=args.num_processes,
        process_id=args.process_id,
        auto=args.distributed,
    )
    try:
        cluster.validate()
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    if cluster.enabled:
        # Before anything else touches JAX (choosing the default preset asks for its backend).
        info = initialize(cluster)
        print(f"jax.distributed: {info}", file=sys.stderr)
    try:
        cfg = config_from_args(args)
        cfg.validate()
    except (ValueError, FileNotFoundError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    if args.print_config:
        print(json.dumps(cfg.to_dict(), indent=2))
        return 0
    from scorpion_mjx.training.checkpoints import CheckpointError
    from scorpion_mjx.training.init_policy import InitPolicyError
    from scorpion_mjx.training.runner import run_training

    try:
        result = run_training(cfg, run_dir=args.run_dir, resume=args.resume)
    except (FileExistsError, CheckpointError, InitPolicyError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    return 0 if result.policy_path is not None else 1


if __name__ == "__main__":
    raise SystemExit(main())
