"""The RL ecosystem's own entry points: SB3's `make_vec_env` (which asks for
`render_mode="rgb_array"`), `gymnasium.make_vec`'s vector entry point, Gymnasium's vector
wrappers in both autoreset modes, and the wheel's stable ABI."""

import importlib.metadata
import json
import re
import sys

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode

import aeolus

# The agent's colour in the top view (`aeolus_sim::eval::plot::COLOURS[0]`).
AGENT_RED = np.array([214, 48, 39], dtype=np.uint8)


def test_sb3_make_vec_env_builds_waypoint_envs():
    sb3_util = pytest.importorskip("stable_baselines3.common.env_util")
    venv = sb3_util.make_vec_env("aeolus/Waypoint-v0", n_envs=4, seed=0)
    obs = venv.reset()
    assert obs.shape == (4, venv.observation_space.shape[0])
    obs, rewards, dones, infos = venv.step(np.zeros((4, 2), dtype=np.float32))
    assert rewards.shape == (4,) and len(infos) == 4
    # SB3 asked for rgb_array, and the envs took it.
    frames = venv.get_images()
    assert len(frames) == 4 and frames[0].shape == (480, 640, 3)
    venv.close()


def test_top_view_follows_the_vessel():
    env = gym.make("aeolus/Waypoint-v0", render_mode="top_view", sea={"calm": {}})
    assert env.metadata["render_modes"] == ["rgb_array", "top_view"]
    assert env.metadata["render_fps"] == 10
    env.reset(seed=0)
    first = env.render()
    assert first.dtype == np.uint8 and first.shape == (400, 400, 3)

    def vessel_pixels(frame):
        return np.argwhere(np.all(frame == AGENT_RED, axis=-1))

    assert len(vessel_pixels(first)) > 20, "no vessel or waypoint drawn"
    for _ in range(100):
        env.step(np.array([1.0, 0.0]))
    later = env.render()
    assert not np.array_equal(first, later), "10 s at full thrust and the picture did not change"
    # Without a render mode, render() draws nothing.
    plain = gym.make("aeolus/Waypoint-v0")
    plain.reset(seed=0)
    assert plain.render() is None
    # ("human" through gym.make is Gymnasium's HumanRendering over rgb_array.)
    with pytest.raises(aeolus.ConfigError, match="render_mode.*rgb_array") as bad:
        aeolus.WaypointEnv(render_mode="human")
    assert bad.value.key == "render_mode"


def test_rgb_array_is_the_vessels_camera_and_a_step_does_not_draw():
    env = gym.make("aeolus/Waypoint-v0", render_mode="rgb_array")
    env.reset(seed=0)
    frame = env.render()
    assert frame.dtype == np.uint8 and frame.shape == (480, 640, 3)
    # A level camera: sky above the middle row, sea below it, bluer above than the sea.
    sky, sea = frame[:100].reshape(-1, 3).mean(axis=0), frame[300:].reshape(-1, 3).mean(axis=0)
    assert sky[2] > sky[0] and not np.allclose(sky, sea, atol=10)
    for _ in range(30):
        env.step(np.array([1.0, 0.0]))
    assert not np.array_equal(frame, env.render()), "3 s on and the sea did not move"
    # Any size, and a chase camera that sees the vessel it follows (vessel 0).
    small, labels = env.unwrapped.camera_frame(width=160, height=120, chase=True)
    assert small.shape == (120, 160, 3)
    assert [label["vessel"] for label in labels] == [0]
    x, y, w, h = labels[0]["bbox"]
    assert 0 <= x < x + w <= 160 and 0 <= y < y + h <= 120 and labels[0]["visible_pixels"] > 0


def test_a_frame_then_torch_in_one_process():
    """Mesa's software Vulkan loads its LLVM on the first frame; triton (PyTorch's CUDA
    build brings it), imported after it, crashed the process (`aeolus._frames`)."""
    import subprocess

    pytest.importorskip("torch")
    code = (
        "import aeolus, gymnasium as gym\n"
        "env = gym.make('aeolus/Waypoint-v0', render_mode='rgb_array'); env.reset(seed=0); env.render()\n"
        "import torch, torch._dynamo\n"
        "print('ok')\n"
    )
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=600)
    assert run.returncode == 0 and "ok" in run.stdout, (run.returncode, run.stderr[-2000:])


def test_aeolus_render_returns_a_scenarios_frames_and_labels():
    import pathlib

    head_on = pathlib.Path(__file__).resolve().parents[3] / "assets" / "scenarios" / "head_on.toml"
    frames = aeolus.render(str(head_on), frames=3, every=500, width=320, height=240)
    assert len(frames) == 3
    for rgb, labels in frames:
        assert rgb.shape == (240, 320, 3) and rgb.dtype == np.uint8
        assert all(label["name"] == "target" for label in labels)
    # The target closes head-on: its box grows as the range falls.
    widths = [labels[0]["bbox"][2] for _, labels in frames if labels]
    assert len(widths) >= 2 and widths == sorted(widths), widths
    with pytest.raises(aeolus.ConfigError, match="no such vessel"):
        aeolus.render(str(head_on), camera="nobody")


