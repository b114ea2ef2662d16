"""The scenario table of evaluate.py: the command line's errors, and the table on a tiny run."""

from __future__ import annotations

import json

import pytest

from scorpion_mjx.evaluation import cli
from scorpion_mjx.evaluation import scenario_table as st

pytestmark = pytest.mark.timeout(300)


def usage_error(capsys, *argv: str) -> str:
    with pytest.raises(SystemExit) as exc:
        cli.main(list(argv))
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1, err
    return err


@pytest.mark.parametrize(
    "argv, needle",
    [
        (["--scenario", "no_such_scenario"], "unknown scenario 'no_such_scenario'"),
        (["--scenario", "friction:mu=-1"], "mu=-1 is outside"),
        (["--scenario", "friction:grip=2"], "unknown parameter 'grip'"),
        (["--scenario", "friction:mu"], "expected param=value"),
        (["--scenario", "slope:direction=sideways"], "direction='sideways'"),
        (["--scenario", "friction,friction"], "listed twice"),
        (["--scenario", ","], "no scenario"),
        (
            ["--scenario", "friction", "--engines", "mujoco,bullet3"],
            "unknown engine(s) ['bullet3']",
        ),
        (["--scenario", "friction", "--engines", "mujoco,mujoco"], "names an engine twice"),
        (["--scenario", "friction", "--protocol", "waypoint-shift"], "random-starts"),
        (["--scenario", "friction", "--compare-baseline"], "column already"),
        (["--scenario", "nominal", "--scenarios", "all"], "exclude each other"),
        (["--scenario", "nominal", "--no-heading", "--controller", "heading"], "no column"),
        (["--policy", "a.npz", "--policy", "b.npz"], "need --scenario"),
        (["--engines", "mujoco"], "--engines needs --scenario"),
        (["--resume"], "--resume needs --scenario"),
        (["--engine", "pybullet", "--gait-check-s", "0"], "--gait-check-s must be > 0"),
    ],
)
def test_bad_scenario_command_lines_are_one_line_errors(capsys, tmp_path, argv, needle):
    err = usage_error(capsys, *argv, "--out", str(tmp_path))
    assert needle in err, err


def test_scenario_items_keep_the_names_as_written():
    from scorpion_mjx import scenarios

    items = cli.scenario_items("friction:mu=0.5, latency+noise")
    assert [n for n, _ in items] == ["friction:mu=0.5", "latency+noise"]
    assert items[0][1] == scenarios.Friction(mu=0.5)
    assert {p.name for p in items[1][1].parts()} == {"latency", "noise"}
    assert [n for n, _ in cli.scenario_items("all")] == list(scenarios.PRESETS)


@pytest.fixture(scope="module")
def tiny_table(tmp_path_factory):
    """Two scenarios x the heading controller in C MuJoCo, 2 starts x 40 steps."""
    from scorpion_mjx import scenarios

    items = [("nominal", scenarios.Scenario()), ("weak", scenarios.WeakMotor(factor=0.0))]
    cols = st.make_columns(heading=True, policies=None)
    table = st.run_table(items, cols, engines=["mujoco"], runs=2, steps=40, progress=False)
    out = tmp_path_factory.mktemp("table")
    return table, out, st.write_table(table, out)


def test_table_writer_writes_json_markdown_and_plot(tiny_table):
    table, out, files = tiny_table
    assert [f.name for f in files] == [
        "scenario_table.md",
        "scenario_table.png",
        "scenario_table.json",
    ]
    data = json.loads((out / "scenario_table.json").read_text())
    assert data["protocol"]["runs"] == 2 and data["engines"] == ["mujoco"]
    assert [r["scenario"] for r in data["rows"]] == ["nominal", "weak"]
    cell = data["rows"][0]["cells"]["mujoco"]["heading"]
    assert cell["status"] == "ok" and cell["runs"] == 2 and len(cell["final_errors_cm"]) == 2
    for key in (
        "converged",
        "mean_final_error_cm",
        "median_final_error_cm",
        "invalid_physics_runs",
    ):
        assert key in cell
    assert (out / "scenario_table.png").stat().st_size > 1000
    md = (out / "scenario_table.md").read_text()
    assert "| nominal | `nominal` |" in md and "### C MuJoCo" in md
    assert "| weak | `weak_motor(side='left', factor=0.0)` |" in md


def test_the_table_measures_the_scenario(tiny_table):
    """The same starts in both rows; a dead left motor moves the robot less far."""
    table, _, _ = tiny_table
    nominal, weak = (r["cells"]["mujoco"]["heading"] for r in table["rows"])
    moved = [
        abs(a - b) for a, b in zip(nominal["final_errors_cm"], weak["final_errors_cm"], strict=True)
    ]
    assert max(moved) > 0.5  # the scenario changed the runs


