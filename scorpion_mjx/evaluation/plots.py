"""PNG figures matching the paper's Section IV plots (matplotlib, Agg backend)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from scorpion_mjx.evaluation.rollout import Rollout  # noqa: E402
from scorpion_mjx.figures import save_figure  # noqa: E402


def _save(fig, path: Path) -> str:
    return save_figure(fig, path, dpi=120).name


def random_starts_plots(
    roll: Rollout, out: Path, margin_cm: float, arena_half_cm: float, title: str, prefix: str = ""
) -> list[str]:
    """Trajectories (x-y), distance vs time, and x(t), y(t) of all runs."""
    out = Path(out)
    files = []
    target = roll.target_cm[0]
    n = roll.xy_cm.shape[0]
    colors = plt.cm.viridis(np.linspace(0, 1, max(n, 2)))

    fig, ax = plt.subplots(figsize=(6, 6))
    h = arena_half_cm
    ax.plot([-h, h, h, -h, -h], [-h, -h, h, h, -h], color="0.7", lw=1, label="arena")
    for i in range(n):
        ax.plot(roll.xy_cm[i, :, 0], roll.xy_cm[i, :, 1], color=colors[i], lw=1)
        ax.plot(*roll.xy_cm[i, 0], "o", color=colors[i], ms=4)
    ax.add_patch(plt.Circle(target, margin_cm, color="r", fill=False, ls="--", label="margin"))
    ax.plot(*target, "r*", ms=14, label="target")
    ax.set_aspect("equal")
    ax.set_xlabel("x (cm)")
    ax.set_ylabel("y (cm)")
    ax.set_title(f"{title}: trajectories of {n} runs (o = start)")
    ax.legend(loc="upper right", fontsize=8)
    files.append(_save(fig, out / f"{prefix}random_starts_trajectories.png"))

    fig, ax = plt.subplots(figsize=(7, 4))
    for i in range(n):
        ax.plot(roll.t_s, roll.dist_cm[i], color=colors[i], lw=1)
    ax.axhline(margin_cm, color="r", ls="--", lw=1, label=f"margin {margin_cm:g} cm")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("distance to target (cm)")
    ax.set_title(f"{title}: distance to the waypoint, {n} runs")
    ax.legend(fontsize=8)
    files.append(_save(fig, out / f"{prefix}random_starts_distance.png"))

    fig, axes = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for j, (ax, name) in enumerate(zip(axes, "xy", strict=True)):
        for i in range(n):
            ax.plot(roll.t_s, roll.xy_cm[i, :, j], color=colors[i], lw=1)
        ax.plot(roll.t_s, roll.target_cm[:, j], "r--", lw=1.5, label="target")
        ax.set_ylabel(f"{name} (cm)")
        ax.legend(fontsize=8, loc="upper right")
    axes[0].set_title(f"{title}: x(t) and y(t), {n} runs")
    axes[1].set_xlabel("time (s)")
    files.append(_save(fig, out / f"{prefix}random_starts_xy.png"))
    return files


def waypoint_shift_plots(roll: Rollout, out: Path, title: str, prefix: str = "") -> list[str]:
    """x(t), y(t) of the waypoint-shift run with the target, and its x-y path."""
    out = Path(out)
    files = []
    fig, axes = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for j, (ax, name) in enumerate(zip(axes, "xy", strict=True)):
        ax.plot(roll.t_s, roll.xy_cm[0, :, j], lw=1.5, label=f"scorpion {name}")
        ax.plot(roll.t_s, roll.target_cm[:, j], "r--", lw=1.5, label=f"target {name}0")
        ax.set_ylabel(f"{name} (cm)")
        ax.legend(fontsize=8, loc="upper right")
    axes[0].set_title(f"{title}: waypoint tracking, target shifted at 200 s")
    axes[1].set_xlabel("time (s)")
    files.append(_save(fig, out / f"{prefix}waypoint_shift_xy.png"))

    fig, ax = plt.subplots(figsize=(6, 6))
    ax.plot(roll.xy_cm[0, :, 0], roll.xy_cm[0, :, 1], lw=1.2, label="path")
    ax.plot(*roll.xy_cm[0, 0], "ko", ms=5, label="start")
    targets = np.unique(roll.target_cm, axis=0)
    ax.plot(targets[:, 0], targets[:, 1], "r*", ms=14, label="targets")
    ax.set_aspect("equal")
    ax.set_xlabel("x (cm)")
    ax.set_ylabel("y (cm)")
    ax.set_title(f"{title}: waypoint-shift path")
    ax.legend(fontsize=8)
    files.append(_save(fig, out / f"{prefix}waypoint_shift_path.png"))
    return files
