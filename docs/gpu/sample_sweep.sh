#!/usr/bin/env bash
# Device call: PPO layouts for sample efficiency, three training seeds each, all side by side on
# the one GPU (wall times shared: only env steps to the criterion count; the fast preset's own
# wall time comes from fast_default.sh, run alone). Each run stops at the criterion.
# WORKERS (default 2): criterion-check processes per run (six runs share the host's 16 cores).
# Usage: TOTAL=570 SETTINGS="u10 e8" bash docs/gpu/sample_sweep.sh   (carry .gpuwB)
source docs/gpu/lib.sh
declare -A ARGS=(
  [u10]="--unroll-length 10"                                   # twice the updates per env step
  [e8]="--num-updates-per-batch 8"                             # twice the SGD epochs per batch
  [n4k]="--num-envs 4096 --batch-size 128"                     # half the envs, same minibatches
  [lr3]="--learning-rate 3e-4"
  [kl]="--desired-kl 0.01"                                     # adaptive-KL learning rate (RSL-RL's)
)
l=$(left); W=$(( l - 20 ))
for k in ${SETTINGS:-u10 n4k}; do
  for s in 0 1 2; do
    timeout "$l" python train.py --seed "$s" --runs-root "$R/runs" --name "sweep-$k-s$s" ${ARGS[$k]} \
      --criterion-workers "${WORKERS:-2}" --no-evaluate --max-wall-s "$W" > "$R/sweep-$k-s$s.log" 2>&1 &
  done
done
while [ "$(jobs -r | wc -l)" -gt 0 ]; do sleep 20; pack; done
log done; pack
