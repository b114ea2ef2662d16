"""Why a policy loses the waypoint in one engine: trace its hold, and the drive's open loop.

Used on 2026-12-22 for docs/training.md ("Standing still at the waypoint"). Two modes:

``trace``: one start of the random-starts protocol (start seed, run index) in C MuJoCo or
PyBullet; prints, every ``--every`` control steps from ``--from``, the distance, the target in
the heading frame (cm), the bearing, roll and pitch and the action.

``stiff-servo``: the random-starts runs in C MuJoCo with both drive servos ``--factor`` times
as stiff (kv and the gain on the command together, so the same set point); prints how many
hold 5 cm over the last 10 s and the final distances. Asks whether a servo that tracks small
commands harder, as PyBullet's velocity motor does, breaks the hold.

``open-loop``: each engine from the same start, 20 steps at rest, then ``--steps`` steps of
constant actions; prints how far the base moved and turned. Shows how the two engines answer
the small commands a policy holds the waypoint with.

    cd docs/robust_from_imitation/hold_diagnosis
    python trace_hold.py trace POLICY.npz --engine pybullet --run 24 --from 700
    python trace_hold.py stiff-servo POLICY.npz --factor 10
    python trace_hold.py open-loop
"""

from __future__ import annotations

import argparse

import mujoco
import numpy as np

from scorpion_mjx import task
from scorpion_mjx.evaluation.bullet_replay import BulletReplayEnv
from scorpion_mjx.evaluation.metrics import run_metrics
from scorpion_mjx.evaluation.protocols import draw_starts
from scorpion_mjx.policy import Policy
from scorpion_mjx.replay import ReplayEnv

ENGINES = {"mujoco": ReplayEnv, "pybullet": BulletReplayEnv}
OPEN_LOOP_ACTIONS = ((0.03, 0.03, 0.06), (0.08, -0.03, 0.06), (0.15, 0.15, 0.06), (0.3, 0.3, 0.06))


def trace(args: argparse.Namespace) -> None:
    policy = Policy.load(args.policy)
    cfg = task.TaskConfig.from_dict(policy.metadata["task_config"])
    xy, yaw = draw_starts(args.runs, args.seed, cfg)
    env = ENGINES[args.engine](None, cfg)
    obs = env.reset(start_xy_cm=xy[args.run], yaw=float(yaw[args.run]), target_cm=(0.0, 0.0))
    for t in range(args.steps):
        action = np.asarray(policy(obs))
        if t >= args.start and t % args.every == 0:
            bearing = np.degrees(np.arctan2(obs[1], obs[0]))
            print(
                f"step {t:4d}  {env.distance_cm():5.2f} cm  target ({obs[0] * 100:5.2f}, "
                f"{obs[1] * 100:5.2f}) cm  bearing {bearing:4.0f} deg  roll {obs[2]:6.3f}  "
                f"pitch {obs[3]:6.3f}  action {np.round(action, 2)}"
            )
        obs, _, done, _ = env.step(action)
        if done:
            print(f"ended at step {t + 1} (invalid physics)")
            break
    print(f"final distance {env.distance_cm():.2f} cm")


def stiff_servo(args: argparse.Namespace) -> None:
    policy = Policy.load(args.policy)
    cfg = task.TaskConfig.from_dict(policy.metadata["task_config"])
    xy, yaw = draw_starts(args.runs, args.seed, cfg)
    env = ReplayEnv(None, cfg)
    for name in ("motor_left", "motor_right"):
        a = mujoco.mj_name2id(env.model, mujoco.mjtObj.mjOBJ_ACTUATOR, name)
        env.model.actuator_gainprm[a, 0] *= args.factor
        env.model.actuator_biasprm[a, 2] *= args.factor
    held, finals = 0, []
    for i in range(args.runs):
        obs = env.reset(start_xy_cm=xy[i], yaw=float(yaw[i]), target_cm=(0.0, 0.0))
        dist = np.full(args.steps + 1, np.nan)  # NaN after an invalid-physics end
        dist[0] = env.distance_cm()
        for k in range(args.steps):
            obs, _, done, _ = env.step(np.asarray(policy(obs)))
            if done:
                break
            dist[k + 1] = env.distance_cm()
        held += run_metrics(dist, cfg.control_dt, margin_cm=5.0)["converged"]
        finals.append(round(float(dist[-1]), 1))
    print(f"servos x{args.factor:g}: {held} / {args.runs} hold 5 cm; finals (cm) {finals}")


def open_loop(args: argparse.Namespace) -> None:
    cfg = task.TaskConfig(observation="heading_frame")
    for name, cls in ENGINES.items():
        env = cls(None, cfg)
        for action in OPEN_LOOP_ACTIONS:
            env.reset(start_xy_cm=(50.0, 0.0), yaw=0.0, target_cm=(0.0, 0.0))
            for _ in range(20):
                env.step([0.0, 0.0, 0.06])
            xy0, yaw0 = env.base_xy_cm.copy(), env.yaw
            for _ in range(args.steps):
                env.step(action)
            moved = np.linalg.norm(env.base_xy_cm - xy0)
            turned = np.degrees(env.yaw - yaw0)
            print(f"{name:8s} action {action}: moved {moved:5.2f} cm, turned {turned:6.1f} deg")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="mode", required=True)
    t = sub.add_parser("trace")
    t.add_argument("policy")
    t.add_argument("--engine", choices=sorted(ENGINES), default="pybullet")
    t.add_argument("--run", type=int, default=0)
    t.add_argument("--runs", type=int, default=25)
    t.add_argument("--seed", type=int, default=0)
    t.add_argument("--steps", type=int, default=1000)
    t.add_argument("--from", dest="start", type=int, default=0)
    t.add_argument("--every", type=int, default=5)
    k = sub.add_parser("stiff-servo")
    k.add_argument("policy")
    k.add_argument("--factor", type=float, default=10.0)
    k.add_argument("--runs", type=int, default=25)
    k.add_argument("--seed", type=int, default=0)
    k.add_argument("--steps", type=int, default=1000)
    o = sub.add_parser("open-loop")
    o.add_argument("--steps", type=int, default=200)
    args = parser.parse_args()
    {"trace": trace, "stiff-servo": stiff_servo, "open-loop": open_loop}[args.mode](args)


if __name__ == "__main__":
    main()
