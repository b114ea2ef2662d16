"""PyBullet as a second referee: the paper's task on the paper's engine, behind ``ReplayEnv``.

:class:`BulletReplayEnv` is a :class:`~scorpion_mjx.replay.ReplayEnv` whose physics step
(``_advance``) runs PyBullet instead of C MuJoCo. Everything else is ReplayEnv's own code: the
start pose, the observation, action scaling, reward and termination (``scorpion_mjx.task``),
and a scenario's control and sensing path (latency, dead band, noise, yaw drift:
``scorpion_mjx.scenarios.SignalPath``). After every control step the PyBullet state is written
into the env's ``MjData`` (base pose, joint angles and speeds, time), so the task math reads
it exactly as it reads C MuJoCo's: there is no second copy of it.

The robot is the committed URDF (``bench.pybullet_engine.BulletScorpion``) with its
``<loop_joint>`` closures as point-to-point constraints, at the MJCF's timestep (1/150 s) with
100 solver iterations. The world is mirrored from the env's ``MjModel`` *after* a scenario
edited it, so a scenario is defined once (``scorpion_mjx.scenarios``) and PyBullet reads its
result:

=====================  ====================================================================
model field            PyBullet
=====================  ====================================================================
``geom_friction``      each link's lateral friction = max(link geom, floor) as MuJoCo
                       combines them; the floor gets 1 (Bullet multiplies the two)
``opt.gravity``        ``setGravity`` at every reset (a slope is a tilted gravity)
base mass/COM/inertia  the difference from the nominal base, as a point-mass link fixed to
                       the base (``scenarios.Payload`` is a point mass)
``geom_margin``        a foot with a margin < 0 (``scenarios.LostFoot``) stops colliding
                       with the floor
actuator gain/force    the servo's set point (gain / kv) and force limit
                       (``scenarios.WeakMotor``)
``site_pos``           a moved loop-closure point moves the constraint's pivot
                       (``scenarios.LegTolerance``)
terrain heightfield    a ``GEOM_HEIGHTFIELD`` of the same heights, spacing and placement
=====================  ====================================================================

A scenario that changes any other field raises :class:`BulletScenarioError` naming it
(MuJoCo's own solver settings, :data:`SOLVER_FIELDS`, excepted: PyBullet has its solver).

Not mirrored (PyBullet has no counterpart, or the paper's setup had none): MuJoCo's joint
armature and crank friction loss, soft contacts (``solref``/``solimp``); PyBullet's velocity
motors are constraints limited to the MJCF's force range, where MuJoCo's are ``kv = 3``
servos. These are the engine differences the referee measures.

How the loops are kept closed (:class:`BulletSettings`): the constraints' force is not the
limit (1 kN and 100 kN give the same gaps); Bullet's sequential-impulse solver runs out of
iterations when the feet scrub sideways (turning in place). ``BulletSettings()`` is the
paper's setup (1/150 s, 100 iterations: loops open ~2 mm walking, ~10 mm turning);
``SETTINGS["tight"]`` steps PyBullet 4 times per 1/150 s step, which keeps them under 1 mm
in both at ~4x the CPU time; more iterations or inner loop-constraint iterations close them
less per CPU second and slow the turn (numbers: ``docs/evaluation_scenarios.md``).
"""

from __future__ import annotations

import dataclasses
import math
import os
import tempfile
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from scorpion_mjx import scenarios, task
from scorpion_mjx.replay import ReplayEnv
from scorpion_mjx.scenarios.faults import LOST_FOOT_MARGIN


class BulletScenarioError(scenarios.ScenarioError):
    """A scenario that the PyBullet copy of the world cannot mirror."""


