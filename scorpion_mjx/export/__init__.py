"""Policies out of training and onto the robot.

* ``checkpoint``: Brax PPO params or checkpoints -> ``Policy`` / ``policy.npz`` (``train.py
  --export``, and what training writes at the end);
* ``formats``: a ``Policy`` -> ``npz``, ``onnx`` (``onnx_model``) or a C99 header
  (``c_header``), each carrying the task metadata of ``metadata``;
* ``python -m scorpion_mjx.export POLICY.npz --format onnx|c --out FILE`` (``__main__``).
"""

from scorpion_mjx.export.checkpoint import (
    export_checkpoint,
    library_versions,
    policy_from_checkpoint,
    policy_from_params,
)
from scorpion_mjx.export.formats import FORMATS, ExportError, default_out, export_policy

__all__ = [
    "FORMATS",
    "ExportError",
    "default_out",
    "export_checkpoint",
    "export_policy",
    "library_versions",
    "policy_from_checkpoint",
    "policy_from_params",
]
