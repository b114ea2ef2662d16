"""``python -m scorpion_mjx.export``: what it writes, and a clear error for every bad input."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest
from test_export import ROOT, SHIPPED, random_policy

from scorpion_mjx.export import ExportError, default_out, export_policy
from scorpion_mjx.export.__main__ import main
from scorpion_mjx.export.check import c_compiler, max_error
from scorpion_mjx.policy import Policy


@pytest.fixture()
def policy_file(tmp_path):
    path = tmp_path / "mine.npz"
    random_policy().save(path)
    return path


def test_module_entry_point_writes_a_header_from_the_shipped_policy(tmp_path):
    out = tmp_path / "policy.h"
    res = subprocess.run(
        [sys.executable, "-m", "scorpion_mjx.export", SHIPPED, "--format", "c", "--out", str(out)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert res.returncode == 0, res.stderr
    assert f"wrote {out} (c): obs 4 -> action 3, hidden [128, 64]" in res.stdout
    assert "scorpion_policy(const float *obs, float *action)" in out.read_text()


def test_format_from_the_out_suffix_and_default_out(policy_file, tmp_path, capsys):
    assert main([str(policy_file), "--out", str(tmp_path / "x.h")]) == 0
    assert (tmp_path / "x.h").read_text().startswith("/*")
    assert main([str(policy_file), "--format", "c"]) == 0  # next to the input, suffix .h
    assert (tmp_path / "mine.h").is_file()
    assert default_out(policy_file, "onnx") == str(tmp_path / "mine.onnx")
    assert default_out(tmp_path, "c") == str(tmp_path / "policy.h")
    assert "wrote" in capsys.readouterr().out


def test_onnx_through_the_cli(policy_file, tmp_path):
    ort = pytest.importorskip("onnxruntime", reason="needs the [onnx] extra")
    pytest.importorskip("onnx", reason="needs the [onnx] extra")
    out = tmp_path / "m.onnx"
    assert main([str(policy_file), "--format", "onnx", "--out", str(out)]) == 0
    pol = Policy.load(policy_file)
    obs = np.random.default_rng(0).normal(size=(8, pol.observation_size)).astype(np.float32)
    got = ort.InferenceSession(str(out), providers=["CPUExecutionProvider"]).run(
        None, {"observation": obs}
    )[0]
    np.testing.assert_allclose(got, pol(obs), atol=1e-5)


def _error(argv, capsys) -> str:
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ")
    return err


def test_missing_policy_file(tmp_path, capsys):
    err = _error([str(tmp_path / "nope.npz"), "--format", "c"], capsys)
    assert "policy file not found" in err and "nope.npz" in err


def test_corrupt_policy_file(tmp_path, capsys):
    bad = tmp_path / "bad.npz"
    bad.write_bytes(b"PK\x03\x04 this is not a zip archive")
    err = _error([str(bad), "--format", "c", "--out", str(tmp_path / "p.h")], capsys)
    assert "not a readable policy .npz" in err
    assert not (tmp_path / "p.h").exists()


def test_truncated_policy_file(policy_file, tmp_path, capsys):
    data = policy_file.read_bytes()
    policy_file.write_bytes(data[: len(data) // 2])
    err = _error([str(policy_file), "--format", "c"], capsys)
    assert "corrupt or truncated" in err


def test_unknown_format(policy_file, capsys):
    with pytest.raises(SystemExit) as exc:
        main([str(policy_file), "--format", "tflite"])
    assert exc.value.code == 2
    assert "invalid choice: 'tflite'" in capsys.readouterr().err
    with pytest.raises(ExportError, match="unknown export format 'tflite'; known: npz, onnx, c"):
        export_policy(Policy.load(policy_file), "p.tflite", "tflite")


def test_no_format_and_an_unknown_suffix(policy_file, tmp_path, capsys):
    err = _error([str(policy_file), "--out", str(tmp_path / "policy.bin")], capsys)
    assert "--format (onnx, c)" in err and "policy.bin" in err
    assert "--format" in _error([str(policy_file)], capsys)


def test_out_in_a_missing_directory(policy_file, tmp_path, capsys):
    out = tmp_path / "no" / "such" / "p.h"
    err = _error([str(policy_file), "--format", "c", "--out", str(out)], capsys)
    assert "does not exist" in err and str(tmp_path / "no" / "such") in err


def test_out_is_a_directory(policy_file, tmp_path, capsys):
    err = _error([str(policy_file), "--format", "c", "--out", str(tmp_path)], capsys)
    assert "is a directory" in err


@pytest.mark.skipif(
    hasattr(os, "geteuid") and os.geteuid() == 0, reason="root writes into read-only dirs"
)
def test_out_in_a_read_only_directory(policy_file, tmp_path, capsys):
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    try:
        err = _error([str(policy_file), "--format", "c", "--out", str(ro / "p.h")], capsys)
    finally:
        ro.chmod(0o700)
    assert "not writable" in err


def test_a_failed_write_leaves_no_file(policy_file, tmp_path, monkeypatch):
    """An OSError while writing (disk full, say) is an ExportError and leaves nothing behind."""
    import scorpion_mjx.export.formats as formats

    def full(*_args, **_kw):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(formats.os, "fsync", full)
    with pytest.raises(ExportError, match="cannot write .*No space left on device"):
        export_policy(Policy.load(policy_file), tmp_path / "p.h", "c")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mine.npz"]


@pytest.mark.skipif(c_compiler() is None, reason="no C compiler (gcc or cc) on PATH")
def test_check_runs_the_header_and_fails_on_the_wrong_one(policy_file, tmp_path, capsys):
    out = tmp_path / "p.h"
    assert main([str(policy_file), "--out", str(out), "--check", "500"]) == 0
    assert "on 500 observations: max |error|" in capsys.readouterr().out
    other = random_policy(seed=3)  # the header of one policy checked against another
    assert max_error(other, out, "c", 500) > 0.01
    with pytest.raises(SystemExit):
        main([str(policy_file), "--check", "-1"])


def test_check_of_an_onnx_model(policy_file, tmp_path, capsys):
    pytest.importorskip("onnx", reason="needs the [onnx] extra")
    pytest.importorskip("onnxruntime", reason="needs the [onnx] extra")
    out = tmp_path / "p.onnx"
    assert main([str(policy_file), "--out", str(out), "--check", "500"]) == 0
    line = capsys.readouterr().out.splitlines()[-1]
    assert line.startswith(f"check: {out}") and "within 1e-05" in line
    assert max_error(random_policy(seed=3), out, "onnx", 500) > 0.01


def test_npz_needs_its_suffix_and_check_needs_a_compiler(policy_file, tmp_path, monkeypatch):
    import scorpion_mjx.export.check as check

    pol = Policy.load(policy_file)
    with pytest.raises(ExportError, match=r"end in \.npz"):
        export_policy(pol, tmp_path / "p.bin", "npz")
    export_policy(pol, tmp_path / "p.h", "c")
    monkeypatch.setattr(check, "c_compiler", lambda: None)
    with pytest.raises(ExportError, match="needs a C compiler"):
        max_error(pol, tmp_path / "p.h", "c", 10)
