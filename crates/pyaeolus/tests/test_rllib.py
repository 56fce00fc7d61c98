"""`aeolus.rllib`: the training scene as an RLlib MultiAgentEnv, PPO on a local Ray
cluster of two env runners, and the export that the native controller runs."""

import json
import subprocess
import sys

import numpy as np
import pytest

ray = pytest.importorskip("ray")
pytest.importorskip("ray.rllib")
torch = pytest.importorskip("torch")

import aeolus  # noqa: E402
import aeolus.rllib as ar  # noqa: E402
from aeolus._options import with_compact_sea  # noqa: E402
from aeolus.train.model import ActorCritic, RunningMeanStd  # noqa: E402
from aeolus.train.ppo_config import PPOConfig  # noqa: E402

# One area of two vessels on the compact sea: builds and steps in milliseconds.
TINY = {"grid": 1, "areas": 1, "agents_per_area": 2, "islands": False}


def tiny_env_config(**kw):
    text, base = aeolus.load_config(TINY)
    return {"config": with_compact_sea(text), "base": base, **kw}


def test_import_aeolus_does_not_import_ray():
    code = "import sys, aeolus, aeolus.train, aeolus.eval; print('ray' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_the_agents_and_steps_are_the_pettingzoo_envs():
    env = ar.AeolusMultiAgentEnv(tiny_env_config())
    pz = aeolus.parallel_env(**TINY)
    assert env.possible_agents == pz.possible_agents == ["agent_0", "agent_1"]
    obs, _ = env.reset(seed=5)
    pz_obs, _ = pz.reset(seed=5)
    assert set(obs) == {"agent_0", "agent_1"}
    assert obs["agent_0"].shape == env.observation_spaces["agent_0"].shape
    actions = {"agent_0": np.array([0.5, 0.1]), "agent_1": np.array([0.2, -0.3])}
    obs, rew, term, trunc, info = env.step(actions)
    assert {"__all__"} < set(term) and {"__all__"} < set(trunc)
    assert not term["__all__"] and not trunc["__all__"]
    for name in ar.REWARD_TERMS:
        assert isinstance(info["agent_0"][name], float)
    # The reward is the sum of the named terms (the scene's r_total).
    assert rew["agent_0"] == pytest.approx(info["agent_0"]["r_total"])
    assert pz_obs["agent_0"].shape == obs["agent_0"].shape


def test_an_episode_ends_when_the_last_agent_has_and_each_agent_leaves_once():
    # A T_max of 500 physics steps: every agent is truncated together, unless it ended
    # before.
    env = ar.AeolusMultiAgentEnv(tiny_env_config(overrides={"max_steps": 500}))
    env.reset(seed=1)
    ended: list[str] = []
    for _ in range(1000):
        obs, _, term, trunc, _ = env.step({a: np.array([0.8, 0.0]) for a in env.agents})
        ended += [a for a in obs if term.get(a) or trunc.get(a)]
        if term["__all__"] or trunc["__all__"]:
            break
    assert sorted(ended) == ["agent_0", "agent_1"]
    assert env.agents == [] and (term["__all__"] != trunc["__all__"])


def test_traffic_vessels_are_no_agents():
    text, base = aeolus.load_config({**TINY, "agents_per_area": 3})
    env = ar.AeolusMultiAgentEnv({"config": with_compact_sea(text), "base": base, "traffic": 1})
    assert env.possible_agents == ["agent_0", "agent_1"]
    obs, _ = env.reset(seed=2)
    assert set(obs) == {"agent_0", "agent_1"}
    obs, *_ = env.step({a: np.zeros(2) for a in env.agents})
    assert "agent_2" not in obs


