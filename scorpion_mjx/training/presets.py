"""Training configurations: one dataclass, six presets (``paper``, ``fast``, ``robust``,
``robust_cpu``, ``cpu``, ``smoke``).

Every field is a command-line option of ``train.py`` (``--num-envs`` for ``num_envs`` ...), so a
preset is only a starting point.

Batch layout (Brax PPO). Each *update* collects ``batch_size * num_minibatches`` sequences of
``unroll_length`` env steps from ``num_envs`` parallel envs (so ``batch_size * num_minibatches``
must be a multiple of ``num_envs``: each env contributes that many consecutive unrolls), then
runs ``num_updates_per_batch`` epochs of ``num_minibatches`` SGD steps of ``batch_size``
sequences. Env steps per update = ``batch_size * num_minibatches * unroll_length``. With several
local devices Brax pmaps: ``num_envs`` and ``batch_size`` must divide by the device count
(``validate`` checks).

Shared by all presets, from the paper (Section III): policy and value MLPs 128-64 tanh,
learning rate 1e-3, discount 0.99, entropy coefficient 5e-4; episodes of 500 control steps.
Observations are normalised (Brax's running mean/std, exported with the policy).

``paper`` — the full run, for one H100 on the MJX backend. 8,192 envs (MJX throughput keeps
    growing up to ~100k envs, but PPO sample efficiency falls with huge batches; 8k is the usual
    Brax/Playground locomotion size), unroll 20 (2 s of the 50 s episode per sequence; GAE with
    lambda 0.95 looks ~20 steps ahead), batch 512 x 16 minibatches = 8,192 sequences, i.e. each
    env contributes one unroll per update: 163,840 env steps per update, 4 epochs. 50M env steps
    = ~305 updates in 20 eval intervals; at the ~30k env steps/s measured for Brax PPO on the
    stand-in model on one H100 that is ~30 min of training (the paper trained ~6 h on a GTX
    1080 Ti). Measured on one H100 with the real model (2026-12-14, JAX 0.11.2): setup + compile
    + first eval 185 s (164 s of it compiling). Measured on one H200 (2026-12-14, JAX 0.11.2), with
    batch 256 x 32 minibatches (the same 8,192 sequences per update) and the heading-frame
    observation, i.e. the ``fast`` preset: 45.5k env steps/s over the training epochs. This
    preset itself on one H100 (2026-12-14): 42.4k env steps/s, 205 s of compile (the cache
    held only the other preset's programs), eval return -108.9 -> -76.5 after 2.13M env steps.
``fast`` — ``paper`` with the ``heading_frame`` observation (the waypoint in the robot's heading
    frame, roll, pitch; no absolute yaw) and batch 256 x 32 minibatches; network, learning
    rate, discount and entropy are the paper's. The task is invariant to rotating the scene
    about the vertical; this observation is too, so the policy need not learn the rotation
    from (x, y, yaw) itself. Measured on one H100 (2026-12-14, 13 evals of 2.13M env steps,
    42.1-42.7k env steps/s): training seeds 0, 1 and 2 reached >= 24 / 25 on the sweep's
    selection seed at 4.26M / 8.52M / 6.39M env steps, 418 s (cold compile, 272 s) / 301 s /
    235 s (compile cache warm, 30 s) into the run, and 25+25 / 25+25 / 24+25 of 25 on the two
    unseen seeds (docs/results.md). Earlier, one H200 interval of 8.5M env steps: 21 and 19.
    Until 2026-12-17 its budget was 12.78M env steps in 6 intervals of 2.13M (those runs' eval
    interval; they stopped at their wall budgets by 12.78M), i.e. ~300 s of training, ~100 s of
    evals and 30-270 s of compile on one H100. Since then it checkpoints every 4 updates, checks
    each checkpoint against the criterion in C MuJoCo while it trains, and stops at the first
    that meets it (the fields below say so). The final checkpoint is not always the best (seed
    2: 24 / 25 at 6.39M, 23 / 25 at 12.78M on the selection seed); ``python -m
    scorpion_mjx.evaluation.sweep`` picks.
    ``python train.py`` uses this preset where JAX sees an accelerator.
``robust`` — ``fast`` (its batch layout, observation and PPO values) in three steps, each
    measured against the alternatives on a CPU (docs/training.md, "Robust training"):
    1. *Imitation* (``init_policy=IMITATE``, training/imitate.py): the run first fits a
       network of the policy's shape to the heading controller in eight scenarios (~90 s on
       2 CPU cores); the controller holds the fault rows where every PPO policy trained from
       scratch or from the shipped one stopped short.
    2. *PPO under the draws*: ``robust_faults`` (``scorpion_mjx.scenarios.per_episode``):
       every training episode draws a floor friction, a slope to 8 deg
       (``CLIMBABLE_SLOPE_DEG``: past it the waypoint uphill is out of reach for any
       controller), a payload, link tolerances, observation noise, latency and a yaw drift,
       and in some episodes a weak motor, a lost foot or a dead band. The critic sees the
       drawn world (``EnvConfig.privileged_critic``, an asymmetric actor-critic; the policy
       reads the task's observation alone). The reward adds
       ``ROBUST_REWARD_INSIDE_BONUS`` within 5 cm of the waypoint, so that PPO keeps the
       imitation's hold, and the loss a behaviour-cloning term toward the heading controller
       there (``ROBUST_CONTROLLER_LOSS``), so that the hold is the controller's standing still,
       not corrections tuned to one engine (since 2026-12-22, 09:00 UTC).
    3. A short budget, ``ROBUST_BUDGET_ENV_STEPS`` (1.97M env steps, 3 intervals): longer
       runs lost the hold again.
    Measured in this layout on C MuJoCo (seed 1, 2026-12-22, start seed 0): the run this
    recipe was picked from converges in >= 24 / 25 of the paper's runs in 19 of the 20
    scenario rows at 1.97M env steps (the 10 deg climb 2 / 25); ``robust_cpu --seed 1``
    itself, its imitation fitted afresh, in 16 (every fault row; rough ground 23, steps 22,
    noise 23 / 25). Each checkpoint is checked against the nominal criterion as the run goes;
    the run does not stop there (nominal success says nothing about the scenarios):
    ``evaluate.py --scenarios all`` on its checkpoints picks. Until 2026-12-22
    this preset drew ``robust_climbable`` from a fresh policy for 60.9M env steps, a budget
    no run had measured; on a CPU that recipe reached the nominal criterion but stopped
    short under a weak motor and a lost foot (docs/training.md keeps those runs and their
    commands).
``robust_cpu`` — ``robust`` on the ``mujoco`` (C MuJoCo) backend for a machine without a GPU,
    each env on its own C model (``envs.episode_models``): the same layout (8,192 envs,
    163,840 env steps per update), imitation, draws, critic, reward and budget. Measured on the
    2-core CPU (2026-12-22, seed 1): 894 s in all, 68 s of it the imitation; 2,432 env steps/s
    with evaluations sharing the cores (2,953 in a run alone); with the controller term,
    942-1,405 s (1,529-2,305 env steps/s, PyBullet evaluations sharing the cores). The
    nominal criterion is not checked as it goes (its worker processes would take the cores
    from training). Until 2026-12-22 it trained ``robust_climbable`` from a fresh policy
    for 11.1M env steps (4,731 s; 25 / 25 nominal from 7.86M).
``cpu`` — what 2 CPU cores do in about an hour on the ``mujoco`` (C MuJoCo) backend, which is
    30-100x faster than MJX on a CPU, with the ``heading_frame`` observation (as ``fast``):
    in one hour it reached 17 / 25 where the paper's observation reached 2 / 25
    (docs/results.md, the observation study). 64 envs, unroll 20, batch 64 x 8 minibatches = 512
    sequences (8 unrolls per env per update): 10,240 env steps per update, 4 epochs. On the CPU
    the rollout batch size barely changes env steps/s (~350-600 measured here at 16-256 envs,
    20 physics substeps per env step at the first model's 5 ms timestep, under load from other
    jobs; ~1,000 at today's 15 substeps), so small updates are free
    and PPO gets more of them: 3.07M env steps = 300 updates in 12 intervals, + 13 evals of 32
    episodes (208k env steps). Measured here: 3,072,000 env steps in 59 min wall (compile 22 s,
    930 env steps/s while a test run shared the VM).
``smoke`` — a CI-sized end-to-end run: under 3 minutes wall on 2 CPU cores with compile, on the
    ``mujoco`` backend. 32 envs, batch 32 x 8 = 256 sequences of 20 steps (5,120 env steps per
    update), 40,960 env steps = 8 updates, 3 evals of 8 episodes (12k env steps). Measured on the
    2-core CPU here (shared with other jobs): 131 s wall (compile 30 s, training 70 s at 588 env
    steps/s, evals 22 s); the mean distance to the waypoint fell from 131 to 73 cm and the final
    distance from 172 to 79 cm (mostly unlearning the untrained policy's drift away from it).
    The paper evaluation at the end is off (``--evaluate`` turns it on: ~85 s more here).
"""

