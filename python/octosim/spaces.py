"""octosim.spaces: the Box space the environments describe their actions and observations with.

It has what Gymnasium's `gymnasium.spaces.Box` offers an agent (shape, dtype, low, high, sample(),
contains(), seed()), so the environments need no package beyond NumPy. When Gymnasium is
installed, octosim.env uses Gymnasium's own Box instead (env.make_box), which its wrappers check
for.
"""

import numpy as np


class Box:
    """A box in R^shape: every element in [low, high] (bounds may be ±inf)."""

    def __init__(self, low, high, shape=None, dtype=np.float64, seed=None):
        self.dtype = np.dtype(dtype)
        if shape is None:
            shape = np.broadcast(np.asarray(low), np.asarray(high)).shape
        self.shape = tuple(int(s) for s in shape)
        self.low = np.broadcast_to(np.asarray(low, dtype=self.dtype), self.shape).copy()
        self.high = np.broadcast_to(np.asarray(high, dtype=self.dtype), self.shape).copy()
        if np.any(self.low > self.high):
            raise ValueError("Box: low must not exceed high")
        self._np_random = None
        self.seed(seed)

    @property
    def np_random(self):
        return self._np_random

    def seed(self, seed=None):
        """Seeds sample(); returns [seed] as Gymnasium's spaces do."""
        self._np_random = np.random.default_rng(seed)
        return [seed]

    def sample(self):
        """Uniform in a bounded element; normal, or exponential from the finite bound, in an unbounded one."""
        rng = self._np_random
        low, high = self.low.astype(np.float64), self.high.astype(np.float64)
        out = np.empty(self.shape)
        lo_f, hi_f = np.isfinite(low), np.isfinite(high)
        both = lo_f & hi_f
        out[both] = rng.uniform(low[both], high[both])
        neither = ~lo_f & ~hi_f
        out[neither] = rng.normal(size=int(neither.sum()))
        only_low = lo_f & ~hi_f
        out[only_low] = low[only_low] + rng.exponential(size=int(only_low.sum()))
        only_high = ~lo_f & hi_f
        out[only_high] = high[only_high] - rng.exponential(size=int(only_high.sum()))
        return out.astype(self.dtype)

    def contains(self, x):
        try:
            a = np.asarray(x)
        except Exception:
            return False
        if a.shape != self.shape or not np.can_cast(a.dtype, self.dtype, casting="same_kind"):
            return False
        return bool(np.all(a >= self.low) and np.all(a <= self.high))

    def __contains__(self, x):
        return self.contains(x)

    def __eq__(self, other):
        return (isinstance(other, Box) and self.shape == other.shape and self.dtype == other.dtype
                and np.array_equal(self.low, other.low) and np.array_equal(self.high, other.high))

    def __repr__(self):
        return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"