def test_fine_tuning_starts_from_the_shipped_policy(cluster):
    # `init` as in `aeolus.train`: before any update, RLlib's module and normalisation
    # act as the shipped policy does natively, on a scene of its observation layout.
    from aeolus.train.trainer import initial_network

    shipped = aeolus.load_policy("builtin:colav")
    layout = {k: v for k, v in shipped.scene.items() if k not in ("encounters", "seed")}
    text, base = aeolus.load_config({**layout, **TINY})
    env_config = {"config": with_compact_sea(text), "base": base}
    model, rms = initial_network(PPOConfig(init="builtin:colav"), shipped.observation_length)
    ppo = PPOConfig(hidden=model.hidden, squash=model.squash, buffer_size=100, batch_size=50)
    algo = ar.rllib_config(ppo, env_config, ar.Cluster(num_env_runners=1, restart_failed_runners=False)).build_algo()
    ar.start_from(algo, model, rms)
    env = ar.AeolusMultiAgentEnv(env_config)
    obs = np.concatenate([np.stack(list(env.reset(seed=s)[0].values())) for s in range(6)]).astype(np.float32)

    def runner_actions(runner):
        # On the remote runner: its module and normalisation, as it would act.
        norm = runner._env_to_module[ar.SharedObservationNorm][0]
        z = torch.from_numpy(norm.stats.normalise(obs))
        return ar.deterministic_actions(runner.module[ar.MODULE], z).numpy()

    remote = algo.env_runner_group.foreach_env_runner(runner_actions, local_env_runner=False)[0]
    assert np.abs(remote - shipped(obs)).max() <= 1e-5
    assert np.abs(remote).max() > 0.1
    with pytest.raises(ValueError, match="net.actor.0.weight"):
        ar.start_from(algo, ActorCritic(obs.shape[1], 2, [8], model.squash), rms)
    other = "clip" if model.squash == "tanh" else "tanh"
    with pytest.raises(ValueError, match="squash"):
        ar.start_from(algo, ActorCritic(obs.shape[1], 2, model.hidden, other), rms)
    algo.stop()


def test_bad_env_config_names_the_key():
    with pytest.raises(aeolus.ConfigError, match="unknown env_config key `trafic`") as e:
        ar.AeolusMultiAgentEnv({**tiny_env_config(), "trafic": 1})
    assert e.value.key == "trafic"
    with pytest.raises(aeolus.ConfigError, match="value_clip"):
        ar.rllib_config(PPOConfig(value_clip=0.2), tiny_env_config())
    with pytest.raises(aeolus.ConfigError, match="expert_coef") as e:
        ar.rllib_config(PPOConfig(expert_coef=[0.0, 1.0]), tiny_env_config())
    assert e.value.key == "expert_coef"
    with pytest.raises(aeolus.ConfigError, match="base") as e:
        ar.rllib_config(PPOConfig(base="sbmpc"), tiny_env_config())
    assert e.value.key == "base"
    with pytest.raises(aeolus.ConfigError, match="benchmark") as e:
        ar.rllib_config(PPOConfig(benchmark="imazu"), tiny_env_config())
    assert e.value.key == "benchmark"
    with pytest.raises(aeolus.ConfigError, match="critic_warmup") as e:
        ar.rllib_config(PPOConfig(critic_warmup=2), tiny_env_config())
    assert e.value.key == "critic_warmup"


def test_combine_is_the_statistics_of_the_union():
    rng = np.random.default_rng(0)
    parts = [rng.normal(m, s, size=(n, 3)) for m, s, n in ((0.0, 1.0, 50), (3.0, 0.5, 7), (-1.0, 2.0, 300))]
    mean, var, count = ar.combine([(p.mean(0), p.var(0), float(len(p))) for p in parts])
    union = np.concatenate(parts)
    assert count == len(union)
    np.testing.assert_allclose(mean, union.mean(0), rtol=1e-12)
    np.testing.assert_allclose(var, union.var(0), rtol=1e-12)


def test_merged_runner_states_normalise_as_one_running_mean():
    # Two runners after a broadcast of the same statistics, each with what it saw since:
    # their merge is the statistics of every observation, as `aeolus.train` keeps them.
    rng = np.random.default_rng(1)
    seen = [rng.normal(2.0, 3.0, size=(40, 4)) for _ in range(3)]
    expected = RunningMeanStd(4)
    for batch in seen:
        expected.update(batch)
    first = ar.SharedObservationNorm()
    first.observe(seen[0])
    broadcast = first.merge_states([first.get_state()])
    norms = [ar.SharedObservationNorm(), ar.SharedObservationNorm()]
    for norm, batch in zip(norms, seen[1:]):
        norm.set_state(broadcast)
        z = norm.observe(batch)
        # Between broadcasts a runner normalises with the broadcast and its own share.
        mine = RunningMeanStd(4)
        mine.update(seen[0])
        mine.update(batch)
        np.testing.assert_allclose(z, mine.normalise(batch), rtol=1e-6, atol=1e-6)
    merged = norms[0].merge_states([n.get_state() for n in norms])
    np.testing.assert_allclose(merged["mean"], expected.mean, rtol=1e-9)
    np.testing.assert_allclose(merged["var"], expected.var, rtol=1e-9)
    assert merged["count"] == pytest.approx(expected.count)


