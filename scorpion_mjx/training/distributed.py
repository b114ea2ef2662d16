"""Multi-host training: start JAX's distributed runtime before anything else touches JAX.

Brax PPO already spans every process of a JAX cluster: each process steps
``num_envs / (processes x local devices)`` envs on each of its devices, gradients are averaged
with ``pmean`` over all of them, and only process 0 evaluates, logs and saves checkpoints. What
it needs is ``jax.distributed.initialize`` called once per process, before the first JAX
computation. ``train.py`` does that from ``--coordinator-address``, ``--num-processes`` and
``--process-id`` (or ``--distributed`` to let JAX read them from the cluster, e.g. SLURM or
Cloud TPU), via :func:`initialize`.

On CPUs, cross-process collectives need the gloo implementation; :func:`initialize` selects
it (the multi-process test in ``tests/test_training_multiprocess.py`` runs two processes on one
machine this way).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class ClusterSpec:
    """How this process joins a JAX cluster (all None + ``auto`` False = single process)."""

    coordinator_address: str | None = None
    num_processes: int | None = None
    process_id: int | None = None
    #: Let JAX detect the cluster (SLURM, Open MPI, Cloud TPU) instead of explicit values.
    auto: bool = False

    @property
    def enabled(self) -> bool:
        return self.auto or self.coordinator_address is not None

    def validate(self) -> None:
        explicit = (self.coordinator_address, self.num_processes, self.process_id)
        given = [v is not None for v in explicit]
        if self.auto and any(given):
            raise ValueError(
                "--distributed detects the cluster itself; do not combine it with "
                "--coordinator-address/--num-processes/--process-id"
            )
        if any(given) and not all(given):
            raise ValueError(
                "multi-host training needs all three of --coordinator-address HOST:PORT, "
                "--num-processes N and --process-id I (or --distributed)"
            )
        if all(given):
            if ":" not in str(self.coordinator_address):
                raise ValueError(
                    f"--coordinator-address {self.coordinator_address!r}: expected HOST:PORT"
                )
            if self.num_processes < 1:
                raise ValueError(f"--num-processes {self.num_processes}: must be >= 1")
            if not 0 <= self.process_id < self.num_processes:
                raise ValueError(
                    f"--process-id {self.process_id}: must be in [0, {self.num_processes})"
                )


def initialize(spec: ClusterSpec) -> dict[str, Any]:
    """Join the cluster described by ``spec`` (no-op for a single process); return a summary.

    Must run before any JAX array is created: JAX fixes its backends at first use.
    """
    spec.validate()
    if not spec.enabled:
        return {"processes": 1, "process_id": 0}
    import jax

    # CPU collectives across processes (no-op for GPU/TPU backends, which use NCCL/ICI).
    try:
        jax.config.update("jax_cpu_collectives_implementation", "gloo")
    except (AttributeError, ValueError):  # pragma: no cover - older/newer JAX without the flag
        pass
    if spec.auto:
        jax.distributed.initialize()
    else:
        jax.distributed.initialize(
            coordinator_address=spec.coordinator_address,
            num_processes=spec.num_processes,
            process_id=spec.process_id,
        )
    return {
        "processes": jax.process_count(),
        "process_id": jax.process_index(),
        "local_devices": jax.local_device_count(),
        "global_devices": jax.device_count(),
    }
