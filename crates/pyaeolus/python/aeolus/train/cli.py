"""The command line of `python -m aeolus.train`: its options (every default shown by
`--help`, which needs no PyTorch) and the run."""

from __future__ import annotations

import argparse
import json
import sys

from .ppo_config import PPOConfig

__all__ = ["main", "parser"]


def parser() -> argparse.ArgumentParser:
    """The options, with the paper's defaults (Table 1)."""
    d = PPOConfig()
    p = argparse.ArgumentParser(
        prog="python -m aeolus.train",
        description="PPO on the Aeolus training scene. Defaults are the paper's (Table 1); "
        "on a CPU a smaller network (--hidden 128 128) is sensible. Needs the extra "
        "`aeolus-usv[train]` (PyTorch, TensorBoard, safetensors, tqdm).",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    p.add_argument("--config", help="training-scene TOML (the keys of `aeolus train-scene --config`)")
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
    p.add_argument("--checkpoint-every", type=int, default=d.checkpoint_every, help="updates between checkpoints")
    p.add_argument(
        "--checkpoint-minutes", type=float, default=d.checkpoint_minutes, help="wall-clock minutes between checkpoints"
    )
    p.add_argument("--threads", type=int, default=d.threads, help="torch threads (None: torch's own choice)")
    return p


def main(argv: list[str] | None = None) -> int:
    a = parser().parse_args(argv)
    try:
        from .trainer import train
    except ModuleNotFoundError as e:
        print(
            f"python -m aeolus.train needs {e.name}, which is not installed: "
            "pip install \"aeolus-usv[train]\" (PyTorch, TensorBoard, safetensors, tqdm)",
            file=sys.stderr,
        )
        return 2
    from ..vector import VecEnv

    config = PPOConfig(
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
        checkpoint_every=a.checkpoint_every,
        checkpoint_minutes=a.checkpoint_minutes,
        threads=a.threads,
    )
    env = VecEnv(a.config)
    result = train(env, config, out=a.out, resume=a.resume)
    last = result["history"][-1] if result["history"] else {}
    summary = {k: v for k, v in last.items() if isinstance(v, (int, float))}
    summary["interrupted"] = result.get("interrupted", False)
    print(json.dumps(summary, indent=2))
    return 130 if summary["interrupted"] else 0