def test_the_encounter_env_gives_the_training_observation():
    text, _ = aeolus.load_config(TINY)
    env = ar.EncounterMultiAgentEnv({"suite": "imazu", "config": text})
    scene = ar.AeolusMultiAgentEnv(tiny_env_config())
    obs, info = env.reset(seed=0)
    assert obs["agent_0"].shape == scene.observation_spaces["agent_0"].shape
    assert info["agent_0"]["case"] == env.inner.cases[0]
    obs, rew, term, trunc, info = env.step({"agent_0": np.array([0.5, 0.0])})
    assert set(term) == {"agent_0", "__all__"} and isinstance(rew["agent_0"], float)


@pytest.fixture(scope="module")
def cluster():
    ray.init(num_cpus=3, include_dashboard=False, log_to_driver=False, configure_logging=False)
    yield
    ray.shutdown()


def test_ppo_on_two_env_runners_exports_what_the_native_controller_runs(cluster, tmp_path):
    from aeolus.rllib.trainer import train

    ppo = PPOConfig(hidden=[32, 32], buffer_size=400, batch_size=100, epochs=2, total_steps=1200, seed=3)
    env_config = tiny_env_config(threads=1)
    out = tmp_path / "run"
    result = train(ppo, env_config, out=str(out), cluster=ar.Cluster(num_env_runners=2, restart_failed_runners=False))
    history = result["history"]
    assert len(history) >= 3 and history[-1]["steps"] >= 1200
    # The named reward terms are among the metrics, and so in TensorBoard.
    for name in ar.REWARD_TERMS:
        assert f"reward/{name}" in history[-1]
        assert np.isfinite(history[-1][f"reward/{name}"])
    assert any((out / "tb").iterdir())
    # Both runners sampled, and their normalisation was merged: the count is every
    # decision normalised (two per env step, plus the resets' observations).
    algo = result["algo"]
    rms = ar.observation_stats(algo)
    assert rms.count > 1200
    # The export runs natively and acts as the RLlib module does, on raw observations
    # the scene gives.
    policy = aeolus.load_policy(out / "policy.safetensors")
    assert policy.scene is not None and policy.scene["agents_per_area"] == 2
    env = ar.AeolusMultiAgentEnv(tiny_env_config())
    raw = [np.stack(list(env.reset(seed=s)[0].values())) for s in range(4)]
    for _ in range(30):
        step = env.step({a: np.array([0.6, 0.3]) for a in env.agents})[0]
        if step:
            raw.append(np.stack(list(step.values())))
    obs = np.concatenate(raw).astype(np.float32)
    module = ar.policy_module(algo)
    # The runners act with the learner's updated weights (the log-std moved off its
    # initial −0.5 under the entropy bonus), and that is what was exported.
    assert not torch.allclose(module.net.log_std, torch.full((2,), -0.5))
    expected = ar.deterministic_actions(module, torch.from_numpy(rms.normalise(obs))).double().numpy()
    got = policy(obs)
    assert np.abs(got - expected).max() <= 1e-5
    assert np.abs(expected).max() > 1e-3  # a policy that acts, not all zeros
    # What `aeolus eval` runs: the exported file records the training scene and trainer.
    from safetensors import safe_open

    with safe_open(str(out / "policy.safetensors"), framework="pt") as f:
        meta = f.metadata()
    assert json.loads(meta["ppo"])["trainer"] == "rllib"
    assert json.loads(meta["scene"]) == json.loads(result["scene"])
    algo.stop()



def test_resume_builds_the_checkpoints_network_not_the_options(cluster, tmp_path):
    # A run begun as a tanh-squashed [16] network goes on as one, whatever the resumed
    # command's options say (as `aeolus.train --resume` does).
    from aeolus.rllib.trainer import train

    out = str(tmp_path / "run")
    one = ar.Cluster(num_env_runners=1, restart_failed_runners=False)
    first = PPOConfig(hidden=[16], squash="tanh", buffer_size=200, batch_size=100, epochs=1, total_steps=200, seed=1)
    done = train(first, tiny_env_config(threads=1), out=out, cluster=one)
    done["algo"].stop()
    again = PPOConfig(hidden=[32, 32], buffer_size=200, batch_size=100, epochs=1, total_steps=400, seed=1)
    result = train(again, tiny_env_config(threads=1), out=out, resume=True, cluster=one)
    net = ar.policy_module(result["algo"]).net
    assert (list(net.hidden), net.squash) == ([16], "tanh")
    assert result["history"][0]["steps"] > 200  # it went on from the checkpoint's count
    result["algo"].stop()
