"""Environment settings that are not part of the paper's task (those live in ``TaskConfig``)."""

from __future__ import annotations

import dataclasses
import math
from typing import Any

BACKENDS: tuple[str, ...] = ("mjx", "mujoco")
#: Integrators both backends run (MJX has no ``implicit``), by their MJCF names.
INTEGRATORS: tuple[str, ...] = ("euler", "implicitfast", "rk4")
#: Constraint Jacobian layouts, by their MJCF names.
JACOBIANS: tuple[str, ...] = ("dense", "sparse", "auto")
#: Keys of the observation dict under ``EnvConfig.privileged_critic``: Brax PPO's default
#: ``policy_obs_key``, and MuJoCo Playground's name for the critic's part.
POLICY_OBS_KEY = "state"
CRITIC_OBS_KEY = "privileged_state"


@dataclasses.dataclass(frozen=True)
class EnvConfig:
    """How the environment simulates the task.

    The task itself (observation, reward, action scaling, start, termination, episode length)
    is ``scorpion_mjx.task.TaskConfig``; this holds the simulation and waypoint choices.
    """

    #: Waypoint (cm) used when ``random_target`` is off: the paper's target is the origin.
    target_cm: tuple[float, float] = (0.0, 0.0)
    #: Draw the waypoint uniformly from [-target_half_cm, target_half_cm]^2 at every reset.
    random_target: bool = False
    target_half_cm: float = 100.0
    #: MJX implementation passed to ``mjx.put_model`` ("jax" or "warp").
    mjx_impl: str = "jax"
    #: Overrides of the model's solver settings (None keeps the MJCF's values). They apply to
    #: both backends, so the two simulate the same model.
    solver_iterations: int | None = None
    ls_iterations: int | None = None
    #: Override of the model's integrator (one of ``INTEGRATORS``) and of its constraint
    #: Jacobian layout (one of ``JACOBIANS``); None keeps the MJCF's. Simulation-speed knobs
    #: for benchmarks: a change must keep the robot acceptance figures before it is a default.
    integrator: str | None = None
    jacobian: str | None = None
    #: MuJoCo Warp capacities (``mjx_impl="warp"`` only). Warp keeps one contact buffer for
    #: the whole batch: by default it holds ``warp_worlds`` (the batch size) times one world's
    #: contacts (``physics_mjx.warp_capacities``); ``warp_naconmax`` sets it outright, and
    #: ``warp_njmax`` the constraint rows per world.
    warp_worlds: int = 1
    warp_naconmax: int | None = None
    warp_njmax: int | None = None
    #: ``unroll`` of the substep ``lax.scan`` of the MJX backend (1 = a loop of ``substeps``
    #: iterations; ``substeps`` = straight-line code). Where an XLA loop on a GPU has the host
    #: read its condition back at every iteration, a step with much host-side work (MuJoCo
    #: Warp's foreign-function call) leaves the device idle once per substep; unrolled, the
    #: host can run ahead. Untimed on a GPU so far (docs/benchmarks.md). With the JAX
    #: implementation it multiplies the compiled program (and compile time) by the unroll.
    substep_unroll: int = 1
    #: MuJoCo Warp physics steps per MJX call (``mjx_impl="warp"`` only; must divide the
    #: substeps): ``envs.warp_substeps.fused_step`` runs them in one foreign-function call and
    #: one captured CUDA graph instead of one call per step, for the fixed per-call cost
    #: measured on an H100 (docs/benchmarks.md). 1 = MJX's own ``mjx.step``. None (default) =
    #: all substeps of a control step in one call on Warp (+2.7 % on an H200, mujoco-mjx 4.1;
    #: falling back, with a warning, to 1 where the installed mujoco-mjx's binding cannot be
    #: fused) and 1 on JAX.
    substep_fusion: int | None = None
    #: Threads for the C MuJoCo backend (``mujoco.rollout``); None = ``os.cpu_count()``.
    nthread: int | None = None
    #: An asymmetric actor-critic's observations: ``obs`` becomes ``{"state": the policy's
    #: observation, "privileged_state": what only the critic sees}`` (Brax PPO's
    #: ``policy_obs_key`` / ``value_obs_key``, MuJoCo Playground's convention). The critic's
    #: part is the noise-free, drift-free observation, the base velocities, the episode's time
    #: and, under a randomization, the episode's drawn uniforms: the world the return depends
    #: on, which the policy cannot see (``ScorpionNav.privileged_observation``). Training only;
    #: the shipped policy still reads the task's observation alone.
    privileged_critic: bool = False
    #: Share of training resets that start within ``near_start_cm`` of the waypoint (uniform
    #: over that disc, any heading) instead of the task's start distribution; 0 = the paper's
    #: starts only. Training only: the evaluations and criterion checks (C MuJoCo) and Brax's
    #: in-training evals (``runner.make_training_env(nominal=True)``) start from
    #: ``task.start_pose``. Why: a policy that
    #: reaches the waypoint has seldom been trained with it close behind or beside itself, and
    #: in PyBullet the robust policy walked away from there (docs/training.md, "Standing still
    #: at the waypoint"); starts inside the margin train standing still around it. Measured
    #: 2026-12-22 (a quarter, with ``reward_inside_action=0.05``): PyBullet nominal 20 / 25 (21
    #: without), C MuJoCo noise 18 / 25 (24): no preset sets it.
    near_start_share: float = 0.0
    near_start_cm: float = 5.0

    def __post_init__(self) -> None:
        if not (0.0 <= self.near_start_share <= 1.0):
            raise ValueError(
                f"EnvConfig.near_start_share must be in [0, 1], got {self.near_start_share!r}"
            )
        if not (math.isfinite(self.near_start_cm) and self.near_start_cm > 0):
            raise ValueError(f"EnvConfig.near_start_cm must be > 0, got {self.near_start_cm!r}")
        if len(self.target_cm) != 2:
            raise ValueError(f"EnvConfig.target_cm must have 2 entries, got {self.target_cm!r}")
        if self.target_half_cm < 0:
            raise ValueError("EnvConfig.target_half_cm must be >= 0")
        if self.mjx_impl not in ("jax", "warp"):
            raise ValueError(f"EnvConfig.mjx_impl={self.mjx_impl!r}; expected 'jax' or 'warp'")
        if self.integrator is not None and self.integrator not in INTEGRATORS:
            raise ValueError(
                f"EnvConfig.integrator={self.integrator!r}; expected one of {INTEGRATORS}"
            )
        if self.jacobian is not None and self.jacobian not in JACOBIANS:
            raise ValueError(f"EnvConfig.jacobian={self.jacobian!r}; expected one of {JACOBIANS}")
        if self.warp_worlds < 1:
            raise ValueError(f"EnvConfig.warp_worlds must be >= 1, got {self.warp_worlds}")
        if self.substep_unroll < 1:
            raise ValueError(f"EnvConfig.substep_unroll must be >= 1, got {self.substep_unroll}")
        if self.substep_fusion is not None and self.substep_fusion < 1:
            raise ValueError(f"EnvConfig.substep_fusion must be >= 1, got {self.substep_fusion}")
        if self.substep_fusion is not None and self.substep_fusion > 1 and self.mjx_impl != "warp":
            raise ValueError(
                f"EnvConfig.substep_fusion={self.substep_fusion} needs mjx_impl='warp' "
                f"(got {self.mjx_impl!r}): it fuses MuJoCo Warp calls"
            )
        for name in ("solver_iterations", "ls_iterations", "warp_naconmax", "warp_njmax"):
            value = getattr(self, name)
            if value is not None and int(value) < 1:
                raise ValueError(f"EnvConfig.{name} must be >= 1, got {value}")
        if self.nthread is not None and self.nthread < 1:
            raise ValueError("EnvConfig.nthread must be >= 1")

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, values: dict[str, Any]) -> EnvConfig:
        known = {f.name for f in dataclasses.fields(cls)}
        unknown = set(values) - known
        if unknown:
            raise ValueError(f"unknown EnvConfig keys: {sorted(unknown)}")
        values = dict(values)
        if "target_cm" in values:
            values["target_cm"] = tuple(float(v) for v in values["target_cm"])
        return cls(**values)
