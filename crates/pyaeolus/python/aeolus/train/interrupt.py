"""Stopping at a safe point: the first Ctrl-C (SIGINT), SIGTERM or SIGHUP only asks the
trainer to stop, and the trainer raises `KeyboardInterrupt` itself between steps
(`check`), so that the interrupt never lands inside a library's critical section (a
TensorBoard writer's queue interrupted while it holds its lock leaves `close()` waiting
forever); the trainer then saves its checkpoint. A second signal acts at once, as it
would have without this context. SIGTERM is what `kill`, a batch scheduler or a container
runtime sends, and the only one of the three a background job (`nohup … &`, whose SIGINT
is ignored) still receives; the command-line tools (`aeolus run`, `eval`) stop on the same
three.
"""

from __future__ import annotations

import signal
import threading
from types import FrameType, TracebackType
from typing import Any

__all__ = ["DeferredInterrupt"]

# Each signal with the handler it is taken over from: a signal whose handler is another
# (an ignored SIGINT, a handler of the application's own) keeps it.
_DEFAULTS: dict[signal.Signals, Any] = {signal.SIGINT: signal.default_int_handler, signal.SIGTERM: signal.SIG_DFL}
if hasattr(signal, "SIGHUP"):  # not on Windows
    _DEFAULTS[signal.SIGHUP] = signal.SIG_DFL


class DeferredInterrupt:
    """A context in which SIGINT, SIGTERM and SIGHUP set `requested` instead of acting.
    Installed only in the main thread, and for each signal only over its default handler
    (Python's `default_int_handler` for SIGINT)."""

    def __init__(self) -> None:
        self.requested = False
        self._installed: dict[signal.Signals, Any] = {}

    def _handle(self, signum: int, frame: FrameType | None) -> None:
        self.requested = True
        # A second signal does what it usually does.
        for sig, previous in self._installed.items():
            signal.signal(sig, previous)

    def check(self) -> None:
        """Raises `KeyboardInterrupt` if a stop was asked for since the context began."""
        if self.requested:
            raise KeyboardInterrupt

    def __enter__(self) -> DeferredInterrupt:
        if threading.current_thread() is threading.main_thread():
            for sig, default in _DEFAULTS.items():
                if signal.getsignal(sig) is default:
                    signal.signal(sig, self._handle)
                    self._installed[sig] = default
        return self

    def __exit__(
        self, kind: type[BaseException] | None, value: BaseException | None, tb: TracebackType | None
    ) -> None:
        for sig, previous in self._installed.items():
            signal.signal(sig, previous)
        self._installed = {}
