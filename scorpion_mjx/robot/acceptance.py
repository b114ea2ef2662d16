"""Physics acceptance of the robot model: the figures the robot must reach, measured in C MuJoCo
(and the loop gap also in MJX) on ``models/mjcf/scene.xml``.

    python -m scorpion_mjx.robot.acceptance          # C MuJoCo figures (a few seconds)
    python -m scorpion_mjx.robot.acceptance --mjx    # also the MJX loop gap (JAX compile ~1 min)
    python -m scorpion_mjx.robot.acceptance --warp   # also on MuJoCo Warp (the [warp] extra)

Each ``measure_*`` function runs one experiment and returns plain numbers; the tests in
``tests/test_robot_acceptance.py`` assert the thresholds on them, and ``main`` prints them.
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import json
import math
import os
import sys
from collections.abc import Iterator
from pathlib import Path

import mujoco
import numpy as np

from scorpion_mjx import paths, task

ACTUATORS = ("motor_left", "motor_right", "tail", "claw_left", "claw_right")
MOTOR_SPEED = 3.5  # rad/s, the paper's largest crank speed


@dataclasses.dataclass
class Sim:
    """A scene with its actuator ids and loop-closure site pairs."""

    model: mujoco.MjModel
    data: mujoco.MjData

    @classmethod
    def load(cls, scene: Path | str | None = None) -> Sim:
        model = mujoco.MjModel.from_xml_path(str(scene or paths.scene_path()))
        data = mujoco.MjData(model)
        sim = cls(model, data)
        sim.reset()
        return sim

    def reset(self) -> None:
        key = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_KEY, "home")
        if key >= 0:
            mujoco.mj_resetDataKeyframe(self.model, self.data, key)
        else:
            mujoco.mj_resetData(self.model, self.data)
        mujoco.mj_forward(self.model, self.data)

    def actuator(self, name: str) -> int:
        idx = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_ACTUATOR, name)
        if idx < 0:
            raise KeyError(f"actuator {name!r} not in the model")
        return idx

    def set_ctrl(self, **values: float) -> None:
        self.data.ctrl[:] = 0.0
        for name, value in values.items():
            self.data.ctrl[self.actuator(name)] = value

    def loop_gap(self) -> float:
        """Largest distance (m) between the two sites of any connect loop closure."""
        m, d = self.model, self.data
        mask = (m.eq_type == mujoco.mjtEq.mjEQ_CONNECT) & (m.eq_objtype == mujoco.mjtObj.mjOBJ_SITE)
        if not mask.any():
            return 0.0
        a, b = m.eq_obj1id[mask], m.eq_obj2id[mask]
        return float(np.max(np.linalg.norm(d.site_xpos[a] - d.site_xpos[b], axis=1)))

    def base_xy(self) -> np.ndarray:
        return self.data.qpos[:2].copy()

    def rpy(self) -> np.ndarray:
        """Base roll, pitch, yaw (the task's own convention)."""
        return task.quat_to_rpy(self.data.qpos[3:7], np)

    def yaw(self) -> float:
        return float(self.rpy()[2])

    def joint_qpos(self, name: str) -> float:
        j = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_JOINT, name)
        return float(self.data.qpos[self.model.jnt_qposadr[j]])

    def joint_qvel(self, name: str) -> float:
        j = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_JOINT, name)
        return float(self.data.qvel[self.model.jnt_dofadr[j]])

    def run(self, seconds: float, every=None) -> dict:
        """Step ``seconds``; track the loop gap, NaN and warnings; call ``every(sim)`` each step."""
        n = int(round(seconds / self.model.opt.timestep))
        gap, finite = 0.0, True
        warnings_before = self.data.warning.number.copy()
        for _ in range(n):
            mujoco.mj_step(self.model, self.data)
            gap = max(gap, self.loop_gap())
            if every is not None:
                every(self)
            if not (np.all(np.isfinite(self.data.qpos)) and np.all(np.isfinite(self.data.qvel))):
                finite = False
                break
        warnings = int(np.sum(self.data.warning.number - warnings_before))
        return {"max_loop_gap_mm": 1000 * gap, "finite": finite, "warnings": warnings}


def _unwrap_yaw(sim: Sim, track: list[float]):
    def every(s: Sim) -> None:
        y = s.yaw()
        prev = track[-1]
        track.append(prev + math.remainder(y - prev, 2 * math.pi))

    return every


def measure_names(sim: Sim) -> dict:
    m = sim.model
    actuators = [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_ACTUATOR, i) for i in range(m.nu)]
    base = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "base")
    free = base >= 0 and m.body_jntnum[base] == 1 and m.jnt_type[m.body_jntadr[base]] == 0
    return {
        "actuators": actuators,
        "missing_actuators": [a for a in ACTUATORS if a not in actuators],
        "base_has_free_joint": bool(free),
        "base_qposadr": int(m.jnt_qposadr[m.body_jntadr[base]]) if free else -1,
    }


