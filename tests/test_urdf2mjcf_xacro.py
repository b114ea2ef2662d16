"""xacro input (``robot.urdf.xacro`` with ``name:=value`` arguments) through the PyPI xacro
package (``pip install '.[xacro]'``); skipped where it is not installed."""

from __future__ import annotations

from pathlib import Path

import pytest

from scorpion_mjx.urdf2mjcf import ConversionConfig, URDFConversionError, convert
from scorpion_mjx.urdf2mjcf.cli import main
from scorpion_mjx.urdf2mjcf.xacro_input import parse_xacro_args

XBOT = (
    Path(__file__).parent
    / "assets"
    / "urdf"
    / "xacro"
    / "xbot_description"
    / "urdf"
    / "xbot.urdf.xacro"
)


def test_xacro_args_syntax():
    assert parse_xacro_args(["a:=1", "b:=x:=y", "c:="]) == {"a": "1", "b": "x:=y", "c": ""}
    with pytest.raises(URDFConversionError, match=r"'a=1' is not of the form name:=value"):
        parse_xacro_args(["a=1"])


def test_xacro_defaults_and_arguments(tmp_path):
    pytest.importorskip("xacro", reason="xacro input needs pip install '.[xacro]'")
    m = convert(XBOT, ConversionConfig(free_joint=False)).compile(scene=False)
    assert [m.body(i).name for i in range(1, m.nbody)] == ["left_base", "left_arm", "left_hand"]
    assert m.body("left_hand").pos[2] == pytest.approx(0.3)  # the include's macro, default arg
    cfg = ConversionConfig(free_joint=False, xacro_args={"prefix": "r_", "arm_length": "0.5"})
    m = convert(XBOT, cfg).compile(scene=False)
    assert m.joint("r_shoulder").range.tolist() == [-1.0, 1.0]
    assert m.body("r_hand").pos[2] == pytest.approx(0.5)
    out = tmp_path / "out"
    assert main([str(XBOT), "--out", str(out), "--xacro-arg", "prefix:=cli_"]) == 0
    assert 'name="cli_shoulder"' in (out / "xbot.xml").read_text()


def test_xacro_errors_name_the_cause(tmp_path, capsys):
    pytest.importorskip("xacro", reason="xacro input needs pip install '.[xacro]'")
    bad = tmp_path / "bad.urdf.xacro"
    bad.write_text(
        '<robot name="b" xmlns:xacro="http://www.ros.org/wiki/xacro">'
        '<link name="$(arg side)_base"/></robot>'
    )
    with pytest.raises(URDFConversionError, match=r"xacro cannot expand bad\.urdf\.xacro: .*side"):
        convert(bad)
    missing = tmp_path / "pkg.urdf.xacro"
    missing.write_text(
        '<robot name="p" xmlns:xacro="http://www.ros.org/wiki/xacro">'
        '<xacro:include filename="$(find no_such_pkg)/x.xacro"/><link name="a"/></robot>'
    )
    with pytest.raises(URDFConversionError, match=r"package 'no_such_pkg' not found"):
        convert(missing)
    assert main([str(bad), "--out", str(tmp_path / "o")]) == 2
    assert "xacro cannot expand" in capsys.readouterr().err
