#!/usr/bin/env bash
# Device call: the 2026-12-17 physics changes on a GPU. MuJoCo Warp at 16,384 envs beside C
# MuJoCo (all host cores) on the committed model, then on the model before the solver change
# to 6 Newton / 6 line-search iterations and loop solimp 0.99-0.995 (from git, commit a24d7b9:
# 4 / 4, 0.95-0.99), in one process each; then the physics-validity counts (NaN, bad
# acceleration, loop gap >= 1 mm) under random actions over the randomization range, >= 1e6 env
# steps each, on MuJoCo Warp and MJX-JAX, and on rough terrain (the old model's benchmark last).
# Usage (after call 1): TOTAL=560 bash docs/gpu/physics_fix.sh   (carry .gpuwB)
# The one figure still missing after 2026-12-22 (rough ground on the GPU; its MuJoCo Warp
# kernels outran a 100 s step compiling): ONLY=validity-warp-rough TOTAL=380 bash docs/gpu/physics_fix.sh
source docs/gpu/lib.sh
# the old model travels in .gpuwB/old/ (the machine has no git history): build_carry.sh puts it there
mkdir -p /tmp/old && cp .gpuwB/old/*.xml /tmp/old/ 2>/dev/null
step bench-new 130 python -m scorpion_mjx.bench --engines warp,mujoco --num-envs 16384 --threads all \
  --case-timeout 110 --time-budget 120 --note "committed model (6 / 6 solver iterations, loop solimp 0.99-0.995)" --out "$R/bench-new.json"
# the validity counts on MuJoCo Warp next: with little time left, these two steps are the figures
step validity-warp 100 python -m scorpion_mjx.bench.validity --engine warp --num-envs 16384 --env-steps 1048576 \
  --out "$R/validity-warp.json" --note "MuJoCo Warp, random actions over the randomization range"
# MJX-JAX third: the issue asks for its count as for MuJoCo Warp's (2026-12-22 order)
step validity-mjx 150 python -m scorpion_mjx.bench.validity --engine mjx --num-envs 16384 --env-steps 1048576 \
  --out "$R/validity-mjx.json" --note "MJX-JAX, random actions over the randomization range"
step validity-warp-rough 300 python -m scorpion_mjx.bench.validity --engine warp --num-envs 4096 --env-steps 1048576 \
  --terrain rough --out "$R/validity-warp-rough.json" --note "MuJoCo Warp on rough terrain"
# the before/after benchmark last: no figure of the issue depends on it; OLD=0 skips it
[ "${OLD:-1}" = 1 ] && [ -s /tmp/old/scene.xml ] && step bench-old 130 python -m scorpion_mjx.bench --engines warp,mujoco --num-envs 16384 \
  --threads all --model /tmp/old/scene.xml --case-timeout 110 --time-budget 120 \
  --note "model of a24d7b9 (4 / 4 solver iterations, loop solimp 0.95-0.99), same machine" --out "$R/bench-old.json"
log done; pack
