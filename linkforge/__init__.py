"""linkforge: closed-loop robot limbs from a few numbers to printable parts, simulator models and policies."""

__version__ = "0.1.0"