def test_several_cameras_of_one_run_come_as_a_dict_and_match_their_runs_alone():
    import pathlib

    head_on = str(pathlib.Path(__file__).resolve().parents[3] / "assets" / "scenarios" / "head_on.toml")
    size = dict(frames=2, every=750, width=480, height=360)
    cameras = ["ego", "overview", "fixed:0,-200,40,90,10"]
    shots = aeolus.render(head_on, camera=cameras, **size)
    assert list(shots) == cameras and all(len(shots[c]) == 2 for c in cameras)
    # Each camera draws, beside the others, what it draws alone, bit for bit.
    for camera in ["overview", "fixed:0,-200,40,90,10"]:
        alone = aeolus.render(head_on, camera=camera, **size)
        for (rgb, labels), (rgb_alone, labels_alone) in zip(shots[camera], alone):
            assert np.array_equal(rgb, rgb_alone) and labels == labels_alone
    # The overview camera is placed to see every vessel whole.
    for _, labels in shots["overview"]:
        assert sorted(label["name"] for label in labels) == ["ego", "target"]
        assert not any(label["truncated"] for label in labels)
    with pytest.raises(ValueError, match="named twice"):
        aeolus.render(head_on, camera=["ego", "ego"])
    with pytest.raises(ValueError, match="empty list"):
        aeolus.render(head_on, camera=[])


def test_a_scenarios_own_cameras_are_drawn_when_none_is_named(tmp_path):
    import pathlib

    head_on = pathlib.Path(__file__).resolve().parents[3] / "assets" / "scenarios" / "head_on.toml"
    listed = tmp_path / "listed.toml"
    text = head_on.read_text()  # built-in vessels only: it reads the same from any folder
    listed.write_text('cameras = ["overview", "chase:ego"]\n' + text)
    size = dict(frames=1, width=160, height=120)
    shots = aeolus.render(str(listed), **size)
    assert isinstance(shots, dict) and list(shots) == ["overview", "chase:ego"]
    named = aeolus.render(str(head_on), camera=["overview", "chase:ego"], **size)
    for camera in shots:
        assert np.array_equal(shots[camera][0][0], named[camera][0][0])
    # A camera named replaces them.
    (rgb, _), = aeolus.render(str(listed), camera="ego", **size)
    assert rgb.shape == (120, 160, 3)
    listed.write_text('cameras = ["ego", "nobody"]\n' + text)
    with pytest.raises(aeolus.ConfigError, match="no such vessel") as error:
        aeolus.render(str(listed))
    assert error.value.key == "cameras[1]"
    # An entry with intrinsics of its own keeps them; the others take the call's.
    listed.write_text('cameras = [{ camera = "overview", width = 96, height = 64 }, "chase:ego"]\n' + text)
    shots = aeolus.render(str(listed), **size)
    assert shots["overview"][0][0].shape == (64, 96, 3)
    assert shots["chase:ego"][0][0].shape == (120, 160, 3)
    listed.write_text('cameras = [{ camera = "overview", fov_deg = 500.0 }]\n' + text)
    with pytest.raises(aeolus.ConfigError) as error:
        aeolus.render(str(listed))
    assert error.value.key == "cameras[0].fov_deg"


def test_the_parallel_env_and_vec_env_render_the_whole_scene():
    vec = aeolus.VecEnv(grid=2, agents_per_area=1, render_mode="rgb_array")
    vec.reset(seed=0)
    (frame,) = vec.render()
    assert frame.shape == (800, 800, 3)
    par = aeolus.parallel_env(grid=2, agents_per_area=1, render_mode="rgb_array")
    par.reset(seed=0)
    assert par.render().shape == (800, 800, 3)
    # And any agent's camera.
    assert vec.camera_frame(3, width=64, height=48)[0].shape == (48, 64, 3)
    assert par.camera_frame("agent_2", width=64, height=48)[0].shape == (48, 64, 3)


def test_make_vec_gives_one_vec_env_of_independent_areas():
    venv = gym.make_vec("aeolus/Waypoint-v0", num_envs=3)
    assert isinstance(venv, aeolus.VecEnv)
    assert venv.num_envs == 3
    # A 2 × 2 grid with three areas in use, one vessel each, on the compact sea.
    assert (venv.config["grid"], venv.config["areas"], venv.config["agents_per_area"]) == (2, 3, 1)
    assert venv.config["sea"]["waves"]["grid"] == 64
    assert not venv.config["islands"]
    a, _ = venv.reset(seed=5)
    actions = np.tile([[0.7, 0.2]], (3, 1))
    trace_a = [venv.step(actions)[0] for _ in range(5)]
    b, _ = venv.reset(seed=5)
    trace_b = [venv.step(actions)[0] for _ in range(5)]
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(np.stack(trace_a), np.stack(trace_b))
    # The sub-environments are independent episodes: different spawns and waypoints.
    assert not np.array_equal(a[0], a[1])
    # The sync mode still gives the single envs, each with the compact sea too.
    sync = gym.make_vec("aeolus/Waypoint-v0", num_envs=2, vectorization_mode="sync")
    assert sync.num_envs == 2
    inner = sync.envs[0].unwrapped
    assert json.loads(inner.scene.config_json())["sea"]["waves"]["grid"] == 64


