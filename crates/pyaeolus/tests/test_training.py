"""Training: Stable-Baselines3 runs on the adapter, and our PPO learns an easy task."""

import json
import os
import stat

import numpy as np
import pytest

torch = pytest.importorskip("torch")

import aeolus  # noqa: E402

# The shipped easy recipe: one vessel per area, no islands, no traffic, calm water,
# waypoints 40 m or more away in 200 m areas, episodes of 30 s, and its [ppo] table.
EASY = os.path.join(os.path.dirname(__file__), "..", "..", "..", "assets", "training", "easy.toml")


def test_stable_baselines3_ppo_trains_on_the_adapter():
    sb3 = pytest.importorskip("stable_baselines3")
    from aeolus.sb3 import SB3VecEnv

    env = SB3VecEnv(grid=2, agents_per_area=1, islands=False, sea={"calm": {}})
    model = sb3.PPO("MlpPolicy", env, n_steps=128, batch_size=256, n_epochs=2, seed=0, device="cpu")
    model.learn(total_timesteps=2048)
    actions, _ = model.predict(env.reset(), deterministic=True)
    assert actions.shape == (4, 2)


def run_random(env, decisions, seed=0):
    rng = np.random.default_rng(seed)
    env.reset(seed=seed)
    returns, reached, running = [], 0, np.zeros(env.num_envs)
    for _ in range(decisions):
        _, r, term, trunc, _ = env.step(rng.uniform(-1, 1, (env.num_envs, 2)))
        running += r
        for i in np.flatnonzero(term | trunc):
            returns.append(running[i])
            reached += int(term[i] and r[i] > 1.0)
            running[i] = 0.0
    return float(np.mean(returns)), reached / max(1, len(returns))


def test_ppo_learns_to_reach_waypoints_better_than_a_random_policy():
    from aeolus.train.cli import recipe
    from aeolus.train.trainer import PPOConfig, train

    random_return, random_success = run_random(aeolus.VecEnv(EASY), 1500)
    config = PPOConfig(**recipe(EASY))
    assert config.total_steps == 450_000 and config.hidden == [64, 64]
    history = train(aeolus.VecEnv(EASY), config)["history"]
    last = history[-8:]
    learned_return = float(np.nanmean([h["mean_return"] for h in last]))
    learned_success = float(np.nanmean([h["success_rate"] for h in last]))
    print(f"random: return {random_return:.2f}, success {random_success:.3f}; "
          f"PPO: return {learned_return:.2f}, success {learned_success:.3f}")
    assert learned_return > random_return + 15.0
    assert learned_success > max(0.05, 3.0 * random_success)


def test_the_training_command_logs_checkpoints_exports_and_resumes(tmp_path):
    from aeolus.train.cli import main

    config = tmp_path / "scene.toml"
    config.write_text('grid = 1\nagents_per_area = 2\nislands = false\n[sea.calm]\n')
    out = tmp_path / "run"
    args = ["--config", str(config), "--out", str(out), "--hidden", "16", "16",
            "--buffer-size", "128", "--batch-size", "64", "--checkpoint-every", "1"]
    assert main(args + ["--total-steps", "256"]) == 0
    assert (out / "checkpoint.pt").exists() and (out / "policy.safetensors").exists()
    assert any((out / "tb").iterdir()), "no TensorBoard events"
    first = torch.load(out / "checkpoint.pt", weights_only=False)
    assert first["steps"] == 256
    # Resuming continues from the checkpoint's step count to the new total.
    assert main(args + ["--total-steps", "512", "--resume"]) == 0
    assert torch.load(out / "checkpoint.pt", weights_only=False)["steps"] == 512
    # A total that is not a whole number of buffers is met, not overshot (102k for 100k).
    assert main(args + ["--total-steps", "600", "--resume"]) == 0
    assert torch.load(out / "checkpoint.pt", weights_only=False)["steps"] == 600
    # A resumed run keeps the checkpoint's network, whatever --hidden says (here its default).
    unsized = [a for a in args if a not in ("--hidden", "16")]
    assert main(unsized + ["--total-steps", "700", "--resume"]) == 0
    resumed = torch.load(out / "checkpoint.pt", weights_only=False)
    assert resumed["steps"] == 700 and resumed["config"]["hidden"] == [16, 16]
    # The policy file has the permissions of any file the user makes, not safetensors' 0600.
    umask = os.umask(0)
    os.umask(umask)
    assert stat.S_IMODE((out / "policy.safetensors").stat().st_mode) == 0o666 & ~umask
    # The exported policy runs in Rust.
    obs = aeolus.VecEnv(config).reset(seed=0)[0]
    actions = aeolus.Policy(str(out / "policy.safetensors")).act(obs)
    assert actions.shape == (2, 2) and np.all(np.abs(actions) <= 1.0)


