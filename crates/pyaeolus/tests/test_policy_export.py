"""An exported policy: the Rust MLP and PyTorch give the same actions."""

import numpy as np
import pytest

torch = pytest.importorskip("torch")
pytest.importorskip("safetensors")

import aeolus  # noqa: E402
from aeolus.train import ActorCritic, RunningMeanStd, export_policy, load_policy  # noqa: E402


@pytest.mark.parametrize("squash", ["clip", "tanh"])
def test_rust_and_pytorch_agree_on_the_actions(tmp_path, squash):
    torch.manual_seed(3)
    env = aeolus.VecEnv(grid=1, agents_per_area=2, islands=False)
    obs_size = env.single_observation_space.shape[0]
    model = ActorCritic(obs_size, 2, [64, 32], squash)
    # Larger last-layer weights than the initialisation, so the actions are not all ~0
    # and some outputs lie beyond ±1 (where tanh and the clip differ).
    with torch.no_grad():
        model.actor[-1].weight.normal_(0.0, 1.0)
    rms = RunningMeanStd(obs_size)
    rng = np.random.default_rng(0)
    rms.update(rng.normal(0.5, 2.0, size=(500, obs_size)))
    path = tmp_path / "policy.safetensors"
    export_policy(model, rms, path)
    obs = rng.normal(0.0, 3.0, size=(256, obs_size)).astype(np.float32)
    with torch.no_grad():
        expected = model.act(torch.from_numpy(rms.normalise(obs))).double().numpy()
    got = aeolus.Policy(str(path)).act(obs)
    assert np.abs(got - expected).max() <= 1e-5
    assert np.abs(expected).max() > 0.1  # not a trivially zero policy
    with torch.no_grad():
        out = model.actor(torch.from_numpy(rms.normalise(obs))).double().numpy()
    assert np.abs(out).max() > 1.5
    squashed = np.tanh(out) if squash == "tanh" else np.clip(out, -1.0, 1.0)
    assert np.abs(got - squashed).max() <= 1e-5
    # And the file loads back into PyTorch as the same actor.
    back, back_rms = load_policy(path)
    assert back.squash == squash
    with torch.no_grad():
        again = back.act(torch.from_numpy(back_rms.normalise(obs))).double().numpy()
    assert np.abs(again - expected).max() <= 1e-5


def test_a_policy_of_another_shape_is_refused(tmp_path):
    model = ActorCritic(10, 2, [8])
    path = tmp_path / "small.safetensors"
    export_policy(model, RunningMeanStd(10), path)
    policy = aeolus.Policy(str(path))
    with pytest.raises(ValueError, match=r"expected \(n, 10\)"):
        policy.act(np.zeros((1, 11), dtype=np.float32))
    with pytest.raises(ValueError, match="not a safetensors file|No such file"):
        aeolus.Policy(str(tmp_path / "missing.safetensors"))


@pytest.mark.parametrize("observation", [{}, {"own_motion": True, "track_range": True}])
def test_a_loaded_policy_is_a_callable_that_the_benchmark_runs_natively(tmp_path, observation):
    # Also with the observation's options that are not the paper's: the policy file
    # records them, and the benchmark's own ship observes as the policy was trained.
    env = aeolus.VecEnv(grid=1, agents_per_area=2, islands=False, observation=observation)
    obs_size = env.single_observation_space.shape[0]
    assert obs_size == 285 + (3 + 8 if observation else 0)
    torch.manual_seed(0)
    model = ActorCritic(obs_size, 2, [16])
    with torch.no_grad():
        model.actor[-1].weight.normal_(0.0, 0.3)
    path = tmp_path / "p.safetensors"
    export_policy(model, RunningMeanStd(obs_size), path, scene=env.scene.config_json())
    policy = aeolus.load_policy(path)
    obs = env.reset(seed=0)[0]
    # One observation gives one action; a batch gives a batch; both the native MLP's.
    expected = aeolus.Policy(str(path)).act(obs)
    assert np.array_equal(policy(obs), expected)
    assert np.array_equal(policy(obs[0]), expected[0])
    assert policy.scene["grid"] == 1
    # `evaluate` runs it natively under its file's name, and as `policy:PATH`.
    from aeolus.eval import evaluate

    report = evaluate(policy, "imazu")
    assert report["own"] == f"policy:{path}"
    again = evaluate(f"policy:{path}", "imazu")
    assert again["tallies"] == report["tallies"]
    assert [c["min_separation"] for c in again["cases"]] == [c["min_separation"] for c in report["cases"]]
    with pytest.raises(aeolus.AssetError, match="no such built-in policy"):
        aeolus.load_policy("builtin:nonesuch")


def test_the_shipped_policy_loads_by_name_and_fine_tunes():
    """`builtin:colav` is embedded in the extension: it loads without a file, acts on the
    training scene's observations, records how it was trained, and starts a fine-tuning."""
    from aeolus.train.ppo_config import PPOConfig
    from aeolus.train.trainer import initial_network

    assert "colav" in aeolus.builtin_policies()
    policy = aeolus.load_policy("builtin:colav")
    # The observation it was trained on, as its file records it.
    env = aeolus.VecEnv(grid=1, agents_per_area=2, islands=False, observation=policy.scene["observation"])
    obs = env.reset(seed=0)[0]
    actions = policy(obs)
    assert actions.shape == (2, 2) and np.all(np.abs(actions) <= 1.0)
    assert policy.scene["encounters"] > 0 and policy.scene["rewards"]["colreg"]["weight"] > 0
    model, rms = initial_network(PPOConfig(init="builtin:colav"), obs.shape[1])
    with torch.no_grad():
        again = model.act(torch.from_numpy(rms.normalise(obs))).double().numpy()
    assert np.abs(again - actions).max() <= 1e-5
    # It carries the critic of the run it was trained in (the seventh stage's checkpoint,
    # committed), so that a fine-tuning starts from trained values, without a warm-up.
    import os

    from aeolus.train.trainer import critic_warmup

    assert critic_warmup(PPOConfig(init="builtin:colav")) == 0
    here = os.path.dirname(__file__)
    run = os.path.join(here, "..", "..", "..", "assets", "training", "runs", "own_motion_stand_on", "checkpoint.pt")
    trained, _ = initial_network(PPOConfig(init=run), obs.shape[1])
    x = torch.from_numpy(rms.normalise(obs))
    with torch.no_grad():
        assert torch.equal(model.value(x), trained.value(x))
        assert torch.equal(model.mean(x), trained.mean(x))


def test_a_builtin_policy_is_written_once_and_removed_at_exit(tmp_path):
    """`policy_file("builtin:NAME")` hands readers that want a file one copy of the shipped
    bytes a process, and the process leaves no copy behind in the temporary folder."""
    import os
    import subprocess
    import sys

    from aeolus.policy import policy_file

    first = policy_file("builtin:colav")
    assert policy_file("builtin:colav") == first
    with open(first, "rb") as f:
        assert f.read() == aeolus._aeolus.builtin_policy("colav")
    assert policy_file(str(tmp_path / "mine.safetensors")) == str(tmp_path / "mine.safetensors")
    # In a process of its own (its temporary folder tmp_path), the copy is gone once it exits.
    code = "from aeolus.policy import policy_file; import os; p = policy_file('builtin:colav'); print(p, os.path.exists(p))"
    env = dict(os.environ, TMPDIR=str(tmp_path))
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    path, existed = out.stdout.split()
    assert existed == "True" and os.path.dirname(path) == str(tmp_path)
    assert not os.path.exists(path)
