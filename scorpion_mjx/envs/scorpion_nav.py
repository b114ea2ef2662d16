"""The paper's waypoint-navigation task as a Brax / MuJoCo Playground style JAX environment.

``ScorpionNav`` subclasses ``brax.envs.base.Env`` and returns :class:`State`, a subclass of
``brax.envs.base.State`` whose ``pipeline_state`` holds the physics state (``mjx.Data`` for the
``mjx`` backend, :class:`~scorpion_mjx.envs.physics_mujoco.CState` for ``mujoco``); ``data``
is an alias for it, as in Playground's ``MjxEnv`` State. Brax's training wrappers
(``VmapWrapper``, ``EpisodeWrapper``, ``AutoResetWrapper``) and ``ppo.train`` consume it as is.

All task math (observation, action scaling/sanitising, reward, start distribution, invalid
physics, termination penalty) comes from :mod:`scorpion_mjx.task`.

Scenarios (:mod:`scorpion_mjx.scenarios`): ``scenario=`` applies one to every env: its model
edits go into the C model before ``mjx.put_model`` (nothing per step), its terrain selects the
model variant, and its control/sensing hooks and start-dependent model fields live in
``info["scenario"]`` (only present when the scenario has any). For per-env randomization of
the model, ``sys`` is the physics model (the ``mjx.Model`` on the ``mjx`` backend) and can be
set, as Brax's ``DomainRandomizationVmapWrapper`` does (``scenarios.randomization_fn``).

Per-episode randomization (``randomization=``, a name of ``scenarios.RANDOMIZATIONS``): every
reset draws the episode's uniforms into ``info["scenario"]["u"]``; every step rebuilds that
env's model fields from them before the physics step and runs the drawn sensing and control
items (``scenarios.per_episode``). On the ``mujoco`` backend each env steps its own C model,
rebuilt on the host when its draw changes (``envs.episode_models``).

Episode bookkeeping: ``info["steps"]`` is the number of control steps taken in the episode.
Under Brax's ``EpisodeWrapper`` (detected by the ``episode_metrics`` key it adds to ``info``)
the wrapper counts steps and truncates, so the env only reads the count; used on its own the
env counts and sets ``done``/``info["truncation"]`` at ``TaskConfig.episode_steps``.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import jax
import jax.numpy as jnp
import mujoco
import numpy as np
from brax.envs import base as brax_base
from flax import struct

from scorpion_mjx import scenarios, task
from scorpion_mjx.envs.config import BACKENDS, CRITIC_OBS_KEY, POLICY_OBS_KEY, EnvConfig
from scorpion_mjx.paths import scene_path

HOME_KEYFRAME = "home"
BASE_BODY = "base"
#: Key Brax's EpisodeWrapper adds to ``info``; its presence means the wrapper counts steps.
_EPISODE_WRAPPER_KEY = "episode_metrics"
#: Key of the scenario's per-env state in ``info`` (control-path carry, episode model fields).
SCENARIO_KEY = "scenario"
#: Base velocities the critic sees: the free joint's linear (world frame, m/s) and angular
#: (base frame, rad/s) velocity.
_BASE_VELOCITIES = 6


@struct.dataclass
class State(brax_base.State):
    """``brax.envs.base.State`` with Playground's ``data`` name for the physics state."""

    @property
    def data(self) -> Any:
        return self.pipeline_state


def default_model_path() -> Path:
    """The real scene if it exists, else the stand-in used by the tests."""
    real = scene_path()
    if real.exists():
        return real
    standin = Path(__file__).resolve().parents[2] / "tests" / "assets" / "standin_scene.xml"
    if standin.exists():
        return standin
    raise FileNotFoundError(f"no model: {real} does not exist (and no stand-in found)")


