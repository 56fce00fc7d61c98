"""Type stubs of the extension module `aeolus._aeolus` (pyo3)."""

from typing import Any, final, overload

import numpy as np
import numpy.typing as npt

__all__ = [
    "LAYOUT_VERSION",
    "OUTCOMES",
    "AssetError",
    "ConfigError",
    "Encounter",
    "Policy",
    "Scene",
    "__version__",
    "builtin_policies",
    "builtin_policy",
    "compact_sea_json",
    "evaluate_json",
    "render_scenario",
    "set_threads",
]

__version__: str
LAYOUT_VERSION: int
OUTCOMES: list[str]

class ConfigError(ValueError):
    """A configuration value, key or file is invalid; the message names the key and what
    is allowed."""

    key: str | None

class AssetError(ValueError):
    """A vessel mesh or a policy file is missing, unreadable or unusable."""

    key: str | None

@final
class Scene:
    """A batched training scene: every agent of a grid of training areas."""

    def __new__(cls, config_json: str = "{}", base: str = ".") -> Scene:
        """From a JSON object of `TrainingSpec` keys; vessel files relative to `base`.
        Raises ConfigError naming a bad or unknown key, AssetError for a vessel file."""
    @property
    def num_agents(self) -> int: ...
    @property
    def observation_length(self) -> int: ...
    @property
    def max_steps(self) -> int:
        """T_max of eq. (32), physics steps."""
    @property
    def decision_period(self) -> int: ...
    @property
    def time(self) -> float:
        """Simulation time, s."""
    def layout_json(self) -> str:
        """The observation layout (version, named slices with bounds), JSON."""
    def config_json(self) -> str:
        """The whole configuration with defaults filled in, JSON."""
    def observation_bounds(self) -> tuple[npt.NDArray[np.float32], npt.NDArray[np.float32]]: ...
    @staticmethod
    def reward_terms() -> list[str]: ...
    def reset(self, seed: int | None = None) -> npt.NDArray[np.float32]:
        """New episodes drawn with `seed` (the compiled scene is reused); observations
        (num_agents, observation_length)."""
    def observations(self) -> npt.NDArray[np.float32]: ...
    def step(self, actions: npt.NDArray[np.float64]) -> dict[str, Any]:
        """One decision; `actions` float64 (num_agents, 2). Keys: observations, rewards,
        terminated, truncated, final_observations, outcome (uint8 indices into OUTCOMES),
        collision, nearest_target_m, terms."""
    def stats_json(self) -> str: ...
    def sbmpc_actions(
        self,
        agents: npt.NDArray[np.int64],
        speed: float | None,
        stand_on_range: float | None = None,
        land_distance: float = 0.0,
    ) -> npt.NDArray[np.float64]:
        """The SB-MPC baseline's actions (len(agents), 2) for those agents, steering for
        their waypoints at `speed` m/s (None: their own speeds) and keeping clear of what their radars track (with
        `stand_on_range`, m: holding course for a vessel it stands on for until that close; with
        `land_distance`, m: keeping that far off the land of the scene's chart)."""
    def sbmpc_advice(
        self,
        agents: npt.NDArray[np.int64],
        speed: float | None,
        stand_on_range: float | None = None,
        land_distance: float = 0.0,
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.bool_]]:
        """What `sbmpc_actions` would do now, from the present state alone (no last behaviour, no helm
        integrals: the trainer's imitation target), and, per agent, whether SB-MPC weighed any target
        (False: the waypoint helm's action). In a course-steering scene (`[action] steering =
        "course"`) the second action is SB-MPC's course offset."""
    def nearest_land(self, agents: npt.NDArray[np.int64]) -> npt.NDArray[np.float64]:
        """The distance to the nearest return of each agent's last sonar ping, m (inf: none)."""
    def render(self, pixels: int = 400, area: int | None = None) -> npt.NDArray[np.uint8]:
        """A top view of the scene (or of one area), uint8 (pixels, pixels, 3), north up."""
    def camera_frame(
        self, agent: int = 0, width: int = 640, height: int = 480, fov_deg: float = 90.0, chase: bool = False
    ) -> tuple[npt.NDArray[np.uint8], list[dict[str, Any]]]:
        """What agent `agent`'s forward camera (or a chase camera) sees: rgb uint8 (height,
        width, 3) and a label per vessel in view (`vessel`, `bbox` [x, y, w, h], ...)."""

