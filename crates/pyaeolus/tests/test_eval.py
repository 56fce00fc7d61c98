"""`aeolus.eval`: the benchmark's report from Python agrees with its definition (mirrors
`crates/sim/tests/baselines_avoid_and_obey.rs`)."""

import numpy as np
import pytest

import aeolus
from aeolus.eval import evaluate


def test_the_autopilot_collides_and_velocity_obstacles_pass_imazu_01(tmp_path):
    suite = tmp_path / "one.toml"
    suite.write_text(
        'name = "one"\nsea = { calm = {} }\n[[cases]]\nname = "head-on"\n'
        'targets = [{ course_deg = 180.0, expect = "head_on" }]\n'
    )
    crash = evaluate("autopilot", suite)
    case = crash["cases"][0]
    assert case["collided_with"] == ["target1"] and not case["success"]
    assert case["encounters"][0]["metrics"]["situation"] == "head_on"
    safe = evaluate("velocity_obstacle", suite)
    case = safe["cases"][0]
    assert case["success"] and case["encounters"][0]["metrics"]["passing"] == "port"
    assert safe["tallies"][-1]["family"] == "all" and safe["tallies"][-1]["runs"] == 1


def test_a_relative_policy_path_is_found_from_the_working_folder(tmp_path, monkeypatch):
    """A policy path is the caller's, from its working folder; the suite file, in a folder
    of its own, does not move it."""
    suites = tmp_path / "suites"
    suites.mkdir()
    suite = suites / "one.toml"
    suite.write_text(
        'name = "one"\nsea = { calm = {} }\n[[cases]]\nname = "head-on"\n'
        'targets = [{ course_deg = 180.0, expect = "head_on" }]\n'
    )
    (tmp_path / "mine.safetensors").write_bytes(aeolus._aeolus.builtin_policy("colav"))
    monkeypatch.chdir(tmp_path)
    report = evaluate("mine.safetensors", "suites/one.toml")
    assert report["own"] == "policy:mine.safetensors" and len(report["cases"]) == 1
    with pytest.raises(aeolus.AssetError, match=str(tmp_path / "nonesuch.safetensors")):
        evaluate("nonesuch.safetensors", "suites/one.toml")


def test_bad_suites_and_controllers_are_named():
    with pytest.raises(aeolus.ConfigError, match="own"):
        evaluate("teleport", "imazu")
    with pytest.raises(aeolus.ConfigError, match="no/such/suite.toml"):
        evaluate("autopilot", "no/such/suite.toml")
    with pytest.raises(TypeError, match="own"):
        evaluate(42, "imazu")


def test_the_encounter_env_cycles_through_the_cases_and_reports_outcomes():
    import gymnasium as gym
    from gymnasium.utils.env_checker import check_env

    env = gym.make("aeolus/Encounter-v0", suite="imazu")
    check_env(env.unwrapped, skip_render_check=True)
    _, info = env.reset(seed=0, options={"case": 0})
    assert info["case"] == "imazu-01"
    _, info = env.reset()
    assert info["case"] == "imazu-02"
    obs, _ = env.reset(options={"case": 0})
    assert env.observation_space.contains(obs)
    # Steering for the waypoint, straight through the head-on target.
    for _ in range(900):
        obs, reward, terminated, truncated, info = env.step(aeolus.autopilot_action(obs))
        assert info["outcome"] in aeolus.OUTCOMES and np.isfinite(reward)
        assert info["is_success"] == (info["outcome"] == "reached")
        if info["collision"]:
            break
    assert info["collision"] and info["r_col"] < 0.0
    with pytest.raises(aeolus.ConfigError, match="case"):
        env.reset(options={"case": 99})


def test_a_callable_is_evaluated_decision_by_decision(tmp_path):
    suite = tmp_path / "one.toml"
    suite.write_text(
        'name = "one"\nsea = { calm = {} }\n[[cases]]\nname = "head-on"\n'
        'targets = [{ course_deg = 180.0, expect = "head_on" }]\n'
    )
    report = evaluate(aeolus.autopilot_action, suite)
    case = report["cases"][0]
    # Steering straight for its waypoint, it meets the head-on target.
    assert case["collided_with"] == ["target1"] and not case["success"]
    assert report["own"] == "callable:autopilot_action"
    assert report["tallies"][-1]["runs"] == 1 and report["tallies"][-1]["collisions"] == 1


def test_the_shipped_validation_suite_is_the_generators_seed_2():
    """`assets/suites/validation.toml`, the trainer's benchmark suite, is `aeolus suite random
    --n 100 --seed 2`: a hundred cases of one to three targets, none of the reported seed 1's."""
    import os

    path = os.path.join(os.path.dirname(__file__), "..", "..", "..", "assets", "suites", "validation.toml")
    names = aeolus.Encounter(path).case_names()
    assert len(names) == 100
    text = open(path).read()
    assert "seed 2" in text and 'name = "validation"' in text
