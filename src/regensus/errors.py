"""Errors and warnings of regensus.

Every error that bad user input can cause is a :class:`RegensusInputError`, whose message is one
line naming the bad value, its unit and what is allowed. The command line turns it into that
line on stderr and exit status 2.
"""

from __future__ import annotations


class RegensusInputError(ValueError):
    """Bad input: a parameter, frequency, file or option outside what is allowed."""


class ExtrapolationWarning(UserWarning):
    """A model (the tire damping law) was evaluated outside the band in which it was fitted."""


def check_positive(value, name: str, unit: str):
    """Return ``value`` as a float array after checking every element is finite and > 0.

    Raises
    ------
    RegensusInputError
        Naming the first bad value, its unit and what is allowed.
    """
    import numpy as np

    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise RegensusInputError(f"{name} = {value!r} [{unit}] is not a number") from None
    bad = ~(np.isfinite(arr) & (arr > 0))
    if np.any(bad):
        v = arr[bad].ravel()[0] if arr.ndim else float(arr)
        raise RegensusInputError(f"{name} = {v:g} {unit} is not allowed: it must be finite and > 0")
    return arr
