"""JAX's persistent compilation cache, on by default for training, in a user cache directory.

Compiling the PPO training step is the largest fixed cost of a GPU run (tens of seconds to
minutes, measured in docs/results.md); with the cache a second run of the same configuration on
the same machine loads the compiled programs instead. Programs with host callbacks (the C MuJoCo
backend's ``pure_callback``) are never cached by JAX, so CPU runs gain little.

Where: ``$SCORPION_MJX_CACHE_DIR`` if set, else ``$XDG_CACHE_HOME/scorpion_mjx/jax`` (default
``~/.cache/scorpion_mjx/jax``). A ``JAX_COMPILATION_CACHE_DIR`` set by the user wins over both.
Off: ``--compile-cache off`` or ``SCORPION_MJX_COMPILE_CACHE=off``. MuJoCo Warp keeps its own
kernel cache (``~/.cache/warp``, or ``WARP_CACHE_PATH``), which Warp always uses.
"""

from __future__ import annotations

import os
from pathlib import Path

OFF_VALUES = ("off", "none", "0", "false", "no")


def default_cache_dir() -> Path:
    explicit = os.environ.get("SCORPION_MJX_CACHE_DIR")
    if explicit:
        return Path(explicit).expanduser()
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "scorpion_mjx" / "jax"


def resolve(setting: str | None) -> tuple[Path | None, str]:
    """(directory or None, why) for a ``compile_cache`` setting: "auto", "off" or a path."""
    env_switch = os.environ.get("SCORPION_MJX_COMPILE_CACHE", "").strip().lower()
    text = (setting or "auto").strip()
    if text.lower() in OFF_VALUES:
        return None, "off (--compile-cache off)"
    if env_switch in OFF_VALUES:
        return None, "off (SCORPION_MJX_COMPILE_CACHE)"
    if text.lower() != "auto":
        return Path(text).expanduser(), "--compile-cache"
    user = os.environ.get("JAX_COMPILATION_CACHE_DIR")
    if user:
        return Path(user).expanduser(), "JAX_COMPILATION_CACHE_DIR"
    return default_cache_dir(), "default"


def enable(setting: str | None = "auto") -> tuple[Path | None, str]:
    """Point JAX's persistent cache at the resolved directory (before anything compiles).

    Returns (directory or None, why). Every program that takes at least a second to compile is
    cached (JAX's default threshold), whatever its size.
    """
    import jax

    path, why = resolve(setting)
    if path is None:
        return None, why
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        return None, f"off: cannot create {path} ({exc})"
    if not os.access(path, os.W_OK):
        return None, f"off: {path} is not writable"
    jax.config.update("jax_compilation_cache_dir", str(path))
    jax.config.update("jax_persistent_cache_min_entry_size_bytes", 0)
    jax.config.update("jax_persistent_cache_min_compile_time_secs", 1.0)
    return path, why
