"""Learning curves in the manner of the paper's Fig. 12, from the trainer's TensorBoard logs:
`python -m aeolus.train.curves runs/waypoints runs/colav --out learning_curves.png`.

One panel per quantity — the cumulative reward per episode, the episode length ratio and
the waypoint success rate — against agent decisions, the runs given one after another on
one axis (a run started with `--init` counts its decisions from 0; it is drawn after the
run before it), each in its own colour; `RUN@N` draws a run's first N decisions only (a
run that a later one continued from an earlier checkpoint). The paper draws Fig. 12 against episodes; the
trainer counts decisions, whose relation to episodes changes as episodes shorten (a
length ratio of 0.45 is 900 decisions an episode on the paper's scene).
"""

from __future__ import annotations

import argparse
import os
import sys
from dataclasses import dataclass

import numpy as np

__all__ = ["Curve", "read_run", "draw", "main"]

#: The TensorBoard tags drawn, with their panel titles.
PANELS = (
    ("Environment/Cumulative Reward", "cumulative reward per episode"),
    ("Environment/Episode Length Ratio", "episode length ratio"),
    ("Environment/Waypoint Success Rate", "waypoint success rate"),
)

_COLOURS = [(214, 48, 39), (33, 102, 172), (26, 152, 80), (118, 42, 131)]


@dataclass
class Curve:
    """One run's points of one tag: decisions (x) and values (y)."""

    run: str
    x: np.ndarray
    y: np.ndarray


def read_run(path: str, tag: str) -> Curve:
    """The scalars `tag` of the TensorBoard logs under `path` (a run's `--out`, or its
    `tb` folder). Raises `FileNotFoundError` when there are none."""
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    folder = os.path.join(path, "tb") if os.path.isdir(os.path.join(path, "tb")) else path
    if not os.path.isdir(folder):
        raise FileNotFoundError(f"no run at {path} (expected a trainer's --out, with TensorBoard logs in tb/)")
    acc = EventAccumulator(folder, size_guidance={"scalars": 0})
    acc.Reload()
    if tag not in acc.Tags().get("scalars", []):
        raise FileNotFoundError(f"no `{tag}` scalars in the TensorBoard logs under {folder}")
    events = acc.Scalars(tag)
    return Curve(os.path.basename(os.path.normpath(path)), np.array([e.step for e in events], float),
                 np.array([e.value for e in events], float))


def _smooth(y: np.ndarray, window: int) -> np.ndarray:
    """A centred moving average over `window` points (shorter at the ends)."""
    if window <= 1 or len(y) < 3:
        return y
    k = np.ones(window)
    return np.convolve(y, k, "same") / np.convolve(np.ones_like(y), k, "same")


def _ticks(lo: float, hi: float, n: int = 5) -> np.ndarray:
    """About `n` round values spanning [lo, hi]."""
    span = max(hi - lo, 1e-9)
    raw = span / n
    step = 10 ** np.floor(np.log10(raw))
    step *= min((m for m in (1, 2, 5, 10) if m * step >= raw), default=10)
    return np.arange(np.ceil(lo / step) * step, hi + 1e-9 * span, step)


def _label(v: float) -> str:
    a = abs(v)
    if a < 1e-9:
        return "0"
    if a >= 1e6:
        return f"{v / 1e6:g}M"
    if a >= 1e3:
        return f"{v / 1e3:g}k"
    return f"{v:.3g}"


def draw(runs: list[str], out: str, width: int = 1500, height: int = 440, smooth: int = 9) -> None:
    """Draws the panels of `PANELS` side by side for `runs` (in order) into the PNG `out`:
    each run's raw points faint, their moving average over `smooth` updates bold."""
    from PIL import Image, ImageDraw

    image = Image.new("RGB", (width, height), "white")
    pen = ImageDraw.Draw(image)
    panel_w = width // len(PANELS)
    for p, (tag, title) in enumerate(PANELS):
        curves, offset = [], 0.0
        for run in runs:
            path, _, upto = run.partition("@")
            c = read_run(path, tag)
            if upto:
                keep = c.x <= float(upto)
                c = Curve(c.run, c.x[keep], c.y[keep])
            curves.append(Curve(c.run, c.x + offset, c.y))
            offset = float(c.x.max() + offset) if len(c.x) else offset
        xs = np.concatenate([c.x for c in curves])
        ys = np.concatenate([c.y for c in curves])
        x0, x1 = 0.0, float(xs.max())
        y0, y1 = float(ys.min()), float(ys.max())
        pad = 0.05 * max(y1 - y0, 1e-6)
        y0, y1 = y0 - pad, y1 + pad
        left, right = p * panel_w + 70, (p + 1) * panel_w - 20
        top, bottom = 40, height - 50
        px = lambda x: left + (x - x0) / max(x1 - x0, 1e-9) * (right - left)  # noqa: E731
        py = lambda y: bottom - (y - y0) / max(y1 - y0, 1e-9) * (bottom - top)  # noqa: E731
        pen.rectangle([left, top, right, bottom], outline=(60, 60, 60))
        for t in _ticks(y0, y1):
            pen.line([left - 4, py(t), left, py(t)], fill=(60, 60, 60))
            pen.line([left, py(t), right, py(t)], fill=(235, 235, 235))
            pen.text((left - 8, py(t)), _label(t), fill=(30, 30, 30), anchor="rm")
        for t in _ticks(x0, x1):
            pen.line([px(t), bottom, px(t), bottom + 4], fill=(60, 60, 60))
            pen.text((px(t), bottom + 8), _label(t), fill=(30, 30, 30), anchor="mt")
        pen.text(((left + right) / 2, 14), title, fill=(0, 0, 0), anchor="mt")
        pen.text(((left + right) / 2, height - 18), "agent decisions", fill=(30, 30, 30), anchor="mt")
        for k, c in enumerate(curves):
            colour = _COLOURS[k % len(_COLOURS)]
            faint = tuple(int(255 - 0.3 * (255 - v)) for v in colour)
            points = list(zip(map(px, c.x), map(py, c.y)))
            if len(points) > 1:
                pen.line(points, fill=faint, width=1)
                pen.line(list(zip(map(px, c.x), map(py, _smooth(c.y, smooth)))), fill=colour, width=3)
            if p == 0:
                pen.text((left + 10, top + 10 + 14 * k), c.run, fill=colour, anchor="lt")
    image.save(out)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(
        prog="python -m aeolus.train.curves",
        description="Learning curves (the paper's Fig. 12) of training runs from their TensorBoard logs.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    p.add_argument(
        "runs", nargs="+", help="run directories (each a trainer's --out), in training order; RUN@N: its first N decisions"
    )
    p.add_argument("--out", default="learning_curves.png", help="the PNG to write")
    p.add_argument("--smooth", type=int, default=9, help="updates in the moving average")
    a = p.parse_args(argv)
    try:
        draw(a.runs, a.out, smooth=a.smooth)
    except FileNotFoundError as e:
        print(f"python -m aeolus.train.curves: {e}", file=sys.stderr)
        return 2
    print(a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
