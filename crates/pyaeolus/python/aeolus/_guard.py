"""The order every environment keeps, as Gymnasium states it: `reset()` before the first
`step()`, nothing after `close()`, and one call at a time — the native scene is stepped
without the GIL, so a second thread stepping the same environment would find it busy."""

from __future__ import annotations

import threading
from collections.abc import Iterator
from contextlib import contextmanager

from gymnasium.error import ClosedEnvironmentError, ResetNeeded

__all__ = ["EnvGuard"]


class EnvGuard:
    """Raises a clear error where an environment is used out of order.

    Args:
        name: the environment's class name, for the messages.
    """

    def __init__(self, name: str) -> None:
        self._name = name
        self._needs_reset = True
        self._closed = False
        self._busy = threading.Lock()

    @contextmanager
    def call(self, method: str) -> Iterator[None]:
        """Wraps one `reset` or `step`; raises `ResetNeeded`, `ClosedEnvironmentError` or
        `RuntimeError` (another thread is inside the same environment)."""
        if self._closed:
            raise ClosedEnvironmentError(f"{self._name}.{method}() after close(): make a new environment")
        if method == "step" and self._needs_reset:
            raise ResetNeeded(f"{self._name}.step() before reset(): call reset() first")
        if not self._busy.acquire(blocking=False):
            raise RuntimeError(
                f"{self._name}.{method}() while another thread is inside this environment: "
                "an environment is not thread-safe; give each thread its own"
            )
        try:
            yield
            if method == "reset":
                self._needs_reset = False
        finally:
            self._busy.release()

    def close(self) -> None:
        """Marks the environment closed (closing twice is allowed)."""
        self._closed = True
