"""The bench protocol of Sec. 5 as data: its frequencies, amplitudes, dampers, run and
measurement window, and the supercapacitor behind every motor; read from a protocol file
(``regensus formats protocol``).

The paper's Table 3 is lost; the protocol here follows its text: sine road at 0.5, 1, 2, ..., 15
Hz, 15 mm amplitude up to 7 Hz and 5 mm from 8 Hz, dampers 200, 400 and 1000 N·s/m. Each point
starts from rest with the capacitor at ``V0`` and runs ``duration`` seconds; the RMS values are
taken over the last ``window`` fraction of it (the measurement window).
"""

from __future__ import annotations

import os
from dataclasses import asdict, dataclass, field

import numpy as np

from ..io.errors import RegensusInputError, short
from ..io.limits import (
    AMPLITUDE,
    DAMPING,
    DURATION,
    FREQUENCY,
    MAX_BENCH_POINTS,
    as_float_array,
    check_budget,
    check_inductance,
    check_range,
    toml_number,
    toml_numbers,
)
from ..io.reading import read_toml
from .harvester import Supercap

__all__ = ["Protocol", "load_protocol", "as_protocol", "PAPER_FREQUENCIES", "PAPER_DAMPERS"]


PAPER_FREQUENCIES = (0.5,) + tuple(float(f) for f in range(1, 16))
PAPER_DAMPERS = (200.0, 400.0, 1000.0)


@dataclass(frozen=True)
class Protocol:
    """A sine bench-test protocol."""

    frequencies: tuple = PAPER_FREQUENCIES  #: [Hz]
    dampers: tuple = PAPER_DAMPERS  #: [N·s/m]
    low_amplitude_up_to: float = 7.0  #: highest frequency with the large amplitude [Hz]
    amplitude_low: float = 0.015  #: amplitude up to that frequency [m]
    amplitude_high: float = 0.005  #: amplitude above it [m]
    duration: float = 10.0  #: simulated time per point [s]
    window: float = 0.5  #: measured share at the end of each point [1]
    supercap: Supercap = field(default_factory=Supercap)
    coil_inductance: float = 0.0  #: motor coil inductance [H] (0: none)

    def __post_init__(self):
        for name, unit in (("duration", "s"), ("amplitude_low", "m"), ("amplitude_high", "m"),
                           ("low_amplitude_up_to", "Hz"), ("window", "1"),
                           ("coil_inductance", "H")):
            v = getattr(self, name)
            if np.ndim(v) != 0:
                raise RegensusInputError(f"protocol {name} = {short(v)}: one value [{unit}]")
            as_float_array(v, f"protocol {name}", unit)  # a number, not a text or a switch
        if not isinstance(self.supercap, Supercap):
            raise RegensusInputError(f"protocol supercap = {short(self.supercap)}: a "
                                     "regensus.Supercap")
        f = as_float_array(self.frequencies, "protocol frequencies", "Hz")
        d = as_float_array(self.dampers, "protocol dampers", "N·s/m")
        if f.size == 0 or np.any(~np.isfinite(f) | (f <= 0)):
            raise RegensusInputError("protocol frequencies [Hz] must be a non-empty list, > 0")
        check_range(f, "protocol frequency", "Hz", FREQUENCY)
        if np.unique(f).size != f.size:
            raise RegensusInputError("protocol frequencies [Hz] must not repeat")
        if d.size == 0 or np.any(~np.isfinite(d) | (d < 0)):
            raise RegensusInputError("protocol dampers [N·s/m] must be a non-empty list, >= 0")
        check_range(d, "protocol damper", "N·s/m", DAMPING)
        if np.unique(d).size != d.size:
            raise RegensusInputError("protocol dampers [N·s/m] must not repeat")
        check_budget(f.size * d.size, MAX_BENCH_POINTS, "bench points (frequencies x dampers)")
        check_range(self.duration, "protocol duration", "s", DURATION)
        check_range(self.amplitude_low, "protocol amplitude_low", "m", AMPLITUDE)
        check_range(self.amplitude_high, "protocol amplitude_high", "m", AMPLITUDE)
        check_inductance(self.coil_inductance, "protocol coil_inductance")
        for name, unit in (("amplitude_low", "m"), ("amplitude_high", "m"),
                           ("duration", "s"), ("low_amplitude_up_to", "Hz")):
            v = getattr(self, name)
            if not (np.isfinite(v) and v > 0):
                raise RegensusInputError(f"protocol {name} = {v:g} {unit} must be > 0")
        if not (np.isfinite(self.coil_inductance) and self.coil_inductance >= 0):
            raise RegensusInputError(
                f"protocol coil_inductance = {self.coil_inductance:g} H must be >= 0")
        if not 0 < self.window <= 1:
            raise RegensusInputError(f"protocol window = {self.window:g} must be in (0, 1]")

    def amplitude(self, frequency):
        """Road amplitude at a frequency [m]."""
        f = np.asarray(frequency, dtype=float)
        return np.where(f <= self.low_amplitude_up_to, self.amplitude_low, self.amplitude_high)

    def with_dampers(self, dampers) -> Protocol:
        from dataclasses import replace

        return replace(self, dampers=tuple(float(d) for d in dampers))

    def to_dict(self):
        d = asdict(self)
        d["supercap"] = self.supercap.to_dict()
        return d