def load_model(
    model_path: str | os.PathLike | None,
    config: EnvConfig,
    scenario: scenarios.Scenario | str | None = None,
    textures: bool = True,
) -> mujoco.MjModel:
    """The C model the env simulates: the scene (or the scenario's terrain variant) with the
    scenario's model edits and the config's solver overrides; ``textures=False`` leaves out
    the render-only textures (for one model per env: ``envs.episode_models``)."""
    path = Path(model_path) if model_path is not None else default_model_path()
    if not path.exists():
        raise FileNotFoundError(f"model file not found: {path}")
    m = scenarios.load_mj_model(path, scenarios.get(scenario), textures=textures)
    # C MuJoCo silently resets to qpos0 on divergence; MJX cannot. Let it show as NaN in both.
    m.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_AUTORESET)
    if config.solver_iterations is not None:
        m.opt.iterations = int(config.solver_iterations)
    if config.ls_iterations is not None:
        m.opt.ls_iterations = int(config.ls_iterations)
    # EnvConfig checked the names against INTEGRATORS / JACOBIANS (MJCF spellings).
    if config.integrator is not None:
        m.opt.integrator = getattr(mujoco.mjtIntegrator, f"mjINT_{config.integrator.upper()}")
    if config.jacobian is not None:
        m.opt.jacobian = getattr(mujoco.mjtJacobian, f"mjJAC_{config.jacobian.upper()}")
    return m


def substeps_for(m: mujoco.MjModel, cfg: task.TaskConfig) -> int:
    """Physics steps per control step: round(control_dt / timestep)."""
    n = int(round(cfg.control_dt / m.opt.timestep))
    if n < 1:
        raise ValueError(f"control_dt={cfg.control_dt} s < model timestep {m.opt.timestep} s")
    return n


def _quat_mul(a: Any, b: Any) -> Any:
    aw, ax, ay, az = a[..., 0], a[..., 1], a[..., 2], a[..., 3]
    bw, bx, by, bz = b[..., 0], b[..., 1], b[..., 2], b[..., 3]
    return jnp.stack(
        [
            aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
        ],
        axis=-1,
    )