@dataclasses.dataclass(frozen=True)
class BulletSettings:
    """PyBullet's solver settings for the referee (the MJCF's timestep is kept).

    ``solver_iterations``: sequential-impulse iterations per step (the paper's setup: 100).
    ``non_contact_inner_iterations``: extra passes over the joint and loop constraints inside
    each iteration (PyBullet's ``numNonContactInnerIterations``; 1 = none).
    ``erp``: PyBullet's global error reduction of non-contact constraints (None: its default).
    ``sub_steps``: PyBullet's ``numSubSteps`` (0: one internal step per 1/150 s step).
    ``loop_max_force_n``: force limit of each loop's point-to-point constraint (N).
    """

    solver_iterations: int = 100
    non_contact_inner_iterations: int = 1
    erp: float | None = None
    sub_steps: int = 0
    loop_max_force_n: float = 1000.0

    def __post_init__(self) -> None:
        if self.solver_iterations < 1 or self.non_contact_inner_iterations < 1:
            raise ValueError("BulletSettings: iterations must be >= 1")
        if self.sub_steps < 0:
            raise ValueError("BulletSettings: sub_steps must be >= 0")
        if self.erp is not None and not 0.0 < self.erp <= 1.0:
            raise ValueError(f"BulletSettings: erp={self.erp} is outside (0, 1]")
        if not self.loop_max_force_n > 0:
            raise ValueError("BulletSettings: loop_max_force_n must be > 0")

    def solver_kwargs(self) -> dict[str, Any]:
        kw: dict[str, Any] = {
            "numSolverIterations": int(self.solver_iterations),
            "numSubSteps": int(self.sub_steps),
        }
        if self.non_contact_inner_iterations != 1:
            kw["numNonContactInnerIterations"] = int(self.non_contact_inner_iterations)
        if self.erp is not None:
            kw["erp"] = float(self.erp)
        return kw


#: Named settings (``evaluate.py --bullet-settings``).
SETTINGS: dict[str, BulletSettings] = {
    "paper": BulletSettings(),
    # 4 internal steps of 1/600 s per 1/150 s step: the loops < 1 mm walking and turning
    # (measured: docs/evaluation_scenarios.md) at ~4x the CPU time.
    "tight": BulletSettings(sub_steps=4),
}

#: The model fields a scenario may change for PyBullet to run it (see the module docstring).
MIRRORED_FIELDS: frozenset[str] = frozenset(
    {
        "geom_friction",
        "opt.gravity",
        "body_mass",
        "body_ipos",
        "body_inertia",
        "body_subtreemass",  # derived from body_mass, which is mirrored
        "geom_margin",
        "actuator_gainprm",
        "actuator_forcerange",
        "site_pos",
        "hfield_data",
        "geom_pos",
    }
)
#: MuJoCo solver settings a scenario may tune alongside its physics (a friction scenario
#: raising ``impratio`` so MuJoCo's friction cones hold): PyBullet has its own solver, so
#: they are not mirrored and do not stop a scenario from running.
SOLVER_FIELDS: frozenset[str] = frozenset({"opt.impratio", "opt._impl.impratio_invsqrt"})
#: Robot collision geoms are named after the URDF link that holds them: "<link>_collision".
COLLISION_SUFFIX = "_collision"


def changed_fields(model_path: str | os.PathLike, scenario: scenarios.Scenario) -> set[str]:
    """The model fields ``scenario`` edits (at load and at a reset), found by applying it to
    a fresh copy of the scene."""
    parts = list(scenario.parts())
    terrains = [t for t in (p.terrain() for p in parts) if t is not None]
    probe = (
        scenarios.terrain_model(model_path, terrains[0])
        if terrains
        else mujoco.MjModel.from_xml_path(str(model_path))
    )
    changed = set(scenarios.apply_to_mj_model(probe, scenario))
    if terrains:
        changed |= {"hfield_data", "geom_pos"}
    if scenario.has_episode_model:
        start = scenarios.EpisodeStart(yaw=0.3, xy_cm=np.array([10.0, 20.0]), target_cm=np.zeros(2))
        changed |= set(scenarios.apply_episode_to_mj_model(probe, scenario, start))
    return changed


def check_supported(model_path: str | os.PathLike, scenario: scenarios.Scenario) -> None:
    """Raise :class:`BulletScenarioError` if PyBullet cannot mirror what ``scenario`` does."""
    extra = sorted(changed_fields(model_path, scenario) - MIRRORED_FIELDS - SOLVER_FIELDS)
    if extra:
        raise BulletScenarioError(
            f"PyBullet cannot run scenario {scenario.label()}: it changes model field(s) "
            f"{extra}, which the PyBullet copy does not mirror (it mirrors "
            f"{sorted(MIRRORED_FIELDS)})"
        )


