"""PyBullet engine: the scorpion URDF with its ``<loop_joint>`` closures, one env per process.

PyBullet has no batched stepping: each env is its own physics client (``p.DIRECT``) stepped
by ``p.stepSimulation``; ``num_envs > 1`` runs that many processes at once (one per core at
most) and sums their rates.

The model: ``models/urdf/scorpion.urdf`` loaded with ``URDF_USE_INERTIA_FROM_FILE``; every
``<loop_joint>`` (a top-level element PyBullet's parser ignores) is closed with a
``JOINT_POINT2POINT`` constraint between its two links. PyBullet's link frames (and
``createConstraint``'s pivots) are the links' *inertial* frames, so each URDF link-frame point
is converted into its link's inertial frame first. Actuators follow the MJCF's: the crank
motors are velocity servos, tail and claws position servos, each limited to the MJCF's force
range (PyBullet's constraint-based joint motors; explicit PD torques at 5 ms are unstable on
these light links). Every other joint is passive (its default motor switched off). Timestep,
gravity and the floor's friction are the MJCF scene's; the starts and controls are the
waypoint env's (``env.reset``, ``env.controls``), passed in as arrays.
"""

from __future__ import annotations

import multiprocessing as mp
import time
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from scorpion_mjx.bench.common import (
    ACTION_ENVS,
    base_record,
    control_table,
    cpu_count,
    log,
    make_bench_env,
    peak_memory,
    start_states,
    timed_calls,
)

#: Max force (N) of each loop-closing point-to-point constraint.
LOOP_MAX_FORCE = 1000.0
#: PyBullet's sequential-impulse iterations per step. At the model's 1/150 s timestep 50 left
#: a loop gap of 5.6 mm after 1 s of walking; 100 keeps it under the test's 5 mm.
SOLVER_ITERATIONS = 100


def _floats(text: str | None) -> tuple[float, float, float]:
    if not text:
        return (0.0, 0.0, 0.0)
    x, y, z = (float(v) for v in text.split())
    return (x, y, z)


@dataclass(frozen=True)
class Loop:
    name: str
    link1: str
    link2: str
    #: The closure point in each link's URDF frame.
    xyz1: tuple[float, float, float]
    xyz2: tuple[float, float, float]


def parse_loops(path: str | Path) -> list[Loop]:
    """The URDF's ``<loop_joint>`` closures (PyBullet's parser skips them). The links' inertial
    frames the pivots need come from PyBullet itself (:class:`BulletScorpion`), not the URDF."""
    loops = []
    for lj in ET.parse(str(path)).getroot().findall("loop_joint"):
        l1, l2 = lj.find("link1"), lj.find("link2")
        loops.append(
            Loop(
                name=lj.get("name"),
                link1=l1.get("link"),
                link2=l2.get("link"),
                xyz1=_floats(l1.get("xyz")),
                xyz2=_floats(l2.get("xyz")),
            )
        )
    return loops


def to_inertial_frame(point: Any, inertial: tuple[np.ndarray, np.ndarray]) -> np.ndarray:
    """A point given in a link's URDF frame, in that link's inertial frame (origin, rotation
    of the inertial frame in the link frame)."""
    origin, rot = inertial
    return rot.T @ (np.asarray(point, float) - origin)


@dataclass
class Actuator:
    name: str
    joint: str
    kind: str  # "velocity" or "position"
    force: float
    #: Target = gain * ctrl. MuJoCo's servo force is gainprm[0] * ctrl + bias, bias =
    #: -kv * speed (velocity) or -kp * angle (position), so its set point is
    #: gainprm[0] / kv * ctrl: 1 as built, less for a weakened motor (scenarios.WeakMotor).
    gain: float = 1.0


