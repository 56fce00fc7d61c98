"""Options the environments share: render modes, and the compact sea of the scenes of one
vessel per area."""

from __future__ import annotations

import json

from ._aeolus import ConfigError, compact_sea_json

__all__ = ["RENDER_FPS", "RENDER_PIXELS", "check_render_mode", "with_compact_sea"]

#: Frames per second of simulated time that `render()` shows: one per decision (0.1 s at
#: the defaults).
RENDER_FPS = 10

#: Pixels on a side of the pictures `render()` returns.
RENDER_PIXELS = 400


def check_render_mode(render_mode: str | None, allowed: list[str]) -> str | None:
    """`render_mode` if Gymnasium's `metadata["render_modes"]` allows it, else a
    `ConfigError` naming what is allowed."""
    if render_mode is not None and render_mode not in allowed:
        error = ConfigError(f"invalid `render_mode`: {render_mode!r}: allowed None or one of {allowed}")
        error.key = "render_mode"
        raise error
    return render_mode


def with_compact_sea(text: str) -> str:
    """The configuration (JSON text) with the compact sea (`OceanParams::compact`: 64²
    grids over three cascades of 300 to 18.75 m, a sixteenth of the default's synthesis, made
    every 0.2 s; an `update_interval` of the configuration's own is kept) where
    it has waves and sets neither `grid` nor `cascade_sizes` itself. For scenes of one or
    two vessels, which a 256² sea costs six times their own physics; the error it adds
    (spectral variance, a vessel's motion) is measured in `crates/sim/tests/compact_sea.rs`."""
    table = json.loads(text)
    sea = table.setdefault("sea", {"waves": {}})
    waves = sea.get("waves") if isinstance(sea, dict) else None
    if isinstance(waves, dict) and not ({"grid", "cascade_sizes"} & waves.keys()):
        for key, value in json.loads(compact_sea_json()).items():
            waves.setdefault(key, value)
    return json.dumps(table)
