"""Run an exported ONNX model or C header and compare it with ``Policy`` (``--check N``).

The ONNX model runs in onnxruntime; the C header is compiled by the system C compiler (``$CC``,
else ``gcc``, else ``cc``) as strict C99 (``-std=c99 -pedantic -Wall -Wextra -Werror``) into a
shared library called through ctypes. Both take float32 observations, as a firmware would;
``Policy`` computes in float64, so the difference is the export's float32 rounding.
"""

from __future__ import annotations

import ctypes
import os
import shutil
import subprocess
import tempfile
from collections.abc import Callable

import numpy as np

from scorpion_mjx.export.errors import ExportError
from scorpion_mjx.policy import Policy

#: Largest |exported - Policy| accepted per action entry.
TOLERANCE = 1e-5
CFLAGS = ("-std=c99", "-pedantic", "-Wall", "-Wextra", "-Werror", "-O2")


def sample_observations(policy: Policy, n: int, seed: int = 0) -> np.ndarray:
    """``n`` float32 observations: half near the normaliser's (mean +- 3 std), half in [-3, 3]."""
    rng = np.random.default_rng(seed)
    k = policy.observation_size
    near = policy.obs_mean + policy.obs_std * rng.normal(size=(n // 2, k)) * 3.0
    wide = rng.uniform(-3.0, 3.0, size=(n - n // 2, k))
    return np.concatenate([near, wide]).astype(np.float32)


def c_compiler() -> str | None:
    """Path of ``$CC``, ``gcc`` or ``cc``, whichever is found first (None if none)."""
    for name in (os.environ.get("CC"), "gcc", "cc"):
        if name and shutil.which(name):
            return shutil.which(name)
    return None


def onnx_actions(path: str | os.PathLike, obs: np.ndarray) -> np.ndarray:
    """Actions of the ONNX model at ``path`` for a batch of observations (onnxruntime)."""
    try:
        import onnxruntime as ort
    except ImportError as exc:
        raise ExportError(
            "checking an ONNX model needs onnxruntime: pip install 'scorpion_mjx[onnx]'"
        ) from exc
    sess = ort.InferenceSession(os.fspath(path), providers=["CPUExecutionProvider"])
    return sess.run(["action"], {"observation": np.asarray(obs, dtype=np.float32)})[0]


_WRAPPER = """#define SCORPION_POLICY_API
#include "{header}"
void scorpion_policy_batch(const float *obs, float *action, int n);
void scorpion_policy_batch(const float *obs, float *action, int n)
{{
    int k;
    for (k = 0; k < n; ++k) {{
        scorpion_policy(obs + k * SCORPION_POLICY_OBS_SIZE,
                        action + k * SCORPION_POLICY_ACTION_SIZE);
    }}
}}
"""


def compile_c_header(
    header: str | os.PathLike, workdir: str | os.PathLike, cc: str | None = None
) -> Callable[[np.ndarray], np.ndarray]:
    """Compile ``header`` into ``workdir``; return ``obs batch -> actions`` through ctypes."""
    cc = cc or c_compiler()
    if cc is None:
        raise ExportError("checking a C header needs a C compiler (gcc or cc, or set $CC)")
    header = os.path.abspath(os.fspath(header))
    src = os.path.join(os.fspath(workdir), "scorpion_policy_check.c")
    lib = os.path.join(os.fspath(workdir), "libscorpion_policy_check.so")
    with open(src, "w") as fh:
        fh.write(_WRAPPER.format(header=header.replace("\\", "/")))
    res = subprocess.run(
        [cc, *CFLAGS, "-shared", "-fPIC", src, "-o", lib, "-lm"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    if res.returncode != 0:
        raise ExportError(f"{cc} could not compile {header}:\n{res.stderr.strip()}")
    fn = ctypes.CDLL(lib).scorpion_policy_batch
    fn.restype = None
    n_obs = _define(header, "SCORPION_POLICY_OBS_SIZE")
    n_act = _define(header, "SCORPION_POLICY_ACTION_SIZE")
    ptr = ctypes.POINTER(ctypes.c_float)

    def run(obs: np.ndarray) -> np.ndarray:
        obs = np.ascontiguousarray(obs, dtype=np.float32).reshape(-1, n_obs)
        out = np.zeros((len(obs), n_act), dtype=np.float32)
        fn(obs.ctypes.data_as(ptr), out.ctypes.data_as(ptr), ctypes.c_int(len(obs)))
        return out

    return run


def _define(header: str, name: str) -> int:
    with open(header) as fh:
        for line in fh:
            parts = line.split()
            if parts[:2] == ["#define", name] and len(parts) == 3:
                return int(parts[2])
    raise ExportError(f"{header} defines no {name}: not a scorpion_mjx policy header")


def max_error(policy: Policy, path: str | os.PathLike, fmt: str, n: int, seed: int = 0) -> float:
    """Largest |exported action - ``policy`` action| over ``n`` sampled observations."""
    obs = sample_observations(policy, n, seed)
    if fmt == "onnx":
        got = onnx_actions(path, obs)
    elif fmt == "c":
        with tempfile.TemporaryDirectory(prefix="scorpion-check-") as tmp:
            got = compile_c_header(path, tmp)(obs)
    else:
        raise ExportError(f"--check runs onnx and c exports, not {fmt!r}")
    return float(np.max(np.abs(got - policy(obs))))