def fake_table() -> dict:
    def cell(conv, mean, invalid=0):
        return {
            "status": "ok",
            "runs": 25,
            "converged": conv,
            "mean_final_error_cm": mean,
            "median_final_error_cm": mean,
            "mean_time_to_margin_s": 30.0,
            "invalid_physics_runs": invalid,
            "loop_gap_max_mm": 2.5,
        }

    skip = {"status": "unsupported", "reason": "PyBullet cannot run scenario x"}
    return {
        "protocol": {"name": "random-starts", "runs": 25, "steps": 1000, "seed": 0,
                     "margin_cm": 5.0, "window_s": 10.0},  # fmt: skip
        "engines": ["mujoco", "pybullet"],
        "columns": [{"label": "heading"}, {"label": "policy"}],
        "rows": [
            {"scenario": "nominal", "label": "nominal",
             "cells": {"mujoco": {"heading": cell(25, 2.3), "policy": cell(24, 1.5)},
                       "pybullet": {"heading": cell(23, 3.0), "policy": cell(19, 3.0, 1)}}},
            {"scenario": "x", "label": "x()",
             "cells": {"mujoco": {"heading": cell(25, 2.0), "policy": cell(20, 4.0)},
                       "pybullet": {"heading": skip, "policy": skip}}},
        ],
    }  # fmt: skip


def test_markdown_gives_the_engines_difference_and_unsupported_cells():
    md = st.format_markdown(fake_table())
    assert "### PyBullet minus C MuJoCo" in md
    assert "| nominal | -2 runs, 0.7 cm | -5 runs, 1.5 cm |" in md
    assert "| x | n/a | n/a |" in md
    assert "n/a: PyBullet cannot run scenario x" in md
    assert "19/25 · 3.0 / 3.0 cm · 30 s · **1 invalid**" in md
    assert "largest loop gap over all cells: 2.5 mm" in md


def test_plot_of_a_table_with_unsupported_cells(tmp_path):
    path = st.plot_table(fake_table(), tmp_path / "t.png")
    assert path.stat().st_size > 1000


def test_unknown_policy_column_is_a_clear_error(tmp_path, capsys):
    rc = cli.main(["--scenario", "nominal", "--policy", str(tmp_path / "nope.npz"),
                   "--runs", "1", "--steps", "1", "--out", str(tmp_path), "--quiet"])  # fmt: skip
    assert rc == 1
    assert "nope.npz" in capsys.readouterr().err


def test_an_interrupted_table_resumes_from_its_partial_file(tmp_path, monkeypatch):
    from scorpion_mjx import scenarios

    items = [("nominal", scenarios.Scenario()), ("latency", scenarios.ActionLatency(steps=1))]
    cols = st.make_columns(heading=True, policies=None)
    partial = tmp_path / st.PARTIAL_NAME
    kw = dict(engines=["mujoco"], runs=1, steps=5, progress=False, partial_path=partial)
    first = st.run_table(items[:1], cols, **kw)
    assert json.loads(partial.read_text())["cells"]  # written after the cell

    calls = []
    real = st.protocols.random_starts
    monkeypatch.setattr(
        st.protocols, "random_starts", lambda *a, **k: calls.append(k["scenario"]) or real(*a, **k)
    )
    again = st.run_table(items, cols, resume=True, **kw)
    assert calls == [items[1][1]]  # only the new row ran
    assert again["rows"][0]["cells"] == first["rows"][0]["cells"]
    st.run_table(items[:1], cols, resume=True, **{**kw, "steps": 6})  # other settings: rerun
    assert len(calls) == 2
    st.write_table(again, tmp_path, plot=False)
    assert not partial.exists()


def test_a_finished_table_gains_a_column_without_running_the_others(tmp_path, monkeypatch):
    """``--resume`` reuses a finished table's cells per column: adding a policy column runs
    only that column; a changed policy file (other SHA-256) or model runs again."""
    import shutil

    from scorpion_mjx import scenarios
    from scorpion_mjx.evaluation.runner import default_policy_path

    items = [("nominal", scenarios.Scenario())]
    partial = tmp_path / st.PARTIAL_NAME
    kw = dict(engines=["mujoco"], runs=1, steps=5, progress=False, partial_path=partial)
    first = st.run_table(items, st.make_columns(heading=True, policies=[None]), **kw)
    st.write_table(first, tmp_path, plot=False)
    assert not partial.exists()

    calls = []
    real = st.protocols.random_starts
    monkeypatch.setattr(
        st.protocols, "random_starts", lambda *a, **k: calls.append(a[3]) or real(*a, **k)
    )
    copy = tmp_path / "robust.npz"
    shutil.copy(default_policy_path(), copy)
    cols = st.make_columns(heading=True, policies=[str(default_policy_path()), str(copy)])
    assert [c.label for c in cols] == ["heading", "scorpion_ppo (shipped)", "robust"]
    again = st.run_table(items, cols, resume=True, **kw)
    assert len(calls) == 1  # only the new column ran
    cells = again["rows"][0]["cells"]["mujoco"]
    assert cells["heading"] == first["rows"][0]["cells"]["mujoco"]["heading"]
    assert again["columns"][2]["id"].startswith("sha256:")

    st.write_table(again, tmp_path, plot=False)
    copy.write_bytes(copy.read_bytes() + b"\0")  # another file under the same name
    st.run_table(items, cols, resume=True, **kw)
    assert len(calls) == 2
    assert st.reusable_cells([tmp_path / "scenario_table.json"], {"protocol": {}}, {}) == {}


def test_scenario_file_names_keep_every_part_of_the_spelling():
    from pathlib import Path

    names = ["friction_0.5", "friction:mu=0.5", "slope:degrees=10:direction=down+noise"]
    stems = [st._slug(n) for n in names]
    assert len(set(stems)) == 3
    for stem in stems:
        assert Path(stem).with_suffix(".png").name == stem + ".png"
