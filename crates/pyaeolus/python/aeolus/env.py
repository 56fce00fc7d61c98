"""Single-agent Gymnasium environments: `aeolus/Waypoint-v0` (one vessel in open water)
and `aeolus/Colav-v0` (among islands, with a second vessel under a waypoint autopilot)."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from ._aeolus import OUTCOMES, Scene
from ._guard import EnvGuard
from ._frames import before_first_frame
from ._options import RENDER_FPS, RENDER_PIXELS, check_render_mode, with_compact_sea
from .config import load_config
from .vector import make_spaces

__all__ = ["WaypointEnv", "ColavEnv", "autopilot_action"]


def autopilot_action(observation: np.ndarray, beta_index: int = 1) -> np.ndarray:
    """A scripted helm: steer for the waypoint (yaw ∝ the heading error β) at 70 % thrust."""
    beta = float(observation[beta_index])
    return np.array([0.7, np.clip(4.0 * beta, -1.0, 1.0)], dtype=np.float64)


class WaypointEnv(gym.Env):
    """One vessel reaching waypoints across the sea (no islands, no traffic).

    Each `reset` builds the scene anew with a seed drawn from the environment's generator
    (seeded by `reset(seed=...)`), so a seed reproduces the whole trajectory.

    The sea is the compact one (`with_compact_sea`) unless the configuration sets its grid:
    about six times as many decisions per second in waves as the 256² default. For many
    vessels at once, `aeolus.VecEnv` (or `gymnasium.make_vec("aeolus/Waypoint-v0", n)`,
    which gives one) shares one sea and one thread pool among them.

    Args:
        config: a TOML file, a dict of `TrainingSpec` keys, or None.
        render_mode: None; "rgb_array": `render()` returns the vessel's forward camera
            frame (`camera_frame`), uint8 (480, 640, 3), drawn on wgpu (Mesa's software
            Vulkan where there is no GPU); or "top_view": a top view of the area
            (`Scene.render`), uint8 (400, 400, 3), north up.
        **overrides: keys that replace those of `config` and of this environment's
            defaults (one area, one agent, no island).
    """

    metadata = {"render_modes": ["rgb_array", "top_view"], "render_fps": RENDER_FPS}
    _defaults: dict[str, Any] = {"grid": 1, "agents_per_area": 1, "islands": False}

    def __init__(self, config: Any = None, render_mode: str | None = None, **overrides: Any) -> None:
        self.render_mode = check_render_mode(render_mode, self.metadata["render_modes"])
        text, self._base = load_config(config, **{**self._defaults, **overrides})
        text = with_compact_sea(text)
        self._text = text
        self.scene = Scene(text, self._base)
        self.observation_space, self.action_space = make_spaces(self.scene)
        self._others = self.scene.num_agents - 1
        self._last = self.scene.observations()
        self._guard = EnvGuard(type(self).__name__)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        with self._guard.call("reset"):
            super().reset(seed=seed)
            scene_seed = int(self.np_random.integers(0, 2**63 - 1))
            self._last = self.scene.reset(scene_seed)
        return self._last[0].copy(), {}

    def step(self, action):
        a = np.asarray(action, dtype=np.float64)
        if a.shape != (2,):
            raise ValueError(f"action of shape {a.shape}: expected (2,), [thrust, yaw] in [-1, 1]")
        actions = np.empty((self.scene.num_agents, 2), dtype=np.float64)
        actions[0] = a
        for i in range(1, self.scene.num_agents):
            actions[i] = autopilot_action(self._last[i])
        with self._guard.call("step"):
            out = self.scene.step(actions)
        self._last = out["observations"]
        terminated, truncated = bool(out["terminated"][0]), bool(out["truncated"][0])
        obs = out["final_observations"][0] if terminated or truncated else out["observations"][0]
        info = {name: float(v[0]) for name, v in out["terms"].items()}
        info["outcome"] = OUTCOMES[int(out["outcome"][0])]
        info["is_success"] = info["outcome"] == "reached"
        info["collision"] = bool(out["collision"][0])
        info["nearest_target_m"] = float(out["nearest_target_m"][0])
        return obs.copy(), float(out["rewards"][0]), terminated, truncated, info

    # Gymnasium types frames as an unbound TypeVar (`RenderFrame`), which no concrete
    # return type overrides in mypy's eyes; the frame is an RGB array.
    def render(self) -> np.ndarray | None:  # type: ignore[override]
        """The vessel's camera frame (`render_mode="rgb_array"`), the top view of its area
        (`"top_view"`), or None without a render mode. A step never draws: only this does."""
        if self.render_mode is None:
            return None
        with self._guard.call("render"):
            if self.render_mode == "top_view":
                return self.scene.render(RENDER_PIXELS, 0)
            before_first_frame()
            return self.scene.camera_frame(0)[0]

    def camera_frame(
        self, width: int = 640, height: int = 480, fov_deg: float = 90.0, chase: bool = False
    ) -> tuple[np.ndarray, list[dict[str, Any]]]:
        """What the vessel's forward camera (or, with `chase`, a camera 30 m astern and 10 m
        up) sees now: rgb uint8 (height, width, 3) and a label per vessel in view (`vessel`,
        `bbox` [x, y, width, height] in pixels, `truncated`, `visible_pixels`,
        `distance_m`, `contrast`), whatever the render mode."""
        with self._guard.call("camera_frame"):
            before_first_frame()
            return self.scene.camera_frame(0, width, height, fov_deg, chase)

    def close(self) -> None:
        """Marks the environment closed: later calls raise `ClosedEnvironmentError`."""
        self._guard.close()

    def __getstate__(self) -> dict[str, Any]:
        # Pickled as its configuration and random stream: the copy is a new scene that
        # needs a reset (the native scene itself does not pickle).
        return {k: v for k, v in self.__dict__.items() if k not in ("scene", "_last", "_guard")}

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)
        self.scene = Scene(self._text, self._base)
        self._last = self.scene.observations()
        self._guard = EnvGuard(type(self).__name__)


class ColavEnv(WaypointEnv):
    """The vessel of `WaypointEnv` among islands, sharing its area with a second vessel
    that steers for its own waypoints without avoiding anyone."""

    _defaults: dict[str, Any] = {"grid": 1, "agents_per_area": 2, "islands": True}
