# Shared by the device-call scripts in docs/gpu/ (sourced, not run). See docs/gpu/README.md.
# Each script writes everything under $OUT/r and re-packs it into $OUT/results.tgz after each
# step, so a call cut short by its time limit (or a machine taken back) still returns results.
set -u
T0=$(date +%s)
TOTAL=${TOTAL:-570}
R="$OUT/r"
mkdir -p "$R"
log() { echo "[$(( $(date +%s) - T0 ))s] $*" | tee -a "$R/chain.log"; }
pack() { tar -czf "$OUT/results.tgz" -C "$R" --exclude='*.tmp' . 2>/dev/null || true; }
left() { echo $(( TOTAL - ($(date +%s) - T0) - 15 )); }
# MuJoCo Warp's wheel is larger than one call may carry: call 1 leaves its first part in
# runs/warp.part, this call brings the rest in .gpuwB (docs/gpu/README.md).
SP=$(python -c 'import site; print(site.getsitepackages()[0])')
python -c 'import warp' 2>/dev/null || {
  [ -f runs/warp.part ] && [ -f .gpuwB/part ] && cat runs/warp.part .gpuwB/part | xz -d | tar -xf - -C "$SP" \
    && log "warp extracted into $SP"; }
# the few wheels that did not fit call 1 travel with the second part
python -c 'import trimesh, tensorboardX' 2>/dev/null || python -m pip install --no-deps -q .gpuwB/*.whl
if ! python -c 'import warp, mujoco.mjx, brax, yourdfpy, trimesh' 2>>"$R/chain.log"; then
  log "warp/mjx/brax missing: a fresh machine? run call 1 (docs/gpu/README.md) first"; pack; exit 3
fi
export PYTHONUNBUFFERED=1 XLA_PYTHON_CLIENT_PREALLOCATE=false
# re-pack every 10 s too, so a call cut mid-step still returns that step's log so far
( while sleep 10; do pack; done ) &
nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader >> "$R/chain.log" 2>&1
python -c 'import jax, mujoco, warp; print("jax", jax.__version__, "mujoco", mujoco.__version__, "warp", warp.__version__)' >> "$R/chain.log" 2>&1
# step NAME TIMEOUT_S CMD...: run one step (skipped when too little time is left, or when
# ONLY, a space-separated list of step names, is set and does not name it), log, pack.
step() {
  local name=$1 t=$2; shift 2; local l; l=$(left)
  if [ -n "${ONLY:-}" ] && [[ " $ONLY " != *" $name "* ]]; then log "skip $name (not in ONLY)"; return; fi
  if [ "$l" -lt 30 ]; then log "skip $name (${l}s left)"; return; fi
  [ "$t" -gt "$l" ] && t=$l
  log "start $name (timeout ${t}s): $*"
  timeout "$t" "$@" > "$R/$name.log" 2>&1
  log "end $name rc=$?"; pack
}
# cold NAME: fresh, empty JAX / MuJoCo Warp / CUDA caches for the next command, in this shell
cold() { export SCORPION_MJX_CACHE_DIR="$HOME/cache-$1/jax" WARP_CACHE_PATH="$HOME/cache-$1/warp" CUDA_CACHE_PATH="$HOME/cache-$1/cuda"; rm -rf "$HOME/cache-$1"; }
# warm NAME: the caches that run NAME filled
warm() { export SCORPION_MJX_CACHE_DIR="$HOME/cache-$1/jax" WARP_CACHE_PATH="$HOME/cache-$1/warp" CUDA_CACHE_PATH="$HOME/cache-$1/cuda"; }
