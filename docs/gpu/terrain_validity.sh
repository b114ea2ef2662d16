#!/usr/bin/env bash
# Device call: physics validity on uneven ground on the GPU (NaN, bad acceleration, loop gap
# >= 1 mm under random actions over the randomization range, 5 rad/s), 1,048,576 env steps
# each. MuJoCo Warp at 1,024 envs: at 4,096 its heightfield collision asked for 5.3 GB more
# than an H100 had left (2026-12-22 morning), and at 1,024 for 203 MB more (afternoon): its CCD
# scratch was sized by 619 contact slots a world; since then by 12 CCD rows and 67 contacts
# (physics_mjx.warp_buffer_sizes; docs/physics_validity.md), 0.09 GB at 1,024 envs.
# Where it stands (2026-12-22, docs/physics_validity.md): with the floor plane under the
# heightfield patch, MuJoCo Warp on rough ground still had 5 env steps with a loop gap >= 1 mm
# (max 3.75 mm, one H200) and heightfield-collision overflows. This call names the worlds of
# those events (the record's "failures", new that day) and tries the solver budget: the same
# run on a copy of the scene with 50 Newton / 50 line-search iterations (C MuJoCo's rough-ground
# gaps were unconverged solves). Then MJX-JAX on rough ground (its 4,096-env run needed more
# than 150 s: 2,048 envs here) and MuJoCo Warp on the step field.
# Order (2026-12-25): the issue's figures first (MuJoCo Warp rough, MuJoCo Warp steps, MJX-JAX
# rough), then the 50 / 50-iteration copy only if the rough run had loop-gap events. Each
# failure in a record now says where the robot was (base height, up axis) and which MuJoCo
# Warp overflow flags its world had raised (HFIELD, ITERATIONS, ...).
# 2026-12-25 (one H200): the rough run spent its 170 s building modules one by one (two
# heightfield kernels ~58 s each), the step field stopped at 461,824 env steps (1 gap step,
# 3.12 mm), MJX-JAX at 319,488 (0 events). Since: the benchmark builds Warp's modules in
# parallel (the training warm-up), a step cut by its timeout (SIGTERM) still writes its record
# (complete: false), and MuJoCo Warp runs NUM_ENVS envs (default 1,024, which ran that day;
# 4,096 is untried since the buffer fix).
# Usage (after call 1, carry .gpuwB): TOTAL=560 bash docs/gpu/terrain_validity.sh
source docs/gpu/lib.sh
python - <<'EOF'
import mujoco
s = mujoco.MjSpec.from_file("models/mjcf/scene.xml")
s.option.iterations = s.option.ls_iterations = 50
open("models/mjcf/_scene_iter50.xml", "w").write(s.to_xml())
EOF
step warp-rough 170 python -m scorpion_mjx.bench.validity --engine warp --num-envs "${NUM_ENVS:-1024}" --env-steps 1048576 \
  --terrain rough --out "$R/validity-warp-rough.json" --note "MuJoCo Warp on rough terrain, floor plane under the patch"
step warp-steps 120 python -m scorpion_mjx.bench.validity --engine warp --num-envs "${NUM_ENVS:-1024}" --env-steps 1048576 \
  --terrain steps --out "$R/validity-warp-steps.json" --note "MuJoCo Warp on the step field, floor plane under the patch"
step mjx-rough 250 python -m scorpion_mjx.bench.validity --engine mjx --num-envs 2048 --env-steps 1048576 \
  --terrain rough --out "$R/validity-mjx-rough.json" --note "MJX-JAX on rough terrain, floor plane under the patch"
# the solver-budget diagnosis, only where the rough run had loop-gap events
if python -c 'import json, sys; sys.exit(json.load(open(sys.argv[1]))["gap_steps_over_limit"] == 0)' \
    "$R/validity-warp-rough.json" 2>/dev/null; then
  step warp-rough-iter50 120 python -m scorpion_mjx.bench.validity --engine warp --num-envs "${NUM_ENVS:-1024}" \
    --env-steps 1048576 --terrain rough --model models/mjcf/_scene_iter50.xml \
    --out "$R/validity-warp-rough-iter50.json" \
    --note "MuJoCo Warp on rough terrain, the scene with 50 / 50 solver iterations (diagnosis)"
fi
rm -f models/mjcf/_scene_iter50.xml
log done; pack
