"""The command line of `python -m aeolus.train`: its options (every default shown by
`--help`, which needs no PyTorch) and the run."""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import tomllib
from typing import Any, Callable

from .._aeolus import ConfigError

from .ppo_config import PPOConfig

__all__ = ["main", "missing", "parser", "ppo_config", "recipe", "suppress"]


# Options to the `PPOConfig` fields they set (the others are named alike).
_FIELDS = {"lr": "learning_rate", "lam": "gae_lambda", "entropy": "entropy_coef"}
# Options that are not hyperparameters.
_NOT_PPO = {"config", "out", "resume"}


_DESCRIPTION = (
    "PPO on the Aeolus training scene. Defaults are the paper's (Table 1); "
    "on a CPU a smaller network (--hidden 128 128) is sensible. Needs the extra "
    "`aeolus-usv[train]` (PyTorch, TensorBoard, safetensors, tqdm)."
)


def parser(
    suppress_defaults: bool = False, prog: str = "python -m aeolus.train", description: str = _DESCRIPTION
) -> argparse.ArgumentParser:
    """The options, with the paper's defaults (Table 1). With `suppress_defaults`, options
    not given are left out of the result (to tell them from a config file's). `prog` and
    `description` for another command line that takes the same options
    (`python -m aeolus.rllib_train` adds its own to them)."""
    d = PPOConfig()
    p = argparse.ArgumentParser(
        prog=prog,
        description=description,
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    p.add_argument(
        "--config",
        help="training-scene TOML (the keys of `aeolus train-scene --config`), with an optional "
        "[ppo] table of PPOConfig fields (e.g. assets/training/easy.toml); options given here win",
    )
    p.add_argument("--total-steps", type=int, default=d.total_steps, help="agent decisions (K)")
    p.add_argument("--out", default="runs/ppo", help="directory for TensorBoard logs, checkpoints and policy.safetensors")
    p.add_argument("--resume", action="store_true", help="continue from OUT/checkpoint.pt")
    p.add_argument("--lr", type=float, default=d.learning_rate, help="Adam's learning rate")
    p.add_argument("--gamma", type=float, default=d.gamma, help="discount γ")
    p.add_argument("--clip", type=float, default=d.clip, help="ε of the clipped objective")
    p.add_argument("--lam", type=float, default=d.gae_lambda, help="λ of GAE")
    p.add_argument("--entropy", type=float, default=d.entropy_coef, help="entropy coefficient β")
    p.add_argument("--hidden", type=int, nargs="+", default=d.hidden, help="hidden layer sizes (SiLU)")
    p.add_argument("--batch-size", type=int, default=d.batch_size, help="minibatch of each gradient step")
    p.add_argument("--buffer-size", type=int, default=d.buffer_size, help="decisions collected per update")
    p.add_argument("--time-horizon", type=int, default=d.time_horizon, help="steps before a trajectory is cut")
    p.add_argument("--epochs", type=int, default=d.epochs, help="passes over each buffer")
    p.add_argument("--value-clip", type=float, default=d.value_clip, help="clip of the value update")
    p.add_argument("--no-normalize", action="store_true", help="do not normalise observations")
    p.add_argument("--seed", type=int, default=d.seed, help="seed of the scene and of torch")
    p.add_argument(
        "--init",
        default=d.init,
        help="start from this policy (fine-tuning): a checkpoint.pt, a policy.safetensors or a "
        "built-in name (builtin:colav); its network replaces --hidden",
    )
    p.add_argument(
        "--benchmark",
        default=d.benchmark,
        help="a COLREG suite (paper, imazu or a suite file) run every --benchmark-every updates: "
        "its tallies logged, the best policy kept as OUT/best.safetensors",
    )
    p.add_argument(
        "--critic-warmup",
        type=int,
        default=d.critic_warmup,
        help="updates in which only the critic learns, first (None: 10 where --init brings no critic, else 0)",
    )
    p.add_argument("--benchmark-every", type=int, default=d.benchmark_every, help="updates between benchmark runs")
    p.add_argument("--checkpoint-every", type=int, default=d.checkpoint_every, help="updates between checkpoints")
    p.add_argument(
        "--checkpoint-minutes", type=float, default=d.checkpoint_minutes, help="wall-clock minutes between checkpoints"
    )
    p.add_argument("--threads", type=int, default=d.threads, help="torch threads of the updates (None: torch's own choice)")
    p.add_argument(
        "--collect-threads",
        type=int,
        default=d.collect_threads,
        help="torch threads while collecting decisions (0: as --threads); one leaves the cores to the simulator",
    )
    if suppress_defaults:
        suppress(p)
    return p


def suppress(p: argparse.ArgumentParser) -> None:
    """Leaves the options not given out of `p`'s results."""
    for action in p._actions:
        if action.dest != "help":
            action.default = argparse.SUPPRESS


def recipe(path: str | None) -> dict[str, Any]:
    """The [ppo] table of a config file (empty without one); an unknown key is a
    `ConfigError` naming it. (`VecEnv` leaves the table out of the scene.)"""
    if path is None:
        return {}
    with open(path, "rb") as f:
        ppo = tomllib.load(f).get("ppo", {})
    known = {f.name for f in dataclasses.fields(PPOConfig)}
    for key in ppo:
        if key not in known:
            error = ConfigError(f"unknown key `ppo.{key}`: allowed {sorted(known)}")
            error.key = f"ppo.{key}"
            raise error
    return ppo


def ppo_config(a: argparse.Namespace, given: dict[str, Any], not_ppo: set[str] = _NOT_PPO) -> PPOConfig:
    """The hyperparameters of a run: the defaults, then the config file's [ppo] table, then
    the options given (`given`: the parse with `suppress_defaults`; `not_ppo` the options
    that are no hyperparameters)."""
    ppo = recipe(a.config)
    options = dict(
        total_steps=a.total_steps,
        learning_rate=a.lr,
        gamma=a.gamma,
        clip=a.clip,
        gae_lambda=a.lam,
        entropy_coef=a.entropy,
        hidden=a.hidden,
        batch_size=a.batch_size,
        buffer_size=a.buffer_size,
        time_horizon=a.time_horizon,
        epochs=a.epochs,
        value_clip=a.value_clip,
        normalize_observations=not a.no_normalize,
        seed=a.seed,
        init=a.init,
        checkpoint_every=a.checkpoint_every,
        checkpoint_minutes=a.checkpoint_minutes,
        threads=a.threads,
        collect_threads=a.collect_threads or None,
        benchmark=a.benchmark,
        benchmark_every=a.benchmark_every,
        critic_warmup=a.critic_warmup,
    )
    # Defaults, then the file's [ppo] table, then the options given.
    explicit = {_FIELDS.get(k, k): v for k, v in given.items() if k not in not_ppo}
    if "no_normalize" in explicit:
        explicit["normalize_observations"] = not explicit.pop("no_normalize")
    fields = {**options, **ppo}
    fields.update({k: options[k] for k in explicit})
    return PPOConfig(**fields)


def missing(command: str, error: ModuleNotFoundError, extra: str, what: str) -> int:
    """Says which extra brings the module `command` could not import; exit status 2."""
    print(
        f"{command} needs {error.name}, which is not installed: "
        f'pip install "aeolus-usv[{extra}]" ({what})',
        file=sys.stderr,
    )
    return 2


def parse(
    make: Callable[..., argparse.ArgumentParser], argv: list[str] | None
) -> tuple[argparse.Namespace, dict[str, Any]]:
    """`argv` parsed by the parser `make()` builds, and the options given on it alone (the
    parse of `make(suppress_defaults=True)`), which override a config file's [ppo]."""
    return make().parse_args(argv), vars(make(suppress_defaults=True).parse_args(argv))


def finish(result: dict[str, Any]) -> int:
    """Prints a training run's last record (its numbers) and whether it was interrupted as
    JSON; the exit status: 130 when interrupted (Ctrl-C), 0 otherwise."""
    last = result["history"][-1] if result["history"] else {}
    summary = {k: v for k, v in last.items() if isinstance(v, (int, float))}
    summary["interrupted"] = bool(result.get("interrupted", False))
    print(json.dumps(summary, indent=2))
    return 130 if summary["interrupted"] else 0


def main(argv: list[str] | None = None) -> int:
    a, given = parse(parser, argv)
    try:
        from .trainer import train
    except ModuleNotFoundError as e:
        return missing("python -m aeolus.train", e, "train", "PyTorch, TensorBoard, safetensors, tqdm")
    from ..vector import VecEnv

    config = ppo_config(a, given)
    env = VecEnv(a.config)
    return finish(train(env, config, out=a.out, resume=a.resume))
