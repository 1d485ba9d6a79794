"""What another CPU's trig kernel may return: numpy's result one unit in the last place off, up or down at
random, where the result is not exact (0 or +-1). For the tests that a build does not depend on it."""

import numpy as np


def other_cpu(fn, rng: np.random.Generator):
    def f(x, *a, **k):
        y = np.asarray(fn(x, *a, **k))
        exact = (y == 0) | (np.abs(y) == 1)
        z = np.where(exact, y, np.nextafter(y, np.where(rng.random(y.shape) < 0.5, np.inf, -np.inf)))
        return z if z.shape else z[()]

    return f
