"""The simulation overrides (``--model``, ``--env-config``) both benchmark command lines take.

Shared by ``python -m scorpion_mjx.bench`` and ``python -m scorpion_mjx.bench.stages``; a lower
module than either, so neither command line imports the other.
"""

from __future__ import annotations

import argparse

from scorpion_mjx.envs.config import INTEGRATORS as E_INTEGRATORS
from scorpion_mjx.envs.config import JACOBIANS as E_JACOBIANS

#: EnvConfig fields a benchmark may override (simulation settings, not the task or waypoint):
#: integer knobs and named choices.
ENV_CONFIG_INTS = (
    "solver_iterations",
    "ls_iterations",
    "warp_naconmax",
    "warp_njmax",
    "substep_unroll",
    "substep_fusion",
)
ENV_CONFIG_CHOICES = {"integrator": E_INTEGRATORS, "jacobian": E_JACOBIANS}
ENV_CONFIG_KEYS = ENV_CONFIG_INTS + tuple(ENV_CONFIG_CHOICES)


def add_simulation_arguments(ap: argparse.ArgumentParser) -> None:
    """``--model`` and ``--env-config`` (parsed by :func:`parse_env_config`), shared by the
    benchmark and the stage profiler."""
    ap.add_argument("--model", default=None, help="MJCF scene (default models/mjcf/scene.xml)")
    ap.add_argument(
        "--env-config",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override a scorpion_mjx.envs.EnvConfig simulation setting, one of "
        f"{', '.join(ENV_CONFIG_KEYS)}, e.g. ls_iterations=8 or integrator=euler (repeatable; "
        "stored in each record and in its label, so variants run one after another compare "
        "in one report)",
    )


def parse_env_config(items: list[str]) -> dict[str, int | str]:
    """``["ls_iterations=4", "integrator=euler"]`` -> ``{"ls_iterations": 4, "integrator":
    "euler"}``; a clear ValueError otherwise."""
    out: dict[str, int | str] = {}
    for item in items:
        key, sep, value = item.partition("=")
        key, value = key.strip(), value.strip()
        if not sep or key not in ENV_CONFIG_KEYS:
            raise ValueError(
                f"--env-config {item!r}: expected KEY=VALUE with KEY one of {ENV_CONFIG_KEYS}"
            )
        if key in ENV_CONFIG_CHOICES:
            if value not in ENV_CONFIG_CHOICES[key]:
                raise ValueError(
                    f"--env-config {item!r}: {key} must be one of {ENV_CONFIG_CHOICES[key]}"
                )
            out[key] = value
            continue
        try:
            number = int(value)
        except ValueError:
            raise ValueError(f"--env-config {item!r}: {key} must be an integer") from None
        if number < 1:
            raise ValueError(f"--env-config {item!r}: {key} must be >= 1")
        out[key] = number
    return out
