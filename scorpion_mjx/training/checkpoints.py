"""Crash-safe PPO checkpoints: one directory per eval, never a half-written latest one.

Layout under a run directory::

    runs/<name>-<timestamp>/checkpoints/
        000000131072/            # env steps, 12 digits (Brax's own naming)
            ...orbax files...    # (normaliser, policy, value) params, as brax.training.checkpoint
            ppo_network_config.json   # Brax's network config (sizes, activation, normalise)
            scorpion_meta.json   # task config, env steps, seed, versions, file checksums

A checkpoint is written into ``checkpoints/.staging-<step>-<pid>/`` and renamed into place only
once every file (and the SHA-256 of every file, in ``scorpion_meta.json``) is on disk; a rename
within one file system is atomic, so a crash leaves either the previous checkpoints only or the
new one complete. Staging leftovers are ignored and cleaned up by the next save.

``latest_checkpoint`` verifies checksums and falls back to the newest checkpoint that checks
out, saying which ones it skipped and why; ``load_checkpoint`` raises ``CheckpointError`` with
the reason when a checkpoint is damaged.

Brax's ``ppo.train(save_checkpoint_path=...)`` is not used: it writes its config file after
orbax's atomic save (so a crash can leave a checkpoint without it) and names checkpoints by the
step count of the current ``ppo.train`` call, which restarts from 0 on resume.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import re
import shutil
import types
import warnings
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

META_FILE = "scorpion_meta.json"
NETWORK_CONFIG_FILE = "ppo_network_config.json"
CHECKPOINTS_SUBDIR = "checkpoints"
_STEP_RE = re.compile(r"^\d{12}$")


class CheckpointError(RuntimeError):
    """A checkpoint (or a run directory's checkpoints) that cannot be used."""


@dataclass
class Checkpoint:
    path: Path
    step: int
    params: Any  # (normaliser state, policy params, value params), NumPy leaves
    network_config: dict[str, Any]
    meta: dict[str, Any]


def _file_digests(root: Path) -> dict[str, str]:
    out = {}
    for p in sorted(root.rglob("*")):
        if p.is_file() and p.name != META_FILE:
            out[p.relative_to(root).as_posix()] = hashlib.sha256(p.read_bytes()).hexdigest()
    return out


def checkpoints_dir(run_or_ckpt_root: str | os.PathLike) -> Path:
    root = Path(run_or_ckpt_root)
    return root / CHECKPOINTS_SUBDIR if (root / CHECKPOINTS_SUBDIR).is_dir() else root


def list_checkpoints(root: str | os.PathLike) -> list[Path]:
    """Checkpoint directories under a run dir (or its ``checkpoints/``), oldest first."""
    ck = checkpoints_dir(root)
    if not ck.is_dir():
        return []
    return sorted(p for p in ck.iterdir() if p.is_dir() and _STEP_RE.match(p.name))


def _host_copy(tree: Any) -> Any:
    """``tree`` with every array as a NumPy array, Brax's ``UInt64`` counters included (their
    constructor turns values back into device arrays, so they are rebuilt field by field)."""
    import copy

    import jax
    from brax.training.types import UInt64

    def host(x: Any) -> Any:
        if isinstance(x, UInt64):
            y = copy.copy(x)
            object.__setattr__(y, "hi", np.asarray(x.hi))
            object.__setattr__(y, "lo", np.asarray(x.lo))
            return y
        return np.asarray(x)

    return jax.tree_util.tree_map(host, tree, is_leaf=lambda x: isinstance(x, UInt64))


@contextlib.contextmanager
def _orbax_for_this_process_only() -> Iterator[None]:
    """Make Brax's ``checkpoint.save`` write from this process alone (multi-process runs).

    Brax PPO saves on process 0 only, but Orbax's default checkpointer waits at a barrier for
    every process of the cluster, so a multi-host run would hang at its first checkpoint.
    Inside this context Brax's module sees a ``PyTreeCheckpointer`` whose only active process
    is this one.
    """
    import jax
    import orbax.checkpoint as ocp
    from brax.training import checkpoint as brax_checkpoint

    me = jax.process_index()

    def checkpointer() -> Any:
        opts = ocp.options.MultiprocessingOptions(primary_host=me, active_processes={me})
        return ocp.Checkpointer(ocp.PyTreeCheckpointHandler(), multiprocessing_options=opts)

    original = brax_checkpoint.ocp
    brax_checkpoint.ocp = types.SimpleNamespace(**vars(original))
    brax_checkpoint.ocp.PyTreeCheckpointer = checkpointer
    try:
        yield
    finally:
        brax_checkpoint.ocp = original


def save_checkpoint(
    root: str | os.PathLike,
    step: int,
    params: Any,
    network_config: Any,
    meta: dict[str, Any],
) -> Path:
    """Write checkpoint ``step`` under ``root`` (the ``checkpoints`` dir) atomically."""
    from brax.training import checkpoint as brax_checkpoint

    root = Path(root)
    root.mkdir(parents=True, exist_ok=True)
    for leftover in root.glob(".staging-*"):
        shutil.rmtree(leftover, ignore_errors=True)
    final = root / f"{step:012d}"
    staging = root / f".staging-{step:012d}-{os.getpid()}"
    # brax.training.checkpoint.save writes <staging>/<step:012d>/ (orbax + network config).
    import jax

    if jax.process_count() == 1:
        brax_checkpoint.save(staging, step, params, network_config, NETWORK_CONFIG_FILE)
    else:
        # Orbax refuses host-local device arrays in a multi-host run; the values are small
        # and replicated, so save host copies, from this process alone.
        with _orbax_for_this_process_only():
            brax_checkpoint.save(
                staging, step, _host_copy(params), network_config, NETWORK_CONFIG_FILE
            )
    inner = staging / f"{step:012d}"
    meta = {**meta, "step": int(step), "files": _file_digests(inner)}
    with open(inner / META_FILE, "w") as fh:
        json.dump(meta, fh, indent=2, sort_keys=True)
        fh.flush()
        os.fsync(fh.fileno())
    if final.exists():  # same step written before (e.g. a resumed run's first eval)
        shutil.rmtree(final)
    os.rename(inner, final)
    shutil.rmtree(staging, ignore_errors=True)
    return final


def verify_checkpoint(path: str | os.PathLike) -> dict[str, Any]:
    """Check a checkpoint's files against its recorded checksums; return its metadata."""
    path = Path(path)
    if not path.is_dir():
        raise CheckpointError(f"checkpoint not found: {path}")
    meta_path = path / META_FILE
    if not meta_path.is_file():
        raise CheckpointError(
            f"{path}: no {META_FILE} (incomplete or not a scorpion_mjx checkpoint)"
        )
    try:
        meta = json.loads(meta_path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise CheckpointError(f"{path}: {META_FILE} is corrupt: {exc}") from exc
    recorded = meta.get("files")
    if not isinstance(recorded, dict) or not recorded:
        raise CheckpointError(f"{path}: {META_FILE} lists no files")
    actual = _file_digests(path)
    missing = sorted(set(recorded) - set(actual))
    changed = sorted(k for k in recorded if k in actual and actual[k] != recorded[k])
    if missing or changed:
        parts = []
        if missing:
            parts.append(f"missing {missing}")
        if changed:
            parts.append(f"checksum mismatch in {changed}")
        raise CheckpointError(f"{path}: corrupt checkpoint: " + ", ".join(parts))
    if NETWORK_CONFIG_FILE not in recorded:
        raise CheckpointError(f"{path}: no {NETWORK_CONFIG_FILE}")
    return meta


def load_checkpoint(path: str | os.PathLike) -> Checkpoint:
    """Load one checkpoint directory (verified first); ``CheckpointError`` if unusable."""
    from brax.training import checkpoint as brax_checkpoint

    path = Path(path)
    meta = verify_checkpoint(path)
    try:
        network_config = json.loads((path / NETWORK_CONFIG_FILE).read_text())
        # Orbax refuses relative paths ("Checkpoint path should be absolute"), and
        # `train.py --export runs/x` is how people type it.
        params = brax_checkpoint.load(path.absolute())
    except Exception as exc:  # orbax raises many types on damaged data
        raise CheckpointError(f"{path}: cannot load: {type(exc).__name__}: {exc}") from exc
    return Checkpoint(
        path=path, step=int(meta["step"]), params=params, network_config=network_config, meta=meta
    )


def resolve_checkpoint(path: str | os.PathLike, warn: bool = True) -> Checkpoint:
    """Load ``path`` if it is a checkpoint, else the newest good checkpoint of a run dir.

    Damaged checkpoints are skipped with a warning naming each; if none is usable, raises
    ``CheckpointError`` listing why each was rejected.
    """
    path = Path(path)
    if not path.exists():
        raise CheckpointError(f"no such run or checkpoint directory: {path}")
    if (path / META_FILE).exists() or _STEP_RE.match(path.name):
        return load_checkpoint(path)
    candidates = list_checkpoints(path)
    if not candidates:
        raise CheckpointError(
            f"{path}: no checkpoints (expected {path}/{CHECKPOINTS_SUBDIR}/<12-digit step>/)"
        )
    rejected = []
    for cand in reversed(candidates):
        try:
            ckpt = load_checkpoint(cand)
        except CheckpointError as exc:
            rejected.append(str(exc))
            continue
        if rejected and warn:
            warnings.warn(
                "skipped damaged checkpoint(s), using "
                f"{ckpt.path.name} instead:\n  " + "\n  ".join(rejected),
                RuntimeWarning,
                stacklevel=2,
            )
        return ckpt
    raise CheckpointError(f"{path}: no usable checkpoint:\n  " + "\n  ".join(rejected))
