#!/usr/bin/env bash
# Device call: physics validity on uneven ground on the GPU (NaN, bad acceleration, loop gap
# >= 1 mm under random actions over the randomization range, 5 rad/s), 1,048,576 env steps
# each: MuJoCo Warp on rough ground, MJX-JAX on rough ground, MuJoCo Warp on the step field.
# MuJoCo Warp at 1,024 envs: at 4,096 its heightfield collision asked for 5.3 GB more than
# the card had left (2026-12-22). Since 2026-12-22 the terrain variant keeps the floor plane
# under its heightfield patch (scenarios/terrain.py), which these figures are to confirm.
# Usage (after call 1, carry .gpuwB): TOTAL=330 bash docs/gpu/terrain_validity.sh
source docs/gpu/lib.sh
step warp-rough 120 python -m scorpion_mjx.bench.validity --engine warp --num-envs 1024 --env-steps 1048576 \
  --terrain rough --out "$R/validity-warp-rough.json" --note "MuJoCo Warp on rough terrain, floor plane under the patch"
step mjx-rough 150 python -m scorpion_mjx.bench.validity --engine mjx --num-envs 4096 --env-steps 1048576 \
  --terrain rough --out "$R/validity-mjx-rough.json" --note "MJX-JAX on rough terrain, floor plane under the patch"
step warp-steps 120 python -m scorpion_mjx.bench.validity --engine warp --num-envs 1024 --env-steps 1048576 \
  --terrain steps --out "$R/validity-warp-steps.json" --note "MuJoCo Warp on the step field, floor plane under the patch"
log done; pack