# --------------------------------------------------------------------------- the URDF
def _payload(model: mujoco.MjModel, nominal: mujoco.MjModel, base: int) -> tuple[float, Any]:
    """(mass kg, position m in the base frame) of the point mass that turns the nominal base
    into ``model``'s; (0, None) if the base is unchanged."""
    m0, m1 = float(nominal.body_mass[base]), float(model.body_mass[base])
    c0, c1 = nominal.body_ipos[base], model.body_ipos[base]
    dm = m1 - m0
    if abs(dm) < 1e-9:
        if not np.allclose(c0, c1) or not np.allclose(
            nominal.body_inertia[base], model.body_inertia[base]
        ):
            raise BulletScenarioError(
                "the scenario changes the base's centre of mass or inertia without a mass: "
                "the PyBullet copy mirrors a base change only as an added point mass"
            )
        return 0.0, None
    if dm < 0:
        raise BulletScenarioError(f"the scenario removes {-dm:.3g} kg from the base")
    return dm, (m1 * c1 - m0 * c0) / dm


def write_urdf(
    urdf: str | os.PathLike,
    out: str | os.PathLike,
    payload: tuple[float, Any] = (0.0, None),
    loop_offsets: dict[str, np.ndarray] | None = None,
) -> Path:
    """A copy of ``urdf`` with a payload link fixed to the base and the ``<link1>`` points of
    the named loops moved by ``loop_offsets`` (m, in link1's frame)."""
    tree = ET.parse(str(urdf))
    root = tree.getroot()
    for lj in root.findall("loop_joint"):
        delta = (loop_offsets or {}).get(lj.get("name"))
        if delta is not None:
            l1 = lj.find("link1")
            xyz = np.array([float(v) for v in l1.get("xyz", "0 0 0").split()]) + delta
            l1.set("xyz", " ".join(f"{v:.10g}" for v in xyz))
    mass, pos = payload
    if mass > 0:
        link = ET.SubElement(root, "link", name="scenario_payload")
        inertial = ET.SubElement(link, "inertial")
        ET.SubElement(inertial, "origin", xyz="0 0 0", rpy="0 0 0")
        ET.SubElement(inertial, "mass", value=f"{mass:.10g}")
        # A point mass; PyBullet needs a positive inertia, so a 1 mm ball's.
        i = 0.4 * mass * 1e-6
        ET.SubElement(
            inertial, "inertia", ixx=f"{i:.6g}", iyy=f"{i:.6g}", izz=f"{i:.6g}", ixy="0", ixz="0",
            iyz="0",
        )  # fmt: skip
        joint = ET.SubElement(root, "joint", name="scenario_payload_fixed", type="fixed")
        ET.SubElement(joint, "parent", link="base")
        ET.SubElement(joint, "child", link="scenario_payload")
        ET.SubElement(joint, "origin", xyz=" ".join(f"{v:.10g}" for v in pos), rpy="0 0 0")
    out = Path(out)
    tree.write(str(out))
    return out


