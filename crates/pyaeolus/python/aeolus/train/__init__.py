"""PPO training on the Aeolus scene (the extra `aeolus-usv[train]`: PyTorch, TensorBoard,
safetensors). `python -m aeolus.train --help` lists every option with the paper's default,
and works without PyTorch; training says which extra to install.
"""

from __future__ import annotations

from typing import Any

__all__ = ["ActorCritic", "RunningMeanStd", "export_policy", "gae", "load_policy", "ppo_losses"]

_HOMES = {
    "ActorCritic": "model",
    "RunningMeanStd": "model",
    "export_policy": "export",
    "load_policy": "export",
    "gae": "losses",
    "ppo_losses": "losses",
}


def __getattr__(name: str) -> Any:
    # Imported on first use: these need PyTorch, the command-line help does not.
    if name not in _HOMES:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    from importlib import import_module

    return getattr(import_module(f".{_HOMES[name]}", __name__), name)
