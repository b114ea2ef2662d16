#!/usr/bin/env bash
# Device call: `python train.py` (the fast preset, MuJoCo Warp chosen by itself) from cold caches,
# training seeds 0, 1, 2 one after another, then seed 0 again on the warm caches; then the
# physics-validity benchmark on MuJoCo Warp (>= 1e6 env steps over the randomization range).
# Usage (after call 1): TOTAL=570 bash docs/gpu/fast_default.sh   (carry .gpuwB)
source docs/gpu/lib.sh
for s in 0 1 2; do
  cold "s$s"
  step "fast-s$s" 200 python train.py --seed "$s" --runs-root "$R/runs" --name "fast-s$s" --max-wall-s 190
done
warm s0
step fast-s0-warm 120 python train.py --seed 0 --runs-root "$R/runs" --name fast-s0-warm --max-wall-s 110
step validity-warp 120 python -m scorpion_mjx.bench.validity --engine warp --num-envs 8192 --env-steps 1048576 \
  --out "$R/validity-warp.json" --note "MuJoCo Warp, random actions over the randomization range"
log done; pack
