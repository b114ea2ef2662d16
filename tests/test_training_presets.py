"""Presets are valid and paper-faithful; the command line exposes and applies every option."""

from __future__ import annotations

import dataclasses
import json
import os
import subprocess
import sys

import pytest
from markers import needs_warp

from scorpion_mjx.training.cli import build_parser, config_from_args, main
from scorpion_mjx.training.presets import PRESETS, TrainConfig, get_preset
from scorpion_mjx.training.runner import steps_layout

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_presets_valid_and_paper_values(name):
    cfg = get_preset(name)
    cfg.validate(device_count=1)
    assert cfg.preset == name
    # the paper's learning rate, but for the fine-tune of an already trained policy
    assert cfg.learning_rate == 1e-3
    assert cfg.discounting == 0.99 and cfg.entropy_cost == 5e-4
    assert cfg.policy_hidden_sizes == (128, 64) and cfg.value_hidden_sizes == (128, 64)
    assert cfg.activation == "tanh"
    layout = steps_layout(cfg)
    assert layout["total_env_steps"] >= cfg.num_timesteps
    assert layout["env_steps_per_eval"] % layout["env_steps_per_update"] == 0
    assert TrainConfig.from_dict(json.loads(json.dumps(cfg.to_dict()))) == cfg


def test_preset_backends_and_sizes():
    assert PRESETS["paper"].backend == "mjx" and PRESETS["paper"].num_envs >= 4096
    assert PRESETS["cpu"].backend == "mujoco" and PRESETS["smoke"].backend == "mujoco"
    assert (
        steps_layout(PRESETS["smoke"])["total_env_steps"]
        < steps_layout(PRESETS["cpu"])["total_env_steps"]
        < steps_layout(PRESETS["paper"])["total_env_steps"]
    )
    for n in (2, 4, 8):  # multi-GPU hosts: the paper layout divides by the device count
        PRESETS["paper"].validate(device_count=n)
        PRESETS["fast"].validate(device_count=n)
    # the paper preset observes what the paper's policy did; the others the heading frame
    assert PRESETS["paper"].task == {}
    assert PRESETS["fast"].task == PRESETS["cpu"].task == {"observation": "heading_frame"}
    fast, paper = PRESETS["fast"], PRESETS["paper"]
    assert steps_layout(fast)["env_steps_per_update"] == steps_layout(paper)["env_steps_per_update"]


def test_get_preset_returns_a_copy():
    a = get_preset("smoke")
    a.task["observation"] = "sincos_yaw"
    assert get_preset("smoke").task == {}


def test_invalid_layouts_are_explained():
    with pytest.raises(ValueError, match="multiple of num_envs"):
        get_preset("smoke").replace(num_envs=48).validate()
    with pytest.raises(ValueError, match="divide by the 2 local devices"):
        get_preset("smoke").replace(num_envs=8, batch_size=9, num_minibatches=8).validate(2)
    with pytest.raises(ValueError, match="backend"):
        get_preset("smoke").replace(backend="bullet").validate()
    with pytest.raises(ValueError, match="num_evals"):
        get_preset("smoke").replace(num_evals=1).validate()
    with pytest.raises(ValueError, match="progress_every_s=0 must be > 0"):
        get_preset("smoke").replace(progress_every_s=0).validate()
    get_preset("smoke").replace(progress_every_s=None).validate()  # None: lines at evals only


