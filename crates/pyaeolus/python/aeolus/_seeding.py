"""Gymnasium's seeding for a native scene: a seed given to `reset` seeds once, and later
resets without one continue that stream; never seeded at all (neither by `reset` nor by the
configuration's `seed`), the stream starts from the operating system's entropy, so two fresh
environments differ, as Gymnasium's do."""

from __future__ import annotations

import numpy as np

__all__ = ["SeedStream"]

_LIMIT = 2**64


class SeedStream:
    """The seeds a scene is reset with.

    Args:
        configured: the configuration's `seed` if it gave one: the first unseeded reset
            uses it as it is (so the scene is the one the constructor built), then the
            stream it seeds goes on.
    """

    def __init__(self, configured: int | None) -> None:
        self._first = configured
        self._rng = np.random.default_rng(configured)
        #: The seed of the last reset, to reproduce it with `reset(seed=...)`.
        self.last: int | None = None

    def next(self, seed: int | None) -> int:
        """The scene seed for a reset given `seed` (None: continue the stream); raises
        `ValueError` for a seed out of range, before anything is changed."""
        if seed is not None:
            seed = int(seed)
            if not 0 <= seed < _LIMIT:
                raise ValueError(f"seed {seed}: allowed 0 to 2**64 - 1")
            self._rng = np.random.default_rng(seed)
            self._first = None
            self.last = seed
        elif self._first is not None:
            self.last, self._first = self._first, None
        else:
            self.last = int(self._rng.integers(0, 2**63 - 1))
        return self.last
