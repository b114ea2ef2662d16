#!/usr/bin/env bash
# Device call: `python train.py` (fast preset, MuJoCo Warp by itself) from cold caches for the
# training seeds in SEEDS, with the levers of issue "Fast by default" set by environment:
#   AUTOTUNE=0|1   XLA's GPU autotuning (SCORPION_MJX_XLA_AUTOTUNE; default 0 = off)
#   CONFIRM="4,5"  confirm seeds a checkpoint must pass too (--criterion-confirm-seeds; "" = none);
#                  one seed (4) would not have rejected either weak pick of 2026-12-17 (docs/results.md)
#   WORKERS=12     criterion-check worker processes (the host has 16 cores)
#   WALL=140       --max-wall-s of each run
#   WARM=1         then the first seed again on the caches its cold run filled (0 = skip)
#   BASELINE=0     1: then the first seed again from cold caches with the 2026-12-17 MuJoCo Warp
#                  warm-up (SCORPION_MJX_WARP_WARMUP=step: one step in a thread, modules built
#                  serially), to BASE_WALL s, the same machine's figure for the parallel build
# Usage (after call 1, carry .gpuwB): SEEDS="0 1" TOTAL=560 bash docs/gpu/fast_levers.sh
source docs/gpu/lib.sh
SEEDS=${SEEDS:-0 1 2}
AUTOTUNE=${AUTOTUNE:-0}
CONFIRM=${CONFIRM-4,5}
WORKERS=${WORKERS:-12}
WALL=${WALL:-140}
for s in $SEEDS; do
  cold "lever-s$s"
  SCORPION_MJX_XLA_AUTOTUNE=$AUTOTUNE step "fast-s$s" $(( WALL + 10 )) python train.py --seed "$s" \
    --runs-root "$R/runs" --name "fast-s$s" --max-wall-s "$WALL" \
    --criterion-confirm-seeds "$CONFIRM" --criterion-workers "$WORKERS"
done
if [ "${WARM:-1}" = 1 ]; then
  s=${SEEDS%% *}
  warm "lever-s$s"
  SCORPION_MJX_XLA_AUTOTUNE=$AUTOTUNE step "fast-s$s-warm" 80 python train.py --seed "$s" \
    --runs-root "$R/runs" --name "fast-s$s-warm" --max-wall-s 75 \
    --criterion-confirm-seeds "$CONFIRM" --criterion-workers "$WORKERS"
fi
if [ "${BASELINE:-0}" = 1 ]; then
  s=${SEEDS%% *}
  cold "lever-base-s$s"
  SCORPION_MJX_WARP_WARMUP=step SCORPION_MJX_XLA_AUTOTUNE=$AUTOTUNE step "fast-s$s-stepwarmup" \
    $(( ${BASE_WALL:-140} + 10 )) python train.py --seed "$s" --runs-root "$R/runs" \
    --name "fast-s$s-stepwarmup" --max-wall-s "${BASE_WALL:-140}" \
    --criterion-confirm-seeds "$CONFIRM" --criterion-workers "$WORKERS"
fi
log done; pack
