"""The linear electromagnetic motor/generator (the paper's Appendix), stated once.

EMF ``e = k_e v`` across the coil, force ``k_f i`` on the suspension. Closed on its resistance
``R_m`` and an external load ``R_L`` the current is ``i = k_e v / (R_m + R_L)``, so the motor
acts as a viscous damper ``c_eq`` (Eq. 3.1) taking the mechanical power ``c_eq v^2``. Of it the
share ``k_e / k_f`` becomes electrical (all of it for an ideal machine, ``k_e = k_f`` in SI
units), and of that ``R_L / (R_m + R_L)`` reaches the load; the rest heats the coil.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "c_eq",
    "electric_share",
    "load_share",
    "load_resistance",
]



def c_eq(k_e, k_f, R_m, R_L=0.0):
    """Equivalent damping of the motor on its load, ``k_e k_f / (R_m + R_L)`` [N·s/m], Eq. (3.1).

    Parameters
    ----------
    k_e : numeric
        Back-EMF coefficient [V·s/m].
    k_f : numeric
        Thrust coefficient [N/A].
    R_m : numeric
        Coil resistance [Ω], > 0.
    R_L : numeric
        External load resistance [Ω], >= 0 (0: the coil closed on itself).

    Returns
    -------
    numeric
        ``c_eq`` [N·s/m], broadcast over the inputs.

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Eq. (3.1) and Appendix (see docs/model.md, reading 6).
    """
    return k_e * k_f / (R_m + R_L)


def electric_share(k_e, k_f):
    """Share of the motor's mechanical power that becomes electrical, ``k_e / k_f`` [1]
    (0 without a thrust constant).

    Parameters
    ----------
    k_e : numeric
        Back-EMF coefficient [V·s/m].
    k_f : numeric
        Thrust coefficient [N/A].

    Returns
    -------
    numeric
        ``k_e / k_f`` [1].

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Appendix: the motor's EMF ``k_e v`` and force ``k_f i``.
    """
    k_f = np.asarray(k_f, dtype=float)
    share = np.where(k_f > 0, k_e / np.where(k_f > 0, k_f, 1.0), 0.0)
    return share[()] if share.ndim == 0 else share


def load_share(R_m, R_L):
    """Share of the coil's electrical power that reaches the load, ``R_L / (R_m + R_L)`` [1].

    Parameters
    ----------
    R_m : numeric
        Coil resistance [Ω].
    R_L : numeric
        Load resistance [Ω].

    Returns
    -------
    numeric
        ``R_L / (R_m + R_L)`` [1].

    References
    ----------
    .. [1] L. Zuo and P.-S. Zhang, "Energy harvesting, ride comfort, and road handling of
       regenerative vehicle suspensions", J. Vib. Acoust. 135 (2013) 011002.
    """
    return R_L / (R_m + R_L)


def load_resistance(c_eq, k_e, k_f, R_m):
    """The load ``R_L`` [Ω] that gives the motor the damping ``c_eq`` [N·s/m]: the inverse of
    :func:`c_eq`, ``k_e k_f / c_eq - R_m`` (negative when ``c_eq`` exceeds the shorted coil's).

    Parameters
    ----------
    c_eq : numeric
        Wanted motor damping [N·s/m].
    k_e : numeric
        Back-EMF coefficient [V·s/m].
    k_f : numeric
        Thrust coefficient [N/A].
    R_m : numeric
        Coil resistance [Ω].

    Returns
    -------
    numeric
        ``R_L`` [Ω].

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Eq. (3.1).
    """
    return k_e * k_f / c_eq - R_m
