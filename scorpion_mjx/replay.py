"""NumPy replay of the waypoint task on C MuJoCo (``mujoco.MjData``), without JAX.

The replay steps the same scene at the same timestep and substeps as the MJX environment and
takes every piece of task math — observation, action scaling, reward, start pose and
termination — from :mod:`scorpion_mjx.task` (with ``xp = numpy``). It is the reference used by
the evaluation protocols (``scorpion_mjx.evaluation``) and the Gymnasium wrapper
(``scorpion_mjx.gym_env``).

Reset keeps the model's ``home`` keyframe (its leg joints close the four-bar loops) and moves
only the base: x, y from the start pose and a level body turned by the start yaw.

``scenario`` (a :class:`scorpion_mjx.scenarios.Scenario` or its name, e.g. ``"friction"``)
changes the world as the scenario module defines it: the model (its terrain variant and field
edits), the fields that depend on the start (set at every reset), and the control and sensing
path (latency, dead band, noise, ...). Distances, rewards and ``info`` report the true pose;
only the observation goes through the scenario's sensing.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from scorpion_mjx import scenarios, task
from scorpion_mjx.paths import scene_path

HOME_KEYFRAME = "home"
#: MuJoCo's warnings that the simulation diverged (checked after every physics step).
DIVERGENCE_WARNINGS: tuple[Any, ...] = (
    mujoco.mjtWarning.mjWARN_BADQACC,
    mujoco.mjtWarning.mjWARN_BADQVEL,
    mujoco.mjtWarning.mjWARN_BADQPOS,
)
BASE_BODY = "base"


def _quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    out = np.empty(4)
    mujoco.mju_mulQuat(out, np.asarray(a, float), np.asarray(b, float))
    return out


def substeps_for(model: mujoco.MjModel, cfg: task.TaskConfig) -> int:
    """Physics steps per control step, as the MJX env computes them."""
    n = int(round(cfg.control_dt / model.opt.timestep))
    if n < 1:
        raise ValueError(
            f"control_dt={cfg.control_dt} s is shorter than the model timestep "
            f"{model.opt.timestep} s"
        )
    return n


class ReplayEnv:
    """The paper's waypoint task on C MuJoCo, NumPy only.

    ``reset`` -> observation; ``step(action)`` -> ``(obs, reward, terminated, info)``.
    Positions are reported in cm (the paper's units), targets are given in cm.
    """

    def __init__(
        self,
        model_path: str | os.PathLike | None = None,
        task_config: task.TaskConfig | None = None,
        scenario: scenarios.Scenario | str | None = None,
        noise_seed: int = 0,
    ) -> None:
        self.model_path = Path(model_path) if model_path is not None else scene_path()
        if not self.model_path.exists():
            raise FileNotFoundError(f"model file not found: {self.model_path}")
        self.cfg = task_config if task_config is not None else task.TaskConfig()
        self.scenario = scenarios.get(scenario)
        self.model = scenarios.load_mj_model(self.model_path, self.scenario)
        # C MuJoCo silently resets the data to qpos0 on a diverging acceleration; MJX does not.
        # Disable that so divergence shows up as NaN and ends the episode in both engines.
        self.model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_AUTORESET)
        self.data = mujoco.MjData(self.model)
        self.substeps = substeps_for(self.model, self.cfg)

        base_id = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, BASE_BODY)
        if base_id < 0:
            raise ValueError(f"{self.model_path}: no body named {BASE_BODY!r}")
        jnt = int(self.model.body_jntadr[base_id])
        if jnt < 0 or self.model.jnt_type[jnt] != mujoco.mjtJoint.mjJNT_FREE:
            raise ValueError(f"{self.model_path}: body {BASE_BODY!r} has no free joint")
        self.base_qpos_adr = int(self.model.jnt_qposadr[jnt])
        self.base_dof_adr = int(self.model.jnt_dofadr[jnt])

        self.policy_ctrl_ids = np.array(
            [self._actuator_id(n) for n in task.POLICY_ACTUATORS], dtype=int
        )
        self.held_ctrl_ids = np.array(
            [
                self._actuator_id(n)
                for n in task.HELD_ACTUATORS
                if mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_ACTUATOR, n) >= 0
            ],
            dtype=int,
        )

        key = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_KEY, HOME_KEYFRAME)
        self.home_key = int(key)
        if key >= 0:
            mujoco.mj_resetDataKeyframe(self.model, self.data, key)
        else:
            mujoco.mj_resetData(self.model, self.data)
        self.home_qpos = self.data.qpos.copy()
        self.home_ctrl = self.data.ctrl.copy()
        a = self.base_qpos_adr
        self.home_base_quat = self.home_qpos[a + 3 : a + 7].copy()
        # Heading of the home pose, so that the start yaw is the yaw the observation reports.
        home_yaw = float(task.quat_to_rpy(self.home_base_quat, np)[2])
        self._home_level = _quat_mul(
            task.yaw_to_quat(np.float64(-home_yaw), np), self.home_base_quat
        )

        self.robot = scenarios.RobotIndex.of(self.model)
        self.signals = scenarios.SignalPath(self.scenario, self.robot, self.cfg.observation_size)
        self.neutral_ctrl = np.asarray(
            task.action_to_controls(np.zeros(self.cfg.action_size), self.cfg, np), np.float64
        )
        self.noise_seed = int(noise_seed)
        self._carry = self.signals.init(self.neutral_ctrl, np)
        self._noise_rng = np.random.default_rng(self.noise_seed)

        self.target_cm = np.zeros(2)
        self.steps = 0
        self.terminated = False

    # ------------------------------------------------------------------ helpers
    def _actuator_id(self, name: str) -> int:
        i = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_ACTUATOR, name)
        if i < 0:
            raise ValueError(f"{self.model_path}: no actuator named {name!r}")
        return int(i)

    @property
    def base_pos_m(self) -> np.ndarray:
        a = self.base_qpos_adr
        return self.data.qpos[a : a + 3].copy()

    @property
    def base_quat(self) -> np.ndarray:
        a = self.base_qpos_adr
        return self.data.qpos[a + 3 : a + 7].copy()

    @property
    def base_xy_cm(self) -> np.ndarray:
        return self.base_pos_m[:2] * 100.0

    @property
    def yaw(self) -> float:
        return float(task.quat_to_rpy(self.base_quat, np)[2])

    @property
    def time(self) -> float:
        return float(self.data.time)

    def observation(self) -> np.ndarray:
        """The policy's observation: the task's, through the scenario's sensing (if any)."""
        pos, quat = self.signals.pose(self.base_pos_m, self.base_quat, self.data.time, np)
        cranks = None
        if self.cfg.uses_crank_speeds:
            cranks = self.data.qvel[self.robot.crank_dofs]
        obs = np.asarray(
            task.observation(pos, quat, self.target_cm, self.cfg, np, crank_speed=cranks),
            np.float64,
        )
        if self.signals.noise_size:
            normals = self._noise_rng.standard_normal(self.signals.noise_size)
            obs = self.signals.observation(obs, normals, np)
        return obs

    def distance_cm(self) -> float:
        return float(task.distance_cm(self.base_pos_m, self.target_cm, np))

    def set_target(self, target_cm: Sequence[float]) -> None:
        """Move the waypoint (cm); the next observation is relative to it."""
        t = np.asarray(target_cm, dtype=np.float64).reshape(2)
        self.target_cm = t

    @staticmethod
    def draw_start(rng: np.random.Generator, cfg: task.TaskConfig) -> tuple[np.ndarray, float]:
        """One start from the task's distribution, from a NumPy Generator: (xy_cm, yaw)."""
        xy, yaw = task.start_pose(rng.uniform(size=3), cfg, np)
        return np.asarray(xy, dtype=np.float64), float(yaw)

    # ---------------------------------------------------------------- main API
    def reset(
        self,
        seed: int | np.random.Generator | None = None,
        start_xy_cm: Sequence[float] | None = None,
        yaw: float | None = None,
        target_cm: Sequence[float] = (0.0, 0.0),
    ) -> np.ndarray:
        """Home pose with the base at ``start_xy_cm`` (cm) turned to ``yaw`` (rad).

        Whatever of the start is not given is drawn from ``task.start_pose`` with uniforms from
        ``numpy.random.default_rng(seed)`` (or the Generator passed as ``seed``).
        """
        if start_xy_cm is None or yaw is None:
            rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)
            xy, y = self.draw_start(rng, self.cfg)
            if start_xy_cm is None:
                start_xy_cm = xy
            if yaw is None:
                yaw = y
        if self.home_key >= 0:
            mujoco.mj_resetDataKeyframe(self.model, self.data, self.home_key)
        else:
            mujoco.mj_resetData(self.model, self.data)
        a = self.base_qpos_adr
        self.data.qpos[a : a + 2] = np.asarray(start_xy_cm, dtype=np.float64).reshape(2) / 100.0
        self.data.qpos[a + 3 : a + 7] = _quat_mul(
            task.yaw_to_quat(np.float64(yaw), np), self._home_level
        )
        self.data.qvel[:] = 0.0
        self.set_target(target_cm)
        start = scenarios.EpisodeStart(
            yaw=float(yaw), xy_cm=np.asarray(start_xy_cm, float), target_cm=self.target_cm.copy()
        )
        scenarios.apply_episode_to_mj_model(self.model, self.scenario, start, self.robot)
        self._carry = self.signals.init(self.neutral_ctrl, np)
        if self.signals.noise_size:
            self._noise_rng = self._noise_generator(seed, start)
        self._set_ctrl(self.neutral_ctrl)
        mujoco.mj_forward(self.model, self.data)
        self.steps = 0
        self.terminated = False
        return self.observation()

    def _noise_generator(self, seed: Any, start: scenarios.EpisodeStart) -> np.random.Generator:
        """Observation noise of a run: from ``seed`` if given, else from ``noise_seed`` and the
        start itself, so a run's noise does not depend on which runs this env made before."""
        if isinstance(seed, np.random.Generator):
            return np.random.default_rng(seed.integers(2**63))
        if seed is not None:
            return np.random.default_rng([self.noise_seed, int(seed)])
        words = np.r_[start.xy_cm, start.yaw, start.target_cm].astype(np.float64).view(np.uint32)
        return np.random.default_rng([self.noise_seed, *words.tolist()])

    def _set_ctrl(self, policy_ctrl: np.ndarray) -> None:
        self.data.ctrl[self.policy_ctrl_ids] = policy_ctrl
        if self.held_ctrl_ids.size:
            self.data.ctrl[self.held_ctrl_ids] = self.cfg.claw_hold_angle

    def _apply_controls(self, action: np.ndarray) -> None:
        """Action -> the task's controls -> the scenario's control path -> the actuators."""
        ctrl = task.action_to_controls(np.asarray(action, dtype=np.float64), self.cfg, np)
        dt = self.substeps * float(self.model.opt.timestep)
        self._carry, ctrl = self.signals.controls(self._carry, np.asarray(ctrl, float), dt, np)
        self._set_ctrl(ctrl)

    def _advance(self) -> bool:
        """Step the physics through one control step with ``data.ctrl`` as set; True if it
        diverged (MuJoCo's bad-QACC, -QVEL or -QPOS warning). The one place the physics is
        stepped, so that another engine can stand in for C MuJoCo behind the same task and
        scenario code (``scorpion_mjx.evaluation.bullet_replay``)."""
        # One substep at a time, stopping at the first sign of divergence: stepped on, a
        # NaN pose reaches the collision code, and MuJoCo 4.1's heightfield collider
        # segfaults on it (rough terrain, 2026-12-17: a whole evaluation process died).
        warnings = [self.data.warning[int(w)] for w in DIVERGENCE_WARNINGS]
        before = [int(w.number) for w in warnings]
        for _ in range(self.substeps):
            mujoco.mj_step(self.model, self.data)
            if any(int(w.number) > b for w, b in zip(warnings, before, strict=True)):
                return True
        return False

    def step(self, action: Sequence[float]) -> tuple[np.ndarray, float, bool, dict[str, Any]]:
        """One control step (``substeps`` physics steps with the action held)."""
        action = np.asarray(action, dtype=np.float64).reshape(self.cfg.action_size)
        clean, bad = task.sanitize_action(action, np)
        self._apply_controls(action)
        diverged = self._advance()
        self.steps += 1
        invalid = bool(
            task.invalid_physics(self.data.qpos, self.data.qvel, self.base_quat, self.cfg, np)
        )
        terminated = invalid or diverged
        obs = self.observation()
        dist = self.distance_cm()
        reward = float(task.reward(self.base_pos_m, self.target_cm, self.cfg, np, action=clean))
        penalty = 0.0
        if terminated:
            obs = np.nan_to_num(obs, nan=0.0, posinf=0.0, neginf=0.0)
            penalty = float(task.termination_penalty(self.steps - 1, self.cfg, np))
            reward = penalty
        self.terminated = terminated
        info = {
            "distance_cm": dist,
            "xy_cm": self.base_xy_cm,
            "yaw": self.yaw,
            "target_cm": self.target_cm.copy(),
            "time": self.time,
            "invalid_physics": terminated,
            "termination_penalty": penalty,
            "bad_action_entries": int(bad),
        }
        return obs, reward, terminated, info
