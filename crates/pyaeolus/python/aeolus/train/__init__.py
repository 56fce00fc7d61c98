"""PPO training on the Aeolus scene (the extra `aeolus-usv[train]`: PyTorch, TensorBoard,
safetensors). `python -m aeolus.train --help` lists every option with the paper's default.
"""

from .losses import gae, ppo_losses
from .model import ActorCritic, RunningMeanStd
from .export import export_policy, load_policy

__all__ = ["ActorCritic", "RunningMeanStd", "export_policy", "gae", "load_policy", "ppo_losses"]