def test_cli_help_lists_every_option():
    res = subprocess.run(
        [sys.executable, "train.py", "--help"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert res.returncode == 0, res.stderr
    text = res.stdout
    for flag in ("--preset", "--resume", "--export", "--out", "--run-dir", "--print-config"):
        assert flag in text
    for f in dataclasses.fields(TrainConfig):
        if f.name != "preset":
            assert "--" + f.name.replace("_", "-") in text, f.name
    envs = "paper: 8192; fast: 8192; robust: 8192; robust_cpu: 8192; cpu: 64; smoke: 32"
    assert envs in " ".join(text.split())


def test_cli_overrides_apply():
    args = build_parser().parse_args(
        [
            "--preset",
            "smoke",
            "--backend",
            "mjx",
            "--num-timesteps",
            "5000",
            "--num-envs",
            "32",
            "--seed",
            "7",
            "--task",
            'observation="sincos_yaw"',
            "--task",
            "episode_steps=200",
            "--env-config",
            "random_target=true",
            "--policy-hidden-sizes",
            "64,32",
            "--no-normalize-observations",
            "--max-grad-norm",
            "none",
            "--learning-rate",
            "3e-4",
        ]
    )
    cfg = config_from_args(args)
    assert cfg.preset == "smoke" and cfg.backend == "mjx" and cfg.num_timesteps == 5000
    assert cfg.num_envs == 32 and cfg.seed == 7 and cfg.learning_rate == 3e-4
    assert cfg.task == {"observation": "sincos_yaw", "episode_steps": 200}
    assert cfg.env_config == {"random_target": True}
    assert cfg.policy_hidden_sizes == (64, 32) and cfg.normalize_observations is False
    assert cfg.max_grad_norm is None
    assert cfg.batch_size == PRESETS["smoke"].batch_size  # untouched values keep the preset's


def test_cli_print_config_and_errors(capsys):
    assert main(["--preset", "cpu", "--seed", "3", "--print-config"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["preset"] == "cpu" and out["seed"] == 3 and out["backend"] == "mujoco"
    assert main(["--preset", "smoke", "--num-envs", "48", "--print-config"]) == 2
    assert "multiple of num_envs" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["--preset", "nope"])


def test_evaluation_hook(monkeypatch, tmp_path):
    import types

    from scorpion_mjx.training.runner import maybe_run_evaluation

    calls, lines = [], []
    fake = types.ModuleType("scorpion_mjx.evaluation")

    def run_evaluation(policy, **kw):
        calls.append((policy, kw))
        return {"runs": 25, "converged": 24, "mean_final_error_cm": 3.2}

    fake.run_evaluation = run_evaluation
    monkeypatch.setitem(sys.modules, "scorpion_mjx.evaluation", fake)
    cfg = get_preset("smoke")
    report = maybe_run_evaluation(tmp_path / "policy.npz", tmp_path, cfg, lines.append)
    assert report["converged"] == 24 and calls[0][0] == str(tmp_path / "policy.npz")
    assert calls[0][1]["out_dir"] == tmp_path / "evaluation"
    assert "24/25 converged" in lines[-1]

    def broken(policy, **kw):
        raise RuntimeError("boom")

    fake.run_evaluation = broken
    assert maybe_run_evaluation(tmp_path / "p.npz", tmp_path, cfg, lines.append) is None
    assert "evaluation failed" in lines[-1] and "boom" in lines[-1]

    monkeypatch.setitem(sys.modules, "scorpion_mjx.evaluation", None)  # not installed
    assert maybe_run_evaluation(tmp_path / "p.npz", tmp_path, cfg, lines.append) is None
    assert "not available" in lines[-1]
    pm = cfg.replace(env="pointmass")
    monkeypatch.setitem(sys.modules, "scorpion_mjx.evaluation", fake)
    assert maybe_run_evaluation(tmp_path / "p.npz", tmp_path, pm, lines.append) is None


@needs_warp
def test_training_on_warp_sizes_the_contact_buffer_for_the_batch():
    """Warp keeps one contact buffer for all envs: sized for the larger of the training and
    evaluation batches unless the config sets it."""
    from scorpion_mjx.task import TaskConfig
    from scorpion_mjx.training.runner import make_training_env

    cfg = dataclasses.replace(
        get_preset("smoke"), backend="mjx", env_config={"mjx_impl": "warp"}, num_envs=4
    )
    env = make_training_env(cfg, TaskConfig())
    assert env.config.warp_worlds == max(4, cfg.num_eval_envs)
    cfg = dataclasses.replace(cfg, env_config={"mjx_impl": "warp", "warp_worlds": 3})
    assert make_training_env(cfg, TaskConfig()).config.warp_worlds == 3


def test_validate_checks_the_env_config_before_a_run_starts():
    cfg = dataclasses.replace(get_preset("fast"), env_config={"substep_fusion": 3})
    with pytest.raises(ValueError, match="env_config: .*substep_fusion=3 needs mjx_impl='warp'"):
        cfg.validate()
    with pytest.raises(ValueError, match="env_config: unknown EnvConfig keys"):
        dataclasses.replace(get_preset("fast"), env_config={"substeps": 3}).validate()
    dataclasses.replace(
        get_preset("fast"), env_config={"mjx_impl": "warp", "substep_fusion": 3}
    ).validate()


def test_the_log_names_the_mjx_implementation_a_run_steps():
    """Runs on MJX-JAX and on MuJoCo Warp share a preset; the devices line tells them apart."""
    from scorpion_mjx.training.runner import describe_physics

    smoke = get_preset("smoke")
    # on this CPU the JAX implementation, and the line says why (impl_choice.py)
    assert describe_physics(smoke.replace(backend="mjx")).startswith(
        "env=scorpion backend=mjx mjx_impl=jax (MuJoCo Warp is the default only on a CUDA GPU"
    )
    warp = smoke.replace(backend="mjx", env_config={"mjx_impl": "warp"})
    assert describe_physics(warp).endswith("mjx_impl=warp (set in env_config)")
    assert describe_physics(smoke) == "env=scorpion backend=mujoco"
    assert describe_physics(smoke.replace(env="pointmass", backend="mjx")) == (
        "env=pointmass backend=mjx"
    )


def test_a_bad_task_option_is_refused_before_the_run(capsys):
    with pytest.raises(ValueError, match="task: TaskConfig.observation='bogus'"):
        get_preset("smoke").replace(task={"observation": "bogus"}).validate()
    with pytest.raises(ValueError, match="unknown TaskConfig keys"):
        get_preset("smoke").replace(task={"no_such_key": 1}).validate()
    assert main(["--preset", "smoke", "--task", "observation=bogus", "--print-config"]) == 2
    assert "TaskConfig.observation='bogus'" in capsys.readouterr().err