class ScorpionNav(brax_base.Env):
    """Walk the scorpion to a waypoint (the paper's task), on MJX or C MuJoCo."""

    def __init__(
        self,
        backend: str = "mjx",
        task_config: task.TaskConfig | None = None,
        config: EnvConfig | None = None,
        model_path: str | os.PathLike | None = None,
        scenario: scenarios.Scenario | str | None = None,
        randomization: scenarios.Randomization | str | None = None,
    ) -> None:
        if backend not in BACKENDS:
            raise ValueError(f"backend={backend!r}; expected one of {BACKENDS}")
        self.task = task_config if task_config is not None else task.TaskConfig()
        self.config = config if config is not None else EnvConfig()
        self.model_path = Path(model_path) if model_path is not None else default_model_path()
        self.scenario = scenarios.get(scenario)
        if self.scenario.has_episode_model and backend != "mjx":
            raise ValueError(
                f"scenario {self.scenario.label()} sets model fields per episode, which the "
                "C MuJoCo backend (one model for the batch) cannot; use backend='mjx', the "
                "ReplayEnv, or a world-frame slope (Slope(frame='world'))"
            )
        self.randomization = _check_randomization(
            scenarios.get_randomization(randomization), backend, self.config, self.scenario
        )
        built = self.scenario
        if self.randomization is not None and self.randomization.terrain is not None:
            # compiled at the top of the drawn range; each episode scales it to its draw
            built = scenarios.compose(self.scenario, self.randomization.terrain)
        self.mj_model = load_model(self.model_path, self.config, built)
        self.substeps = substeps_for(self.mj_model, self.task)
        self._backend = backend
        m = self.mj_model

        base = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, BASE_BODY)
        if base < 0:
            raise ValueError(f"{self.model_path}: no body named {BASE_BODY!r}")
        jnt = int(m.body_jntadr[base])
        if jnt < 0 or m.jnt_type[jnt] != mujoco.mjtJoint.mjJNT_FREE:
            raise ValueError(f"{self.model_path}: body {BASE_BODY!r} has no free joint")
        self._qadr = int(m.jnt_qposadr[jnt])
        self._vadr = int(m.jnt_dofadr[jnt])

        def actuator(name: str) -> int:
            i = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, name)
            if i < 0:
                raise ValueError(f"{self.model_path}: no actuator named {name!r}")
            return int(i)

        self._policy_ids = np.array([actuator(n) for n in task.POLICY_ACTUATORS], dtype=np.int32)
        held = [
            n
            for n in task.HELD_ACTUATORS
            if mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, n) >= 0
        ]
        self._held_ids = np.array([actuator(n) for n in held], dtype=np.int32)

        # Home pose: the keyframe's qpos (closed leg loops) and ctrl; else the model defaults.
        d = mujoco.MjData(m)
        key = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_KEY, HOME_KEYFRAME)
        if key >= 0:
            mujoco.mj_resetDataKeyframe(m, d, key)
        d.qvel[:] = 0.0
        mujoco.mj_forward(m, d)
        self.home_qpos = d.qpos.copy()
        self.home_ctrl = d.ctrl.copy()
        a = self._qadr
        home_quat = self.home_qpos[a + 3 : a + 7]
        home_yaw = float(task.quat_to_rpy(home_quat, np)[2])
        # The home orientation with its heading removed: start yaw = the yaw the obs reports.
        self._home_level = np.asarray(
            _quat_mul(jnp.asarray(task.yaw_to_quat(np.float64(-home_yaw), np)), home_quat)
        )

        self.robot = scenarios.RobotIndex.of(m)
        self.signals = scenarios.SignalPath(self.scenario, self.robot, self.task.observation_size)
        self._neutral_ctrl = np.asarray(
            task.action_to_controls(np.zeros(self.task.action_size), self.task, np)
        )
        self.randomizer = (
            scenarios.EpisodeRandomizer(self.randomization, self.robot, self.task.observation_size)
            if self.randomization is not None
            else None
        )
        self._scenario_state = (
            (not self.signals.identity)
            or self.scenario.has_episode_model
            or self.randomizer is not None
        )

        if backend == "mjx":
            from scorpion_mjx.envs.physics_mjx import MjxPhysics

            self.physics = MjxPhysics(
                m,
                self.substeps,
                impl=self.config.mjx_impl,
                naconmax=self.config.warp_naconmax,
                njmax=self.config.warp_njmax,
                worlds=self.config.warp_worlds,
                unroll=self.config.substep_unroll,
                fusion=self.config.substep_fusion,
            )
            self.mjx_model = self.physics.model
        else:
            from scorpion_mjx.envs.physics_mujoco import MujocoPhysics

            per_env = None
            if self.randomization is not None and self.randomization.edits_model:
                from scorpion_mjx.envs.episode_models import EpisodeModels

                # one model per env, so their base leaves out the textures (episode_models)
                physics_only = load_model(self.model_path, self.config, built, textures=False)
                per_env = EpisodeModels(physics_only, self.randomization.items, self.robot)
            self.physics = MujocoPhysics(
                m, self.substeps, nthread=self.config.nthread, template=d, episode_models=per_env
            )
            self.mjx_model = None

    # ------------------------------------------------------------ properties
    @property
    def sys(self) -> Any:
        """The model the physics steps: the ``mjx.Model`` (mjx backend), else the C model.

        Settable on the mjx backend, for Brax's ``DomainRandomizationVmapWrapper``."""
        return self.physics.model if self._backend == "mjx" else self.mj_model

    @sys.setter
    def sys(self, value: Any) -> None:
        if self._backend != "mjx":
            raise ValueError("per-env models (domain randomization) need backend='mjx'")
        self.physics.model = value

    @property
    def observation_size(self) -> int | dict[str, tuple[int]]:
        """The policy's observation size; with ``privileged_critic`` the shapes of both parts
        (Brax's ``ObservationSize`` mapping)."""
        if not self.config.privileged_critic:
            return self.task.observation_size
        return {
            POLICY_OBS_KEY: (self.task.observation_size,),
            CRITIC_OBS_KEY: (self.privileged_size,),
        }

    @property
    def privileged_size(self) -> int:
        """Entries of :meth:`privileged_observation`: the clean observation, the base's 6
        velocities, the episode's time, and the randomization's uniforms (if any)."""
        drawn = self.randomization.size if self.randomization is not None else 0
        return self.task.observation_size + _BASE_VELOCITIES + 1 + drawn

    @property
    def action_size(self) -> int:
        return self.task.action_size

    @property
    def backend(self) -> str:
        return self._backend

    @property
    def dt(self) -> float:
        """Control step (s) actually simulated: substeps * model timestep."""
        return self.substeps * float(self.mj_model.opt.timestep)

    # --------------------------------------------------------------- helpers
    def controls(self, clean_action: jax.Array) -> jax.Array:
        """Full ctrl vector: policy actuators from the action, claws held, others at home.

        The task's controls only: the scenario's control path (which keeps state) is applied
        in ``step``."""
        return self._full_ctrl(task.action_to_controls(clean_action, self.task, jnp))

    def _full_ctrl(self, policy_ctrl: jax.Array) -> jax.Array:
        ctrl = jnp.asarray(self.home_ctrl, policy_ctrl.dtype)
        ctrl = ctrl.at[self._policy_ids].set(policy_ctrl)
        if self._held_ids.size:
            ctrl = ctrl.at[self._held_ids].set(self.task.claw_hold_angle)
        return ctrl

    def base_pose(self, pipeline_state: Any) -> tuple[jax.Array, jax.Array]:
        """Base position (m) and quaternion (w, x, y, z) of a physics state."""
        qpos = pipeline_state.qpos
        a = self._qadr
        return qpos[..., a : a + 3], qpos[..., a + 3 : a + 7]

    def crank_speeds(self, pipeline_state: Any) -> jax.Array | None:
        """(left, right) crank joint speeds (rad/s) where the task's observation reads them."""
        if not self.task.uses_crank_speeds:
            return None
        return pipeline_state.qvel[..., jnp.asarray(self.robot.crank_dofs)]

    def observe(
        self,
        pipeline_state: Any,
        target_cm: jax.Array,
        noise_key: jax.Array | None = None,
        u: jax.Array | None = None,
    ) -> jax.Array:
        """The policy's observation: the task's, through the scenario's sensing (if any) and
        the episode's drawn sensing (``u``, with a randomization); noise needs ``noise_key``."""
        pos, quat = self.base_pose(pipeline_state)
        time = pipeline_state.time
        pos, quat = self.signals.pose(pos, quat, time, jnp)
        rnd = self.randomizer if u is not None else None
        if rnd is not None:
            pos, quat = rnd.pose(u, pos, quat, time, jnp)
        cranks = self.crank_speeds(pipeline_state)
        obs = task.observation(pos, quat, target_cm, self.task, jnp, crank_speed=cranks)
        if self.signals.noise_size and noise_key is not None:
            normals = jax.random.normal(noise_key, (self.signals.noise_size,), obs.dtype)
            obs = self.signals.observation(obs, normals, jnp)
        if rnd is not None and rnd.noise_size and noise_key is not None:
            key = jax.random.fold_in(noise_key, 7)
            obs = rnd.observation(u, obs, jax.random.normal(key, (rnd.noise_size,), obs.dtype), jnp)
        return obs

    def privileged_observation(
        self, pipeline_state: Any, target_cm: jax.Array, steps: Any, u: jax.Array | None = None
    ) -> jax.Array:
        """What the critic of an asymmetric actor-critic sees (``EnvConfig.privileged_critic``).

        The return of a randomized episode depends on its world (a slope, a weak motor, the
        friction), which the policy's observation does not show; a critic that cannot see it
        either must fit every world's return with one number, and the advantages PPO learns
        from carry that error. Here the critic gets the world: the task's observation of the
        true pose (no noise, drift or scenario sensing), the base velocities, the fraction of
        the episode gone (``steps`` taken / ``episode_steps``: the time limit ends the return)
        and the episode's drawn uniforms ``u`` (every drawn parameter, as drawn). The policy
        never reads it, so the exported policy needs none of it.
        """
        pos, quat = self.base_pose(pipeline_state)
        cranks = self.crank_speeds(pipeline_state)
        clean = task.observation(pos, quat, target_cm, self.task, jnp, crank_speed=cranks)
        a = self._vadr
        vel = pipeline_state.qvel[..., a : a + _BASE_VELOCITIES].astype(clean.dtype)
        time = jnp.asarray(steps, clean.dtype)[..., None] / float(self.task.episode_steps)
        parts = [clean, vel, time]
        if self.randomization is not None:
            if u is None:
                raise ValueError("a randomized env's privileged observation needs its draw u")
            parts.append(jnp.asarray(u, clean.dtype))
        return jnp.concatenate(parts, axis=-1)

    def _observation(
        self,
        pipeline_state: Any,
        target_cm: jax.Array,
        noise_key: jax.Array | None,
        u: jax.Array | None,
        steps: Any,
    ) -> Any:
        """``State.obs``: the policy's observation, or with ``privileged_critic`` the dict of
        it and the critic's."""
        obs = self.observe(pipeline_state, target_cm, noise_key, u)
        if not self.config.privileged_critic:
            return obs
        return {
            POLICY_OBS_KEY: obs,
            CRITIC_OBS_KEY: self.privileged_observation(pipeline_state, target_cm, steps, u),
        }

    def _scenario_info(
        self, xy_cm: Any, yaw: Any, target_cm: Any, key: jax.Array | None = None
    ) -> dict[str, Any]:
        """The scenario's per-env state at a start: control-path carry, episode fields, and
        with a randomization the episode's uniforms (drawn from ``key``) and their carry."""
        dtype = jnp.zeros(()).dtype
        neutral = jnp.asarray(self._neutral_ctrl, dtype)
        carry = self.signals.init(neutral, jnp)
        model: dict[str, Any] = {}
        if self.scenario.has_episode_model:
            start = scenarios.EpisodeStart(yaw=yaw, xy_cm=xy_cm, target_cm=target_cm)
            model = scenarios.episode_updates(self.physics.model, self.scenario, start, self.robot)
        info = {"carry": carry, "model": model}
        if self.randomizer is not None:
            if key is None:
                raise ValueError("a randomized env needs a key for the episode's draw")
            info["u"] = self.randomizer.draw(key).astype(dtype)
            info["random_carry"] = self.randomizer.init(neutral, jnp)
        return info

    def episode_model_updates(self, scenario_info: dict[str, Any]) -> dict[str, Any]:
        """The model fields one env steps with: the episode's draw (a randomization's model
        items, rebuilt from its uniforms), then the scenario's start-dependent fields."""
        updates: dict[str, Any] = {}
        if self.randomizer is not None and self.randomization.edits_model:
            updates.update(self.randomizer.model_updates(self.physics.model, scenario_info["u"]))
        updates.update(scenario_info["model"])
        return updates

    def start_qpos(self, xy_cm: Any, yaw: Any) -> jax.Array:
        """The home pose (legs' loops closed) with only the base moved to xy_cm and turned.

        Base height and every joint come from the home keyframe; the base orientation is the
        home one with its heading replaced by ``yaw`` (level if the home pose is level).
        """
        a = self._qadr
        qpos = jnp.asarray(self.home_qpos, jnp.zeros(()).dtype)
        qpos = qpos.at[a : a + 2].set(jnp.asarray(xy_cm, qpos.dtype) / 100.0)
        quat = _quat_mul(task.yaw_to_quat(jnp.asarray(yaw, qpos.dtype), jnp), self._home_level)
        return qpos.at[a + 3 : a + 7].set(quat)

    def _place(self, xy_cm: jax.Array, yaw: jax.Array, forward: bool = True) -> Any:
        """Physics state at the home pose with the base moved to xy_cm and turned to yaw."""
        qpos = self.start_qpos(xy_cm, yaw)
        qvel = jnp.zeros(self.mj_model.nv, qpos.dtype)
        ctrl = self.controls(jnp.zeros(self.action_size, qpos.dtype))
        return self.physics.init(qpos, qvel, ctrl, forward=forward)

    def _start_pose(self, key: jax.Array, target_cm: jax.Array) -> tuple[jax.Array, jax.Array]:
        """The task's start (``task.start_pose``); with ``EnvConfig.near_start_share``, that
        share of them moved to within ``near_start_cm`` of ``target_cm`` (heading kept: it is
        uniform already). Off, the draw is the task's alone, from the same key."""
        xy, yaw = task.start_pose(jax.random.uniform(key, (3,)), self.task, jnp)
        share = self.config.near_start_share
        if not share:
            return xy, yaw
        u = jax.random.uniform(jax.random.fold_in(key, 7), (3,), dtype=xy.dtype)
        radius = self.config.near_start_cm * jnp.sqrt(u[0])  # uniform over the disc
        angle = 2.0 * jnp.pi * u[1]
        near = jnp.asarray(target_cm, xy.dtype) + radius * jnp.stack(
            [jnp.cos(angle), jnp.sin(angle)]
        )
        return jnp.where(u[2] < share, near, xy), yaw

    def _draw_target(self, key: jax.Array) -> jax.Array:
        if self.config.random_target:
            h = self.config.target_half_cm
            return jax.random.uniform(key, (2,), minval=-h, maxval=h)
        return jnp.asarray(self.config.target_cm, jnp.zeros(()).dtype)

    def _metrics(self, pipeline_state: Any, target_cm: jax.Array) -> dict[str, jax.Array]:
        pos, _ = self.base_pose(pipeline_state)
        zero = jnp.zeros(())
        return {
            "distance_cm": task.distance_cm(pos, target_cm, jnp),
            "reward": task.reward(
                pos, target_cm, self.task, jnp, action=jnp.zeros(self.task.action_size, zero.dtype)
            ),
            "speed_cm_s": zero,
            "invalid": zero,
            "nan_actions": zero,
        }

    def _state(
        self,
        pipeline_state: Any,
        rng: jax.Array,
        target_cm: jax.Array,
        xy_cm: Any = None,
        yaw: Any = None,
    ) -> State:
        zero = jnp.zeros(())
        info = {
            "rng": rng,
            "target_cm": target_cm,
            "steps": zero,
            "truncation": zero,
        }
        noise_key, u = None, None
        if self._scenario_state:
            info[SCENARIO_KEY] = self._scenario_info(
                xy_cm, yaw, target_cm, jax.random.fold_in(rng, 3)
            )
            noise_key = jax.random.fold_in(rng, 1)
            u = info[SCENARIO_KEY].get("u")
        return State(
            pipeline_state=pipeline_state,
            obs=self._observation(pipeline_state, target_cm, noise_key, u, zero),
            reward=zero,
            done=zero,
            metrics=self._metrics(pipeline_state, target_cm),
            info=info,
        )

    # ------------------------------------------------------------------- API
    def reset(self, rng: jax.Array, forward: bool = True) -> State:
        """A random start from ``task.start_pose`` (and a random waypoint if configured).

        ``forward=False`` skips the forward pass: the observation, reward and metrics depend
        only on ``qpos``, and ``step`` begins with a forward pass, so stepping the state gives
        the same result. The training loop's auto-reset draws a fresh start for every env on
        every step and keeps it only where an episode ended; without the forward pass that
        costs a few array ops instead of one more physics solve per control step.
        """
        rng, k_start, k_target = jax.random.split(rng, 3)
        target = self._draw_target(k_target)
        xy_cm, yaw = self._start_pose(k_start, target)
        ps = self._place(xy_cm, yaw, forward=forward)
        return self._state(ps, rng, target, xy_cm, yaw)

    def reset_to(
        self,
        xy_cm: Any,
        yaw: Any,
        target_cm: Any | None = None,
        rng: jax.Array | None = None,
    ) -> State:
        """A start at a given base position (cm) and yaw (rad), e.g. for evaluation."""
        rng = jax.random.PRNGKey(0) if rng is None else rng
        if target_cm is None:
            target_cm = self.config.target_cm
        target = jnp.asarray(target_cm, jnp.zeros(()).dtype)
        xy_cm = jnp.asarray(xy_cm, target.dtype)
        yaw = jnp.asarray(yaw, target.dtype)
        return self._state(self._place(xy_cm, yaw), rng, target, xy_cm, yaw)

    def set_target(self, state: State, target_cm: Any) -> State:
        """Move the waypoint (cm): the observation is recomputed in the new frame."""
        target = jnp.broadcast_to(
            jnp.asarray(target_cm, state.info["target_cm"].dtype), state.info["target_cm"].shape
        )
        info = dict(state.info, target_cm=target)
        noisy = self.signals.noise_size or (self.randomizer and self.randomizer.noise_size)
        key = jax.random.fold_in(info["rng"], 2) if noisy else None
        u = info.get(SCENARIO_KEY, {}).get("u")
        obs = self._observation(state.pipeline_state, target, key, u, info["steps"])
        return state.replace(obs=obs, info=info)

    def step(self, state: State, action: jax.Array) -> State:
        cfg = self.task
        dtype = state.reward.dtype
        action = jnp.asarray(action, dtype)
        clean, bad = task.sanitize_action(action, jnp)
        prev_pos, _ = self.base_pose(state.pipeline_state)
        info = dict(state.info)

        policy_ctrl = task.action_to_controls(clean, cfg, jnp)
        scenario = info.get(SCENARIO_KEY)
        if scenario is None:
            ps = self.physics.step(state.pipeline_state, self._full_ctrl(policy_ctrl))
        else:
            scenario = dict(scenario)
            if self.randomizer is not None:  # latency first: it delays the command as sent
                scenario["random_carry"], policy_ctrl = self.randomizer.controls(
                    scenario["random_carry"], scenario["u"], policy_ctrl, self.dt, jnp
                )
            carry, policy_ctrl = self.signals.controls(scenario["carry"], policy_ctrl, self.dt, jnp)
            scenario["carry"] = carry
            ctrl = self._full_ctrl(policy_ctrl)
            if self._backend == "mujoco":
                # C MuJoCo: with model items, one model per env, rebuilt on the host from the
                # episode's draw
                per_env = self.physics.episode_models is not None
                u = scenario["u"] if per_env else None
                ps = self.physics.step(state.pipeline_state, ctrl, episode_u=u)
            elif updates := self.episode_model_updates(scenario):
                ps = self.physics.step(state.pipeline_state, ctrl, updates)
            else:
                ps = self.physics.step(state.pipeline_state, ctrl)

        pos, quat = self.base_pose(ps)
        invalid = task.invalid_physics(ps.qpos, ps.qvel, quat, cfg, jnp)

        # Replace an invalid env by a fresh (finite) random start so that NaN never leaves the
        # env. Its derived quantities are not recomputed (that would compile and run a second
        # forward pass every step); the next physics step recomputes them from qpos/qvel.
        rng, key = jax.random.split(info["rng"])
        fresh_xy, fresh_yaw = self._start_pose(key, info["target_cm"])
        fresh = self._place(fresh_xy, fresh_yaw, forward=False)
        ps = self.physics.where(invalid, fresh, ps)
        noise_key = None
        if scenario is not None:
            restart = self._scenario_info(
                fresh_xy, fresh_yaw, info["target_cm"], jax.random.fold_in(key, 3)
            )
            info[SCENARIO_KEY] = jax.tree_util.tree_map(
                lambda f, x: jnp.where(invalid, f, x), restart, scenario
            )
            noise_key = jax.random.fold_in(key, 1)
        pos, _ = self.base_pose(ps)
        target = info["target_cm"]

        steps = info["steps"]  # steps taken before this one
        steps_before = steps
        owns_episode = _EPISODE_WRAPPER_KEY not in info
        penalty = task.termination_penalty(steps, cfg, jnp)
        paper_reward = task.reward(pos, target, cfg, jnp, action=clean)
        reward = jnp.where(invalid, penalty, paper_reward)
        done = invalid
        if owns_episode:
            steps = steps + 1
            truncated = (steps >= cfg.episode_steps) & ~invalid
            done = done | truncated
            info["steps"] = steps
            info["truncation"] = truncated.astype(dtype)
        info["rng"] = rng

        moved = (pos[..., :2] - prev_pos[..., :2]) * 100.0
        speed = jnp.sqrt(jnp.sum(moved * moved, axis=-1)) / self.dt
        metrics = dict(state.metrics)
        metrics.update(
            distance_cm=task.distance_cm(pos, target, jnp),
            reward=paper_reward,
            speed_cm_s=jnp.where(invalid, 0.0, speed),
            invalid=invalid.astype(dtype),
            nan_actions=bad.astype(dtype),
        )
        return state.replace(
            pipeline_state=ps,
            obs=self._observation(
                ps,
                target,
                noise_key,
                None if scenario is None else info[SCENARIO_KEY].get("u"),
                jnp.where(invalid, 0.0, steps_before + 1),
            ),
            reward=reward.astype(dtype),
            done=done.astype(dtype),
            metrics=metrics,
            info=info,
        )


