#!/usr/bin/env bash
# Build, on the development machine, what the device calls carry (all git-ignored):
#   .gpuwheelsmin/  the wheels the GPU image lacks (mujoco, mujoco-mjx, brax, ...; ~19 MB)
#   .gpuwA/part     the first 44,400,000 bytes of MuJoCo Warp's package tree, xz'd
#   .gpuwB/part     the rest of it (warp-lang's wheel is ~150 MB: more than one call may carry)
# Takes ~2 min to download and 10-40 min of xz on a busy 2-core machine.
set -euo pipefail
root=$(git rev-parse --show-toplevel); cd "$root"
for d in .gpuwheelsmin .gpuwA .gpuwB; do grep -qx "/$d/" .git/info/exclude || echo "/$d/" >> .git/info/exclude; done
PYTHON=${PYTHON:-.venv/bin/python} bash ../shared/tools/gpu-wheels.sh --warp
rm -rf .gpuwheelsmin && mkdir .gpuwheelsmin && cp .gpuwheels/*.whl .gpuwheelsmin/
rm -f .gpuwheelsmin/glfw-* .gpuwheelsmin/pyopengl-*   # rendering only; keeps call 1 under 64 MiB
tmp=$(mktemp -d); cat .gpuwarp1/part .gpuwarp2/part .gpuwarp3/part .gpuwarp4/part > "$tmp/warp.whl"
mkdir "$tmp/tree" && (cd "$tmp/tree" && unzip -q ../warp.whl && tar -cf - . | xz -T2 -9 > ../tree.tar.xz)
mkdir -p .gpuwA .gpuwB
head -c 44400000 "$tmp/tree.tar.xz" > .gpuwA/part
tail -c +44400001 "$tmp/tree.tar.xz" > .gpuwB/part
# call 1 carries the tree too (~4 MB): three small wheels go with the second part instead
mv .gpuwheelsmin/trimesh-*.whl .gpuwheelsmin/simplejson-*.whl .gpuwheelsmin/tensorboardx-*.whl .gpuwB/
# the model before the 2026-12-17 physics change, for physics_fix.sh's before/after benchmark
mkdir -p .gpuwB/old && for f in scene.xml scorpion.xml; do git show a24d7b9:models/mjcf/$f > .gpuwB/old/$f; done
ls -la .gpuwA/part .gpuwB/part; du -sh .gpuwheelsmin; rm -rf "$tmp"
