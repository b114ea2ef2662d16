"""Pytest marks shared by several test files."""

import importlib.util

import pytest

#: Tests of MJX's MuJoCo Warp implementation: run where warp-lang is installed (``.[warp]``;
#: it runs, slowly, on a CPU too), skipped in CI, which installs it not.
needs_warp = pytest.mark.skipif(
    importlib.util.find_spec("warp") is None,
    reason="MuJoCo Warp needs NVIDIA Warp (pip install '.[warp]')",
)
