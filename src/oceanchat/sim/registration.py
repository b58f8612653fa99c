"""Gymnasium registration (light: imports only gymnasium; the env module loads on make())."""

from __future__ import annotations


def register_envs() -> None:
    import gymnasium as gym

    for env_id in ("oceanchat/CanyonTransit-v0", "CanyonTransit-v0"):
        # the bare id serves gymnasium.make("oceanchat.sim:CanyonTransit-v0")
        if env_id not in gym.registry:
            gym.register(
                id=env_id,
                entry_point="oceanchat.sim.gym_env:CanyonTransitEnv",
                kwargs={"scenario": "canyon-v0"},
            )
