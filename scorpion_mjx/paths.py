"""Where the project's committed models live.

The models are generated files committed under ``models/`` at the repository root (see
``python -m scorpion_mjx.robot.build``). ``SCORPION_MJX_MODELS`` overrides the location, for an
installed copy of the package that is not next to its repository.
"""

from __future__ import annotations

import os
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parent.parent


def models_dir() -> Path:
    override = os.environ.get("SCORPION_MJX_MODELS")
    return Path(override) if override else REPO_ROOT / "models"


def urdf_path() -> Path:
    return models_dir() / "urdf" / "scorpion.urdf"


def conversion_config_path() -> Path:
    return models_dir() / "urdf" / "scorpion_mjcf.toml"


def mjcf_dir() -> Path:
    return models_dir() / "mjcf"


def scene_path() -> Path:
    return mjcf_dir() / "scene.xml"


def robot_mjcf_path() -> Path:
    return mjcf_dir() / "scorpion.xml"


def model_digest(model_path: str | os.PathLike | None = None) -> str:
    """SHA-256 of a compiled model's MJB bytes (default: the committed scene).

    The same for any path or formatting that gives the same model, different after any edit to
    the MJCF or the files it includes. Results cached per model (the evaluation sweep's) key
    on it, so a model regenerated in place is never mistaken for the one they were made on.
    """
    import hashlib

    import mujoco
    import numpy as np

    path = Path(model_path) if model_path is not None else scene_path()
    if not path.is_file():
        raise FileNotFoundError(f"model file not found: {path}")
    m = mujoco.MjModel.from_xml_path(str(path))
    buf = np.zeros(mujoco.mj_sizeModel(m), dtype=np.uint8)
    mujoco.mj_saveModel(m, None, buf)
    return hashlib.sha256(buf.tobytes()).hexdigest()