def make_env(
    backend: str = "mjx",
    task: task.TaskConfig | None = None,
    config: EnvConfig | None = None,
    model_path: str | os.PathLike | None = None,
    scenario: scenarios.Scenario | str | None = None,
    randomization: scenarios.Randomization | str | None = None,
) -> ScorpionNav:
    """The waypoint environment on the ``mjx`` (pure JAX) or ``mujoco`` (C, CPU) backend,
    optionally under a scenario (``scorpion_mjx.scenarios``) applied to every env and a
    randomization (``scenarios.RANDOMIZATIONS``) drawn per episode."""
    return ScorpionNav(
        backend=backend,
        task_config=task,
        config=config,
        model_path=model_path,
        scenario=scenario,
        randomization=randomization,
    )


def _check_randomization(
    r: scenarios.Randomization | None,
    backend: str,
    config: EnvConfig,
    scenario: scenarios.Scenario,
) -> scenarios.Randomization | None:
    """``r`` if this env can draw it per episode, else a ValueError saying why not."""
    if r is None:
        return None
    if r.terrain is not None:
        if backend == "mjx" and config.mjx_impl == "warp":
            raise ValueError(
                f"randomization {r.name!r} scales the terrain per env, which MuJoCo Warp cannot "
                "(it shares hfield_data across the batch): use mjx_impl='jax' or a flat "
                "randomization ('robust')"
            )
        if scenario.terrain() is not None:
            raise ValueError(
                f"randomization {r.name!r} brings its own terrain; the scenario "
                f"{scenario.label()} has one too"
            )
    return r