def test_make_vec_reads_a_config_file_with_its_own_vessel(tmp_path):
    import shutil
    from pathlib import Path

    hulls = Path(__file__).resolve().parents[3] / "assets" / "hulls"
    for name in ("motorboat.toml", "motorboat.obj"):
        shutil.copy(hulls / name, tmp_path / name)
    (tmp_path / "scene.toml").write_text('vessel = "motorboat.toml"\n[sea.calm]\n')
    venv = gym.make_vec("aeolus/Waypoint-v0", num_envs=2, config=str(tmp_path / "scene.toml"),
                        autoreset_mode=AutoresetMode.NEXT_STEP)
    assert venv.num_envs == 2
    assert venv.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
    venv.reset(seed=0)
    venv.step(np.zeros((2, 2)))


def test_the_single_env_uses_the_compact_sea_unless_told_otherwise():
    def sea(env):
        return json.loads(env.unwrapped.scene.config_json())["sea"]

    assert sea(gym.make("aeolus/Waypoint-v0"))["waves"]["cascade_sizes"] == [300.0, 75.0, 18.75]
    assert sea(gym.make("aeolus/Waypoint-v0", sea={"waves": {"grid": 256}}))["waves"]["grid"] == 256
    assert "calm" in sea(gym.make("aeolus/Waypoint-v0", sea={"calm": {}}))
    # A whole-scene VecEnv keeps the default sea.
    assert aeolus.VecEnv(grid=1, agents_per_area=1).config["sea"]["waves"]["grid"] == 256


def short_episodes(mode):
    # Episodes of 20 physics steps: four decisions.
    return aeolus.VecEnv(
        grid=1, agents_per_area=2, islands=False, sea={"calm": {}}, max_steps=20, autoreset_mode=mode
    )


def test_normalize_observation_needs_next_step_and_gets_it():
    # Gymnasium 1.3 on says why; 1.2 (which Ray RLlib pins) asserts without a message.
    with pytest.raises(Exception) as refused:
        gym.wrappers.vector.NormalizeObservation(short_episodes(AutoresetMode.SAME_STEP))
    assert isinstance(refused.value, AssertionError) or re.search("NEXT_STEP|NextStep", str(refused.value))
    env = short_episodes(AutoresetMode.NEXT_STEP)
    assert env.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
    wrapped = gym.wrappers.vector.NormalizeObservation(env)
    wrapped.reset(seed=0)
    for _ in range(12):
        obs, rewards, term, trunc, info = wrapped.step(np.full((2, 2), 0.5))
        assert np.all(np.isfinite(obs))
    assert wrapped.obs_rms.count > 12


def test_both_autoreset_modes_give_the_same_episodes():
    """SAME_STEP and NEXT_STEP differ only in when the next episode starts: the first
    episode of every agent has the same return and length in both, as Gymnasium's
    RecordEpisodeStatistics counts them, and NEXT_STEP's step after an end earns nothing."""
    results = {}
    for mode in (AutoresetMode.SAME_STEP, AutoresetMode.NEXT_STEP):
        env = gym.wrappers.vector.RecordEpisodeStatistics(short_episodes(mode))
        env.reset(seed=3)
        episodes, after_end = [], None
        for k in range(6):
            obs, rewards, term, trunc, info = env.step(np.tile([[0.8, 0.3]], (2, 1)))
            if "episode" in info:
                done = info["_episode"]
                episodes.append((k, info["episode"]["r"][done].tolist(), info["episode"]["l"][done].tolist()))
            if k == 4:
                after_end = rewards.copy()
        results[mode] = episodes[0]
        if mode == AutoresetMode.NEXT_STEP:
            np.testing.assert_array_equal(after_end, np.zeros(2, dtype=np.float32))
    same, nxt = results[AutoresetMode.SAME_STEP], results[AutoresetMode.NEXT_STEP]
    assert same[0] == nxt[0] == 3, "both end at the fourth decision"
    assert same[2] == nxt[2] == [4, 4]
    np.testing.assert_allclose(same[1], nxt[1], rtol=1e-6)
    with pytest.raises(aeolus.ConfigError, match="autoreset_mode") as bad:
        aeolus.VecEnv(grid=1, agents_per_area=1, autoreset_mode="sometimes")
    assert bad.value.key == "autoreset_mode"


def test_the_extension_is_built_for_the_stable_abi_from_the_floor():
    # One wheel (cp311-abi3) for every CPython from the 3.11 floor on: the wheel's tag and
    # the package's Requires-Python name the same floor, and this interpreter meets it.
    assert aeolus._aeolus.__file__.endswith(".abi3.so")
    dist = importlib.metadata.distribution("aeolus-usv")
    assert dist.metadata["Requires-Python"] == ">=3.11"
    tags = [line.split(": ", 1)[1] for line in (dist.read_text("WHEEL") or "").splitlines() if line.startswith("Tag: ")]
    assert tags and all(t.startswith("cp311-abi3-") for t in tags), tags
    assert sys.version_info >= (3, 11)
