"""The single-agent environments against Gymnasium's checker."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import aeolus


@pytest.mark.parametrize("env_id", ["aeolus/Waypoint-v0", "aeolus/Colav-v0"])
def test_registered_envs_pass_the_gymnasium_checker(env_id):
    env = gym.make(env_id)
    check_env(env.unwrapped, skip_render_check=True)


def test_a_seed_reproduces_a_trajectory():
    def run(seed):
        env = aeolus.WaypointEnv()
        obs, _ = env.reset(seed=seed)
        out = [obs]
        for k in range(20):
            obs, r, term, trunc, _ = env.step(np.array([0.8, 0.3 * np.sin(k)], dtype=np.float32))
            out += [obs, np.array([r])]
        return out

    a, b, c = run(5), run(5), run(6)
    assert all(np.array_equal(x, y) for x, y in zip(a, b))
    assert not np.array_equal(a[0], c[0])


def test_a_wrong_action_shape_is_an_error():
    env = aeolus.WaypointEnv()
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"expected \(2,\)"):
        env.step(np.zeros(3))
