"""The paper's statements about Fig. 3 (Sec. 3.2), each computed true or false with the figure
behind it."""

from __future__ import annotations

import numpy as np

from .local import LocalSensitivity
from .oat import FIG3_PARAMETERS, OATResult

__all__ = ["paper_claims", "LOW_BAND", "MID_BAND", "HIGH_BAND", "NEGLIGIBLE_ETA_CHANGE"]


LOW_BAND = (0.5, 2.0)  #: "low frequency", around the 1 Hz body resonance [Hz]
MID_BAND = (3.0, 7.0)  #: "middle frequency" [Hz]
HIGH_BAND = (8.0, 12.0)  #: "high frequency", around the 10 Hz wheel resonance [Hz]
#: a change of eta below this over the ±40 % levels counts as "almost no effect" [1]
NEGLIGIBLE_ETA_CHANGE = 0.02


def _band(f, band):
    return (f >= band[0]) & (f <= band[1])


def paper_claims(oat: OATResult, local: LocalSensitivity) -> dict:
    """The paper's statements on Fig. 3, each computed true or false with the figure behind it.

    Bands: low 0.5-2 Hz, middle 3-7 Hz, high 8-12 Hz. "Almost no effect" / "barely matters":
    the largest change of ``eta`` across the ±40 % levels stays below 0.02 (2 points). Signs and
    steepness use the exact elasticities averaged over each band.

    Parameters
    ----------
    oat : OATResult
        Fig. 3's sweeps.
    local : LocalSensitivity
        The exact elasticities on the same frequencies.

    Returns
    -------
    dict
        ``claims`` (key -> claim, holds, evidence), the bands and the rankings.

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Sec. 3.2.
    """
    fo, fl = oat.frequency, local.frequency
    S = local.elasticity["eta"]
    D = local.derivative["eta"]

    def spread(name, band):
        e = oat.eta[name][:, _band(fo, band)]
        return float(np.max(e.max(axis=0) - e.min(axis=0)))

    def mean_S(name, band):
        return float(np.mean(S[name][_band(fl, band)]))

    structural = [p for p in FIG3_PARAMETERS if p in S]

    def ranking(band):
        score = {p: float(np.mean(np.abs(S[p][_band(fl, band)]))) for p in S}
        return sorted(score.items(), key=lambda kv: -kv[1])

    low_rank, high_rank = ranking(LOW_BAND), ranking(HIGH_BAND)
    struct_low = [p for p, _ in low_rank if p in structural]
    struct_high = [p for p, _ in high_rank if p in structural]
    full = (0.5, 15.0)
    claims = {}

    def claim(key, text, value, evidence):
        claims[key] = {"claim": text, "holds": bool(value), "evidence": evidence}

    claim("m_s_negligible", "the sprung mass has almost no effect on eta",
          spread("m_s", full) < NEGLIGIBLE_ETA_CHANGE,
          {"max_eta_change_0.5_15Hz": spread("m_s", full), "threshold": NEGLIGIBLE_ETA_CHANGE})
    claim("m_t_lowers_high_not_low",
          "the unsprung mass lowers eta at high frequency and barely matters at low",
          mean_S("m_t", HIGH_BAND) < 0 and spread("m_t", LOW_BAND) < NEGLIGIBLE_ETA_CHANGE,
          {"mean_elasticity_high": mean_S("m_t", HIGH_BAND),
           "max_eta_change_low": spread("m_t", LOW_BAND), "threshold": NEGLIGIBLE_ETA_CHANGE})
    d_low = float(np.mean(np.abs(D["c_s"][_band(fl, LOW_BAND)])))
    d_high = float(np.mean(np.abs(D["c_s"][_band(fl, HIGH_BAND)])))
    claim("c_s_lowers_more_at_low", "eta falls with c_s, more steeply at low frequency",
          bool(np.all(D["c_s"] < 0)) and d_low > d_high,
          {"max_derivative_0.5_15Hz": float(np.max(D["c_s"])),
           "mean_abs_derivative_low_per_Ns_m": d_low, "mean_abs_derivative_high_per_Ns_m": d_high})
    mid_high = (MID_BAND[0], HIGH_BAND[1])
    claim("k_s_low_down_mid_high_up",
          "k_s lowers eta at low frequency and raises it slightly at middle/high frequency",
          mean_S("k_s", LOW_BAND) < 0 and mean_S("k_s", mid_high) > 0,
          {"mean_elasticity_low": mean_S("k_s", LOW_BAND),
           "mean_elasticity_mid_high": mean_S("k_s", mid_high)})
    claim("k_t_raises_high", "k_t raises eta at high frequency", mean_S("k_t", HIGH_BAND) > 0,
          {"mean_elasticity_high": mean_S("k_t", HIGH_BAND)})
    claim("c_s_most_sensitive", "the damper c_s is the most sensitive structural parameter",
          bool(struct_low and struct_high and struct_low[0] == "c_s" and struct_high[0] == "c_s"),
          {"structural_ranking_low": struct_low, "structural_ranking_high": struct_high})
    return {
        "bands_hz": {"low": LOW_BAND, "middle": MID_BAND, "high": HIGH_BAND},
        "ranking_low": [{"parameter": p, "mean_abs_elasticity": s} for p, s in low_rank],
        "ranking_high": [{"parameter": p, "mean_abs_elasticity": s} for p, s in high_rank],
        "claims": claims,
    }