def measure_stand(sim: Sim, seconds: float = 30.0, settle: float = 1.0) -> dict:
    """Zero commands: drift of the base after settling, NaN, warnings."""
    sim.reset()
    sim.set_ctrl()
    first = sim.run(settle)
    start = sim.base_xy()
    out = sim.run(seconds)
    drift = float(np.linalg.norm(sim.base_xy() - start))
    return {
        "drift_cm": 100 * drift,
        "height_cm": 100 * float(sim.data.qpos[2]),
        "finite": first["finite"] and out["finite"],
        "warnings": first["warnings"] + out["warnings"],
        "max_loop_gap_mm": max(first["max_loop_gap_mm"], out["max_loop_gap_mm"]),
    }


def measure_walk(
    sim: Sim, command: float, seconds: float = 30.0, settle: float = 1.0, tail: float = 0.0
) -> dict:
    """Both motors at ``command`` rad/s (tail servo at ``tail``): speed along the body's initial
    +x axis, heading change, and the largest body pitch (a tall walker can rear up)."""
    sim.reset()
    sim.set_ctrl(tail=tail)
    sim.run(settle)
    start, yaw0 = sim.base_xy(), sim.yaw()
    track, pitch = [yaw0], [0.0]
    sim.set_ctrl(motor_left=command, motor_right=command, tail=tail)
    unwrap = _unwrap_yaw(sim, track)

    def every(s: Sim) -> None:
        unwrap(s)
        pitch[0] = max(pitch[0], abs(float(s.rpy()[1])))

    out = sim.run(seconds, every=every)
    heading = np.array([math.cos(yaw0), math.sin(yaw0)])
    disp = sim.base_xy() - start
    return {
        "command_rad_s": command,
        "forward_speed_cm_s": 100 * float(disp @ heading) / seconds,
        "lateral_drift_cm": 100 * float(disp @ np.array([-heading[1], heading[0]])),
        "heading_change_deg": math.degrees(track[-1] - yaw0),
        "max_abs_pitch_deg": math.degrees(pitch[0]),
        **out,
    }


def measure_turn(sim: Sim, seconds: float = 10.0, settle: float = 1.0) -> dict:
    """Left motor +3.5, right -3.5 rad/s: yaw rate (positive = counter-clockwise)."""
    sim.reset()
    sim.set_ctrl()
    sim.run(settle)
    start, track = sim.base_xy(), [sim.yaw()]
    sim.set_ctrl(motor_left=MOTOR_SPEED, motor_right=-MOTOR_SPEED)
    out = sim.run(seconds, every=_unwrap_yaw(sim, track))
    return {
        "yaw_rate_rad_s": (track[-1] - track[0]) / seconds,
        "displacement_cm": 100 * float(np.linalg.norm(sim.base_xy() - start)),
        **out,
    }


def measure_crank_rates(sim: Sim, revolutions: float = 20.0) -> dict:
    """Every crank of a side vs its motor crank over ``revolutions`` at 3.5 rad/s."""
    sim.reset()
    sim.set_ctrl(motor_left=MOTOR_SPEED, motor_right=MOTOR_SPEED)
    sim.run(1.0)
    sides = ("left", "right")
    cranks = {s: [f"{s}_crank{i}_joint" for i in range(4)] for s in sides}
    start = {j: sim.joint_qpos(j) for s in sides for j in cranks[s]}
    min_vel = {j: math.inf for s in sides for j in cranks[s]}

    def every(s_: Sim) -> None:
        for j in min_vel:
            min_vel[j] = min(min_vel[j], s_.joint_qvel(j))

    out = sim.run(revolutions * 2 * math.pi / MOTOR_SPEED, every=every)
    ratios, reversed_ = {}, {}
    for s in sides:
        motor_turn = sim.joint_qpos(cranks[s][0]) - start[cranks[s][0]]
        for j in cranks[s][1:]:
            ratios[j] = (sim.joint_qpos(j) - start[j]) / motor_turn
        for j in cranks[s]:
            reversed_[j] = min_vel[j] < 0.0
    motor_revs = (sim.joint_qpos("left_crank0_joint") - start["left_crank0_joint"]) / (2 * math.pi)
    return {
        "motor_revolutions": motor_revs,
        "rate_ratio": ratios,
        "max_rate_error": max(abs(r - 1.0) for r in ratios.values()),
        "min_crank_speed_rad_s": min(min_vel.values()),
        "any_reversed": any(reversed_.values()),
        **out,
    }


def measure_tail(sim: Sim, angles=(-0.47, 0.0, 0.26), hold: float = 2.0) -> dict:
    """The tail servo holding each commanded angle: error at the end of each hold."""
    sim.reset()
    errors = {}
    for a in angles:
        sim.set_ctrl(tail=a)
        sim.run(hold)
        errors[f"{a:+.2f}"] = sim.joint_qpos("tail_joint") - a
    return {"errors_rad": errors, "max_abs_error_rad": max(abs(e) for e in errors.values())}