from __future__ import annotations

import copy
import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from scorpion_mjx.task import TaskConfig

BACKENDS = ("mjx", "mujoco")
ENVS = ("scorpion", "pointmass")
#: ``TrainConfig.init_policy`` value that starts the policy from an imitation of the heading
#: controller fitted at the start of the run (training/imitate.py) instead of from a file.
IMITATE = "imitate"


@dataclass
class TrainConfig:
    # --- what to train on -----------------------------------------------------------------
    #: Physics backend of the scorpion env: "mjx" (pure JAX; GPU) or "mujoco" (C MuJoCo; CPU).
    backend: str = "mjx"
    #: "scorpion" (scorpion_mjx.envs.make_env) or "pointmass" (a tiny pure-JAX debugging env
    #: with the same observation/action sizes and metrics; for testing the training stack).
    env: str = "scorpion"
    #: MJCF scene; None = the committed models/mjcf/scene.xml.
    model_path: str | None = None
    #: Overrides of scorpion_mjx.task.TaskConfig fields (e.g. {"observation": "sincos_yaw"}).
    task: dict[str, Any] = field(default_factory=dict)
    #: Overrides of scorpion_mjx.envs.EnvConfig fields.
    env_config: dict[str, Any] = field(default_factory=dict)
    #: Scenarios drawn afresh for every training episode: a name of
    #: ``scorpion_mjx.scenarios.RANDOMIZATIONS`` ("default", "sensing", "robust",
    #: "robust_climbable", "robust_faults", "robust_terrain"); None = the nominal world.
    #: Brax's own evals stay nominal.
    randomization: str | None = None
    # --- run size and batch layout --------------------------------------------------------
    num_timesteps: int = 50_000_000
    num_envs: int = 8192
    unroll_length: int = 20
    batch_size: int = 512
    num_minibatches: int = 16
    num_updates_per_batch: int = 4
    num_evals: int = 21
    num_eval_envs: int = 128
    # --- PPO (paper values where the paper gives them) -------------------------------------
    learning_rate: float = 1e-3
    #: Adapt the learning rate to keep each update's policy KL near this value (Brax's
    #: ``ADAPTIVE_KL`` schedule, as RSL-RL's PPO: /1.5 above twice it, x1.5 below half,
    #: within 1e-5-1e-2, starting from ``learning_rate``); None = the fixed rate (the paper).
    desired_kl: float | None = None
    entropy_cost: float = 5e-4
    discounting: float = 0.99
    gae_lambda: float = 0.95
    clipping_epsilon: float = 0.3
    reward_scaling: float = 1.0
    normalize_observations: bool = True
    max_grad_norm: float | None = 1.0
    bootstrap_on_timeout: bool = False
    deterministic_eval: bool = True
    #: Brax's own evals at each eval interval (``num_eval_envs`` MJX episodes on the
    #: accelerator). Off, every interval still writes a checkpoint (and logs training
    #: metrics), and the run learns of the criterion from ``criterion_check`` instead.
    run_evals: bool = True
    # --- the paper's criterion during training ------------------------------------------
    #: Check each checkpoint with the paper's protocol (25 random starts x 1000 steps, C
    #: MuJoCo, the sweep's selection seed) in worker processes on the host's CPU cores while
    #: training goes on (training/criterion.py); results in RUN_DIR/criterion/.
    criterion_check: bool = False
    #: End the run at the first checkpoint that meets the criterion (needs criterion_check);
    #: that checkpoint becomes the run's policy.npz.
    stop_at_criterion: bool = False
    #: Worker processes of the criterion check (None = half the usable cores, at most 8).
    criterion_workers: int | None = None
    #: Further start seeds a checkpoint must also pass (>= criterion of 25) before the run
    #: counts it as meeting the criterion; never the report seeds (training/criterion.py).
    criterion_confirm_seeds: tuple[int, ...] = ()
    #: JAX persistent compilation cache: "auto" (``~/.cache/scorpion_mjx/jax``, see
    #: training/compile_cache.py), "off", or a directory.
    compile_cache: str = "auto"
    # --- networks -------------------------------------------------------------------------
    policy_hidden_sizes: tuple[int, ...] = (128, 64)
    value_hidden_sizes: tuple[int, ...] = (128, 64)
    activation: str = "tanh"
    #: Start the policy and observation normaliser from this ``policy.npz`` (a fine-tune; the
    #: value network starts fresh; training/init_policy.py). None = a fresh policy;
    #: ``IMITATE`` ("imitate") = first fit a policy to the heading controller
    #: (training/imitate.py with its defaults, its seed included) and start from that.
    init_policy: str | None = None
    #: Weight of the left-right mirror loss (training/mirror_loss.py): 0 = the paper's PPO;
    #: > 0 adds ``coefficient * mean ||f(mirrored s) - mirrored f(s)||^2`` of the policy
    #: network's output, so that the policy uses both motors alike.
    mirror_loss: float = 0.0
    #: Weight of a behaviour-cloning term toward the heading controller near the waypoint
    #: (training/controller_loss.py): 0 = the paper's PPO; > 0 adds ``coefficient * mean
    #: ||tanh(loc(s)) - controller(s)||^2`` over the samples within ``controller_loss_radius_cm``.
    controller_loss: float = 0.0
    #: Where the controller term applies: samples whose waypoint is within this many cm
    #: (5 = the task's inside radius, where the controller stops at 2.5; inf = everywhere).
    controller_loss_radius_cm: float = 5.0
    # --- bookkeeping ----------------------------------------------------------------------
    seed: int = 0
    #: Use at most this many local devices (None = all; Brax pmaps over them).
    max_devices: int | None = None
    #: Parent of run directories; a run is <runs_root>/<name>-<timestamp>.
    runs_root: str = "runs"
    #: Run name (default: the preset name).
    name: str | None = None
    #: Wall-clock budget (s) for the whole run, setup and compile included; None = no limit.
    #: Checked at each eval (where a checkpoint has just been written): the run ends there,
    #: as if finished (export, evaluation), when one more eval interval would overrun it.
    #: For fixed-time comparisons and for machines that are taken back after a time limit.
    max_wall_s: float | None = None
    #: Seconds between progress lines inside an eval interval (env steps, env steps/s, ETA);
    #: None = lines at evals only. Where JAX runs on the CPU only (training/live_progress.py):
    #: the count comes from a host callback per env step, which would stall an accelerator.
    progress_every_s: float | None = 15.0
    #: Run scorpion_mjx.evaluation.run_evaluation on the exported policy at the end (if the
    #: module exists).
    evaluate: bool = True
    #: Preset this config started from (informational).
    preset: str = "paper"

    def env_steps_per_update(self) -> int:
        return self.batch_size * self.num_minibatches * self.unroll_length

    def to_dict(self) -> dict[str, Any]:
        d = dataclasses.asdict(self)
        d["policy_hidden_sizes"] = list(self.policy_hidden_sizes)
        d["value_hidden_sizes"] = list(self.value_hidden_sizes)
        return d

    @classmethod
    def from_dict(cls, values: dict[str, Any]) -> TrainConfig:
        known = {f.name for f in dataclasses.fields(cls)}
        unknown = set(values) - known
        if unknown:
            raise ValueError(f"unknown TrainConfig keys: {sorted(unknown)}")
        v = dict(values)
        for k in ("policy_hidden_sizes", "value_hidden_sizes", "criterion_confirm_seeds"):
            if k in v:
                v[k] = tuple(int(x) for x in v[k])
        return cls(**v)

    def replace(self, **changes: Any) -> TrainConfig:
        return dataclasses.replace(self, **changes)

    def task_config(self) -> TaskConfig:
        """The run's ``scorpion_mjx.task.TaskConfig``: its defaults with ``task`` laid over them.

        The one place that merge happens: ``validate`` checks it, the runner builds the task
        from it. Raises TypeError / ValueError on an unknown field or a bad value."""
        from scorpion_mjx.task import TaskConfig  # NumPy only: cheap to build here

        return TaskConfig.from_dict({**TaskConfig().to_dict(), **self.task})

    def validate(self, device_count: int = 1) -> None:
        """Raise ValueError naming every inconsistent setting."""
        errs = []
        if self.backend not in BACKENDS:
            errs.append(f"backend={self.backend!r}; expected one of {BACKENDS}")
        if self.env not in ENVS:
            errs.append(f"env={self.env!r}; expected one of {ENVS}")
        for name in (
            "num_timesteps",
            "num_envs",
            "unroll_length",
            "batch_size",
            "num_minibatches",
            "num_updates_per_batch",
            "num_eval_envs",
        ):
            if getattr(self, name) <= 0:
                errs.append(f"{name}={getattr(self, name)} must be positive")
        if self.progress_every_s is not None and not self.progress_every_s > 0:
            errs.append(f"progress_every_s={self.progress_every_s} must be > 0 (or None: off)")
        if self.num_evals < 2:
            errs.append(
                f"num_evals={self.num_evals}; need >= 2 (one before training, one or "
                "more during it: checkpoints are written at each eval)"
            )
        if not errs:
            seqs = self.batch_size * self.num_minibatches
            if seqs % self.num_envs:
                errs.append(
                    f"batch_size * num_minibatches = {seqs} must be a multiple of num_envs = "
                    f"{self.num_envs} (each env contributes whole unrolls to a batch)"
                )
            if self.num_envs % device_count:
                errs.append(
                    f"num_envs={self.num_envs} must divide by the {device_count} "
                    "local devices Brax pmaps over"
                )
            if self.batch_size % device_count:
                errs.append(
                    f"batch_size={self.batch_size} must divide by the {device_count} "
                    "local devices (each takes batch_size/devices per minibatch)"
                )
        if self.env == "scorpion" and self.env_config:
            # the env would reject it only once the run has started; say so up front
            from scorpion_mjx.envs.config import EnvConfig

            try:
                EnvConfig.from_dict(self.env_config)
            except (TypeError, ValueError) as exc:
                errs.append(f"env_config: {exc}")
        if self.activation not in ("tanh", "relu", "swish", "silu", "elu"):
            errs.append(f"activation={self.activation!r} not supported for export")
        if not self.policy_hidden_sizes or not self.value_hidden_sizes:
            errs.append("hidden sizes must be non-empty")
        if self.max_wall_s is not None and not self.max_wall_s > 0:
            errs.append(f"max_wall_s={self.max_wall_s} must be positive (or None)")
        if self.max_devices is not None and self.max_devices <= 0:
            errs.append("max_devices must be positive")
        if self.stop_at_criterion and not self.criterion_check:
            errs.append("stop_at_criterion needs criterion_check (--criterion-check)")
        if self.criterion_check and self.env != "scorpion":
            errs.append(
                f"criterion_check needs env=scorpion (the paper's protocol), got {self.env}"
            )
        if self.criterion_confirm_seeds:
            if not self.criterion_check:
                errs.append("criterion_confirm_seeds needs criterion_check (--criterion-check)")
            from scorpion_mjx.training.criterion import CriterionSpec

            try:
                CriterionSpec(confirm_seeds=tuple(self.criterion_confirm_seeds))
            except ValueError as exc:
                errs.append(f"criterion_confirm_seeds: {exc}")
        if self.desired_kl is not None and not (0 < self.desired_kl < 1):
            errs.append(f"desired_kl must be in (0, 1) (or None), got {self.desired_kl}")
        if self.criterion_workers is not None and self.criterion_workers <= 0:
            errs.append("criterion_workers must be positive (or None)")
        if not (math.isfinite(self.mirror_loss) and self.mirror_loss >= 0):
            errs.append(f"mirror_loss={self.mirror_loss} must be finite and >= 0")
        elif self.mirror_loss > 0 and self.env != "scorpion":
            errs.append(
                f"mirror_loss needs env=scorpion (the robot's left-right mirror), got {self.env}"
            )
        from scorpion_mjx.training.controller_loss import check_options

        try:
            check_options(self.controller_loss, self.controller_loss_radius_cm)
        except ValueError as exc:
            errs.append(str(exc))
        if self.controller_loss > 0 and self.env != "scorpion":
            errs.append(
                f"controller_loss needs env=scorpion (the heading controller), got {self.env}"
            )
        try:  # the run would raise this only after setting up; say it before
            self.task_config()
        except (TypeError, ValueError) as exc:
            errs.append(f"task: {exc}")
        if self.init_policy == IMITATE:
            if self.env != "scorpion":
                errs.append(f"init_policy={IMITATE} needs env=scorpion, got {self.env}")
        elif self.init_policy is not None and not Path(self.init_policy).is_file():
            errs.append(f"init_policy: no policy file at {self.init_policy}")
        errs.extend(self._randomization_errors())
        if errs:
            raise ValueError("invalid training config:\n  " + "\n  ".join(errs))

    def _randomization_errors(self) -> list[str]:
        """What is wrong with ``randomization`` for this config (names, terrain, env)."""
        if self.randomization is None:
            return []
        from scorpion_mjx.scenarios import ScenarioError, get_randomization

        try:
            r = get_randomization(self.randomization)
        except ScenarioError as exc:
            return [f"randomization: {exc}"]
        errs = []
        if self.env != "scorpion":
            errs.append(f"randomization needs env=scorpion (the scenarios' robot), got {self.env}")
        if (
            r.terrain is not None
            and self.backend == "mjx"
            and (self.env_config or {}).get("mjx_impl") != "jax"
        ):
            errs.append(
                f"randomization={r.name!r} scales the terrain per env, which MuJoCo Warp cannot: "
                "set --env-config mjx_impl=jax"
            )
        return errs


