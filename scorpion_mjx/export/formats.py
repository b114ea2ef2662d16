"""Write a ``Policy`` in one of the deployment formats, atomically, with clear errors.

``npz`` is the NumPy file ``Policy.load`` reads; ``onnx`` an ONNX model (``onnx_model.py``);
``c`` a C99 header (``c_header.py``). Each writer renders the whole file in memory first, so
a failure leaves no half-written output, and writes it through a temporary file and a rename.
"""

from __future__ import annotations

import os
from collections.abc import Callable

from scorpion_mjx.export.errors import ExportError
from scorpion_mjx.policy import Policy

#: Format name -> the file suffix it is written with by default.
SUFFIXES: dict[str, str] = {"npz": ".npz", "onnx": ".onnx", "c": ".h"}
FORMATS: tuple[str, ...] = tuple(SUFFIXES)


def check_format(fmt: str) -> str:
    if fmt not in SUFFIXES:
        raise ExportError(f"unknown export format {fmt!r}; known: {', '.join(FORMATS)}")
    return fmt


def default_out(source: str | os.PathLike, fmt: str) -> str:
    """``POLICY.npz`` -> ``POLICY.onnx`` / ``POLICY.h``; a run directory -> ``RUN/policy.<ext>``."""
    source = os.fspath(source)
    suffix = SUFFIXES[check_format(fmt)]
    if os.path.isdir(source):
        return os.path.join(source, "policy" + suffix)
    return os.path.splitext(source)[0] + suffix


def check_out_path(out: str | os.PathLike) -> str:
    """``out`` if a file can be written there, else ``ExportError`` saying why not."""
    out = os.fspath(out)
    if not out:
        raise ExportError("empty output path")
    if os.path.isdir(out):
        raise ExportError(f"output path {out} is a directory; give a file name")
    parent = os.path.dirname(os.path.abspath(out))
    if not os.path.isdir(parent):
        raise ExportError(f"cannot write {out}: directory {parent} does not exist")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise ExportError(f"cannot write {out}: directory {parent} is not writable")
    if os.path.exists(out) and not os.access(out, os.W_OK):
        raise ExportError(f"cannot write {out}: the existing file is read-only")
    return out


def write_bytes(out: str | os.PathLike, data: bytes) -> None:
    """Write ``data`` to ``out`` atomically (a temporary file beside it, then a rename)."""
    out = check_out_path(out)
    tmp = f"{out}.tmp-{os.getpid()}"
    try:
        with open(tmp, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, out)
    except OSError as exc:
        raise ExportError(f"cannot write {out}: {exc.strerror or exc}") from exc
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def _write_npz(policy: Policy, out: str) -> None:
    out = check_out_path(out)
    if not out.endswith(".npz"):
        raise ExportError(f"policy files end in .npz (np.load needs it): {out}")
    try:
        policy.save(out)
    except OSError as exc:
        raise ExportError(f"cannot write {out}: {exc.strerror or exc}") from exc


def _write_onnx(policy: Policy, out: str) -> None:
    from scorpion_mjx.export.onnx_model import onnx_bytes

    check_out_path(out)
    write_bytes(out, onnx_bytes(policy))


def _write_c(policy: Policy, out: str) -> None:
    from scorpion_mjx.export.c_header import c_header

    check_out_path(out)
    write_bytes(out, c_header(policy).encode("ascii"))


_WRITERS: dict[str, Callable[[Policy, str], None]] = {
    "npz": _write_npz,
    "onnx": _write_onnx,
    "c": _write_c,
}


def export_policy(policy: Policy, out: str | os.PathLike, fmt: str) -> str:
    """Write ``policy`` to ``out`` in format ``fmt`` (one of ``FORMATS``); return the path."""
    _WRITERS[check_format(fmt)](policy, os.fspath(out))
    return os.fspath(out)