def model_size(sim: Sim) -> dict:
    """nv, constraint rows and contacts of the standing robot, and the timestep."""
    sim.reset()
    sim.run(1.0)
    m, d = sim.model, sim.data
    mujoco.mj_forward(m, d)
    return {
        "timestep_s": float(m.opt.timestep),
        "substeps_per_0.1s": int(round(0.1 / m.opt.timestep)),
        "nq": int(m.nq),
        "nv": int(m.nv),
        "nbody": int(m.nbody),
        "neq": int(m.neq),
        "nu": int(m.nu),
        "nefc_standing": int(d.nefc),
        "ncon_standing": int(d.ncon),
        "total_mass_kg": float(np.sum(m.body_mass)),
    }


def measure_mjx_loop_gap(
    scene: Path | str | None = None, seconds: float = 3.0, impl: str = "jax"
) -> dict:
    """Largest loop gap in MJX (same options as the MJCF) while walking, then turning.

    ``impl="warp"`` measures MJX's MuJoCo Warp implementation (a different solver code, the
    fast one on GPUs) the same way; its keys say ``warp`` instead of ``mjx``.
    """
    import jax
    import jax.numpy as jnp
    from mujoco import mjx

    from scorpion_mjx.envs.physics_mjx import MjxPhysics

    sim = Sim.load(scene)
    m = sim.model
    mask = (m.eq_type == mujoco.mjtEq.mjEQ_CONNECT) & (m.eq_objtype == mujoco.mjtObj.mjOBJ_SITE)
    a, b = jnp.asarray(m.eq_obj1id[mask]), jnp.asarray(m.eq_obj2id[mask])
    ml, mr = sim.actuator("motor_left"), sim.actuator("motor_right")
    n = int(round(seconds / m.opt.timestep))
    ctrl = np.zeros((2 * n, m.nu), dtype=np.float32)
    ctrl[:n, [ml, mr]] = MOTOR_SPEED
    ctrl[n:, ml], ctrl[n:, mr] = MOTOR_SPEED, -MOTOR_SPEED
    physics = MjxPhysics(m, substeps=1, impl=impl)  # MuJoCo Warp's buffers and flags set up
    mx = physics.model
    dx = physics.init(sim.data.qpos, sim.data.qvel, sim.data.ctrl)

    @jax.jit
    def rollout(dx, ctrl):
        def body(d, u):
            d = mjx.step(mx, d.replace(ctrl=u))
            gap = jnp.max(jnp.linalg.norm(d.site_xpos[a] - d.site_xpos[b], axis=-1))
            return d, (gap, jnp.all(jnp.isfinite(d.qpos)))

        return jax.lax.scan(body, dx, ctrl)

    final, (gaps, finite) = rollout(dx, jnp.asarray(ctrl))
    gaps = np.asarray(gaps)
    key = "mjx" if impl == "jax" else impl
    return {
        f"{key}_max_loop_gap_mm": 1000 * float(np.max(gaps)),
        f"{key}_finite": bool(np.all(np.asarray(finite))),
        f"{key}_walk_dx_cm": 100 * float(np.asarray(final.qpos)[0] - sim.data.qpos[0]),
    }


def measure_all(scene: Path | str | None = None, mjx: bool = False, warp: bool = False) -> dict:
    sim = Sim.load(scene)
    out = {
        "names": measure_names(sim),
        "size": model_size(sim),
        "stand": measure_stand(sim),
        "walk_forward": measure_walk(sim, MOTOR_SPEED),
        "walk_backward": measure_walk(sim, -MOTOR_SPEED),
        "turn": measure_turn(sim),
        "cranks": measure_crank_rates(sim),
        "tail": measure_tail(sim),
    }
    gaps = [
        v["max_loop_gap_mm"] for v in out.values() if isinstance(v, dict) and "max_loop_gap_mm" in v
    ]
    out["max_loop_gap_mm"] = max(gaps)
    if mjx:
        out["mjx"] = measure_mjx_loop_gap(scene)
    if warp:
        out["warp"] = measure_mjx_loop_gap(scene, impl="warp")
    return out


@contextlib.contextmanager
def _stdout_to_stderr() -> Iterator[None]:
    """Send everything written to stdout meanwhile to stderr, at the file-descriptor level.

    NVIDIA Warp logs its start-up and every kernel module it loads to stdout (Python prints and
    native printf alike), which would corrupt the JSON this tool prints there.
    """
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        os.dup2(2, 1)
        with contextlib.redirect_stdout(sys.stderr):
            yield
    finally:
        sys.stdout.flush()
        os.dup2(saved, 1)
        os.close(saved)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description="Print the robot's physics acceptance figures.")
    ap.add_argument("--scene", default=None, help="scene MJCF (default: models/mjcf/scene.xml)")
    ap.add_argument("--mjx", action="store_true", help="also measure the loop gap in MJX")
    ap.add_argument(
        "--warp",
        action="store_true",
        help="also measure it on MJX's MuJoCo Warp implementation (needs the [warp] extra)",
    )
    ap.add_argument(
        "--json",
        action="store_true",
        help="print JSON only (the default; other output, e.g. Warp's log, goes to stderr)",
    )
    args = ap.parse_args(argv)
    with _stdout_to_stderr():
        res = measure_all(args.scene, mjx=args.mjx, warp=args.warp)
    print(json.dumps(res, indent=2, default=float))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