_PAPER = TrainConfig(preset="paper")

#: Env steps between the checkpoints of ``fast``, ``robust`` and ``robust_cpu``: 4 updates of
#: their 163,840 env steps.
CHECKPOINT_ENV_STEPS = 655_360
#: The ``robust`` and ``robust_cpu`` presets' budget: 3 intervals of 655,360 env steps (12
#: updates) of PPO after the imitation. In the measured run (C MuJoCo, seed 1, 2026-12-22,
#: docs/training.md) the 1.97M checkpoint was the selection seed's pick of four (0.66-2.62M):
#: the only one >= 24 / 25 nominal, on the step field and under the weak motor, the lost foot
#: and the noise; at 2.62M nominal and the step field fell to 23 and 22 / 25.
ROBUST_BUDGET_ENV_STEPS = 3 * CHECKPOINT_ENV_STEPS
#: The robust presets' reward: the paper's plus 0.02 per step within 5 cm of the waypoint
#: (``TaskConfig.reward_inside_bonus``). Started from the imitation, which holds the waypoint,
#: PPO without it kept moving there: 15-17 / 25 on the step field and 17-23 / 25 nominal at
#: 0.66-5.24M env steps (selection seed 1), where with it 22-25 and 23-25 (docs/training.md).
ROBUST_REWARD_INSIDE_BONUS = 0.02
#: The robust presets' behaviour-cloning term toward the heading controller within 5 cm of the
#: waypoint (``controller_loss``, training/controller_loss.py). Without it the policies PPO
#: made of the imitation held the waypoint in C MuJoCo but lost it in PyBullet (19-23 / 25
#: nominal over five runs, start seed 0); with 10, training seeds 1 and 2 each reached 24 / 25
#: there, with every row of the C MuJoCo selection table (nominal, steps, weak motor, lost foot,
#: noise) at >= 24 / 25; with 1, 22 / 25 (C MuJoCo, 2-core CPU, 2026-12-22, docs/training.md).
ROBUST_CONTROLLER_LOSS = 10.0

