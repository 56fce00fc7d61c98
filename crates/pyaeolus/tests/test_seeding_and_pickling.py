"""Gymnasium's seeding (a seed seeds once; unseeded resets continue the stream; never
seeded, two environments differ), environments that pickle by their configuration and
seed, and SB3's `is_success` (issue 16, items 3, 5 and 6)."""

import pickle

import numpy as np

import aeolus
from aeolus.parallel import parallel_env


def _first_obs(env, **kw):
    obs, _ = env.reset(**kw)
    return obs


def test_a_seed_seeds_once_and_unseeded_resets_continue_its_stream(small_config):
    a, b = aeolus.VecEnv(**small_config), aeolus.VecEnv(**small_config)
    first = [_first_obs(a, seed=7)] + [_first_obs(a) for _ in range(3)]
    again = [_first_obs(b, seed=7)] + [_first_obs(b) for _ in range(3)]
    # The same seed, the same stream of episodes; each episode a new draw.
    for x, y in zip(first, again):
        np.testing.assert_array_equal(x, y)
    assert not any(np.array_equal(first[k], first[k + 1]) for k in range(3))
    # The seed of each reset is kept: giving it back repeats that reset.
    _first_obs(a)
    np.testing.assert_array_equal(_first_obs(b, seed=a.seed_used), a.scene.observations())


def test_a_configured_seed_is_the_first_reset_and_no_seed_at_all_is_entropy(small_config):
    configured = aeolus.VecEnv(**small_config, seed=4)
    built = configured.scene.observations().copy()
    np.testing.assert_array_equal(_first_obs(configured), built)
    # Neither the configuration nor reset gives a seed: two fresh environments differ.
    x, y = aeolus.VecEnv(**small_config), aeolus.VecEnv(**small_config)
    assert not np.array_equal(_first_obs(x), _first_obs(y))
    assert x.seed_used != y.seed_used


def test_every_pettingzoo_episode_is_a_new_map(small_config):
    env = parallel_env(**small_config)
    starts = []
    for k in range(3):
        obs, _ = env.reset(seed=5 if k == 0 else None)
        starts.append(np.stack([obs[a] for a in env.possible_agents]))
    assert not np.array_equal(starts[0], starts[1])
    assert not np.array_equal(starts[1], starts[2])


def test_environments_pickle_by_configuration_and_seed(small_config):
    for env in (aeolus.VecEnv(**small_config), parallel_env(**small_config), aeolus.WaypointEnv()):
        env.reset(seed=3)
        copy = pickle.loads(pickle.dumps(env))
        assert type(copy) is type(env)
        # The copy is a new scene on the same configuration and stream: reset with the
        # same seed, it starts where the original does.
        a, b = env.reset(seed=11)[0], copy.reset(seed=11)[0]
        if isinstance(a, dict):
            a, b = np.stack(list(a.values())), np.stack(list(b.values()))
        np.testing.assert_array_equal(a, b)


def test_is_success_is_the_reached_outcome(small_config):
    env = aeolus.VecEnv(**small_config, max_steps=40)
    env.reset(seed=1)
    for _ in range(30):
        *_, info = env.step(np.tile([[1.0, 0.3]], (env.num_envs, 1)))
        np.testing.assert_array_equal(info["is_success"], info["outcome"] == "reached")
    single = aeolus.WaypointEnv()
    single.reset(seed=0)
    *_, info = single.step(np.zeros(2))
    assert info["is_success"] is (info["outcome"] == "reached")


def test_gymnasiums_async_vector_env_forks_workers_that_step():
    # The parent builds one environment (for the spaces), then forks its workers: each must
    # build its own thread pool instead of waiting on the parent's, whose threads are gone.
    # Run in a subprocess so that a hang fails the test instead of stopping the suite.
    import subprocess
    import sys

    script = (
        "import gymnasium as gym, numpy as np, aeolus\n"
        "envs = gym.make_vec('aeolus/Waypoint-v0', num_envs=2, vectorization_mode='async')\n"
        "obs, _ = envs.reset(seed=0)\n"
        "for _ in range(5):\n"
        "    obs, *_ = envs.step(np.zeros((2, 2), dtype=np.float32))\n"
        "envs.close()\n"
        "print(obs.shape)\n"
    )
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip().startswith("(2,"), out.stdout


def test_supersuits_concat_vec_envs_copies_the_pettingzoo_env(small_config):
    # The standard PettingZoo → SB3 recipe: SuperSuit copies the environment by pickling it.
    import supersuit as ss

    venv = ss.pettingzoo_env_to_vec_env_v1(parallel_env(**small_config))
    venv = ss.concat_vec_envs_v1(venv, 2, num_cpus=1, base_class="stable_baselines3")
    agents = len(parallel_env(**small_config).possible_agents)
    obs = venv.reset()
    assert obs.shape[0] == 2 * agents
    for _ in range(3):
        obs, rewards, dones, infos = venv.step(np.zeros((venv.num_envs, 2), dtype=np.float32))
    assert np.isfinite(obs).all() and rewards.shape == (2 * agents,)
    assert all("is_success" in info for info in infos)
    venv.close()