# ----------------------------------------------------------------------- the env
class BulletReplayEnv(ReplayEnv):
    """:class:`~scorpion_mjx.replay.ReplayEnv` stepped by PyBullet (see the module docstring).

    ``loop_gap_stats()`` gives the loop-closure gaps since the last reset (measured after
    every control step). ``close()`` ends the PyBullet client.
    """

    def __init__(
        self,
        model_path: str | os.PathLike | None = None,
        task_config: task.TaskConfig | None = None,
        scenario: scenarios.Scenario | str | None = None,
        noise_seed: int = 0,
        settings: BulletSettings | None = None,
        urdf: str | os.PathLike | None = None,
    ) -> None:
        from scorpion_mjx.bench.pybullet_engine import BulletScorpion, mjcf_facts
        from scorpion_mjx.paths import urdf_path

        super().__init__(model_path, task_config, scenario, noise_seed)
        check_supported(self.model_path, self.scenario)
        self.settings = settings if settings is not None else BulletSettings()
        nominal = mujoco.MjModel.from_xml_path(str(self.model_path))
        base = self.robot.base_body
        payload = _payload(self.model, nominal, base)
        offsets = self._loop_offsets(nominal)
        src = Path(urdf) if urdf is not None else urdf_path()
        with tempfile.TemporaryDirectory(prefix="scorpion_bullet_") as tmp:
            if payload[0] > 0 or offsets:
                src = write_urdf(src, Path(tmp) / "scorpion.urdf", payload, offsets)
            facts = mjcf_facts(self.model)
            self.sim = BulletScorpion(
                src,
                facts=facts,
                loop_max_force=self.settings.loop_max_force_n,
                solver=self.settings.solver_kwargs(),
            )
        self.payload_kg = payload[0]
        # the ground: the plane, and a terrain variant's heightfield over it
        self._ground_bodies = [self.sim.plane]
        if self.robot.terrain_geom is not None:
            self._use_terrain()
        self._set_contacts()
        p, cid = self.sim.p, self.sim.client
        self._hinges = [
            (self.sim.joint_index[name], adr, int(self.model.jnt_dofadr[j]))
            for name, adr in self.sim.facts["hinge_qposadr"].items()
            for j in [mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_JOINT, name)]
        ]
        self._joint_ids = [j for j, _, _ in self._hinges]
        self._qadr = np.array([a for _, a, _ in self._hinges])
        self._dadr = np.array([d for _, _, d in self._hinges])
        info = p.getDynamicsInfo(self.sim.robot, -1, physicsClientId=cid)
        # Base link frame <- base inertial frame, to report the link (MJCF body) frame.
        self._com_in_link = np.asarray(info[3], float)
        self._inertial_to_link = p.invertTransform(info[3], info[4])
        self._gaps: list[float] = []

    # ------------------------------------------------------------------ building
    def _loop_offsets(self, nominal: mujoco.MjModel) -> dict[str, np.ndarray]:
        out = {}
        for e in range(self.model.neq):
            s = int(self.model.eq_obj1id[e])
            if int(self.model.eq_objtype[e]) != int(mujoco.mjtObj.mjOBJ_SITE):
                continue
            delta = self.model.site_pos[s] - nominal.site_pos[s]
            if np.any(np.abs(delta) > 0):
                out[mujoco.mj_id2name(self.model, mujoco.mjtObj.mjOBJ_EQUALITY, e)] = delta
        return out

    def _link_of_geom(self, g: int) -> int:
        name = mujoco.mj_id2name(self.model, mujoco.mjtObj.mjOBJ_GEOM, g) or ""
        link = name[: -len(COLLISION_SUFFIX)] if name.endswith(COLLISION_SUFFIX) else None
        if link is None or link not in self.sim.link_index:
            raise BulletScenarioError(
                f"collision geom {name!r} has no PyBullet link (expected '<link>"
                f"{COLLISION_SUFFIX}' naming a URDF link)"
            )
        return self.sim.link_index[link]

    def _set_contacts(self) -> None:
        """Friction per link as MuJoCo combines it, and feet that lost their contact."""
        p, cid, m = self.sim.p, self.sim.client, self.model
        floor_mu = max(float(m.geom_friction[g, 0]) for g in self.robot.floor_geoms)
        for ground in self._ground_bodies:
            p.changeDynamics(ground, -1, lateralFriction=1.0, physicsClientId=cid)
        self.lost_links = []
        for g in self.robot.robot_geoms:
            li = self._link_of_geom(g)
            mu = max(float(m.geom_friction[g, 0]), floor_mu)
            p.changeDynamics(self.sim.robot, li, lateralFriction=mu, physicsClientId=cid)
            if float(m.geom_margin[g]) <= LOST_FOOT_MARGIN / 2:
                for ground in self._ground_bodies:
                    p.setCollisionFilterPair(self.sim.robot, ground, li, -1, 0, physicsClientId=cid)
                self.lost_links.append(li)
            elif float(m.geom_margin[g]) < 0:
                raise BulletScenarioError(
                    f"geom {m.geom(g).name}: a contact margin of {m.geom_margin[g]} m; the "
                    "PyBullet copy mirrors only the lost foot's (no contact at all)"
                )

    def _use_terrain(self) -> None:
        """Add a heightfield of the model's terrain and move the plane to the model's floor
        (under the heightfield: ``scenarios.terrain``)."""
        p, cid, m = self.sim.p, self.sim.client, self.model
        g = self.robot.terrain_geom
        h = int(m.geom_dataid[g])
        nrow, ncol = int(m.hfield_nrow[h]), int(m.hfield_ncol[h])
        adr = int(m.hfield_adr[h])
        data = np.asarray(m.hfield_data[adr : adr + nrow * ncol], float)
        rx, ry, sz, _ = (float(v) for v in m.hfield_size[h])
        if not np.allclose(m.geom_quat[g], [1, 0, 0, 0]):
            raise BulletScenarioError("terrain: a rotated heightfield geom is not mirrored")
        # MuJoCo: row r is y, column c is x, over [-rx, rx] x [-ry, ry]; the height of a
        # point is geom z + data * sz; each cell is split into two triangles along its
        # (x, y) -> (x + 1, y + 1) diagonal. Bullet: index x + y * rows, centred on its AABB,
        # z on the middle of its height range, cells split along the other diagonal. So
        # Bullet's grid is laid out turned by 90 deg about z (its local x along world y, its
        # local y along world -x), which puts its split on MuJoCo's diagonal: the same
        # triangles, not only the same grid points.
        grid = data.reshape(nrow, ncol)  # [y, x]
        local = grid[:, ::-1].T  # [local y = reversed world x, local x = world y]
        shape = p.createCollisionShape(
            p.GEOM_HEIGHTFIELD,
            meshScale=[2 * ry / (nrow - 1), 2 * rx / (ncol - 1), sz],
            heightfieldData=local.ravel().tolist(),
            numHeightfieldRows=nrow,
            numHeightfieldColumns=ncol,
            physicsClientId=cid,
        )
        gx, gy, gz = (float(v) for v in m.geom_pos[g])
        z = gz + sz * 0.5 * (data.min() + data.max())
        quarter = math.sqrt(0.5)
        terrain = p.createMultiBody(
            0,
            shape,
            basePosition=[gx, gy, z],
            baseOrientation=[0.0, 0.0, quarter, quarter],
            physicsClientId=cid,
        )
        floor = self.robot.floor_geom
        if floor is None or int(m.geom_type[floor]) != int(mujoco.mjtGeom.mjGEOM_PLANE):
            raise BulletScenarioError("terrain: the model has no floor plane under its terrain")
        p.resetBasePositionAndOrientation(
            self.sim.plane, [float(v) for v in m.geom_pos[floor]], [0.0, 0.0, 0.0, 1.0],
            physicsClientId=cid,
        )  # fmt: skip
        self._ground_bodies.append(terrain)

    # --------------------------------------------------------------------- state
    def _mirror_state(self) -> None:
        """PyBullet's state -> ``self.data`` (qpos, qvel; MuJoCo's conventions)."""
        p, cid, sim = self.sim.p, self.sim.client, self.sim
        pos, orn = p.getBasePositionAndOrientation(sim.robot, physicsClientId=cid)
        lin, ang = p.getBaseVelocity(sim.robot, physicsClientId=cid)
        lpos, lorn = p.multiplyTransforms(pos, orn, *self._inertial_to_link)
        a, d = self.base_qpos_adr, self.base_dof_adr
        q = self.data.qpos
        q[a : a + 3] = lpos
        q[a + 3 : a + 7] = (lorn[3], lorn[0], lorn[1], lorn[2])
        rot = np.array(p.getMatrixFromQuaternion(lorn)).reshape(3, 3)
        w = np.asarray(ang, float)
        # Free joint: linear velocity of the body origin (world), angular in the body frame.
        self.data.qvel[d : d + 3] = np.asarray(lin) + np.cross(w, -rot @ self._com_in_link)
        self.data.qvel[d + 3 : d + 6] = rot.T @ w
        states = p.getJointStates(sim.robot, self._joint_ids, physicsClientId=cid)
        q[self._qadr] = [s[0] for s in states]
        self.data.qvel[self._dadr] = [s[1] for s in states]
        # Poses of every body from these joints, so that what reads MjData (the renderer of
        # evaluation.video, a site or contact query) sees PyBullet's robot.
        mujoco.mj_kinematics(self.model, self.data)

    def _advance(self) -> bool:
        self.sim.step(self.data.ctrl, self.substeps)
        self.data.time += self.substeps * float(self.model.opt.timestep)
        self._mirror_state()
        self._gaps.append(float(np.max(self.sim.loop_gaps())) if self.sim.loops else 0.0)
        return False  # PyBullet reports no divergence: NaN and a flipped body still end a run

    def reset(
        self,
        seed: int | np.random.Generator | None = None,
        start_xy_cm: Sequence[float] | None = None,
        yaw: float | None = None,
        target_cm: Sequence[float] = (0.0, 0.0),
    ) -> np.ndarray:
        """ReplayEnv's reset (start pose, scenario's episode edits, control path), then the
        same state and gravity in PyBullet."""
        obs = super().reset(seed=seed, start_xy_cm=start_xy_cm, yaw=yaw, target_cm=target_cm)
        self.sim.p.setGravity(*map(float, self.model.opt.gravity), physicsClientId=self.sim.client)
        self.sim.reset(self.data.qpos)
        self.sim.apply(self.data.ctrl)
        self._gaps = []
        return obs

    def loop_gap_stats(self) -> dict[str, float | None]:
        """Largest loop gap (mm) after each control step since the reset: max and mean."""
        if not self._gaps:
            return {"loop_gap_max_mm": None, "loop_gap_mean_mm": None}
        g = 1000.0 * np.asarray(self._gaps)
        finite = g[np.isfinite(g)]
        return {
            "loop_gap_max_mm": float(finite.max()) if finite.size else None,
            "loop_gap_mean_mm": float(finite.mean()) if finite.size else None,
        }

    def close(self) -> None:
        self.sim.close()


