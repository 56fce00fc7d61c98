"""What must happen before the first camera frame of a process."""

from __future__ import annotations

import importlib.util

__all__ = ["before_first_frame"]

_ready = False


def before_first_frame() -> None:
    """Loads triton now if it is installed (PyTorch's CUDA build brings it). Without a
    GPU, frames are drawn by Mesa's software Vulkan, whose llvmpipe loads its own LLVM into
    the process; triton, imported after that (as `torch.compile` and parts of `torch`
    import it), loads another LLVM and the process dies of a segmentation fault. Loaded
    first, both live side by side (measured: render-then-import crashes, import-then-render
    runs)."""
    global _ready
    if _ready:
        return
    _ready = True
    if importlib.util.find_spec("triton") is not None:
        try:
            import triton  # noqa: F401
        except Exception:  # a broken triton is torch's concern, not the renderer's
            pass