_PROTOCOL_KEYS = {"frequencies", "dampers", "low_amplitude_up_to", "amplitude_low",
                  "amplitude_high", "duration", "window", "supercap", "coil_inductance"}
_SUPERCAP_KEYS = {"capacitance", "esr", "v0", "diode_drop", "leakage", "v_max"}


def load_protocol(path) -> Protocol:
    """Read a protocol from TOML (keys of :class:`Protocol`; ``[supercap]`` table).

    Parameters
    ----------
    path : str or path-like
        A protocol file (``regensus formats protocol``).

    Returns
    -------
    Protocol
        The validated protocol.

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Sec. 5 (the bench protocol; docs/model.md, reading 8).
    """
    from ..io.limits import check_keys

    doc = read_toml(path, "protocol file")
    check_keys(doc, sorted(_PROTOCOL_KEYS), str(path))
    sc = doc.pop("supercap", {})
    if not isinstance(sc, dict):
        raise RegensusInputError(f"{path}: supercap must be a table ([supercap]), got "
                                 f"{sc!r:.40}")
    check_keys(sc, sorted(_SUPERCAP_KEYS), f"{path}: [supercap]")
    units = {"frequencies": "Hz", "dampers": "N·s/m", "low_amplitude_up_to": "Hz",
             "amplitude_low": "m", "amplitude_high": "m", "duration": "s", "window": "1",
             "coil_inductance": "H", "capacitance": "F", "esr": "Ω", "v0": "V",
             "diode_drop": "V", "leakage": "Ω", "v_max": "V"}
    for k in list(doc):
        if k in ("frequencies", "dampers"):
            doc[k] = toml_numbers(doc[k], f"{path}: {k}", units[k])
        else:
            doc[k] = toml_number(doc[k], f"{path}: {k}", units[k])
    for k in list(sc):
        sc[k] = toml_number(sc[k], f"{path}: supercap.{k}", units[k])
    try:
        return Protocol(**doc, supercap=Supercap(**sc))
    except (TypeError, ValueError) as exc:  # includes RegensusInputError from the checks
        raise RegensusInputError(f"{path}: {exc}") from None


def as_protocol(protocol) -> Protocol:
    """A bench protocol: a :class:`Protocol`, its file (:func:`load_protocol`) or None (the
    paper's).

    Parameters
    ----------
    protocol : Protocol, str, path-like or None

    Returns
    -------
    Protocol
    """
    if protocol is None:
        return Protocol()
    if isinstance(protocol, (str, os.PathLike)):
        return load_protocol(protocol)
    if not isinstance(protocol, Protocol):
        raise RegensusInputError(f"protocol = {short(protocol)}: a regensus.Protocol or a "
                                 "protocol file (regensus formats protocol)")
    return protocol
