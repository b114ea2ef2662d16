"""C MuJoCo: under the validity benchmark's draws on a terrain, how often a robot geom meets
>= 50 heightfield prisms (MuJoCo Warp's HFIELD overflow), which geom, and the robot's pose
(docs/physics_validity.md, 2026-12-25). Run: python docs/gpu_terrain_validity/hfield_pairs.py
steps|rough ENV_STEPS [SEED]"""

import collections
import json
import sys
import time

import mujoco
import numpy as np

from scorpion_mjx import task
from scorpion_mjx.bench import validity as V
from scorpion_mjx.paths import scene_path

terrain = sys.argv[1]
env_steps = int(sys.argv[2])
seed = int(sys.argv[3]) if len(sys.argv) > 3 else 0
cfg = task.TaskConfig()
base = V.base_model(scene_path(), terrain)
lay = V.Layout(base, cfg)
spec = V.randomization(terrain)
rng = np.random.default_rng(seed)
hf = [g for g in range(base.ngeom) if base.geom_type[g] == mujoco.mjtGeom.mjGEOM_HFIELD][0]
names = {g: mujoco.mj_id2name(base, mujoco.mjtObj.mjOBJ_GEOM, g) for g in range(base.ngeom)}
stats = collections.Counter()
maxper = collections.Counter()
events = []
done = 0
t0 = time.time()
while done < env_steps:
    parts, m, d = V.draw_world(base, lay, spec, rng)
    for k in range(50):
        d.ctrl[:] = lay.controls(rng.uniform(-1, 1, size=(1, 3)), 5.0)[0]
        step_max = collections.Counter()
        gap = 0.0
        for _ in range(lay.substeps):
            mujoco.mj_step(m, d)
            c = collections.Counter()
            for i in range(d.ncon):
                g1, g2 = d.contact.geom1[i], d.contact.geom2[i]
                if hf in (g1, g2):
                    c[names[g2 if g1 == hf else g1]] += 1
            for n, v in c.items():
                step_max[n] = max(step_max[n], v)
            g = d.site_xpos[lay.site_a] - d.site_xpos[lay.site_b]
            gap = max(gap, float(np.sqrt((g * g).sum(1)).max()))
        done += 1
        for n, v in step_max.items():
            stats[n] += 1
            maxper[n] = max(maxper[n], v)
            if v >= 50:
                stats[n + ">=50"] += 1
        base_touch = step_max.get("base_collision", 0)
        if base_touch and len(events) < 30:
            events.append(
                {
                    "step": k,
                    "base_contacts": base_touch,
                    "up_z": float(d.xmat[lay.base_body][8]),
                    "gap_mm": gap * 1e3,
                    "scenario": [p.label() for p in parts],
                }
            )
        if gap >= 1e-3:
            stats["gap>=1mm"] += 1
print(
    json.dumps(
        {
            "terrain": terrain,
            "env_steps": done,
            "wall_s": time.time() - t0,
            "env_steps_touching": dict(stats),
            "max_contacts_per_pair": dict(maxper),
        },
        indent=1,
    )
)
print(json.dumps(events[:10], indent=1))
