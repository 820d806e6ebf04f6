"""Observation and action spaces: Gymnasium's when it is installed, otherwise small stand-ins with the
attributes and methods fastsim's environments and common RL code use (shape, dtype, n, nvec, spaces,
sample(), contains(), seed())."""

import numpy as np

try:  # pragma: no cover - depends on the machine
    from gymnasium.spaces import Box, Dict, Discrete, MultiDiscrete  # noqa: F401
    GYMNASIUM = True
except ImportError:
    GYMNASIUM = False

    class Space:
        def __init__(self, shape, dtype, seed=None):
            self.shape = None if shape is None else tuple(shape)
            self.dtype = None if dtype is None else np.dtype(dtype)
            self.np_random = np.random.default_rng(seed)

        def seed(self, seed=None):
            self.np_random = np.random.default_rng(seed)
            return [seed]

        def __contains__(self, x):
            return self.contains(x)

    class Box(Space):
        def __init__(self, low, high, shape=None, dtype=np.float32, seed=None):
            shape = shape if shape is not None else np.shape(low)
            super().__init__(shape, dtype, seed)
            self.low = np.full(self.shape, low, dtype=self.dtype)
            self.high = np.full(self.shape, high, dtype=self.dtype)

        def sample(self):
            lo = np.where(np.isfinite(self.low), self.low, -1.0)
            hi = np.where(np.isfinite(self.high), self.high, 1.0)
            return self.np_random.uniform(lo, hi).astype(self.dtype)

        def contains(self, x):
            x = np.asarray(x)
            return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

        def __repr__(self):
            return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"

    class Discrete(Space):
        def __init__(self, n, seed=None, start=0):
            super().__init__((), np.int64, seed)
            self.n = int(n)
            self.start = int(start)

        def sample(self, mask=None):
            if mask is not None:
                allowed = np.flatnonzero(np.asarray(mask) > 0)
                return int(self.start + self.np_random.choice(allowed))
            return int(self.start + self.np_random.integers(self.n))

        def contains(self, x):
            try:
                v = int(x)
            except (TypeError, ValueError):
                return False
            return v == x and self.start <= v < self.start + self.n

        def __repr__(self):
            return f"Discrete({self.n})"

    class MultiDiscrete(Space):
        def __init__(self, nvec, dtype=np.int64, seed=None):
            self.nvec = np.asarray(nvec, dtype=np.int64)
            super().__init__(self.nvec.shape, dtype, seed)

        def sample(self):
            return (self.np_random.random(self.nvec.shape) * self.nvec).astype(self.dtype)

        def contains(self, x):
            x = np.asarray(x)
            return x.shape == self.shape and bool(np.all(x >= 0) and np.all(x < self.nvec))

        def __repr__(self):
            return f"MultiDiscrete({self.nvec.tolist()})"

    class Dict(Space):
        def __init__(self, spaces, seed=None):
            super().__init__(None, None, seed)
            self.spaces = dict(spaces)

        def sample(self):
            return {k: s.sample() for k, s in self.spaces.items()}

        def contains(self, x):
            return isinstance(x, dict) and x.keys() == self.spaces.keys() and all(
                self.spaces[k].contains(v) for k, v in x.items())

        def seed(self, seed=None):
            for k, s in enumerate(self.spaces.values()):
                s.seed(None if seed is None else seed + k)
            return [seed]

        def __getitem__(self, key):
            return self.spaces[key]

        def keys(self):
            return self.spaces.keys()

        def __repr__(self):
            return "Dict(" + ", ".join(f"{k}: {s}" for k, s in self.spaces.items()) + ")"


def observation_space(C, N, batch=None):
    """The dict observation of SPEC 5 (see docs/python.md), with a leading batch axis if batch is given."""
    lead = () if batch is None else (batch,)
    return Dict({
        "state_mask": Box(0.0, 1.0, lead + (C,), np.float32),
        "features": Box(-np.inf, np.inf, lead + (C, 8), np.float32),
        "av_mask": Box(0.0, 1.0, lead + (N,), np.float32),
        "av_row": Box(-1, C - 1, lead + (N,), np.int32),
        "obs_mask": Box(0.0, 1.0, lead + (N, C), np.float32),
        "action_mask": Box(0.0, 1.0, lead + (N, 6), np.float32),
    })
