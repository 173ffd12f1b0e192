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
    array, say) is joined onto it, and a quoted value of thousands of characters is cut in
    its middle (:data:`MAX_MESSAGE`), so that the line keeps what is allowed."""

    def __init__(self, message="", *args):
        text = str(message)
        if "\n" in text:
            text = re.sub(r"\s*\n\s*", " ", text)
        if len(text) > MAX_MESSAGE:
            text = f"{text[:MAX_MESSAGE // 2]} ... {text[-MAX_MESSAGE // 4:]}"
        super().__init__(text if text != str(message) else message, *args)


#: the longest message of a :class:`RegensusInputError` [characters]
MAX_MESSAGE = 1000


class ExtrapolationWarning(UserWarning):
    """A model (the tire damping law) was evaluated outside the band in which it was fitted."""


class LinearisedWarning(UserWarning):
    """An analysis that is linear by nature ran on a model with nonlinear elements: it used the
    linearised model (without its stops and dampers' curves)."""


def short(value, width: int = 60) -> str:
    """``repr(value)`` on one line and at most ``width`` characters, for an error message (of
    a long text or list, its head only is written out)."""
    if isinstance(value, (str, bytes, list, tuple)) and len(value) > width:
        head = value[:width]
        text = " ".join(repr(head).split()) + "..."
        return text[:width - 3] + "..." if len(text) > width else text
    text = " ".join(repr(value).split())
    return text if len(text) <= width else text[:width - 3] + "..."