def test_the_help_shows_every_default_and_needs_no_torch():
    # A Python where `import torch` fails, as without the [train] extra.
    import subprocess
    import sys

    hide = "import sys; sys.modules['torch'] = None; from aeolus.train.cli import main; "
    out = subprocess.run([sys.executable, "-c", hide + "main(['--help'])"], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    for default in ("200000000", "0.0003", "0.995", "(default: [1024", "65536", "5.0"):
        assert default in out.stdout, f"{default} missing from --help"
    run = subprocess.run([sys.executable, "-c", hide + "sys.exit(main(['--total-steps', '10']))"],
                         capture_output=True, text=True)
    assert run.returncode == 2
    assert "aeolus-usv[train]" in run.stderr and "Traceback" not in run.stderr, run.stderr


@pytest.mark.parametrize(
    "name",
    [
        "easy.toml",
        "waypoints.toml",
        "colav.toml",
        "colav_traffic.toml",
        "own_motion/waypoints.toml",
        "own_motion/colav.toml",
        "own_motion/traffic.toml",
        "own_motion/multi.toml",
        "own_motion/clearance.toml",
        "own_motion/apparent.toml",
        "own_motion/stand_on.toml",
        "own_motion/lone.toml",
        "own_motion/keep.toml",
        "own_motion/expert.toml",
        "own_motion/cruise.toml",
        "own_motion/land.toml",
        "own_motion/early.toml",
        "course/imitate.toml",
        "course/colav.toml",
        "course/ppo.toml",
        "course/slow.toml",
        "course/refine.toml",
        "residual/sbmpc.toml",
    ],
)
def test_every_shipped_recipe_builds_its_scene_and_its_hyperparameters(name):
    from aeolus.train.cli import recipe
    from aeolus.train.trainer import PPOConfig

    path = os.path.join(os.path.dirname(EASY), name)
    config = PPOConfig(**recipe(path))
    assert config.total_steps > 0 and config.hidden
    env = aeolus.VecEnv(path)
    env.reset(seed=0)
    env.step(np.zeros((env.num_envs, 2)))


def test_a_config_files_ppo_table_sets_the_hyperparameters_and_options_win(tmp_path, monkeypatch):
    from aeolus.train import cli

    seen = {}

    def fake_train(env, config, out, resume):
        seen["config"], seen["agents"] = config, env.num_envs
        return {"history": []}

    import aeolus.train.trainer as trainer

    monkeypatch.setattr(trainer, "train", fake_train)
    assert cli.main(["--config", EASY, "--out", str(tmp_path), "--epochs", "2"]) == 0
    config = seen["config"]
    assert seen["agents"] == 9, "the scene of the file, without its [ppo] table"
    assert (config.learning_rate, config.hidden, config.buffer_size) == (1e-3, [64, 64], 4096)
    assert config.epochs == 2, "the option given wins over the table"
    assert config.clip == 0.1, "a key neither gives keeps its default"
    bad = tmp_path / "bad.toml"
    bad.write_text("grid = 1\n[ppo]\nlearning_rat = 0.1\n")
    with pytest.raises(aeolus.ConfigError, match="ppo.learning_rat") as e:
        cli.main(["--config", str(bad)])
    assert e.value.key == "ppo.learning_rat"


@pytest.mark.parametrize("signame", ["SIGINT", "SIGTERM"])
def test_ctrl_c_or_sigterm_saves_a_checkpoint_and_exits_130(tmp_path, signame):
    import json
    import signal
    import subprocess
    import sys
    import time

    sig = getattr(signal, signame)

    config = tmp_path / "scene.toml"
    config.write_text('grid = 1\nagents_per_area = 2\nislands = false\n[sea.calm]\n')
    out = tmp_path / "run"
    args = [sys.executable, "-m", "aeolus.train", "--config", str(config), "--out", str(out),
            "--hidden", "16", "16", "--buffer-size", "128", "--batch-size", "64",
            "--total-steps", "100000000", "--checkpoint-every", "100000"]
    # SIGINT at its default in the child whatever this process inherited (a background
    # job's is ignored, and an ignored SIGINT stays ignored across exec).
    child = subprocess.Popen(
        args,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    try:
        # The TensorBoard folder appears once training has begun; then a few updates.
        deadline = time.monotonic() + 120
        while not (out / "tb").exists() and time.monotonic() < deadline and child.poll() is None:
            time.sleep(0.2)
        time.sleep(4.0)
        assert child.poll() is None, child.stderr.read()
        child.send_signal(sig)
        try:
            stdout, stderr = child.communicate(timeout=60)
        except subprocess.TimeoutExpired:
            child.kill()
            _, stderr = child.communicate()
            raise AssertionError(f"still running 60 s after {signame}; its stderr ends:\n{stderr[-3000:]}") from None
    finally:
        child.kill()
    assert child.returncode == 130, stderr
    assert "Traceback" not in stderr, stderr
    summary = json.loads(stdout)
    assert summary["interrupted"] is True
    checkpoint = torch.load(out / "checkpoint.pt", weights_only=False)
    assert checkpoint["steps"] > 0
    assert (out / "policy.safetensors").exists()


def test_collection_runs_on_one_torch_thread_and_updates_on_the_configured_ones():
    from aeolus.train.trainer import PPOConfig, train

    env = aeolus.VecEnv(grid=1, agents_per_area=2, islands=False, sea={"calm": {}})
    seen = []
    step = env.step

    def counting_step(actions):
        seen.append(torch.get_num_threads())
        return step(actions)

    env.step = counting_step
    before = torch.get_num_threads()
    try:
        config = PPOConfig(total_steps=256, hidden=[8], buffer_size=128, batch_size=64, epochs=1, threads=2)
        train(env, config)
        assert set(seen) == {1}, "the scene was stepped while torch had other threads"
        assert torch.get_num_threads() == 2, "the updates' thread count is restored"
    finally:
        torch.set_num_threads(before)


def test_each_update_records_where_its_wall_time_went():
    # The scene's step made 20 ms slower by a known sleep: the simulator's share holds it,
    # and the three parts add up to no more than the update's wall time.
    import time

    from aeolus.train.trainer import PPOConfig, train

    env = aeolus.VecEnv(grid=1, agents_per_area=2, islands=False, sea={"calm": {}})
    step = env.step

    def slow_step(actions):
        time.sleep(0.02)
        return step(actions)

    env.step = slow_step
    config = PPOConfig(total_steps=128, hidden=[8], buffer_size=64, batch_size=32, epochs=2)
    history = train(env, config)["history"]
    assert len(history) == 2
    done = 0
    for record in history:
        # 64 decisions of the two agents: 32 steps of the scene.
        assert record["steps"] - done == 64
        done = record["steps"]
        assert record["time/env_s"] >= 0.02 * 32
        assert record["time/act_s"] > 0.0 and record["time/update_s"] > 0.0
        wall = 64 / record["steps_per_s"]
        parts = record["time/env_s"] + record["time/act_s"] + record["time/update_s"]
        assert parts <= wall * 1.0001


def test_an_exported_critic_is_loaded_and_a_file_without_one_warms_the_critic_up_first(tmp_path):
    from safetensors import safe_open
    from safetensors.torch import load_file, save_file

    from aeolus.train import load_policy as load_torch
    from aeolus.train.export import LEGACY_OBS_COUNT, has_critic
    from aeolus.train.trainer import PPOConfig, critic_warmup, train

    def env():
        return aeolus.VecEnv(grid=1, agents_per_area=2, islands=False, sea={"calm": {}})

    small = dict(hidden=[16], buffer_size=128, batch_size=64, epochs=2)
    first = train(env(), PPOConfig(total_steps=256, **small), out=str(tmp_path / "a"))
    exported = tmp_path / "a" / "policy.safetensors"
    model, rms = load_torch(exported)
    x = torch.randn(7, len(rms.mean))
    with torch.no_grad():
        assert torch.equal(model.value(x), first["model"].value(x)), "the file holds the critic"
    # And the normalisation's count, so that a fine-tuning goes on from its statistics
    # rather than replacing them with its first batch's.
    assert rms.count == first["rms"].count == 256 + 1e-4
    # A file as exported before critics and counts were: the actor alone.
    old = tmp_path / "old.safetensors"
    with safe_open(str(exported), framework="pt") as f:
        meta = {k: v for k, v in f.metadata().items() if k not in ("critic_layers", "obs_count")}
    save_file({k: v for k, v in load_file(str(exported)).items() if not k.startswith("critic.")}, str(old), meta)
    assert has_critic(exported) and not has_critic(old)
    assert load_torch(old)[1].count == LEGACY_OBS_COUNT
    assert critic_warmup(PPOConfig(init=str(old))) == 10
    assert critic_warmup(PPOConfig(init=str(exported))) == 0
    assert critic_warmup(PPOConfig(init=str(tmp_path / "a" / "checkpoint.pt"))) == 0
    assert critic_warmup(PPOConfig()) == 0 and critic_warmup(PPOConfig(init=str(old), critic_warmup=3)) == 3
    for bad in (-1, 1.5, True):
        with pytest.raises(aeolus.ConfigError, match="critic_warmup") as e:
            critic_warmup(PPOConfig(critic_warmup=bad))
        assert e.value.key == "critic_warmup"
    # Two updates of warm-up from the old file: the actor and its spread as loaded, the
    # critic moved; a third update moves the actor too.
    loaded, _ = load_torch(old)
    actor = [p.detach().clone() for p in loaded.actor.parameters()] + [loaded.log_std.detach().clone()]
    critic = [p.detach().clone() for p in loaded.critic.parameters()]
    for total, warmed in ((256, [1.0, 1.0]), (384, [1.0, 1.0, 0.0])):
        run = train(env(), PPOConfig(total_steps=total, init=str(old), critic_warmup=2, **small))
        assert [r["critic_only"] for r in run["history"]] == warmed
        after = list(run["model"].actor.parameters()) + [run["model"].log_std]
        held = all(torch.equal(a, b) for a, b in zip(actor, after))
        assert held == (total == 256)
        assert not all(torch.equal(a, b) for a, b in zip(critic, run["model"].critic.parameters()))


def test_init_fine_tunes_from_a_checkpoint_or_an_exported_policy(tmp_path):
    """`--init` starts from another run's network (its hidden sizes win over --hidden) and
    normalisation; the exported file records the scene and hyperparameters it came from."""
    from aeolus.train.cli import main
    from aeolus.train import load_policy as load_torch

    config = tmp_path / "scene.toml"
    config.write_text('grid = 1\nagents_per_area = 2\nislands = false\n[sea.calm]\n')
    base = ["--config", str(config), "--buffer-size", "128", "--batch-size", "64", "--total-steps", "256"]
    assert main(base + ["--out", str(tmp_path / "a"), "--hidden", "16", "8"]) == 0
    first, first_rms = load_torch(tmp_path / "a" / "policy.safetensors")
    for source in ("a/checkpoint.pt", "a/policy.safetensors"):
        out = tmp_path / source.replace("/", "_")
        assert main(base + ["--out", str(out), "--hidden", "64", "--init", str(tmp_path / source)]) == 0
        tuned, tuned_rms = load_torch(out / "policy.safetensors")
        assert [m.out_features for m in tuned.actor if hasattr(m, "out_features")] == [16, 8, 2]
        # It went on learning from the first run's weights and statistics.
        assert tuned_rms.var.shape == first_rms.var.shape
        assert not np.allclose(tuned_rms.mean, first_rms.mean)
        assert torch.allclose(tuned.log_std, first.log_std, atol=0.2)
    policy = aeolus.load_policy(tmp_path / "a" / "policy.safetensors")
    assert policy.scene["grid"] == 1 and policy.scene["islands"] is False
    # A policy for another observation is refused by name.
    other = tmp_path / "other.toml"
    other.write_text('grid = 1\nagents_per_area = 1\nislands = false\n[sea.calm]\n[sonar]\nrays = 9\n')
    with pytest.raises(aeolus.ConfigError, match="takes .* observations") as e:
        main(["--config", str(other), "--out", str(tmp_path / "c"), "--total-steps", "64",
              "--init", str(tmp_path / "a" / "checkpoint.pt")])
    assert e.value.key == "init"


def test_init_log_std_sets_the_spread_and_leaves_the_mean_as_loaded():
    from aeolus.train.ppo_config import PPOConfig
    from aeolus.train.trainer import initial_network

    fresh, _ = initial_network(PPOConfig(hidden=[8], init_log_std=-1.5), 10)
    assert torch.equal(fresh.log_std.detach(), torch.full((2,), -1.5))
    # The shipped policy keeps its own spread unless the option is set; its mean is the same.
    shipped, _ = initial_network(PPOConfig(init="builtin:colav"), 296)
    narrowed, _ = initial_network(PPOConfig(init="builtin:colav", init_log_std=-2.0), 296)
    assert torch.all(shipped.log_std > -1.5)
    assert torch.equal(narrowed.log_std.detach(), torch.full((2,), -2.0))
    x = torch.randn(5, 296)
    assert torch.equal(shipped.actor(x), narrowed.actor(x))
    with pytest.raises(aeolus.ConfigError, match="finite") as e:
        initial_network(PPOConfig(hidden=[8], init_log_std=float("nan")), 10)
    assert e.value.key == "init_log_std"


def test_squash_tanh_keeps_the_loaded_actor_and_puts_its_mean_inside_the_bounds(tmp_path):
    from aeolus.train import export_policy
    from aeolus.train.ppo_config import PPOConfig
    from aeolus.train.trainer import initial_network

    clip, _ = initial_network(PPOConfig(init="builtin:colav", squash="clip"), 296)
    tanh, rms = initial_network(PPOConfig(init="builtin:colav", squash="tanh"), 296)
    assert (clip.squash, tanh.squash) == ("clip", "tanh")
    # Unset, the squash is the loaded network's (a fresh one's: clip).
    export_policy(tanh, rms, tmp_path / "tanh.safetensors")
    again, _ = initial_network(PPOConfig(init=str(tmp_path / "tanh.safetensors")), 296)
    assert again.squash == "tanh"
    assert initial_network(PPOConfig(hidden=[8]), 10)[0].squash == "clip"
    x = torch.randn(64, 296) * 3
    with torch.no_grad():
        out = clip.actor(x)
        assert torch.equal(out, tanh.actor(x))  # the same weights
        assert torch.equal(clip.mean(x), out)
        assert torch.allclose(tanh.mean(x), torch.tanh(out))
        assert tanh.mean(x).abs().max() <= 1.0 < out.abs().max()
        assert (tanh.mean(x) - out.clamp(-1.0, 1.0)).abs().max() > 0.01
    with pytest.raises(aeolus.ConfigError, match="squash") as e:
        initial_network(PPOConfig(hidden=[8], squash="sigmoid"), 10)
    assert e.value.key == "squash"


def test_a_tanh_run_resumes_and_exports_as_tanh(tmp_path):
    from safetensors import safe_open

    from aeolus.train.cli import main

    scene = 'grid = 1\nagents_per_area = 2\nislands = false\n[sea.calm]\n'
    tanh, plain = tmp_path / "tanh.toml", tmp_path / "plain.toml"
    tanh.write_text(scene + '[ppo]\nsquash = "tanh"\n')
    plain.write_text(scene)
    out = tmp_path / "run"
    args = ["--out", str(out), "--hidden", "8", "--buffer-size", "128", "--batch-size", "64"]
    assert main(["--config", str(tanh), *args, "--total-steps", "128"]) == 0
    # Resumed without the option: the checkpoint's network, squash included.
    assert main(["--config", str(plain), *args, "--total-steps", "256", "--resume"]) == 0
    assert torch.load(out / "checkpoint.pt", weights_only=False)["config"]["squash"] == "tanh"
    with safe_open(str(out / "policy.safetensors"), framework="pt") as f:
        assert f.metadata()["squash"] == "tanh"


def test_bound_coef_is_one_weight_for_every_action_or_one_per_action_and_bad_ones_are_named():
    from aeolus.train.trainer import bound_weights

    assert bound_weights(0.5) == [0.5, 0.5]
    assert bound_weights([0.0, 1.0]) == [0.0, 1.0]
    for bad in (-1.0, float("nan"), [1.0], [0.0, 1.0, 2.0], ["a", 1.0], True):
        with pytest.raises(aeolus.ConfigError, match="bound_coef") as e:
            bound_weights(bad)
        assert e.value.key == "bound_coef"


def test_the_learning_curves_are_drawn_from_the_tensorboard_logs(tmp_path):
    pytest.importorskip("PIL")
    from PIL import Image

    from aeolus.train.cli import main
    from aeolus.train.curves import main as curves, read_run

    config = tmp_path / "scene.toml"
    # Episodes of 10 decisions, so that every update logs its episodes.
    config.write_text('grid = 1\nagents_per_area = 2\nislands = false\nmax_steps = 50\n[sea.calm]\n')
    args = ["--config", str(config), "--buffer-size", "128", "--batch-size", "64", "--hidden", "16"]
    assert main(args + ["--out", str(tmp_path / "one"), "--total-steps", "512"]) == 0
    assert main(args + ["--out", str(tmp_path / "two"), "--total-steps", "256",
                        "--init", str(tmp_path / "one" / "checkpoint.pt")]) == 0
    ratio = read_run(str(tmp_path / "one"), "Environment/Episode Length Ratio")
    assert list(ratio.x) == [128, 256, 384, 512]
    # Episodes end at the limit: a length ratio of 1 (unless a waypoint was reached).
    assert np.all(ratio.y <= 1.0 + 1e-6) and np.any(ratio.y > 0.9)
    out = tmp_path / "curves.png"
    assert curves([str(tmp_path / "one"), str(tmp_path / "two"), "--out", str(out)]) == 0
    image = np.asarray(Image.open(out).convert("RGB"))
    assert image.shape == (440, 1500, 3)
    # Both runs are drawn in their colours (red, then blue).
    assert np.any(np.all(image == (214, 48, 39), axis=-1)) and np.any(np.all(image == (33, 102, 172), axis=-1))
    # RUN@N draws a run's first N decisions.
    assert curves([f"{tmp_path / 'one'}@256", str(tmp_path / "two"), "--out", str(out)]) == 0
    assert curves([str(tmp_path / "missing"), "--out", str(out)]) == 2


def test_traffic_agents_steer_for_their_waypoints_and_are_not_trained_on(tmp_path):
    from aeolus.train.cli import main
    from aeolus.train.ppo_config import PPOConfig
    from aeolus.train.trainer import traffic_actions, traffic_mask

    # The last of each area's agents.
    assert traffic_mask(3, 6, 1).tolist() == [False, False, True, False, False, True]
    with pytest.raises(aeolus.ConfigError) as e:
        traffic_mask(2, 4, 2)
    assert e.value.key == "traffic"
    # The helm: thrust as configured, yaw 4·β clipped.
    obs = np.zeros((3, 285), dtype=np.float32)
    obs[:, 1] = [-0.5, 0.1, 0.0]
    np.testing.assert_allclose(traffic_actions(obs, PPOConfig(traffic_thrust=0.2)),
                               [[0.2, -1.0], [0.2, 0.4], [0.2, 0.0]], rtol=1e-6)
    # With course steering the waypoint's course is the offset 0, whatever β.
    np.testing.assert_array_equal(traffic_actions(obs, PPOConfig(traffic_thrust=0.2), course=True),
                                  [[0.2, 0.0]] * 3)
    # One learner and one traffic vessel: the decisions counted are the learner's only.
    config = tmp_path / "scene.toml"
    config.write_text('grid = 1\nagents_per_area = 2\nislands = false\n[sea.calm]\n[ppo]\ntraffic = 1\n')
    out = tmp_path / "run"
    assert main(["--config", str(config), "--out", str(out), "--hidden", "8", "--buffer-size", "64",
                 "--batch-size", "32", "--total-steps", "128"]) == 0
    state = torch.load(out / "checkpoint.pt", weights_only=False)
    assert state["steps"] == 128 and state["update"] == 2  # 64 steps of one learner each
    assert state["config"]["traffic"] == 1


def _tiny_run(tmp_path, tables: str):
    """128 decisions of `python -m aeolus.train` on one calm 2-vessel area with the TOML
    `tables` added; the run's folder and the scene file."""
    from aeolus.train.cli import main

    config = tmp_path / "scene.toml"
    config.write_text("grid = 1\nagents_per_area = 2\nislands = false\n[sea.calm]\n" + tables)
    out = tmp_path / "run"
    assert main(["--config", str(config), "--out", str(out), "--hidden", "8", "--buffer-size", "64",
                 "--batch-size", "32", "--total-steps", "128"]) == 0
    return out, config


def test_sbmpc_traffic_is_steered_by_the_scene_and_bad_settings_are_named(tmp_path):
    from aeolus.train.ppo_config import PPOConfig
    from aeolus.train.trainer import check_traffic_helm

    env = aeolus.VecEnv({"grid": 1, "agents_per_area": 3, "islands": False, "sea": {"calm": {}}})
    env.reset(seed=0)
    # One action pair per agent asked for, inside the bounds; the waypoint is dead ahead
    # of no vessel at rest, so the helm turns each toward its own and drives ahead.
    a = env.sbmpc_actions([1, 2], 5.0)
    assert a.shape == (2, 2) and np.all(np.abs(a) <= 1.0) and np.all(a[:, 0] > 0.0)
    with pytest.raises(aeolus.ConfigError) as e:
        env.sbmpc_actions([3], 5.0)
    assert e.value.key == "agents"
    with pytest.raises(aeolus.ConfigError) as e:
        env.sbmpc_actions([-1], 5.0)
    assert e.value.key == "agents"
    with pytest.raises(aeolus.ConfigError) as e:
        env.sbmpc_actions([0], float("nan"))
    assert e.value.key == "speed"
    with pytest.raises(aeolus.ConfigError) as e:
        check_traffic_helm(PPOConfig(traffic_helm="colregs"))
    assert e.value.key == "traffic_helm"
    with pytest.raises(aeolus.ConfigError) as e:
        check_traffic_helm(PPOConfig(traffic_helm="sbmpc", traffic_speed=0.0))
    assert e.value.key == "traffic_speed"
    check_traffic_helm(PPOConfig(traffic_helm="waypoint", traffic_speed=0.0))  # unused there
    # A run with SB-MPC traffic: the learner's decisions only, the helm recorded.
    out, _ = _tiny_run(tmp_path, '[ppo]\ntraffic = 1\ntraffic_helm = "sbmpc"\n')
    state = torch.load(out / "checkpoint.pt", weights_only=False)
    assert state["steps"] == 128 and state["config"]["traffic_helm"] == "sbmpc"


def test_the_scene_gives_sbmpc_advice_that_stands_on_and_the_nearest_land():
    env = aeolus.VecEnv({"grid": 1, "agents_per_area": 2, "islands": False, "sea": {"calm": {}}})
    env.reset(seed=0)
    a = env.sbmpc_actions([0, 1], 5.0, 80.0)
    assert a.shape == (2, 2) and np.all(np.abs(a) <= 1.0)
    # No island, and the walls unseen by default: no sonar return anywhere.
    assert np.all(np.isinf(env.nearest_land([0, 1])))
    for bad in (-1.0, float("nan")):
        with pytest.raises(aeolus.ConfigError) as e:
            env.sbmpc_actions([0], 5.0, bad)
        assert e.value.key == "stand_on_range"
        with pytest.raises(aeolus.ConfigError) as e:
            env.sbmpc_advice([0], 5.0, None, bad)
        assert e.value.key == "land_distance"
    with pytest.raises(aeolus.ConfigError) as e:
        env.nearest_land([2])
    assert e.value.key == "agents"
    # The advice: the same actions, and whether SB-MPC weighed a target. The two vessels
    # of a meeting at rest have no relative motion to weigh; far off, none is close.
    # The advice remembers nothing (SB-MPC's last behaviour taken as the nominal one, its
    # helm's integrals as zero), so that on a fresh episode, where the traffic's memory is
    # that too, it is the traffic's action, and asking twice gives the same.
    env.reset(seed=0)
    actions, acting = env.sbmpc_advice([0, 1], 5.0, 80.0)
    assert np.array_equal(actions, env.sbmpc_advice([0, 1], 5.0, 80.0)[0])
    assert np.array_equal(actions, env.sbmpc_actions([0, 1], 5.0, 80.0)) and acting.dtype == bool
    islands = aeolus.VecEnv({"grid": 2, "agents_per_area": 2, "sea": {"calm": {}}})
    islands.reset(seed=0)
    sonar = next(sl for sl in islands.layout["slices"] if sl["name"] == "o_s")
    sonar_range = json.loads(islands.scene.config_json())["sonar"]["range"]
    seen = 0
    for _ in range(40):
        obs, *_ = islands.step(np.tile([1.0, 0.3], (islands.num_envs, 1)))
        land = islands.nearest_land(np.arange(islands.num_envs))
        # The same returns as the observation encodes them: per ray (ζ_ray, ζ_hit, ζ_frac).
        rays = obs[:, sonar["start"] : sonar["start"] + sonar["len"]].reshape(islands.num_envs, -1, 5)
        hits = np.where(rays[:, :, 3] > 0.5, rays[:, :, 4] * sonar_range, np.inf).min(axis=1)
        assert np.allclose(land, hits, rtol=1e-5, atol=1e-3)
        seen += int(np.isfinite(land).sum())
    assert seen > 0, "no agent came within sonar range of its island"


def test_with_course_steering_the_advice_is_sbmpcs_course_offset():
    from aeolus.train.trainer import steers_by_course

    # One vessel to an area: nothing to weigh, so SB-MPC's behaviour is the nominal one,
    # the waypoint's course, which is the course offset 0 exactly; by yaw the same advice
    # is the helm's turn toward the waypoint.
    scene = {"grid": 2, "agents_per_area": 1, "islands": False, "sea": {"calm": {}}}
    by_course = aeolus.VecEnv({**scene, "action": {"steering": "course"}})
    by_yaw = aeolus.VecEnv(scene)
    assert steers_by_course(json.loads(by_course.scene.config_json()))
    assert not steers_by_course(json.loads(by_yaw.scene.config_json()))
    for env in (by_course, by_yaw):
        env.reset(seed=3)
    course, acting = by_course.sbmpc_advice(np.arange(4), 5.0, 80.0)
    yaw, _ = by_yaw.sbmpc_advice(np.arange(4), 5.0, 80.0)
    assert not acting.any()
    assert np.array_equal(course[:, 1], np.zeros(4))
    assert np.abs(yaw[:, 1]).max() > 0.1  # the spawn headings are random, the waypoints too
    np.testing.assert_array_equal(course[:, 0], yaw[:, 0])  # the same speed loop
    with pytest.raises(aeolus.ConfigError) as e:
        aeolus.VecEnv({**scene, "action": {"steering": "rudder"}})
    assert "rudder" in str(e.value)


def test_a_cruise_speed_reaches_the_scene_and_a_bad_one_is_named():
    # `[action] cruise_speed` goes through to the scene (whose configuration an exported
    # policy records, so that the policy controller holds the policy to it); the Rust
    # tests prove the cap itself (training_scene, policy_controller).
    scene = {"grid": 1, "agents_per_area": 1, "islands": False, "sea": {"calm": {}}}
    env = aeolus.VecEnv({**scene, "action": {"steering": "course", "cruise_speed": 5.0}})
    assert json.loads(env.scene.config_json())["action"]["cruise_speed"] == 5.0
    assert json.loads(aeolus.VecEnv(scene).scene.config_json())["action"]["cruise_speed"] is None
    for bad in (0.0, 60.0, float("nan")):
        with pytest.raises(aeolus.ConfigError) as e:
            aeolus.VecEnv({**scene, "action": {"cruise_speed": bad}})
        assert "action.cruise_speed" in str(e.value)


def test_the_expert_pulls_the_policys_mean_toward_sbmpc_and_bad_settings_are_named(tmp_path):
    from aeolus.train.ppo_config import PPOConfig
    from aeolus.train.trainer import expert_weights

    assert expert_weights(PPOConfig()) == [0.0, 0.0]
    assert expert_weights(PPOConfig(expert_coef=[0.0, 1.0])) == [0.0, 1.0]
    for field, value in [
        ("expert_coef", -1.0),
        ("expert_coef", [1.0]),
        ("expert_speed", 0.0),
        ("expert_stand_on_range", -5.0),
        ("expert_land_range", float("nan")),
        ("expert_scope", "everywhere"),
    ]:
        with pytest.raises(aeolus.ConfigError) as e:
            expert_weights(PPOConfig(**{field: value}))
        assert e.value.key == field
    # Two runs of the same seed, with the expert's yaw weighted and without; then each
    # policy's mean yaw against the expert's on states neither run trained on: weighted,
    # it comes several times nearer (no land: every decision counts).
    from aeolus.train.trainer import _features, train

    def scene(seed):
        return aeolus.VecEnv({"grid": 1, "agents_per_area": 2, "islands": False, "sea": {"calm": {}}, "seed": seed})

    def yaw_error(model, rms, ppo):
        env = scene(7)
        obs, _ = env.reset(seed=7)
        errors = []
        for _ in range(100):
            with torch.no_grad():
                mean = model.mean(torch.from_numpy(_features(obs, rms, ppo, update=False))).numpy()
            expert = env.sbmpc_actions([0, 1], ppo.expert_speed, ppo.expert_stand_on_range)
            errors.append((mean[:, 1] - expert[:, 1]) ** 2)
            obs, *_ = env.step(np.clip(mean, -1.0, 1.0))
        return float(np.mean(errors))

    errors = {}
    for coef in (0.0, 5.0):
        ppo = PPOConfig(expert_coef=[0.0, coef], learning_rate=3e-3, hidden=[16], buffer_size=512, batch_size=128,
                        epochs=5, total_steps=8192, seed=1)
        run = train(scene(0), ppo)
        if coef:
            history = run["history"]
            assert all(np.isfinite(h["imitation_loss"]) and h["expert_share"] == 1.0 for h in history)
        else:
            assert all("imitation_loss" not in h and h["expert_share"] == 0.0 for h in run["history"])
        errors[coef] = yaw_error(run["model"], run["rms"], ppo)
    assert errors[5.0] < 0.5 * errors[0.0], errors


def test_course_keeping_counts_only_the_decisions_where_sbmpc_weighs_no_target():
    from aeolus.train.ppo_config import PPOConfig
    from aeolus.train.trainer import train

    # One buffer, so that both runs collect the same decisions before any update. In a
    # 200 m area the other vessel is within SB-MPC's close distance (300 m) once the
    # radar tracks it: from then on it weighs a target, and before, none.
    shares = {}
    for scope in ("all", "course_keeping"):
        env = aeolus.VecEnv({"grid": 1, "agents_per_area": 2, "islands": False, "sea": {"calm": {}},
                             "area_size": 200.0, "min_waypoint_distance": 50.0})
        ppo = PPOConfig(expert_coef=1.0, expert_scope=scope, hidden=[8], buffer_size=512, batch_size=256,
                        total_steps=512, seed=2)
        shares[scope] = train(env, ppo)["history"][-1]["expert_share"]
    assert shares["all"] == 1.0 and 0.0 < shares["course_keeping"] < 1.0, shares


def test_a_first_ctrl_c_waits_for_a_safe_point_and_a_second_interrupts_at_once():
    import os
    import signal

    from aeolus.train.interrupt import DeferredInterrupt

    # Python's own handler, whatever this process inherited (a background job ignores
    # SIGINT, and DeferredInterrupt leaves an ignored SIGINT alone).
    inherited = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        _first_and_second_ctrl_c(DeferredInterrupt)
    finally:
        signal.signal(signal.SIGINT, inherited)


def _first_and_second_ctrl_c(DeferredInterrupt):
    import os
    import signal

    with DeferredInterrupt() as stop:
        os.kill(os.getpid(), signal.SIGINT)  # handled before the next bytecode: no raise
        assert stop.requested
        with pytest.raises(KeyboardInterrupt):
            stop.check()
        with pytest.raises(KeyboardInterrupt):
            os.kill(os.getpid(), signal.SIGINT)
            for _ in range(1000):  # the handler runs between bytecodes
                pass
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    # SIGTERM (what `kill` and schedulers send) asks for the stop too; after it the
    # default is back, so that a second one ends the process.
    inherited = signal.signal(signal.SIGTERM, signal.SIG_DFL)
    try:
        with DeferredInterrupt() as stop:
            # Taken over (else the signal below would end pytest).
            assert signal.getsignal(signal.SIGTERM) == stop._handle
            os.kill(os.getpid(), signal.SIGTERM)
            for _ in range(1000):
                pass
            assert stop.requested
            assert signal.getsignal(signal.SIGTERM) is signal.SIG_DFL
            with pytest.raises(KeyboardInterrupt):
                stop.check()
        assert signal.getsignal(signal.SIGTERM) is signal.SIG_DFL
    finally:
        signal.signal(signal.SIGTERM, inherited)


def test_an_update_in_which_no_episode_ended_records_its_rates_as_nan_not_zero():
    from aeolus.train.trainer import _record, _Rollout

    empty = _Rollout.empty(4, 2, 3)
    record = _record(1, 8, 8, 1.0, empty, {}, 0.0)
    assert record["episodes"] == 0
    assert np.isnan(record["success_rate"]) and np.isnan(record["mean_return"])
    ended = _Rollout.empty(4, 2, 3)
    ended.returns, ended.length_ratios, ended.reached = [1.0, 3.0, 2.0, 0.0], [0.5] * 4, 1
    record = _record(1, 8, 8, 1.0, ended, {}, 0.0)
    assert record["success_rate"] == 0.25 and record["mean_return"] == 1.5


def test_a_benchmark_judges_the_policy_as_it_trains_and_keeps_the_best(tmp_path):
    """`benchmark`: every `benchmark_every` updates and at the end the policy runs the suite;
    the tallies are in the history, and the kept `best.safetensors` is the best of them
    (most successes, then score), which the benchmark run again on that file reproduces."""
    from aeolus.eval import evaluate
    from aeolus.train.benchmark import better
    from aeolus.train.trainer import PPOConfig, train

    suite = tmp_path / "two.toml"
    suite.write_text(
        'name = "two"\nsea = { calm = {} }\n'
        '[[cases]]\nname = "head-on"\ntargets = [{ course_deg = 180.0, expect = "head_on" }]\n'
        '[[cases]]\nname = "alone"\ntargets = []\n'
    )
    env = aeolus.VecEnv({"grid": 1, "agents_per_area": 2, "islands": False, "sea": {"calm": {}}})
    config = PPOConfig(
        total_steps=640, buffer_size=128, batch_size=64, hidden=[16, 8], epochs=1,
        benchmark=str(suite), benchmark_every=2,
    )
    out = tmp_path / "run"
    run = train(env, config, out=str(out))
    history = run["history"]
    judged = [r for r in history if "benchmark/success_rate" in r]
    # Updates 2 and 4, and the last (5); and before the first, the policy it starts from.
    assert [r["update"] for r in judged] == [2, 4, 5]
    assert all("benchmark/success_rate" not in r for r in history if r["update"] in (1, 3))
    judged = [{"update": 0, "steps": 0, **run["benchmark_start"]}] + judged
    best = json.loads((out / "best.json").read_text())
    tallies = [{k[len("benchmark/"):]: v for k, v in r.items() if k.startswith("benchmark/")} for r in judged]
    winner = 0
    for k in range(1, len(tallies)):
        if better(tallies[k], tallies[winner]):
            winner = k
    assert best["update"] == judged[winner]["update"] and best["steps"] == judged[winner]["steps"]
    # Judging draws on no random stream: the run trains as it does without it.
    plain = train(aeolus.VecEnv({"grid": 1, "agents_per_area": 2, "islands": False, "sea": {"calm": {}}}),
                  PPOConfig(total_steps=640, buffer_size=128, batch_size=64, hidden=[16, 8], epochs=1))
    for a, b in zip(plain["model"].state_dict().values(), run["model"].state_dict().values()):
        assert torch.equal(a, b)
    assert plain["benchmark_start"] is None
    again = evaluate(str(out / "best.safetensors"), suite)["tallies"][-1]
    assert again["success_rate"] == best["tallies"]["success_rate"]
    assert again["mean_score"] == pytest.approx(best["tallies"]["mean_score"], abs=1e-12)
    # Bad settings are named before any training.
    with pytest.raises(aeolus.ConfigError) as e:
        train(env, PPOConfig(total_steps=64, benchmark=str(tmp_path / "nonesuch.toml")))
    assert e.value.key == "benchmark"
    with pytest.raises(aeolus.ConfigError) as e:
        train(env, PPOConfig(total_steps=64, benchmark="imazu", benchmark_every=0))
    assert e.value.key == "benchmark_every"
    # The command line's options reach it.
    from aeolus.train.cli import main

    scene = tmp_path / "scene.toml"
    scene.write_text('grid = 1\nagents_per_area = 2\nislands = false\n[sea.calm]\n')
    args = ["--config", str(scene), "--buffer-size", "128", "--batch-size", "64", "--total-steps", "256"]
    assert main(args + ["--hidden", "16", "8", "--benchmark", str(suite), "--benchmark-every", "1",
                        "--out", str(tmp_path / "cli")]) == 0
    kept = json.loads((tmp_path / "cli" / "best.json").read_text())
    assert kept["suite"] == str(suite) and kept["update"] in (0, 1, 2)
    # A run resumed goes on comparing with its kept policy; a new run in the folder starts
    # afresh and judges its own start first.
    (tmp_path / "cli" / "best.json").write_text(json.dumps({**kept, "tallies": {**kept["tallies"], "success_rate": 2.0}}))
    more = ["--total-steps", "384", "--benchmark", str(suite), "--out", str(tmp_path / "cli")]
    assert main(args[:-2] + more + ["--resume"]) == 0
    assert json.loads((tmp_path / "cli" / "best.json").read_text())["tallies"]["success_rate"] == 2.0
    assert main(args + ["--hidden", "16", "8", "--benchmark", str(suite), "--out", str(tmp_path / "cli")]) == 0
    assert json.loads((tmp_path / "cli" / "best.json").read_text())["tallies"]["success_rate"] <= 1.0


def test_the_benchmark_keeps_the_most_successful_policy_then_the_best_scored(tmp_path, monkeypatch):
    """`run_benchmark` keeps the export whose tallies are best so far (success, then mean
    score; the first of equals), file and record, whatever order they come in."""
    import aeolus.eval
    from aeolus.train.benchmark import BEST_FILE, best_so_far, run_benchmark

    scripted = iter([(0.2, 0.9), (0.5, 0.1), (0.5, 0.3), (0.5, 0.3), (0.4, 1.0)])

    def fake_evaluate(path, suite, repeat=1):
        success, score = next(scripted)
        keys = ("collisions", "terrain_collisions", "colreg_pass_rate", "median_min_separation")
        return {"tallies": [{"success_rate": success, "mean_score": score, **{k: 0.0 for k in keys}}]}

    monkeypatch.setattr(aeolus.eval, "evaluate", fake_evaluate)
    best = None
    for update in range(1, 6):
        def export(path, update=update):
            with open(path, "w") as f:
                f.write(f"policy of update {update}")

        tallies, best = run_benchmark(export, "suite.toml", 1, str(tmp_path), update, 100 * update, best)
        assert best_so_far(str(tmp_path)) == best
    assert best["update"] == 3 and best["steps"] == 300
    assert best["tallies"]["success_rate"] == 0.5 and best["tallies"]["mean_score"] == 0.3
    assert (tmp_path / BEST_FILE).read_text() == "policy of update 3"


def test_a_residual_policy_with_no_correction_steers_exactly_as_sbmpc_executing(tmp_path):
    # The trainer's collection with `base = "sbmpc"` and a network whose mean is zero (and
    # whose spread is e⁻²⁰) against SB-MPC's own decisions executed in a twin scene of
    # the same seed: the same states, step by step. So the base is decided once a decision,
    # on the state acted in, kept from one to the next, and the action is its sum with the
    # network's.
    from aeolus.train.model import ActorCritic, RunningMeanStd
    from aeolus.train.ppo_config import PPOConfig
    from aeolus.train.trainer import _base_step, _collect, _Episodes

    def scene():
        return aeolus.VecEnv({"grid": 1, "agents_per_area": 3, "islands": False, "sea": {"calm": {}},
                              "encounters": 1.0, "action": {"cruise_speed": 5.0}})

    config = PPOConfig(base="sbmpc", base_stand_on_range=190.0)
    agents = np.arange(3)
    twin, env = scene(), scene()
    expected, _ = twin.reset(seed=3)
    obs, _ = env.reset(seed=3)
    size = obs.shape[1] + 2
    model = ActorCritic(size, 2, [8])
    with torch.no_grad():
        model.actor[-1].weight.zero_()
        model.actor[-1].bias.zero_()
        model.log_std.fill_(-20.0)
    base = _base_step(env, agents, config, 5.0)
    for _ in range(40):
        buf, obs, base = _collect(env, model, RunningMeanStd(size), config, obs, _Episodes(3, 10**6, 5), 5,
                                  base=base, cruise=5.0)
        for _ in range(5):
            expected, *_ = twin.step(twin.sbmpc_actions(agents, 5.0, 190.0, config.base_land_distance))
        np.testing.assert_allclose(obs, expected, atol=1e-5)
    # The network saw the base's action behind the scene's observation.
    assert buf.obs.shape[2] == size
    moved = np.abs(buf.obs[:, :, -2:]).max()
    assert moved > 0.05, moved


def test_a_residual_run_exports_its_base_and_bad_settings_are_named(tmp_path):
    from aeolus.train.ppo_config import PPOConfig
    from aeolus.train.trainer import check_base

    for field, value, scene in [
        ("base", "telepathy", {}),
        ("base_stand_on_range", -1.0, {}),
        ("base_land_distance", float("nan"), {}),
        ("base", "sbmpc", {"action": {"steering": "course"}}),
    ]:
        with pytest.raises(aeolus.ConfigError) as e:
            check_base(PPOConfig(**{"base": "sbmpc", field: value}), scene)
        assert e.value.key == field
    check_base(PPOConfig(), {"action": {"steering": "course"}})  # no base: nothing to check
    out, config = _tiny_run(tmp_path, '[action]\ncruise_speed = 5.0\n[ppo]\nbase = "sbmpc"\nbase_stand_on_range = 150.0\n')
    policy = aeolus.load_policy(str(out / "policy.safetensors"))
    assert policy.base == {"kind": "sbmpc", "stand_on_range": 150.0, "land_distance": 40.0}
    scene_length = aeolus.VecEnv(str(config)).single_observation_space.shape[0]
    assert policy.observation_length == scene_length + 2
    assert aeolus.load_policy("builtin:colav").base is None
    assert aeolus.load_policy("builtin:colav_residual").base == {"kind": "sbmpc", "stand_on_range": 190.0, "land_distance": 0.0}
    # Fine-tuning it in a run without the base is refused, naming `init` and the base.
    from aeolus.train.trainer import initial_network

    with pytest.raises(aeolus.ConfigError, match="needs `\\[ppo\\] base`") as e:
        initial_network(PPOConfig(init=str(out / "policy.safetensors")), scene_length)
    assert e.value.key == "init"
    model, _ = initial_network(PPOConfig(init=str(out / "policy.safetensors"), base="sbmpc"), scene_length + 2)
    assert model.actor[0].in_features == scene_length + 2
    # It steers a benchmark case natively, on its base.
    from aeolus.eval import evaluate

    report = evaluate(str(out / "policy.safetensors"), "paper")
    assert len(report["cases"]) == 7
