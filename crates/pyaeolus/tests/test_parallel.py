"""The PettingZoo parallel environment against PettingZoo's API test."""

import numpy as np
from pettingzoo.test import parallel_api_test

import aeolus


def test_the_parallel_env_passes_the_pettingzoo_api_test(small_config):
    env = aeolus.parallel_env(**small_config)
    parallel_api_test(env, num_cycles=50)


def test_agents_leave_when_their_episode_ends():
    env = aeolus.parallel_env(grid=1, agents_per_area=2, islands=False, max_steps=10)
    obs, infos = env.reset(seed=0)
    assert env.agents == ["agent_0", "agent_1"]
    actions = {a: np.zeros(2, dtype=np.float32) for a in env.agents}
    env.step(actions)
    obs, rewards, terms, truncs, infos = env.step(actions)
    assert all(truncs.values()) and env.agents == []
    assert set(obs) == {"agent_0", "agent_1"}
