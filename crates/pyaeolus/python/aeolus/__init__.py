"""Aeolus: a simulator for teaching unmanned surface vessels to navigate safely.

The training scene of the Rust core as standard reinforcement-learning environments:
`VecEnv` (Gymnasium vector env, one sub-env per agent), `WaypointEnv` / `ColavEnv`
(registered as `aeolus/Waypoint-v0` and `aeolus/Colav-v0`), `aeolus/Encounter-v0` (the
cases of a COLREG suite, `aeolus.encounter`) and `parallel_env` (PettingZoo); the benchmark
itself is `aeolus.eval`.

Bad input raises `ConfigError` (a configuration key or value; a `ValueError` with the
key in `.key`) or `AssetError` (a vessel mesh or policy file; also a `ValueError`).
"""

from __future__ import annotations

import gymnasium as _gym

from ._aeolus import LAYOUT_VERSION, OUTCOMES, AssetError, ConfigError, Encounter, Policy, Scene, __version__, set_threads
from .config import load_config
from .env import ColavEnv, WaypointEnv, autopilot_action
from .policy import LoadedPolicy, builtin_policies, load_policy
from .vector import VecEnv, make_spaces

__all__ = [
    "LAYOUT_VERSION",
    "OUTCOMES",
    "AssetError",
    "ConfigError",
    "ColavEnv",
    "LoadedPolicy",
    "Policy",
    "Scene",
    "VecEnv",
    "WaypointEnv",
    "__version__",
    "autopilot_action",
    "builtin_policies",
    "load_config",
    "load_policy",
    "make_spaces",
    "parallel_env",
    "render",
    "set_threads",
]


def render(
    scenario: str | None = None,
    *,
    camera: str | list[str] | None = None,
    frames: int = 1,
    every: int = 50,
    width: int = 640,
    height: int = 480,
    fov_deg: float = 90.0,
):
    """A scenario's camera frames, as `aeolus render` draws them, in memory: a list of
    (rgb uint8 (height, width, 3), labels) at t = 0 and every `every` physics steps.
    `scenario` is a TOML file (None: the embedded default); `camera` a camera as
    `aeolus render --camera` names it: a vessel's name for its forward camera, `chase:NAME`
    for one following it, `overview` (or `overview:HEADING_DEG,TILT_DEG`) for one over all
    the vessels, `fixed:X,Y,Z,HEADING_DEG,TILT_DEG` for a still one. A list of cameras
    draws them all in one run and returns a dict of frame lists by camera. None: the
    scenario's own `cameras`, as such a list, where it lists any (each at the size and
    field of view its entry gives, else `width`, `height`, `fov_deg`); otherwise the first
    vessel's forward camera. Each label is a dict: `vessel` (index), `name`, `bbox`
    [x, y, width, height] in pixels, `truncated`, `visible_pixels`, `distance_m`,
    `contrast`."""
    from ._aeolus import render_scenario
    from ._frames import before_first_frame

    before_first_frame()
    return render_scenario(
        None if scenario is None else str(scenario),
        list(camera) if isinstance(camera, (list, tuple)) else camera,
        frames, every, width, height, fov_deg,
    )


def parallel_env(config=None, **overrides):
    """The PettingZoo parallel environment of a training scene (needs `pettingzoo`)."""
    from .parallel import parallel_env as _make

    return _make(config, **overrides)


for _id, _entry, _vector in (
    ("aeolus/Waypoint-v0", "aeolus.env:WaypointEnv", "aeolus.vector:waypoint_vec_env"),
    ("aeolus/Colav-v0", "aeolus.env:ColavEnv", None),
    ("aeolus/Encounter-v0", "aeolus.encounter:EncounterEnv", None),
):
    if _id not in _gym.registry:
        _gym.register(id=_id, entry_point=_entry, vector_entry_point=_vector)
