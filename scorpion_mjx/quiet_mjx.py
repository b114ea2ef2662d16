"""Keep MJX quiet about the optional NVIDIA Warp when it is not installed.

mujoco-mjx 4.1 runs ``print('Failed to import warp:', e)`` and
``print('Failed to import mujoco_warp:', e)`` when ``mujoco.mjx.warp`` is imported (by the
first ``from mujoco import mjx``) and ``warp-lang`` is absent. That is not an error: MuJoCo Warp
is the optional ``[warp]`` extra, and every feature that needs it says so when asked for.
To a newcomer running ``python train.py`` the two lines read as a failure, so
:func:`install` (called once by ``scorpion_mjx/__init__.py``, hence before any entry point
can import MJX) wraps the loading of ``mujoco.mjx.warp`` and drops exactly those lines when
the reason is that the module ``warp`` does not exist. Any other output of that import,
including a *broken* Warp install (``Failed to import warp: <another reason>``), still prints,
and exceptions propagate unchanged. Nothing is imported until MJX itself is.
"""

from __future__ import annotations

import contextlib
import importlib.abc
import importlib.machinery
import importlib.util
import io
import re
import sys
from collections.abc import Sequence
from types import ModuleType
from typing import Any

#: The module whose import prints the lines.
TARGET = "mujoco.mjx.warp"
#: A line it prints when warp-lang is absent (and only then).
ABSENT_LINE = re.compile(r"^Failed to import (warp|mujoco_warp): No module named '?warp[\w.']*$")


def is_absent_warp_line(line: str) -> bool:
    """True for MJX's "Failed to import ...: No module named 'warp'" notices."""
    return bool(ABSENT_LINE.match(line.strip()))


def filtered(text: str) -> str:
    """``text`` without MJX's absent-Warp notices (every other line kept, in order)."""
    return "".join(line for line in text.splitlines(keepends=True) if not is_absent_warp_line(line))


def _warp_importable() -> bool:
    try:
        return importlib.util.find_spec("warp") is not None
    except (ImportError, ValueError):
        return False


class _QuietLoader(importlib.abc.Loader):
    """Runs the real loader with stdout captured, then writes back all but the notices."""

    def __init__(self, loader: importlib.abc.Loader) -> None:
        self._loader = loader

    def create_module(self, spec: importlib.machinery.ModuleSpec) -> ModuleType | None:
        return self._loader.create_module(spec)

    def exec_module(self, module: ModuleType) -> None:
        buf = io.StringIO()
        try:
            with contextlib.redirect_stdout(buf):
                self._loader.exec_module(module)
        finally:
            sys.stdout.write(filtered(buf.getvalue()))

    def __getattr__(self, name: str) -> Any:  # get_source, get_filename, is_package, ...
        return getattr(self._loader, name)


class _QuietFinder(importlib.abc.MetaPathFinder):
    """Finds ``mujoco.mjx.warp`` as the other finders do and hands back a quiet loader."""

    def find_spec(
        self, fullname: str, path: Sequence[str] | None, target: ModuleType | None = None
    ) -> importlib.machinery.ModuleSpec | None:
        if fullname != TARGET or _warp_importable():
            return None
        spec = importlib.machinery.PathFinder.find_spec(fullname, path, target)
        if spec is None or spec.loader is None:
            return None
        spec.loader = _QuietLoader(spec.loader)
        return spec


def install() -> None:
    """Put the quiet finder first on ``sys.meta_path`` (once; a no-op once MJX is imported)."""
    if TARGET in sys.modules or any(isinstance(f, _QuietFinder) for f in sys.meta_path):
        return
    sys.meta_path.insert(0, _QuietFinder())
