#!/usr/bin/env bash
# Device call: the benchmark's decisive case (MuJoCo Warp at 16,384 envs beside C MuJoCo on all
# host cores), then the paper preset (the paper's observation and hyper-parameters) on the fast
# path, training seeds 0 and 1 side by side on the one GPU (their wall times are shared, so only
# their env steps count) to >= 50M env steps or the criterion.
# Usage: TOTAL=570 bash docs/gpu/bench_paper.sh   (carry .gpuwB; after call 1 or another call)
source docs/gpu/lib.sh
step bench 130 python -m scorpion_mjx.bench --engines warp,mujoco --num-envs 16384 --threads all \
  --case-timeout 110 --time-budget 120 --note "MuJoCo Warp (fused substeps) beside C MuJoCo, same host" --out "$R/bench.json"
l=$(left); W=$(( l - 20 ))
log "paper seeds 0 and 1 side by side, wall budget ${W}s each"
for s in 0 1; do
  timeout "$l" python train.py --preset paper --seed "$s" --runs-root "$R/runs" --name "paper-s$s" \
    --no-run-evals --criterion-check --stop-at-criterion --criterion-workers 3 \
    --num-timesteps 52428800 --num-evals 33 --no-evaluate --max-wall-s "$W" > "$R/paper-s$s.log" 2>&1 &
done
while [ "$(jobs -r | wc -l)" -gt 0 ]; do sleep 20; pack; done
log done; pack
