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
