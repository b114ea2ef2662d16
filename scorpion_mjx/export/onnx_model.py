"""The policy as an ONNX model, built with the ``onnx`` package's helper API (no PyTorch).

Graph (float32): ``observation [batch, obs]`` -> ``Sub(mean)`` -> ``Div(std)`` -> per hidden
layer ``MatMul`` + ``Add`` + activation -> ``MatMul`` + ``Add`` with the mean half of the last
layer (the scale half only matters for sampling in training) -> ``Tanh`` -> ``action [batch,
act]``: what ``Policy.__call__`` does. Opset 17 and IR version 8 rather than the newest, so
that older runtimes (ONNX Runtime 1.12 and later, by their documented support) load it too.

The task metadata (``metadata.deployment_metadata``) goes into ``metadata_props`` (the whole
JSON under ``scorpion_mjx.deployment``, plus a few flat keys for quick reading) and the text
card into the model's ``doc_string``.
"""

from __future__ import annotations

import json

import numpy as np

import scorpion_mjx
from scorpion_mjx.export.errors import ExportError
from scorpion_mjx.export.metadata import deployment_metadata, describe
from scorpion_mjx.policy import Policy

OPSET = 17
IR_VERSION = 8
INPUT = "observation"
OUTPUT = "action"


def _onnx():
    try:
        import onnx
    except ImportError as exc:
        raise ExportError(
            "ONNX export needs the onnx package: pip install 'scorpion_mjx[onnx]' "
            "(or pip install onnx)"
        ) from exc
    return onnx


def onnx_model(policy: Policy):  # -> onnx.ModelProto (onnx is an optional dependency)
    """Build and check the ONNX model of ``policy``'s deterministic action."""
    onnx = _onnx()
    from onnx import TensorProto, helper, numpy_helper

    def const(name: str, value: np.ndarray):
        return numpy_helper.from_array(np.asarray(value, dtype=np.float32), name=name)

    inits = [const("obs_mean", policy.obs_mean), const("obs_std", policy.obs_std)]
    nodes = [
        helper.make_node("Sub", [INPUT, "obs_mean"], ["obs_centred"]),
        helper.make_node("Div", ["obs_centred", "obs_std"], ["z0"]),
    ]
    activation = policy.metadata.get("activation", "tanh")
    last = len(policy.kernels) - 1
    h = "z0"
    for i, (w, b) in enumerate(zip(policy.kernels, policy.biases, strict=True)):
        if i == last:  # the Gaussian's mean; the pre-softplus scale half is dropped
            w, b = w[:, : policy.action_size], b[: policy.action_size]
        inits += [const(f"w{i}", w), const(f"b{i}", b)]
        nodes += [
            helper.make_node("MatMul", [h, f"w{i}"], [f"mm{i}"]),
            helper.make_node("Add", [f"mm{i}", f"b{i}"], [f"pre{i}"]),
        ]
        h = f"pre{i}"
        if i != last:
            nodes += _activation(activation, h, f"h{i}", helper)
            h = f"h{i}"
    nodes.append(helper.make_node("Tanh", [h], [OUTPUT]))

    meta = deployment_metadata(policy)
    obs_names = [o["name"] for o in meta["observation"]]
    inp = helper.make_tensor_value_info(
        INPUT,
        TensorProto.FLOAT,
        ["batch", policy.observation_size],
        doc_string="raw observation, entries in order: " + ", ".join(obs_names),
    )
    act_names = [a["name"] for a in meta["action"] or []]
    out = helper.make_tensor_value_info(
        OUTPUT,
        TensorProto.FLOAT,
        ["batch", policy.action_size],
        doc_string="deterministic action in [-1, 1]"
        + (": " + ", ".join(act_names) if act_names else ""),
    )
    graph = helper.make_graph(nodes, "scorpion_policy", [inp], [out], initializer=inits)
    model = helper.make_model(
        graph,
        opset_imports=[helper.make_opsetid("", OPSET)],
        producer_name="scorpion_mjx",
        producer_version=scorpion_mjx.__version__,
        doc_string=describe(policy),
    )
    model.ir_version = IR_VERSION
    props = {
        "scorpion_mjx.deployment": json.dumps(meta, sort_keys=True),
        "observation_kind": str(meta["observation_kind"]),
        "observation_names": ",".join(obs_names),
        "observation_units": ",".join(o["unit"] for o in meta["observation"]),
    }
    if meta["action"] is not None:
        props["action_names"] = ",".join(act_names)
        props["action_controls"] = "; ".join(
            f"{a['actuator']}: {a['control']}" for a in meta["action"]
        )
    if meta["control_dt_s"] is not None:
        props["control_dt_s"] = repr(meta["control_dt_s"])
    helper.set_model_props(model, props)
    onnx.checker.check_model(model, full_check=True)
    return model


def _activation(name: str, x: str, y: str, helper) -> list:
    """Nodes computing ``y = act(x)`` as ``policy._ACTIVATIONS[name]`` does."""
    if name == "tanh":
        return [helper.make_node("Tanh", [x], [y])]
    if name == "relu":
        return [helper.make_node("Relu", [x], [y])]
    if name in ("swish", "silu"):
        return [
            helper.make_node("Sigmoid", [x], [f"{y}_sig"]),
            helper.make_node("Mul", [x, f"{y}_sig"], [y]),
        ]
    if name == "elu":
        return [helper.make_node("Elu", [x], [y], alpha=1.0)]
    if name == "linear":
        return [helper.make_node("Identity", [x], [y])]
    raise ExportError(f"activation {name!r} has no ONNX export")  # pragma: no cover


def onnx_bytes(policy: Policy) -> bytes:
    """The serialised ONNX model (what ``--format onnx`` writes)."""
    return onnx_model(policy).SerializeToString()
