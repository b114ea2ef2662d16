#!/usr/bin/env bash
# Device call: `python train.py` (the fast preset, MuJoCo Warp chosen by itself) from cold caches,
# training seed 0; seed 0 again on the warm caches it filled; seed 0 from cold caches with XLA's
# GPU autotuning off (SCORPION_MJX_XLA_AUTOTUNE=0: that lever's measurement); then cold
# seeds 1 and 2 as time allows, and the physics-validity benchmark on MuJoCo Warp.
# Usage (after call 1): TOTAL=560 bash docs/gpu/fast_default.sh   (carry .gpuwB)
source docs/gpu/lib.sh
cold s0
step fast-s0 150 python train.py --seed 0 --runs-root "$R/runs" --name fast-s0 --max-wall-s 140
warm s0
step fast-s0-warm 80 python train.py --seed 0 --runs-root "$R/runs" --name fast-s0-warm --max-wall-s 75
cold s0-autotune-off
SCORPION_MJX_XLA_AUTOTUNE=0 step fast-s0-autotune-off 150 python train.py --seed 0 --runs-root "$R/runs" \
  --name fast-s0-autotune-off --max-wall-s 140
for s in 1 2; do
  cold "s$s"
  step "fast-s$s" 150 python train.py --seed "$s" --runs-root "$R/runs" --name "fast-s$s" --max-wall-s 140
done
step validity-warp 100 python -m scorpion_mjx.bench.validity --engine warp --num-envs 8192 --env-steps 1048576 \
  --out "$R/validity-warp.json" --note "MuJoCo Warp, random actions over the randomization range"
log done; pack