def mjcf_facts(model: Any = None) -> dict[str, Any]:
    """What the PyBullet copy takes from the MJCF scene: timestep, gravity, floor friction,
    actuators (joint, type, force limit, gain), joint names in qpos order.

    ``model``: a scene path (default: the package's scene) or a loaded ``mujoco.MjModel``
    (e.g. one a scenario has edited)."""
    import mujoco

    from scorpion_mjx.paths import scene_path

    if isinstance(model, mujoco.MjModel):
        m, where = model, "the MjModel"
    else:
        where = str(model or scene_path())
        m = mujoco.MjModel.from_xml_path(where)
    acts = []
    for i in range(m.nu):
        jid = int(m.actuator_trnid[i, 0])
        kind = "position" if m.actuator_biasprm[i, 1] != 0 else "velocity"
        force = float(np.max(np.abs(m.actuator_forcerange[i])))
        if not m.actuator_forcelimited[i] and not force:
            force = 1e3
        stiffness = -m.actuator_biasprm[i, 1 if kind == "position" else 2]
        gain = float(m.actuator_gainprm[i, 0] / stiffness) if stiffness else 1.0
        acts.append(
            Actuator(
                name=mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_ACTUATOR, i),
                joint=mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, jid),
                kind=kind,
                force=force,
                gain=gain,
            )
        )
    hinges = {}
    # Compare as ints: MuJoCo 4.1's ``mjtJoint`` is a pybind11 enum whose ``==`` against a
    # ``numpy.int32`` (what ``m.jnt_type[j]`` is) is False, so ``jnt_type[j] in (enum, ...)``
    # matched nothing and left this map (and so every leg joint in ``reset``) empty.
    one_dof = (int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE))
    for j in range(m.njnt):
        if int(m.jnt_type[j]) in one_dof:
            hinges[mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j)] = int(m.jnt_qposadr[j])
    free = sum(int(t) == int(mujoco.mjtJoint.mjJNT_FREE) for t in m.jnt_type)
    if 7 * free + len(hinges) != m.nq:
        raise ValueError(
            f"{where}: the PyBullet copy maps one free joint and 1-DoF "
            f"joints only; {m.nq - 7 * free - len(hinges)} qpos entries are of other joints"
        )
    floor = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "floor")
    friction = float(m.geom_friction[floor, 0]) if floor >= 0 else 1.0
    return {
        "timestep": float(m.opt.timestep),
        "gravity": [float(g) for g in m.opt.gravity],
        "friction": friction,
        "actuators": acts,
        "hinge_qposadr": hinges,
    }


