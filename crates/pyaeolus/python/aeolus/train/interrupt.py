"""Ctrl-C at a safe point: the first SIGINT only asks the trainer to stop, and the trainer
raises `KeyboardInterrupt` itself between steps (`check`), so that the interrupt never
lands inside a library's critical section (a TensorBoard writer's queue interrupted while
it holds its lock leaves `close()` waiting forever). A second Ctrl-C interrupts at once.
"""

from __future__ import annotations

import signal
import threading
from types import FrameType, TracebackType

__all__ = ["DeferredInterrupt"]


class DeferredInterrupt:
    """A context in which SIGINT sets `requested` instead of raising. Installed only in
    the main thread and over Python's default handler (a process that ignores SIGINT, or
    has a handler of its own, keeps it)."""

    def __init__(self) -> None:
        self.requested = False
        self._previous: object = None
        self._installed = False

    def _handle(self, signum: int, frame: FrameType | None) -> None:
        self.requested = True
        # A second Ctrl-C is the usual one.
        signal.signal(signal.SIGINT, signal.default_int_handler)

    def check(self) -> None:
        """Raises `KeyboardInterrupt` if a Ctrl-C came since the context began."""
        if self.requested:
            raise KeyboardInterrupt

    def __enter__(self) -> DeferredInterrupt:
        if threading.current_thread() is threading.main_thread():
            current = signal.getsignal(signal.SIGINT)
            if current is signal.default_int_handler:
                self._previous = current
                signal.signal(signal.SIGINT, self._handle)
                self._installed = True
        return self

    def __exit__(
        self, kind: type[BaseException] | None, value: BaseException | None, tb: TracebackType | None
    ) -> None:
        if self._installed:
            signal.signal(signal.SIGINT, self._previous)  # type: ignore[arg-type]
            self._installed = False
