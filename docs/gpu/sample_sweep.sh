#!/usr/bin/env bash
# Device call: PPO layouts for sample efficiency, three training seeds each, all side by side on
# the one GPU (wall times shared: only env steps to the criterion count; the fast preset's own
# wall time comes from fast_levers.sh, run alone). Each run stops at the criterion, checked as
# fast_levers.sh checks it: the selection seed, then the confirm seeds (CONFIRM, default 4,5).
# WORKERS (default 2): criterion-check processes per run (six runs share the host's 16 cores).
# The first run starts alone and the rest STAGGER s later (default 40), so that MuJoCo Warp's
# modules are built once, into the kernel cache the others then load from, not by six
# processes at once.
# Usage: TOTAL=560 SETTINGS="base bonus" bash docs/gpu/sample_sweep.sh   (carry .gpuwB)
source docs/gpu/lib.sh
declare -A ARGS=(
  [u10]="--unroll-length 10"                                   # twice the updates per env step
  [e8]="--num-updates-per-batch 8"                             # twice the SGD epochs per batch
  [n4k]="--num-envs 4096 --batch-size 128"                     # half the envs, same minibatches
  [lr3]="--learning-rate 3e-4"
  [kl]="--desired-kl 0.01"                                     # adaptive-KL learning rate (RSL-RL's)
  [bonus]="--task reward_inside_bonus=0.02"                    # the robust presets' inside bonus
  [base]=""                                                    # the fast preset as it is
)
CONFIRM=${CONFIRM-4,5}
# each run stops 90 s before the call ends: its last criterion checks (~70 s with the confirm
# seeds on 2 workers) and its export (timings.json) must fit
l=$(left); W=$(( l - 90 ))
first=1
for k in ${SETTINGS:-base bonus}; do
  for s in 0 1 2; do
    # shellcheck disable=SC2086  # ARGS[k] is a list of options
    timeout "$l" python train.py --seed "$s" --runs-root "$R/runs" --name "sweep-$k-s$s" ${ARGS[$k]} \
      --criterion-workers "${WORKERS:-2}" --criterion-confirm-seeds "$CONFIRM" --no-evaluate \
      --max-wall-s "$W" > "$R/sweep-$k-s$s.log" 2>&1 &
    log "started sweep-$k-s$s: ${ARGS[$k]}"
    if [ "$first" = 1 ]; then first=0; sleep "${STAGGER:-40}"; l=$(left); W=$(( l - 90 )); fi
  done
done
while [ "$(jobs -r | wc -l)" -gt 1 ]; do sleep 20; pack; done
log done; pack
