import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import oceanchat.sim  # noqa: F401  (registers the env ids)


@pytest.mark.slow
def test_env_passes_gymnasiums_checker():
    env = gym.make("oceanchat/CanyonTransit-v0")
    check_env(env.unwrapped, skip_render_check=True)


def test_module_prefixed_id_and_rollout():
    env = gym.make("oceanchat.sim:CanyonTransit-v0")
    obs, info = env.reset(seed=5)
    assert obs.shape == env.observation_space.shape and obs in env.observation_space
    d0 = info["distance_to_exit_m"]
    total = 0.0
    for _ in range(50):  # straight ahead at full speed: toward the exit at first
        obs, reward, terminated, _truncated, info = env.step(np.array([0.0, 0.0, 1.0], dtype=np.float32))
        total += reward
        assert not terminated
    assert total == pytest.approx(d0 - info["distance_to_exit_m"], abs=1e-6)
    assert total > 2.0
    obs2, _ = env.reset(seed=5)
    obs3, _ = env.reset(seed=5)
    assert np.array_equal(obs2, obs3)
