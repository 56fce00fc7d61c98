"""A PettingZoo `ParallelEnv` in which the agents are the vessels of a training scene."""

from __future__ import annotations

import functools
from typing import Any

import numpy as np
from pettingzoo import ParallelEnv

from ._aeolus import OUTCOMES, Scene
from ._guard import EnvGuard
from ._frames import before_first_frame
from ._options import RENDER_FPS, RENDER_PIXELS, check_render_mode
from ._seeding import SeedStream
from .config import configured_seed, load_config
from .vector import make_spaces

__all__ = ["AeolusParallelEnv", "parallel_env"]


class AeolusParallelEnv(ParallelEnv):
    """Every vessel of a training scene as a PettingZoo agent (`agent_0`, `agent_1`, …).

    A PettingZoo episode lasts until every agent's own episode has ended (waypoint reached,
    too long in collision, or T_max); an agent whose episode ended leaves `agents` and its
    vessel drifts with zero thrust until `reset`.
    """

    metadata = {"name": "aeolus_parallel_v0", "render_modes": ["rgb_array"], "render_fps": RENDER_FPS}

    def __init__(self, config: Any = None, render_mode: str | None = None, **overrides: Any) -> None:
        check_render_mode(render_mode, ["rgb_array"])
        text, base = load_config(config, **overrides)
        self._build(text, base, SeedStream(configured_seed(text)), render_mode)

    def _build(self, text: str, base: str, seeds: SeedStream, render_mode: str | None = None) -> None:
        self._text, self._base, self._seeds = text, base, seeds
        self.scene = Scene(text, base)
        self.possible_agents = [f"agent_{i}" for i in range(self.scene.num_agents)]
        self.agents = list(self.possible_agents)
        self._index = {a: i for i, a in enumerate(self.possible_agents)}
        self._observation_space, self._action_space = make_spaces(self.scene)
        self.render_mode = render_mode
        self._guard = EnvGuard(type(self).__name__)

    @functools.lru_cache(maxsize=None)
    def observation_space(self, agent: str):
        return self._observation_space

    @functools.lru_cache(maxsize=None)
    def action_space(self, agent: str):
        return self._action_space

    def reset(self, seed: int | None = None, options: dict[str, Any] | None = None):
        # Gymnasium's seeding (see `aeolus.VecEnv.reset`): a seed seeds once, later resets
        # continue its stream, so every episode is a new map of spawns and waypoints.
        with self._guard.call("reset"):
            obs = self.scene.reset(self._seeds.next(seed))
        self.agents = list(self.possible_agents)
        return {a: obs[i].copy() for a, i in self._index.items()}, {a: {} for a in self.agents}

    def step(self, actions: dict[str, Any]):
        batch = np.zeros((self.scene.num_agents, 2), dtype=np.float64)
        for agent, action in actions.items():
            if agent not in self._index:
                raise ValueError(f"unknown agent {agent!r}: the agents are {self.possible_agents}")
            a = np.asarray(action, dtype=np.float64)
            if a.shape != (2,):
                raise ValueError(f"action of {agent} of shape {a.shape}: expected (2,)")
            batch[self._index[agent]] = a
        with self._guard.call("step"):
            out = self.scene.step(batch)
        live = self.agents
        obs, rewards, terms, truncs, infos = {}, {}, {}, {}, {}
        for agent in live:
            i = self._index[agent]
            done = bool(out["terminated"][i] or out["truncated"][i])
            source = out["final_observations"] if done else out["observations"]
            obs[agent] = source[i].copy()
            rewards[agent] = float(out["rewards"][i])
            terms[agent] = bool(out["terminated"][i])
            truncs[agent] = bool(out["truncated"][i])
            info: dict[str, Any] = {name: float(v[i]) for name, v in out["terms"].items()}
            info["outcome"] = OUTCOMES[int(out["outcome"][i])]
            info["is_success"] = info["outcome"] == "reached"
            info["collision"] = bool(out["collision"][i])
            info["nearest_target_m"] = float(out["nearest_target_m"][i])
            infos[agent] = info
        self.agents = [a for a in live if not (terms[a] or truncs[a])]
        return obs, rewards, terms, truncs, infos

    def render(self) -> np.ndarray | None:
        """The top view of the whole scene as it stands (with `render_mode="rgb_array"`;
        None otherwise)."""
        if self.render_mode != "rgb_array":
            return None
        with self._guard.call("render"):
            return self.scene.render(2 * RENDER_PIXELS, None)

    def camera_frame(
        self, agent: str, width: int = 640, height: int = 480, fov_deg: float = 90.0, chase: bool = False
    ) -> tuple[np.ndarray, list[dict[str, Any]]]:
        """What agent `agent`'s (by name) forward camera, or a chase camera, sees now: rgb
        uint8 (height, width, 3) and a label per vessel in view (`Scene.camera_frame`)."""
        with self._guard.call("camera_frame"):
            before_first_frame()
            return self.scene.camera_frame(self.possible_agents.index(agent), width, height, fov_deg, chase)

    def close(self) -> None:
        """Marks the environment closed: later calls raise `ClosedEnvironmentError`."""
        self._guard.close()

    def __reduce__(self):
        # Pickled as its configuration and seed stream (SuperSuit copies envs this way):
        # the copy is a new scene that needs a reset.
        return (_restore_parallel_env, (self._text, self._base, self._seeds, self.render_mode))


def _restore_parallel_env(
    text: str, base: str, seeds: SeedStream, render_mode: str | None = None
) -> AeolusParallelEnv:
    env = AeolusParallelEnv.__new__(AeolusParallelEnv)
    env._build(text, base, seeds, render_mode)
    return env


def parallel_env(config: Any = None, **overrides: Any) -> AeolusParallelEnv:
    """The PettingZoo parallel environment of a training scene (see `AeolusParallelEnv`)."""
    return AeolusParallelEnv(config, **overrides)
