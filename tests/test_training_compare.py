"""Run comparison: shared-step table, resumed-run de-duplication, plot, and bad inputs."""

from __future__ import annotations

import csv

import pytest

from scorpion_mjx.training.compare import comparison_table, load_curve, main, plot_curves
from scorpion_mjx.training.progress import CSV_FIELDS, CSV_NAME


def _write(run_dir, rows):
    run_dir.mkdir(parents=True, exist_ok=True)
    with open(run_dir / CSV_NAME, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=CSV_FIELDS)
        w.writeheader()
        for steps, final, ret in rows:
            w.writerow({"env_steps": steps, "final_distance_cm": final, "eval_return": ret})
    return run_dir


def test_table_uses_shared_steps_and_last_row_of_a_repeated_step(tmp_path):
    a = _write(tmp_path / "a", [(0, 150.0, -110), (100, 60.0, -70), (200, 40.0, -50)])
    # b was resumed at 100: its restart eval repeats that step with the restored policy's value.
    b = _write(tmp_path / "b", [(0, 60.0, -70), (100, 45.0, -52), (100, 44.0, -51), (300, 9, -9)])
    ca, cb = load_curve(a), load_curve(b, label="body frame")
    assert cb.steps == [0, 100, 300]
    table = comparison_table([ca, cb])
    lines = table.splitlines()
    assert lines[0] == "| env steps | a | body frame |"
    assert lines[2:] == ["| 0 | 150.0 | 60.0 |", "| 100 | 60.0 | 44.0 |"]
    png = plot_curves([ca, cb], tmp_path / "out" / "cmp.png", title="t")
    assert png.is_file() and png.stat().st_size > 1000


def test_accepts_the_csv_itself(tmp_path):
    d = _write(tmp_path / "run", [(0, 1.0, -1.0)])
    assert load_curve(d / CSV_NAME).label == "run"


def test_bad_inputs(tmp_path, capsys):
    with pytest.raises(FileNotFoundError, match="no progress.csv"):
        load_curve(tmp_path / "missing")
    empty = _write(tmp_path / "empty", [])
    with pytest.raises(ValueError, match="no eval rows"):
        load_curve(empty)
    junk = tmp_path / "junk.csv"
    junk.write_text("env_steps,final_distance_cm\nabc,1\n")
    with pytest.raises(ValueError, match="not a training progress CSV"):
        load_curve(junk)
    binary = tmp_path / "bin.csv"
    binary.write_bytes(b"\xff\xfe\x00garbage")
    with pytest.raises(ValueError):
        load_curve(binary)
    assert main([str(tmp_path / "missing")]) == 2
    assert "no progress.csv" in capsys.readouterr().err
    ok = _write(tmp_path / "ok", [(0, 1.0, -1.0)])
    with pytest.raises(SystemExit):
        main([str(ok), "--labels", "x,y"])