# --------------------------------------------------------------------- gait check
#: The two gaits of the gait check: both motors forward, and turning in place (left back).
GAITS: dict[str, tuple[float, float, float]] = {"walk": (1.0, 1.0, 0.0), "turn": (-1.0, 1.0, 0.0)}


def mujoco_loop_gaps(env: ReplayEnv) -> float:
    """Largest distance (m) between the two sites of any site-based connect constraint."""
    m, d = env.model, env.data
    mujoco.mj_kinematics(m, d)
    worst = 0.0
    for e in range(m.neq):
        if int(m.eq_objtype[e]) == int(mujoco.mjtObj.mjOBJ_SITE):
            gap = d.site_xpos[m.eq_obj1id[e]] - d.site_xpos[m.eq_obj2id[e]]
            worst = max(worst, float(np.linalg.norm(gap)))
    return worst


def gait_check(env: ReplayEnv, seconds: float = 10.0, settle_s: float = 1.0) -> dict[str, Any]:
    """Walk straight and turn in place at full command from the origin, heading +x: speed
    (cm/s), yaw rate (rad/s, after ``settle_s`` or the first third) and the largest loop gap
    (mm) of each gait.

    Runs on a ``ReplayEnv`` (C MuJoCo) or a ``BulletReplayEnv`` alike, so the two engines
    are compared on the same commands."""
    steps = int(round(seconds / env.cfg.control_dt))
    settle = min(int(round(settle_s / env.cfg.control_dt)), steps // 3)
    out: dict[str, Any] = {"seconds": seconds}
    for gait, action in GAITS.items():
        env.reset(start_xy_cm=(0.0, 0.0), yaw=0.0)
        xy0 = env.base_xy_cm
        yaws, worst = [], 0.0
        for _ in range(steps):
            _, _, done, _ = env.step(np.asarray(action))
            if done:
                break
            yaws.append(env.yaw)
            if isinstance(env, BulletReplayEnv):
                worst = max(worst, env._gaps[-1])
            else:
                worst = max(worst, mujoco_loop_gaps(env))
        yaw = np.unwrap(np.asarray(yaws))
        n = len(yaws)
        rate = math.nan
        if n > settle + 1:
            rate = (yaw[-1] - yaw[settle]) / ((n - 1 - settle) * env.cfg.control_dt)
        out[gait] = {
            "speed_cm_s": float(np.linalg.norm(env.base_xy_cm - xy0) / (n * env.cfg.control_dt)),
            "yaw_rate_rad_s": float(rate),
            "loop_gap_max_mm": 1000.0 * worst,
            "completed": n == steps,
        }
    return out


#: Solver settings compared by :func:`settings_sweep` (docs/evaluation_scenarios.md).
SWEEP: dict[str, BulletSettings] = {
    "paper": BulletSettings(),
    "loop force 100 kN": BulletSettings(loop_max_force_n=1e5),
    "erp 0.8": BulletSettings(erp=0.8),
    "300 iterations": BulletSettings(solver_iterations=300),
    "2 sub-steps": BulletSettings(sub_steps=2),
    "4 sub-steps (tight)": SETTINGS["tight"],
    "inner 3": BulletSettings(non_contact_inner_iterations=3),
    "inner 3, erp 0.8": BulletSettings(non_contact_inner_iterations=3, erp=0.8),
    "inner 10": BulletSettings(non_contact_inner_iterations=10),
}


def settings_sweep(
    settings: dict[str, BulletSettings] | None = None,
    seconds: float = 10.0,
    model_path: str | os.PathLike | None = None,
) -> dict[str, Any]:
    """:func:`gait_check` under each of ``settings`` (default :data:`SWEEP`) and in C MuJoCo,
    with the CPU time (``time.process_time``, so a busy machine does not skew it) per
    simulated second."""
    import time

    out: dict[str, Any] = {}
    envs: dict[str, Any] = {"C MuJoCo": lambda: ReplayEnv(model_path)}
    for name, s in (settings or SWEEP).items():
        envs[name] = lambda s=s: BulletReplayEnv(model_path, settings=s)
    for name, make in envs.items():
        env = make()
        try:
            c0 = time.process_time()
            res = gait_check(env, seconds)
            res["cpu_s_per_sim_s"] = (time.process_time() - c0) / (2 * seconds)
            if isinstance(env, BulletReplayEnv):
                res["settings"] = dataclasses.asdict(env.settings)
            out[name] = res
        finally:
            getattr(env, "close", lambda: None)()
    return out


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m scorpion_mjx.evaluation.bullet_replay [--seconds S] [--out FILE.json]``:
    the solver-settings sweep (walk and turn in place; speed, yaw rate, loop gap, CPU time)."""
    import argparse
    import json

    ap = argparse.ArgumentParser(prog="python -m scorpion_mjx.evaluation.bullet_replay")
    ap.add_argument("--seconds", type=float, default=10.0, help="seconds per gait (default 10)")
    ap.add_argument("--out", default=None, help="write the results to this JSON file")
    a = ap.parse_args(argv)
    if not a.seconds > 0:
        ap.error("--seconds must be > 0")
    res = settings_sweep(seconds=a.seconds)
    print(f"{'':26} {'walk cm/s':>9} {'gap mm':>7} {'turn rad/s':>10} {'gap mm':>7} {'CPU':>6}")
    for name, r in res.items():
        w, t = r["walk"], r["turn"]
        print(
            f"{name:26} {w['speed_cm_s']:9.2f} {w['loop_gap_max_mm']:7.2f} "
            f"{t['yaw_rate_rad_s']:10.3f} {t['loop_gap_max_mm']:7.2f} {r['cpu_s_per_sim_s']:6.2f}"
        )
    if a.out:
        with open(a.out, "w") as fh:
            json.dump(res, fh, indent=2)
            fh.write("\n")
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
