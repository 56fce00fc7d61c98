"""`aeolus.VecEnv`: the training scene as a Gymnasium vector environment, one
sub-environment per agent."""

from __future__ import annotations

import json
import math
from typing import Any

import gymnasium as gym
import numpy as np
import numpy.typing as npt
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from ._aeolus import OUTCOMES, ConfigError, Scene
from ._guard import EnvGuard
from ._frames import before_first_frame
from ._options import RENDER_FPS, RENDER_PIXELS, check_render_mode, with_compact_sea
from ._seeding import SeedStream
from .config import configured_seed, load_config

__all__ = ["VecEnv", "make_spaces", "waypoint_vec_env"]

# Gymnasium's autoreset modes to the scene's `autoreset` key, and back.
_AUTORESET_KEYS = {AutoresetMode.SAME_STEP: "same_step", AutoresetMode.NEXT_STEP: "next_step"}
_AUTORESET_MODES = {key: mode for mode, key in _AUTORESET_KEYS.items()}


def _autoreset_key(mode: AutoresetMode | str) -> str:
    for m, key in _AUTORESET_KEYS.items():
        if mode in (m, m.value, key):
            return key
    allowed = [m.value for m in _AUTORESET_KEYS] + list(_AUTORESET_KEYS.values())
    error = ConfigError(f"invalid `autoreset_mode`: {mode!r}: allowed AutoresetMode.SAME_STEP or NEXT_STEP ({allowed})")
    error.key = "autoreset_mode"
    raise error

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

    Episodes end and restart inside the scene. In autoreset mode `SAME_STEP` (the default,
    and the faster: no step is spent between episodes) an agent whose episode ended this
    step returns the first observation of its next episode, with the last one in
    `info["final_obs"]` (mask `info["_final_obs"]`). In `NEXT_STEP` mode (Gymnasium's
    default, which its vector wrappers such as `NormalizeObservation` need) the step that
    ends an episode returns its last observation, and the agent's next step ignores its
    action, returns reward 0 and the new episode's first observation. `info` also carries every
    named reward term (summed over the decision period), `outcome` (per agent, one of
    `aeolus.OUTCOMES`: "running", or how the episode just ended: "reached", "collided",
    "time_limit"), `collision` and `nearest_target_m` per agent.

    Args:
        config: a TOML file, a dict of `TrainingSpec` keys, or None for the defaults (the
            paper's 4 × 4 areas with 2 agents each).
        autoreset_mode: `AutoresetMode.SAME_STEP` or `NEXT_STEP` (or their values); None
            keeps the configuration's `autoreset` key (default `same_step`).
        render_mode: None, or "rgb_array": `render()` returns a top view of the whole
            scene, uint8 (800, 800, 3) (400 for one area), north up.
        **overrides: keys that replace those of `config`.
    """

    metadata = {
        "autoreset_mode": AutoresetMode.SAME_STEP,
        "render_modes": ["rgb_array"],
        "render_fps": RENDER_FPS,
    }

    def __init__(
        self,
        config: Any = None,
        *,
        autoreset_mode: AutoresetMode | str | None = None,
        render_mode: str | None = None,
        **overrides: Any,
    ) -> None:
        text, base, render_mode = _prepare(config, autoreset_mode, render_mode, overrides)
        self._build(text, base, SeedStream(configured_seed(text)), render_mode)

    def _build(self, text: str, base: str, seeds: SeedStream, render_mode: str | None = None) -> None:
        self._text, self._base = text, base
        self.render_mode = render_mode
        self.scene = Scene(text, base)
        self.num_envs = self.scene.num_agents
        self.single_observation_space, self.single_action_space = make_spaces(self.scene)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.layout = json.loads(self.scene.layout_json())
        self.config = json.loads(self.scene.config_json())
        self.metadata = {**VecEnv.metadata, "autoreset_mode": _AUTORESET_MODES[self.config["autoreset"]]}
        self._next_step = self.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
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
        return (_restore_vec_env, (self._text, self._base, self._seeds, self.render_mode))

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
        if done.any() and not self._next_step:
            info["final_obs"] = out["final_observations"]
            info["_final_obs"] = done
        return out["observations"], out["rewards"], out["terminated"], out["truncated"], info

    # Gymnasium types frames as an unbound TypeVar (`RenderFrame`), which no concrete
    # return type overrides in mypy's eyes; the frame is an RGB array.
    def render(self) -> tuple[np.ndarray, ...] | None:  # type: ignore[override]
        """The top view of the whole scene as it stands, as a one-frame tuple (Gymnasium's
        vector `render` returns frames; every agent is in this one), with
        `render_mode="rgb_array"`; None otherwise."""
        if self.render_mode != "rgb_array":
            return None
        with self._guard.call("render"):
            pixels = RENDER_PIXELS if self.config["grid"] == 1 else 2 * RENDER_PIXELS
            return (self.scene.render(pixels, None),)

    def camera_frame(
        self, agent: int = 0, width: int = 640, height: int = 480, fov_deg: float = 90.0, chase: bool = False
    ) -> tuple[np.ndarray, list[dict[str, Any]]]:
        """What agent `agent`'s forward camera (or a chase camera) sees now: rgb uint8
        (height, width, 3) and a label per vessel in view (`Scene.camera_frame`)."""
        with self._guard.call("camera_frame"):
            before_first_frame()
            return self.scene.camera_frame(agent, width, height, fov_deg, chase)

    def close_extras(self, **kwargs: Any) -> None:
        """Marks the environment closed: later calls raise `ClosedEnvironmentError`."""
        self._guard.close()

    def sbmpc_actions(
        self,
        agents: npt.ArrayLike,
        speed: float | None,
        stand_on_range: float | None = None,
        land_distance: float = 0.0,
    ) -> np.ndarray:
        """The SB-MPC baseline's actions (len(agents), 2) for the agents of index
        `agents`, steering for their waypoints at `speed` m/s (None: each at its own speed
        over ground) and keeping clear, by the
        rules, of what their radars track: traffic that gives way (`Scene.sbmpc_actions`).
        With `stand_on_range` (m) it holds course and speed for a vessel it stands on for
        until that vessel is this close (rule 17); with `land_distance` (m) it keeps that far
        off the land of the scene's chart (0: the land is not weighed)."""
        with self._guard.call("sbmpc_actions"):
            agents = np.ascontiguousarray(agents, dtype=np.int64)
            speed = None if speed is None else float(speed)
            r = None if stand_on_range is None else float(stand_on_range)
            return self.scene.sbmpc_actions(agents, speed, r, float(land_distance))

    def sbmpc_advice(
        self,
        agents: npt.ArrayLike,
        speed: float | None,
        stand_on_range: float | None = None,
        land_distance: float = 0.0,
    ) -> tuple[np.ndarray, np.ndarray]:
        """`sbmpc_actions` and, per agent, whether SB-MPC weighed any target or land: where
        it weighed none (False), its action is the waypoint helm's, keeping course."""
        with self._guard.call("sbmpc_advice"):
            agents = np.ascontiguousarray(agents, dtype=np.int64)
            speed = None if speed is None else float(speed)
            r = None if stand_on_range is None else float(stand_on_range)
            return self.scene.sbmpc_advice(agents, speed, r, float(land_distance))

    def nearest_land(self, agents: npt.ArrayLike) -> np.ndarray:
        """The distance (len(agents),) to the nearest return of each agent's last sonar
        ping, m (land or the area's walls); inf where every ray is clear."""
        with self._guard.call("nearest_land"):
            return self.scene.nearest_land(np.ascontiguousarray(agents, dtype=np.int64))

    def stats(self) -> list[dict[str, Any]]:
        """Per-agent totals since the last reset."""
        return json.loads(self.scene.stats_json())


def _prepare(
    config: Any, autoreset_mode: AutoresetMode | str | None, render_mode: str | None, overrides: dict[str, Any]
) -> tuple[str, str, str | None]:
    """The configuration as (JSON text, base folder) with the autoreset mode in it, and the
    checked render mode: what every way of making a `VecEnv` shares."""
    if autoreset_mode is not None:
        overrides = {**overrides, "autoreset": _autoreset_key(autoreset_mode)}
    render_mode = check_render_mode(render_mode, VecEnv.metadata["render_modes"])
    text, base = load_config(config, **overrides)
    return text, base, render_mode


def _restore_vec_env(text: str, base: str, seeds: SeedStream, render_mode: str | None = None) -> VecEnv:
    env = VecEnv.__new__(VecEnv)
    env._build(text, base, seeds, render_mode)
    return env


def waypoint_vec_env(num_envs: int, config: Any = None, **kwargs: Any) -> VecEnv:
    """`num_envs` independent `aeolus/Waypoint-v0` environments as one `VecEnv`: the
    vector entry point of `gymnasium.make_vec("aeolus/Waypoint-v0", num_envs)`. Each has an
    area of its own (a square grid of ⌈√num_envs⌉ areas a side, `num_envs` of them in use)
    with one vessel and no island, all on one compact sea (as `WaypointEnv`'s), stepped in
    one native call. `autoreset_mode`, `render_mode` and `TrainingSpec` keys as `VecEnv`."""
    if not isinstance(num_envs, int) or num_envs < 1:
        raise ValueError(f"num_envs {num_envs!r}: allowed a positive integer")
    grid = math.isqrt(num_envs - 1) + 1
    defaults = {"grid": grid, "areas": num_envs, "agents_per_area": 1, "islands": False}
    autoreset_mode = kwargs.pop("autoreset_mode", None)
    render_mode = kwargs.pop("render_mode", None)
    text, base, render_mode = _prepare(config, autoreset_mode, render_mode, {**defaults, **kwargs})
    text = with_compact_sea(text)
    return _restore_vec_env(text, base, SeedStream(configured_seed(text)), render_mode)
