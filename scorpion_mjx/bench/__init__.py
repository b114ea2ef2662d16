"""Rollout benchmark of the scorpion on MJX, C MuJoCo, PyBullet, MuJoCo Warp and Brax PPO.

``python -m scorpion_mjx.bench --help`` (console script ``scorpion-bench``) runs it;
``python -m scorpion_mjx.bench.report`` regenerates ``docs/benchmarks.md`` from the committed
JSON. Modules, lowest first (each imports only modules listed before it):

- ``common``: records, host facts, the action stream and the starts every engine shares;
- ``options``: the simulation overrides (``--model``, ``--env-config``) both command lines take;
- ``pybullet_engine``: PyBullet, one env per process;
- ``engines``: one function per engine, :func:`~scorpion_mjx.bench.engines.run_case` for one case;
- ``validity``: NaN, bad-acceleration and loop-gap counts under random actions over the
  scenario range (``python -m scorpion_mjx.bench.validity``);
- ``stages``, ``warp_stages``: where an MJX / MuJoCo Warp physics step spends its time;
- ``report``: tables, JSON checks, the docs page and the plot;
- ``__main__``: the benchmark's command line (a subprocess per case).

Importing this package imports nothing heavy (no JAX).
"""

from scorpion_mjx.bench.common import REQUIRED_FIELDS
from scorpion_mjx.bench.engines import ENGINES, run_case

__all__ = ["ENGINES", "REQUIRED_FIELDS", "run_case"]
