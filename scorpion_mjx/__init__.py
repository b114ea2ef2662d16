"""scorpion_mjx: the scorpion robot's waypoint task on MuJoCo/MJX."""

__version__ = "0.1.0"

from scorpion_mjx import quiet_mjx  # noqa: E402

quiet_mjx.install()  # before any entry point imports MJX: no "Failed to import warp" notices


def _register_gymnasium_envs() -> None:
    """Register ``scorpion_mjx/ScorpionNav-v0`` when gymnasium is installed (lazy entry point,
    so importing scorpion_mjx does not import mujoco)."""
    try:
        import gymnasium
    except ImportError:
        return
    env_id = "scorpion_mjx/ScorpionNav-v0"
    if env_id not in gymnasium.registry:
        gymnasium.register(
            id=env_id,
            entry_point="scorpion_mjx.gym_env:ScorpionNavEnv",
            max_episode_steps=500,  # TaskConfig().episode_steps
        )


_register_gymnasium_envs()