@final
class Encounter:
    """A COLREG suite's encounters as single-agent episodes (vessel 0 is the agent)."""

    def __new__(cls, suite: str = "imazu", config_json: str = "{}") -> Encounter: ...
    def case_names(self) -> list[str]: ...
    def finished(self) -> bool:
        """The case is decided: at the waypoint with every target clear, or after a collision."""
    def record(self, repeat: int = 0) -> str:
        """Scores the case sailed so far and keeps it; the score as JSON."""
    def suite_report_json(self, own: str, wall_time_s: float = 0.0) -> str:
        """Every recorded run tallied as `aeolus eval` reports a suite, JSON."""
    @property
    def observation_length(self) -> int: ...
    def observation_bounds(self) -> tuple[npt.NDArray[np.float32], npt.NDArray[np.float32]]: ...
    def reset(self, case: int, seed: int = 0) -> npt.NDArray[np.float32]:
        """Starts case `case`; the first observation."""
    def step(self, action: tuple[float, float]) -> dict[str, Any]:
        """One decision. Keys: observation, reward, outcome, collision, terms."""

@final
class Policy:
    """An exported policy (safetensors, `aeolus-mlp-v1`) run by the Rust MLP."""

    def __new__(cls, path: str) -> Policy: ...
    def act(self, observations: npt.NDArray[np.float32]) -> npt.NDArray[np.float64]:
        """Actions (n, 2) for observations (n, observation length)."""
    @property
    def observation_length(self) -> int: ...
    @property
    def scene_json(self) -> str | None:
        """The training scene's configuration it records (JSON), or None."""
    @property
    def base_json(self) -> str | None:
        """The controller a residual policy's actions are added to (JSON), or None."""
    @property
    def name(self) -> str: ...

def builtin_policies() -> list[str]:
    """The names of the shipped policies (`builtin:NAME`)."""

def builtin_policy(name: str) -> bytes:
    """The safetensors bytes of the shipped policy `name`."""

def evaluate_json(suite: str, own: str = "autopilot", repeat: int = 1, seed: int = 0) -> str:
    """A COLREG encounter suite run under `own`; the report as JSON."""

@overload
def render_scenario(
    scenario: str | None = None,
    camera: None = None,
    frames: int = 1,
    every: int = 50,
    width: int = 640,
    height: int = 480,
    fov_deg: float = 90.0,
) -> (
    list[tuple[npt.NDArray[np.uint8], list[dict[str, Any]]]]
    | dict[str, list[tuple[npt.NDArray[np.uint8], list[dict[str, Any]]]]]
): ...
@overload
def render_scenario(
    scenario: str | None,
    camera: str,
    frames: int = 1,
    every: int = 50,
    width: int = 640,
    height: int = 480,
    fov_deg: float = 90.0,
) -> list[tuple[npt.NDArray[np.uint8], list[dict[str, Any]]]]: ...
@overload
def render_scenario(
    scenario: str | None,
    camera: list[str],
    frames: int = 1,
    every: int = 50,
    width: int = 640,
    height: int = 480,
    fov_deg: float = 90.0,
) -> dict[str, list[tuple[npt.NDArray[np.uint8], list[dict[str, Any]]]]]:
    """A scenario's camera frames and their labels, a frame every `every` physics steps;
    with a list of cameras, a dict of them by camera; with None, the scenario's `cameras`
    as such a list where it has any."""

def set_threads(threads: int) -> None:
    """Worker threads (0: one per core); each process, a forked one included, has its own pool."""

def compact_sea_json() -> str:
    """The `[sea.waves]` keys (grid, cascade_sizes) of the compact sea, JSON."""
