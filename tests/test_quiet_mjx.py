"""A first run says nothing about the optional NVIDIA Warp (``scorpion_mjx.quiet_mjx``).

Each check runs a fresh interpreter in which ``import warp`` fails as it does where warp-lang
is not installed (a meta-path blocker raising ``No module named 'warp'``), so the checks hold
whether or not this machine has warp-lang.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from scorpion_mjx import quiet_mjx

REPO = Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.timeout(300)

BLOCK_WARP = """
import importlib.abc, sys
class _NoWarp(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path, target=None):
        if name == "warp" or name.startswith("warp."):
            raise {error}
        return None
sys.meta_path.insert(0, _NoWarp())
"""
ABSENT = 'ModuleNotFoundError(f"No module named {name!r}", name=name)'


def run_python(code: str) -> str:
    env = {**os.environ, "PYTHONPATH": str(REPO), "NPROC": "1", "JAX_PLATFORMS": "cpu"}
    proc = subprocess.run(
        [sys.executable, "-c", code],
        cwd=REPO,
        env=env,
        capture_output=True,
        text=True,
        timeout=240,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return proc.stdout + proc.stderr


def test_mjx_alone_prints_the_notices_where_warp_is_absent():
    """The blocker reproduces what users without warp-lang see (else the next test proves
    nothing)."""
    out = run_python(BLOCK_WARP.format(error=ABSENT) + "from mujoco import mjx\n")
    assert "Failed to import warp: No module named 'warp'" in out
    assert "Failed to import mujoco_warp: No module named 'warp'" in out


def test_entry_points_import_mjx_and_brax_without_warp_notices():
    code = BLOCK_WARP.format(error=ABSENT) + (
        "import runpy\n"
        "runpy.run_path('train.py', run_name='not_main')\n"  # the entry point's own imports
        "runpy.run_path('evaluate.py', run_name='not_main')\n"
        "import scorpion_mjx.envs, scorpion_mjx.training.runner\n"
        "from brax.training.agents.ppo import train\n"
        "from mujoco import mjx\n"
        "assert not mjx.warp.WARP_INSTALLED\n"
        "print('imported')\n"
    )
    out = run_python(code)
    assert "imported" in out
    assert "Failed to import" not in out, out


def test_a_broken_warp_install_is_still_reported():
    """Only the absent-module notice is dropped: another reason is a real problem."""
    broken = 'ImportError("libcuda.so.1: cannot open shared object file")'
    code = BLOCK_WARP.format(error=broken) + "import scorpion_mjx\nfrom mujoco import mjx\n"
    out = run_python(code)
    assert "Failed to import warp: libcuda.so.1: cannot open shared object file" in out


def test_the_filter_drops_only_the_absent_warp_notices():
    text = (
        "Failed to import warp: No module named 'warp'\n"
        "something else\n"
        "Failed to import mujoco_warp: No module named 'warp'\n"
        "Failed to import warp: DLL load failed\n"
    )
    assert quiet_mjx.filtered(text) == "something else\nFailed to import warp: DLL load failed\n"
