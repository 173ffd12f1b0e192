"""Errors and warnings of regensus.

Every error that bad user input can cause is a :class:`RegensusInputError`, whose message is one
line naming the bad value, its unit and what is allowed. The command line turns it into that
line on stderr and exit status 2.
"""

from __future__ import annotations

import re


class RegensusInputError(ValueError):
    """Bad input: a parameter, frequency, file or option outside what is allowed.

    Its message is one line whatever it quotes: a value whose ``repr`` spans lines (an
    array, say) is joined onto it."""

    def __init__(self, message="", *args):
        text = str(message)
        super().__init__(re.sub(r"\s*\n\s*", " ", text) if "\n" in text else message, *args)


class ExtrapolationWarning(UserWarning):
    """A model (the tire damping law) was evaluated outside the band in which it was fitted."""


class LinearisedWarning(UserWarning):
    """An analysis that is linear by nature ran on a model with nonlinear elements: it used the
    linearised model (without its stops and dampers' curves)."""


def short(value, width: int = 60) -> str:
    """``repr(value)`` on one line and at most ``width`` characters, for an error message."""
    text = " ".join(repr(value).split())
    return text if len(text) <= width else text[:width - 3] + "..."
