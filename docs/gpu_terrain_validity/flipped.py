"""The robot rolled by ROLL degrees about its long axis (180: turned over, 90: on its side),
its base box 1 mm above a flat heightfield (the step field at 0.1 mm), motors still: C MuJoCo
against MuJoCo Warp (the CPU device will do). Prints how deep the base box dips below z = 0,
the largest loop gap, and Warp's overflow flags (docs/physics_validity.md, 2026-12-25).
Run: python docs/gpu_terrain_validity/flipped.py [ROLL]"""

import json
import sys
import time
from types import SimpleNamespace

import jax
import jax.numpy as jnp
import mujoco
import numpy as np
from mujoco import mjx
from mujoco.mjx.third_party.mujoco_warp._src.types import OverflowType

from scorpion_mjx import scenarios as sc
from scorpion_mjx import task
from scorpion_mjx.bench import validity as V
from scorpion_mjx.envs.physics_mjx import (
    _quiet_iteration_limit,
    warp_buffer_sizes,
    warp_ready_model,
)
from scorpion_mjx.paths import scene_path

SUBSTEPS = 300  # 2 s
ROLL_DEG = float(sys.argv[1]) if len(sys.argv) > 1 else 180.0

m = sc.load_mj_model(scene_path(), sc.StepField(height_cm=0.01))
m.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_AUTORESET)
lay = V.Layout(m, task.TaskConfig())
box = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "base_collision")
signs = np.array([[i, j, k] for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)])
corners = signs * m.geom_size[box]


def box_low(geom_xpos: np.ndarray, geom_xmat: np.ndarray) -> float:
    """The base box's lowest corner (m)."""
    rot = geom_xmat[box].reshape(3, 3)
    return float((geom_xpos[box] + corners @ rot.T)[:, 2].min())


def loop_gap(site_xpos: np.ndarray) -> float:
    g = site_xpos[lay.site_a] - site_xpos[lay.site_b]
    return float(np.sqrt((g * g).sum(1)).max())


# the home pose rolled about x, moved to (0.3, 0.3), its lowest box corner at z = 1 mm
a = lay.qadr
q0 = lay.home_qpos.copy()
flip, turned = np.zeros(4), np.zeros(4)
mujoco.mju_axisAngle2Quat(flip, np.array([1.0, 0.0, 0.0]), np.deg2rad(ROLL_DEG))
mujoco.mju_mulQuat(turned, flip, q0[a + 3 : a + 7])
q0[a + 3 : a + 7] = turned
q0[a : a + 2] = [0.3, 0.3]
d = mujoco.MjData(m)
d.qpos[:] = q0
mujoco.mj_forward(m, d)
q0[a + 2] += 0.001 - box_low(d.geom_xpos, d.geom_xmat)
ctrl = lay.controls(np.zeros((1, 3)), 5.0)[0]

d.qpos[:] = q0
d.qvel[:] = 0.0
d.ctrl[:] = ctrl
mujoco.mj_forward(m, d)
low_c, gap_c, contacts_c = [], [], 0
for _ in range(SUBSTEPS):
    mujoco.mj_step(m, d)
    low_c.append(box_low(d.geom_xpos, d.geom_xmat))
    gap_c.append(loop_gap(d.site_xpos))
    on_box = sum(box in (d.contact.geom1[j], d.contact.geom2[j]) for j in range(d.ncon))
    contacts_c = max(contacts_c, int(on_box))

mw = warp_ready_model(m)
model = _quiet_iteration_limit(mjx.put_model(mw, impl="warp"))
data = mjx.make_data(mw, impl="warp", **warp_buffer_sizes(mw, 1))
data = data.replace(qpos=jnp.asarray(q0, data.qpos.dtype), ctrl=jnp.asarray(ctrl, data.ctrl.dtype))
step = jax.jit(lambda dd: mjx.step(model, dd))
low_w, gap_w = [], []
t0 = time.time()
for _ in range(SUBSTEPS):
    data = step(data)
    low_w.append(box_low(np.asarray(data.geom_xpos), np.asarray(data.geom_xmat)))
    gap_w.append(loop_gap(np.asarray(data.site_xpos)))
bits = int(np.asarray(data._impl.overflow).ravel()[0])

for name, low, gap, extra in (
    ("C MuJoCo", low_c, gap_c, {"max_base_contacts": contacts_c}),
    ("MuJoCo Warp", low_w, gap_w, {
        "overflow": [f.name for f in OverflowType if f.value and bits & f.value == f.value],
        "device": str(jax.devices()[0]), "wall_s": round(time.time() - t0, 1)}),
):  # fmt: skip
    out = SimpleNamespace(
        engine=name,
        box_low_min_mm=round(min(low) * 1e3, 2),
        box_low_end_mm=round(low[-1] * 1e3, 2),
        max_loop_gap_mm=round(max(gap) * 1e3, 3),
        box_low_every_30_substeps_mm=[round(x * 1e3, 2) for x in low[::30]],
        **extra,
    )
    print(json.dumps(vars(out)))