class BulletScorpion:
    """One PyBullet client with the scorpion on a plane.

    Friction: Bullet combines two bodies' friction coefficients by their product (MuJoCo by
    their maximum), so the plane gets 1 and every robot link the floor's coefficient: each
    contact then has the MJCF's coefficient. ``solver`` (keyword arguments of
    ``setPhysicsEngineParameter``) adds to the timestep and iterations set here.
    """

    def __init__(
        self,
        urdf: str | Path | None = None,
        facts: dict[str, Any] | None = None,
        loop_max_force: float = LOOP_MAX_FORCE,
        solver: dict[str, Any] | None = None,
    ) -> None:
        import pybullet as p

        from scorpion_mjx.paths import urdf_path

        self.p = p
        self.urdf = Path(urdf or urdf_path())
        self.facts = facts or mjcf_facts()
        self.client = p.connect(p.DIRECT)
        cid = self.client
        p.setGravity(*self.facts["gravity"], physicsClientId=cid)
        p.setPhysicsEngineParameter(
            fixedTimeStep=self.facts["timestep"],
            numSubSteps=0,
            numSolverIterations=SOLVER_ITERATIONS,
            physicsClientId=cid,
        )
        if solver:
            p.setPhysicsEngineParameter(**solver, physicsClientId=cid)
        plane = p.createCollisionShape(p.GEOM_PLANE, physicsClientId=cid)
        self.plane = p.createMultiBody(0, plane, physicsClientId=cid)
        p.changeDynamics(self.plane, -1, lateralFriction=1.0, physicsClientId=cid)
        self.robot = p.loadURDF(
            str(self.urdf),
            basePosition=[0, 0, 0.2],
            flags=p.URDF_USE_INERTIA_FROM_FILE,
            physicsClientId=cid,
        )
        self.nj = p.getNumJoints(self.robot, physicsClientId=cid)
        self.joint_index: dict[str, int] = {}
        self.link_index: dict[str, int] = {
            p.getBodyInfo(self.robot, physicsClientId=cid)[0].decode(): -1
        }
        for j in range(self.nj):
            info = p.getJointInfo(self.robot, j, physicsClientId=cid)
            self.joint_index[info[1].decode()] = j
            self.link_index[info[12].decode()] = j
        for li in self.link_index.values():
            p.changeDynamics(
                self.robot, li, lateralFriction=self.facts["friction"], physicsClientId=cid
            )
        # Passive joints: switch off PyBullet's default velocity motors.
        p.setJointMotorControlArray(
            self.robot,
            list(range(self.nj)),
            p.VELOCITY_CONTROL,
            forces=[0.0] * self.nj,
            physicsClientId=cid,
        )
        # The inertial frames as PyBullet uses them: with off-diagonal inertia it rotates the
        # URDF's inertial frame onto the principal axes, so ask it rather than the URDF.
        self.inertial = {name: self._inertial_frame(li) for name, li in self.link_index.items()}
        self.loops = []
        for lp in parse_loops(self.urdf):
            a, b = self.link_index[lp.link1], self.link_index[lp.link2]
            pa = to_inertial_frame(lp.xyz1, self.inertial[lp.link1])
            pb = to_inertial_frame(lp.xyz2, self.inertial[lp.link2])
            c = p.createConstraint(
                self.robot, a, self.robot, b, p.JOINT_POINT2POINT, [0, 0, 0],
                pa.tolist(), pb.tolist(), physicsClientId=cid,
            )  # fmt: skip
            p.changeConstraint(c, maxForce=loop_max_force, physicsClientId=cid)
            self.loops.append((lp.name, a, b, pa, pb))
        missing = sorted(set(self.facts["hinge_qposadr"]) - set(self.joint_index))
        missing += sorted({a.joint for a in self.facts["actuators"]} - set(self.joint_index))
        if missing:
            raise ValueError(
                f"{self.urdf}: MJCF joints not in the URDF as PyBullet loads it: {missing}"
            )
        self.actuators = [(self.joint_index[a.joint], a) for a in self.facts["actuators"]]

    def _inertial_frame(self, li: int) -> tuple[np.ndarray, np.ndarray]:
        info = self.p.getDynamicsInfo(self.robot, li, physicsClientId=self.client)
        rot = np.array(self.p.getMatrixFromQuaternion(info[4])).reshape(3, 3)
        return np.array(info[3], float), rot

    # ------------------------------------------------------------------------------------
    def reset(self, qpos: np.ndarray) -> None:
        """Put the robot at an MJCF qpos (free joint: base-frame xyz + quaternion wxyz;
        hinges). PyBullet places the base by its inertial frame, so that is converted."""
        p, cid = self.p, self.client
        q = np.asarray(qpos, float)
        w, x, y, z = q[3:7]
        info = p.getDynamicsInfo(self.robot, -1, physicsClientId=cid)
        pos, orn = p.multiplyTransforms(q[:3].tolist(), [x, y, z, w], info[3], info[4])
        p.resetBasePositionAndOrientation(self.robot, pos, orn, physicsClientId=cid)
        p.resetBaseVelocity(self.robot, [0, 0, 0], [0, 0, 0], physicsClientId=cid)
        for name, adr in self.facts["hinge_qposadr"].items():
            p.resetJointState(
                self.robot, self.joint_index[name], float(q[adr]), 0.0, physicsClientId=cid
            )

    def apply(self, ctrl: np.ndarray) -> None:
        """Actuator controls (MJCF actuator order) as PyBullet joint motors."""
        p, cid = self.p, self.client
        for (j, act), u in zip(self.actuators, ctrl, strict=True):
            if act.kind == "velocity":
                p.setJointMotorControl2(
                    self.robot, j, p.VELOCITY_CONTROL, targetVelocity=act.gain * float(u),
                    force=act.force, physicsClientId=cid,
                )  # fmt: skip
            else:
                p.setJointMotorControl2(
                    self.robot, j, p.POSITION_CONTROL, targetPosition=act.gain * float(u),
                    force=act.force, physicsClientId=cid,
                )  # fmt: skip

    def step(self, ctrl: np.ndarray, substeps: int) -> None:
        self.apply(ctrl)
        for _ in range(substeps):
            self.p.stepSimulation(physicsClientId=self.client)

    def base_position(self) -> np.ndarray:
        return np.array(self.p.getBasePositionAndOrientation(self.robot, self.client)[0])

    def _frame(self, li: int) -> tuple[np.ndarray, np.ndarray]:
        p, cid = self.p, self.client
        if li == -1:
            pos, orn = p.getBasePositionAndOrientation(self.robot, physicsClientId=cid)
        else:
            st = p.getLinkState(self.robot, li, computeForwardKinematics=True, physicsClientId=cid)
            pos, orn = st[0], st[1]
        rot = np.array(p.getMatrixFromQuaternion(orn)).reshape(3, 3)
        return np.array(pos), rot

    def loop_gaps(self) -> np.ndarray:
        """Distance (m) between the two closure points of every loop."""
        gaps = []
        for _, a, b, pa, pb in self.loops:
            (p1, r1), (p2, r2) = self._frame(a), self._frame(b)
            gaps.append(float(np.linalg.norm((p1 + r1 @ pa) - (p2 + r2 @ pb))))
        return np.array(gaps)

    def close(self) -> None:
        try:
            self.p.disconnect(physicsClientId=self.client)
        except Exception:  # noqa: BLE001
            pass


