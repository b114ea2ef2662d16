"""What an exported policy expects and returns, for the person who wires it to the robot.

An ONNX file or a C header holds only numbers; the firmware author must also know which
observation to feed (entries, order, units), that the normaliser is inside the model, and how an
action in [-1, 1] becomes a motor speed or a servo angle. ``deployment_metadata`` gathers that
as JSON-ready data and ``describe`` as plain text; both exporters embed both. Every name, unit
and scale comes from ``scorpion_mjx.task`` (``observation_fields``, ``action_fields``) applied to
the task config recorded in the policy file, so a policy trained with another scaling says so.
"""

from __future__ import annotations

from typing import Any

import scorpion_mjx
from scorpion_mjx.policy import Policy
from scorpion_mjx.task import (
    HELD_ACTUATORS,
    ActionField,
    ObservationField,
    TaskConfig,
    action_fields,
    observation_fields,
)

#: Identifies the metadata layout in exported files (``scorpion_mjx.deployment`` key).
FORMAT = "scorpion_mjx.deployed_policy"
FORMAT_VERSION = 1


def _task(policy: Policy) -> TaskConfig | None:
    cfg = policy.task_config
    return None if cfg is None else TaskConfig.from_dict(dict(cfg))


def _obs_fields(policy: Policy, task: TaskConfig | None) -> list[ObservationField]:
    if task is not None and task.observation_size == policy.observation_size:
        return list(observation_fields(task))
    return [
        ObservationField(f"obs_{i}", "unknown", "not recorded (the policy file has no task config)")
        for i in range(policy.observation_size)
    ]


def _act_fields(policy: Policy, task: TaskConfig | None) -> list[ActionField] | None:
    if task is not None and task.action_size == policy.action_size:
        return list(action_fields(task))
    return None


def deployment_metadata(policy: Policy) -> dict[str, Any]:
    """JSON-ready description of the exported model's input, output and origin."""
    task = _task(policy)
    obs = _obs_fields(policy, task)
    acts = _act_fields(policy, task)
    source_keys = ("training_env_steps", "seed", "source_checkpoint", "versions", "trained_with")
    meta: dict[str, Any] = {
        "format": FORMAT,
        "format_version": FORMAT_VERSION,
        "exported_by": f"scorpion_mjx {scorpion_mjx.__version__}",
        "observation_kind": task.observation if task is not None else None,
        "observation": [
            {
                "index": i,
                "name": f.name,
                "unit": f.unit,
                "meaning": f.meaning,
                "normalizer_mean": float(policy.obs_mean[i]),
                "normalizer_std": float(policy.obs_std[i]),
            }
            for i, f in enumerate(obs)
        ],
        "normalization": "inside the model: z = (observation - normalizer_mean) / normalizer_std; "
        "feed raw observations",
        "network": {
            "hidden_sizes": list(policy.hidden_sizes),
            "activation": policy.metadata.get("activation", "tanh"),
            "output": "tanh(mean of the Gaussian head): the deterministic action",
        },
        "action_range": [-1.0, 1.0],
        "action": None
        if acts is None
        else [
            {
                "index": i,
                "name": f.name,
                "actuator": f.actuator,
                "quantity": f.quantity,
                "unit": f.unit,
                "scale": f.scale,
                "offset": f.offset,
                "control": _formula(f),
                "control_range": list(f.control_range),
            }
            for i, f in enumerate(acts)
        ],
        "control_dt_s": task.control_dt if task is not None else None,
        "held_actuators": {name: task.claw_hold_angle for name in HELD_ACTUATORS}
        if task is not None
        else None,
        "task_config": policy.task_config,
        "source": {k: policy.metadata[k] for k in source_keys if k in policy.metadata},
    }
    return meta


def _num(x: float) -> str:
    return f"{x:.6g}"


def _formula(f: ActionField) -> str:
    text = f"{f.unit} = {_num(f.scale)} * a"
    if f.offset:
        text += f" {'-' if f.offset < 0 else '+'} {_num(abs(f.offset))}"
    return text


def describe(policy: Policy) -> str:
    """Plain-text card of ``deployment_metadata``: ONNX ``doc_string``, C header comment."""
    meta = deployment_metadata(policy)
    obs = meta["observation"]
    kind = meta["observation_kind"]
    n_obs, n_act = policy.observation_size, policy.action_size
    sizes = " -> ".join(str(n) for n in (n_obs, *policy.hidden_sizes, n_act))
    name_w = max(len(o["name"]) for o in obs)
    unit_w = max(len(o["unit"]) for o in obs)
    lines = [
        f"scorpion_mjx policy, exported by {meta['exported_by']}: the deterministic PPO policy,",
        "from raw observation to action in [-1, 1], observation normaliser included.",
        "",
        f"INPUT observation[{n_obs}] (float32, raw values, in this order), "
        + (f"TaskConfig.observation = {kind!r}:" if kind else "observation kind not recorded:"),
    ]
    for o in obs:
        lines.append(
            f"  [{o['index']}] {o['name']:<{name_w}}  {o['unit']:<{unit_w}}  {o['meaning']}"
        )
    lines += [
        "The model normalises by itself, z = (obs - mean) / std, with:",
        "  mean = [" + ", ".join(_num(o["normalizer_mean"]) for o in obs) + "]",
        "  std  = [" + ", ".join(_num(o["normalizer_std"]) for o in obs) + "]",
        "",
        f"NETWORK: MLP {sizes}, {meta['network']['activation']} hidden layers, linear mean head, "
        "then tanh.",
        "",
        f"OUTPUT action[{n_act}] in [-1, 1]; actuator control = scale * a + offset:",
    ]
    if meta["action"] is None:
        lines.append("  action scaling not recorded (the policy file has no matching task config)")
    else:
        act_w = max(len(a["name"]) for a in meta["action"])
        actuator_w = max(len(a["actuator"]) for a in meta["action"])
        for a in meta["action"]:
            lo, hi = a["control_range"]
            lines.append(
                f"  [{a['index']}] {a['name']:<{act_w}}  {a['actuator']:<{actuator_w}}  "
                f"{a['quantity']}: {a['control']}  (range [{_num(lo)}, {_num(hi)}] {a['unit']})"
            )
        held = meta["held_actuators"] or {}
        if held:
            lines.append(
                "  not in the action: "
                + ", ".join(f"{k} held at {_num(v)} rad" for k, v in held.items())
            )
    if meta["control_dt_s"] is not None:
        lines.append(f"Control period: {_num(meta['control_dt_s'])} s (one call per control step).")
    src = meta["source"]
    if src:
        lines.append("")
        origin = []
        if "training_env_steps" in src:
            origin.append(f"{src['training_env_steps']} training env steps")
        if src.get("seed") is not None:
            origin.append(f"seed {src['seed']}")
        versions = src.get("trained_with") or src.get("versions")
        if versions:
            origin.append(
                "trained with "
                + ", ".join(f"{k} {v}" for k, v in sorted(versions.items()) if v != "unknown")
            )
        if origin:
            lines.append("Source: " + "; ".join(origin) + ".")
    return "\n".join(lines) + "\n"