#: The fast preset with the scenarios drawn per episode (module docstring).
_ROBUST = _PAPER.replace(
    preset="robust",
    task={"observation": "heading_frame", "reward_inside_bonus": ROBUST_REWARD_INSIDE_BONUS},
    # PPO is held to the heading controller's actions within 5 cm of the waypoint
    controller_loss=ROBUST_CONTROLLER_LOSS,
    # the critic sees the drawn world (module docstring): measured 0-1 / 25 without it,
    # 25 / 25 nominal from 7.9M env steps with it (this layout on a CPU, 2026-12-18)
    env_config={"privileged_critic": True},
    batch_size=256,
    num_minibatches=32,
    # slopes to 8 deg (what the mechanism climbs), the drive faults more often (docstring)
    randomization="robust_faults",
    # PPO starts from an imitation of the heading controller, fitted at the run's start
    init_policy=IMITATE,
    num_timesteps=ROBUST_BUDGET_ENV_STEPS,
    num_evals=ROBUST_BUDGET_ENV_STEPS // CHECKPOINT_ENV_STEPS + 1,
    run_evals=False,
    # The nominal criterion is checked as the run goes (a progress signal) but does not
    # end it: meeting it nominally says nothing about the scenarios.
    criterion_check=True,
    stop_at_criterion=False,
)