# ----------------------------------------------------------------------------------------
# the benchmark
# ----------------------------------------------------------------------------------------
def _one_env(args: dict[str, Any], barrier: Any = None, out: Any = None) -> dict[str, Any]:
    """Set up one env, (wait for the others), run; returns timing and final state facts."""
    t0 = time.perf_counter()
    sim = BulletScorpion(args.get("urdf"), facts=args["facts"])
    sim.reset(args["qpos"])
    setup = time.perf_counter() - t0
    ctrls, substeps, cs = args["ctrls"], args["substeps"], args["control_steps"]
    t = {"t": 0}

    def call() -> None:
        for _ in range(cs):
            sim.step(ctrls[t["t"] % len(ctrls)], substeps)
            t["t"] += 1

    if barrier is not None:
        barrier.wait()
    w0 = time.perf_counter()
    call()
    warm = time.perf_counter() - w0
    calls, total = timed_calls(call, args["min_time_s"], warm)
    pos = sim.base_position()
    res = {
        "setup_s": setup,
        "warmup_s": warm,
        "calls": calls,
        "seconds": total,
        "finite": bool(np.all(np.isfinite(pos))),
        "max_gap_m": float(np.max(sim.loop_gaps())) if sim.loops else 0.0,
    }
    sim.close()
    if out is not None:
        out.put(res)
    return res


def _child(args: dict[str, Any], barrier: Any, out: Any) -> None:
    try:
        _one_env(args, barrier, out)
    except BaseException as exc:  # noqa: BLE001
        try:
            barrier.abort()
        except Exception:  # noqa: BLE001
            pass
        out.put({"error": f"{type(exc).__name__}: {exc}"})


def run_pybullet(
    num_envs: int,
    control_steps: int,
    seed: int = 0,
    min_time_s: float = 2.0,
    model_path: str | None = None,
) -> dict[str, Any]:
    import pybullet  # noqa: F401 - fail early if missing

    if num_envs > cpu_count():
        raise ValueError(
            f"pybullet: num_envs={num_envs} > {cpu_count()} cores; PyBullet has no batched "
            "stepping (one env per process, at most one process per core)"
        )
    rec = base_record(
        "pybullet",
        "PyBullet, 1 env/process",
        num_envs,
        threads=num_envs,
        message="PyBullet has no batched stepping: one env per process (p.DIRECT)",
        solver_iterations=SOLVER_ITERATIONS,
        loop_max_force_n=LOOP_MAX_FORCE,
    )
    t0 = time.perf_counter()
    env = make_bench_env("mujoco", model_path, nthread=1)
    rec["substeps"] = env.substeps
    rec["control_steps"] = control_steps
    qpos = np.asarray(start_states(env, num_envs, seed).pipeline_state.qpos, np.float64)
    ctrl_table = control_table(env, seed)  # (period, ACTION_ENVS, nu)
    env.physics.close()
    facts = mjcf_facts(model_path)
    if abs(facts["timestep"] * env.substeps - env.dt) > 1e-12:
        raise RuntimeError("timestep mismatch between the MJCF and the env")
    cases = [
        {
            "facts": facts,
            "qpos": qpos[i],
            "ctrls": ctrl_table[:, i % ACTION_ENVS],
            "substeps": env.substeps,
            "control_steps": control_steps,
            "min_time_s": min_time_s,
        }
        for i in range(num_envs)
    ]
    if num_envs == 1:
        results = [_one_env(cases[0])]
    else:
        ctx = mp.get_context("spawn")
        barrier, out = ctx.Barrier(num_envs), ctx.Queue()
        procs = [ctx.Process(target=_child, args=(c, barrier, out)) for c in cases]
        for pr in procs:
            pr.start()
        results = [out.get(timeout=3600) for _ in procs]
        for pr in procs:
            pr.join()
        errors = [r["error"] for r in results if "error" in r]
        if errors:
            raise RuntimeError("pybullet worker failed: " + errors[0])
    rec["setup_s"] = time.perf_counter() - t0
    rec["warmup_s"] = max(r["warmup_s"] for r in results)
    rec["timed_calls"] = min(r["calls"] for r in results)
    steps = sum(r["calls"] * control_steps for r in results)
    rate = sum(r["calls"] * control_steps / max(r["seconds"], 1e-9) for r in results)
    rec["timed_control_steps"] = steps // num_envs
    rec["run_s"] = max(r["seconds"] for r in results)
    rec["env_steps_per_s"] = rate
    rec["physics_steps_per_s"] = rate * env.substeps
    rec["nan_count"] = sum(not r["finite"] for r in results)
    rec["max_loop_gap_m"] = max(r["max_gap_m"] for r in results)
    rec["peak_mem_bytes"], rec["peak_mem_kind"] = peak_memory(use_jax=False)
    if num_envs > 1:
        rec["peak_mem_kind"] = "host maxrss (parent process; each env process is separate)"
    log(f"  max loop gap after the run: {1000 * rec['max_loop_gap_m']:.2f} mm")
    return rec
