"""`aeolus.VecEnv`: the training scene as a Gymnasium vector environment, one
sub-environment per agent."""

from __future__ import annotations

import json
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from ._aeolus import OUTCOMES, Scene
from ._guard import EnvGuard
from ._seeding import SeedStream
from .config import configured_seed, load_config

__all__ = ["VecEnv", "make_spaces"]

# Outcome codes of `Scene.step` to their names, as an array to index with the codes.
_OUTCOME_NAMES = np.array(OUTCOMES)


def make_spaces(scene: Scene) -> tuple[gym.spaces.Box, gym.spaces.Box]:
    """The single-agent observation and action spaces of `scene`, from the layout the
    Rust side exports."""
    low, high = scene.observation_bounds()
    observation = gym.spaces.Box(low=low, high=high, dtype=np.float32)
    action = gym.spaces.Box(low=-1.0, high=1.0, shape=(2,), dtype=np.float32)
    return observation, action


class VecEnv(VectorEnv):
    """The agents of one training scene as a `gymnasium.vector.VectorEnv`.

    Episodes end and restart inside the scene (autoreset mode `SAME_STEP`): an agent whose
    episode ended this step returns the first observation of its next episode, with the
    last one in `info["final_obs"]` (mask `info["_final_obs"]`). `info` also carries every
    named reward term (summed over the decision period), `outcome` (per agent, one of
    `aeolus.OUTCOMES`: "running", or how the episode just ended: "reached", "collided",
    "time_limit"), `collision` and `nearest_target_m` per agent.

    Args:
        config: a TOML file, a dict of `TrainingSpec` keys, or None for the defaults (the
            paper's 4 × 4 areas with 2 agents each).
        **overrides: keys that replace those of `config`.
    """

    metadata = {"autoreset_mode": AutoresetMode.SAME_STEP, "render_modes": []}

    def __init__(self, config: Any = None, **overrides: Any) -> None:
        text, base = load_config(config, **overrides)
        self._build(text, base, SeedStream(configured_seed(text)))

    def _build(self, text: str, base: str, seeds: SeedStream) -> None:
        self._text, self._base = text, base
        self.scene = Scene(text, base)
        self.num_envs = self.scene.num_agents
        self.single_observation_space, self.single_action_space = make_spaces(self.scene)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.layout = json.loads(self.scene.layout_json())
        self.config = json.loads(self.scene.config_json())
        self._seeds = seeds
        self._guard = EnvGuard(type(self).__name__)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """Starts every agent's episode afresh and returns the first observations.

        Seeding follows Gymnasium: `seed` seeds once, and later resets without one continue
        its stream. The first reset without any seed uses the configuration's `seed` if it
        gives one (the scene the constructor built), else the operating system's entropy.
        The seed used is `seed_used`. The compiled scene is reused: the islands stay those
        of the configuration's seed; the reset's seed draws the sea, the spawns and the
        waypoints."""
        with self._guard.call("reset"):
            scene_seed = self._seeds.next(seed)
            self.action_space.seed(seed)
            obs = self.scene.reset(scene_seed)
        return obs, {}

    @property
    def seed_used(self) -> int | None:
        """The seed of the last reset (`reset(seed=env.seed_used)` repeats it)."""
        return self._seeds.last

    def __reduce__(self):
        # Pickled as its configuration and seed stream (SuperSuit, multiprocessing): the
        # copy is a new scene that needs a reset.
        return (_restore_vec_env, (self._text, self._base, self._seeds))

    def step(self, actions):
        """One decision of every agent; `actions` of shape (num_envs, 2) in [−1, 1]."""
        a = np.asarray(actions, dtype=np.float64)
        if a.shape != (self.num_envs, 2):
            raise ValueError(f"actions of shape {a.shape}: expected ({self.num_envs}, 2), one [thrust, yaw] per agent")
        with self._guard.call("step"):
            out = self.scene.step(np.ascontiguousarray(a))
        done = out["terminated"] | out["truncated"]
        info: dict[str, Any] = dict(out["terms"])
        info["outcome"] = _OUTCOME_NAMES[out["outcome"]]
        info["is_success"] = info["outcome"] == "reached"
        info["collision"] = out["collision"]
        info["nearest_target_m"] = out["nearest_target_m"]
        if done.any():
            info["final_obs"] = out["final_observations"]
            info["_final_obs"] = done
        return out["observations"], out["rewards"], out["terminated"], out["truncated"], info

    def close_extras(self, **kwargs: Any) -> None:
        """Marks the environment closed: later calls raise `ClosedEnvironmentError`."""
        self._guard.close()

    def stats(self) -> list[dict[str, Any]]:
        """Per-agent totals since the last reset."""
        return json.loads(self.scene.stats_json())


def _restore_vec_env(text: str, base: str, seeds: SeedStream) -> VecEnv:
    env = VecEnv.__new__(VecEnv)
    env._build(text, base, seeds)
    return env