PRESETS: dict[str, TrainConfig] = {
    # Full run on one GPU (see the module docstring for the numbers behind the layout).
    "paper": _PAPER,
    # The paper's run with the rotation-invariant observation (module docstring).
    "fast": _PAPER.replace(
        preset="fast",
        task={"observation": "heading_frame"},
        batch_size=256,
        num_minibatches=32,
        # Checkpoints every 4 updates (655,360 env steps, ~3 s on one H100 with MuJoCo Warp),
        # each checked against the paper's criterion in C MuJoCo on the host's CPU cores while
        # training goes on; the run stops at the first that meets it. Brax's own MJX evals
        # (a fifth of a run's wall before) are off. Budget: 31 intervals, 20.3M env steps.
        num_timesteps=20_316_160,
        num_evals=32,
        run_evals=False,
        criterion_check=True,
        stop_at_criterion=True,
    ),
    "robust": _ROBUST,
    # The robust preset on C MuJoCo for 2 CPU cores: its layout, draws and critic (docstring).
    "robust_cpu": _ROBUST.replace(
        preset="robust_cpu",
        backend="mujoco",
        # the criterion's worker processes would take the two cores from training; the sweep
        # (evaluation.sweep) and the scenario table judge the checkpoints afterwards
        criterion_check=False,
    ),
    # ~1 hour on 2 CPU cores, C MuJoCo backend.
    "cpu": _PAPER.replace(
        preset="cpu",
        backend="mujoco",
        task={"observation": "heading_frame"},
        num_timesteps=3_072_000,
        num_envs=64,
        unroll_length=20,
        batch_size=64,
        num_minibatches=8,
        num_updates_per_batch=4,
        num_evals=13,
        num_eval_envs=32,
    ),
    # < 3 minutes on 2 CPU cores including compile, C MuJoCo backend.
    "smoke": _PAPER.replace(
        preset="smoke",
        backend="mujoco",
        num_timesteps=40_960,
        num_envs=32,
        unroll_length=20,
        batch_size=32,
        num_minibatches=8,
        num_updates_per_batch=4,
        num_evals=3,
        num_eval_envs=8,
        # The paper evaluation (25 starts x 1000 steps) takes ~85 s here: opt in, --evaluate.
        evaluate=False,
    ),
}


def get_preset(name: str) -> TrainConfig:
    try:
        return copy.deepcopy(PRESETS[name])
    except KeyError:
        raise ValueError(f"unknown preset {name!r}; expected one of {sorted(PRESETS)}") from None
