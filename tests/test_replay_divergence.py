"""C MuJoCo replay: a diverging simulation ends the run where it diverges."""

import pytest

pytestmark = pytest.mark.timeout(60)


def test_replay_stops_stepping_at_the_first_sign_of_divergence():
    """A diverging state ends the control step at once: stepped on, a NaN pose reached
    MuJoCo's heightfield collider, which segfaulted (rough terrain, 2026-12-17)."""
    from scorpion_mjx.replay import ReplayEnv

    env = ReplayEnv()
    env.reset(start_xy_cm=(0.0, 0.0), yaw=0.0)
    env.data.qvel[:] = 1e30  # beyond MuJoCo's "huge value" limit
    _, _, terminated, _ = env.step([1.0, 1.0, 0.0])
    assert terminated
    assert env.time == pytest.approx(env.model.opt.timestep)  # one substep, not fifteen
