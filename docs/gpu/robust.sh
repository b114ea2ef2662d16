#!/usr/bin/env bash
# Device call: `python train.py --preset robust` on one GPU (MuJoCo Warp chosen by itself), then
# the scenario table of its policy beside the shipped nominal policy and the heading baseline.
#
# The preset (since 2026-12-22: ~90 s imitating the heading controller on the host's CPU, then
# 1.97M env steps) should fit one call with its compile; if it does not, the run lives on the
# machine in runs/robust-s$SEED and every call continues it: the first call from
# cold caches (its compile time is the cold one), later calls with --resume on the caches the
# first filled, as long as the machine stays warm (a call within 30 s of the last). Each call
# copies the run directory (logs, progress.csv, checkpoints, criterion checks, policy.npz) to
# $OUT/r/runs as it goes.
# Once the run has trained its whole budget, the rest of that call (or the next call) goes to
# the scenario table in C MuJoCo (`evaluate.py --scenarios all`, 16 worker processes); cells are kept in
# runs/robust-s$SEED-table and an interrupted table resumes in the next call. TABLE=1 makes
# the table from the run's latest policy even if the run is not finished (a partial result:
# its env steps are in the policy's metadata).
# The PyBullet subset runs only if pybullet is installed (the carried wheels lack it): it
# needs no GPU; run it on a CPU host with the policy that comes back (docs/evaluation_scenarios.md).
#
# Usage (after call 1, carry .gpuwB): TOTAL=570 bash docs/gpu/robust.sh   and again within 30 s
# until chain.log says "table done". SEED=1 for another training seed. TRAIN_ARGS adds options
# to the first call's train.py (a resumed run keeps them: config.json), e.g.
# TRAIN_ARGS="--env-config privileged_critic=false" RUN_NAME=robust-plain-critic (the preset's
# critic without its own observation, the ablation of docs/training.md); give such a run its
# own RUN_NAME so the two runs keep apart.
source docs/gpu/lib.sh
SEED=${SEED:-0}
RUN=runs/${RUN_NAME:-robust}-s$SEED
TABLE_DIR=$RUN-table
BULLET_SCENARIOS=${BULLET_SCENARIOS:-nominal,friction,payload,lost_foot_left1,weak_motor_left,noise,latency}

finished() {  # the run has trained its whole budget: policy.npz at the target env steps
  python - "$RUN" <<'EOF'
import json, sys
from pathlib import Path
from scorpion_mjx.policy import Policy
run = Path(sys.argv[1])
if not (run / "policy.npz").is_file():
    sys.exit(1)
target = json.loads((run / "config.json").read_text())["layout"]["total_env_steps"]
steps = int(Policy.load(run / "policy.npz").metadata.get("training_env_steps", 0))
print(f"{run}: policy at {steps:,} of {target:,} env steps")
sys.exit(0 if steps >= target else 1)
EOF
}
save_run() { mkdir -p "$R/runs" && rm -rf "$R/runs/$(basename "$RUN")" && cp -r "$RUN" "$R/runs/"; pack; }

if ! finished >> "$R/chain.log" 2>&1; then
  # the wall budget leaves 75 s for the last criterion check to finish and the export
  budget=$(( $(left) - 20 ))
  if [ -d "$RUN/checkpoints" ]; then
    warm robust
    step robust-train "$budget" python train.py --resume "$RUN" --max-wall-s $(( budget - 75 ))
  else
    cold robust
    # shellcheck disable=SC2086  # TRAIN_ARGS is a list of options
    step robust-train "$budget" python train.py --preset robust --seed "$SEED" --run-dir "$RUN" \
      --max-wall-s $(( budget - 75 )) ${TRAIN_ARGS:-}
  fi
  save_run
  finished >> "$R/chain.log" 2>&1 || log "run not finished: call again within 30 s to continue it"
fi

# TRAIN_ONLY=1: train (or continue) and stop; the table and the cost benchmark run elsewhere
[ "${TRAIN_ONLY:-0}" = 1 ] && { log "done (TRAIN_ONLY)"; pack; exit 0; }
if finished >> "$R/chain.log" 2>&1 || [ "${TABLE:-0}" = 1 ]; then
  if [ -f "$RUN/policy.npz" ]; then
    step scenarios-mujoco "$(left)" python evaluate.py --scenarios all \
      --policy models/policies/scorpion_ppo.npz --policy "$RUN/policy.npz" \
      --engines mujoco --workers 16 --resume --quiet --out "$TABLE_DIR"
    [ -d "$TABLE_DIR" ] && mkdir -p "$R/table-mujoco" && cp -r "$TABLE_DIR"/. "$R/table-mujoco/"
    [ -f "$TABLE_DIR/scenario_table.json" ] && log "table done"
    if python -c 'import pybullet' 2>/dev/null; then
      step scenarios-pybullet "$(left)" python evaluate.py --scenario "$BULLET_SCENARIOS" \
        --policy models/policies/scorpion_ppo.npz --policy "$RUN/policy.npz" \
        --engines pybullet --runs 25 --workers 16 --resume --quiet --out "$TABLE_DIR-pybullet"
      [ -d "$TABLE_DIR-pybullet" ] && mkdir -p "$R/table-pybullet" \
        && cp -r "$TABLE_DIR-pybullet"/. "$R/table-pybullet/"
    else
      log "pybullet not installed here: run the PyBullet subset on a CPU host"
    fi
  fi
fi
# what the per-episode draws cost per env step on this GPU (MuJoCo Warp, the preset's batch)
COST=runs/robust-randomization-cost.json
if [ ! -f "$COST" ] && finished > /dev/null 2>&1; then
  step randomization-cost 240 python -m scorpion_mjx.bench.randomization_cost --num-envs 8192 \
    --mjx-impl warp --steps 50 --out "$COST"
fi
[ -f "$COST" ] && cp "$COST" "$R/"
log done; pack
