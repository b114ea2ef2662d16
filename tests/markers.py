"""Pytest marks shared by several test files."""

import importlib.util

import pytest

from scorpion_mjx.paths import scene_path

#: Tests that step the real scorpion scene (``models/``), not the tests' stand-in.
needs_scene = pytest.mark.skipif(not scene_path().exists(), reason="needs the scorpion scene")

#: Tests of MJX's MuJoCo Warp implementation: run where warp-lang is installed (``.[warp]``;
#: it runs, slowly, on a CPU too), skipped in CI, which installs it not.
needs_warp = pytest.mark.skipif(
    importlib.util.find_spec("warp") is None,
    reason="MuJoCo Warp needs NVIDIA Warp (pip install '.[warp]')",
)


def warp_overflow_warnings(printed: str) -> list[str]:
    """The lines of captured output where MuJoCo Warp reports a buffer overflow.

    Warp prints those at run time ("nconmax overflow ...", "... please increase naconmax ...").
    Its kernel-load log ("Module ..._check_overflow... load on device 'cpu'", mujoco-mjx 4.1)
    also names overflow checks, so those lines are left out.
    """
    return [
        line
        for line in printed.splitlines()
        if "overflow" in line.lower() and not line.lstrip().startswith("Module ")
    ]
