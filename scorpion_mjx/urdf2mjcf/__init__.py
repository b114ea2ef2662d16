"""URDF -> MJCF converter with equality-constrained loop closures.

A general tool: any tree URDF, plus top-level ``<loop_joint>`` elements (the Drake / Isaac Sim
convention) that close kinematic loops, ``<transmission>`` elements (ROS 1 format) that become
MuJoCo actuators, ``<mimic>`` tags that become joint equalities, and xacro input. For every URDF
MuJoCo's own importer loads, the result agrees with it (:mod:`agreement`, checked on published
robots by :mod:`corpus`); what MuJoCo's importer accepts only with an interpretation is a
warning, or an error with ``strict``. User guide: docs/converter.md.

Usage::

    from scorpion_mjx.urdf2mjcf import convert, load_config, write_mjcf

    cfg = load_config("robot.toml")
    res = convert("robot.urdf", cfg)
    write_mjcf(res, "models/mjcf")
"""

from scorpion_mjx.urdf2mjcf.config import ConversionConfig, load_config
from scorpion_mjx.urdf2mjcf.converter import ConversionResult, convert, write_mjcf
from scorpion_mjx.urdf2mjcf.errors import URDFConversionError

__all__ = [
    "ConversionConfig",
    "ConversionResult",
    "URDFConversionError",
    "convert",
    "load_config",
    "write_mjcf",
]
