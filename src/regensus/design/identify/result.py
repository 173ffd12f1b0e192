"""The result of an identification: estimates, uncertainty, identifiability, propagation."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ...io.errors import RegensusInputError
from ...io.labelled import Labelled
from ...response.rig import BenchPoints

__all__ = ["Identification"]


#: the largest correlation between fitted parameters at which the shares of a propagated
#: prediction's variance (Sobol indices, which need independent inputs) are given
SHARE_CORRELATION = 0.3


@dataclass(repr=False)
class Identification(Labelled):
    """A fit of a model's parameters to bench points: the estimates with their uncertainty,
    the identifiability of the fitted set and the starts' agreement."""

    model: object  #: the identified VehicleModel (the estimates in its values)
    points: BenchPoints
    fitted: tuple  #: the fitted parameters' names
    estimates: dict  #: name -> {value, stderr, ci95, profile95, unit}
    covariance: np.ndarray  #: of the fitted parameters [their units squared]
    correlation: np.ndarray  #: [1]
    sigma: dict  #: channel -> the noise used [its unit], and how it was had
    noise_from: str  #: "given" or "repeats"
    chi2: float  #: the weighted residuals' sum of squares at the optimum [1]
    dof: int  #: points' channel values less fitted parameters
    residuals: dict  #: channel -> (prediction - measurement) at each point [its unit]
    identifiability: dict  #: rank, condition, the unseparated combinations, what would help
    starts: list  #: each start's chi2 and estimates
    agree: bool  #: whether the starts reached the same optimum
    notes: list = field(default_factory=list)
    sigma_values: dict = field(default_factory=dict)  #: channel -> the noise at each point
    #: parameter -> the profile likelihood's points: ``value`` and ``delta_chi2`` [1]
    profiles: dict = field(default_factory=dict)

    ROWS = ("parameter",)

    def to_dict(self) -> dict:
        return {"fitted": list(self.fitted), "estimates": self.estimates,
                "correlation": [[float(c) if np.isfinite(c) else None for c in row]
                                for row in self.correlation],  # None: not identified
                "chi2": self.chi2, "dof": self.dof,
                "reduced_chi2": self.chi2 / self.dof if self.dof > 0 else None,
                "noise": self.sigma, "noise_from": self.noise_from,
                "identifiability": self.identifiability,
                "starts": self.starts, "starts_agree": self.agree,
                "residual_rms": {c: float(np.sqrt(np.nanmean(r ** 2)))
                                 for c, r in self.residuals.items()},
                "points": self.points.size, "source": self.points.source,
                "notes": list(self.notes)}

    def headline(self) -> dict:
        return {k: (v["value"], v["unit"]) for k, v in self.estimates.items()}

    def plot(self, ax=None):
        """Measured against fitted and the residuals (see
        :func:`regensus.output.plots.identification_figure`).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from ...output.plots import identification_figure

        return identification_figure(self, ax=ax)

    def plot_profiles(self, ax=None):
        """The profile likelihoods (see
        :func:`regensus.output.plots.identification_profiles_figure`).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from ...output.plots import identification_profiles_figure

        return identification_profiles_figure(self, ax=ax)

    def propagate(self, road_class: str = "C", *, speed=None, output: str = "p_load",
                  samples: int = 200, seed: int = 0) -> dict:
        """The fitted uncertainty carried into a random-road prediction of the identified
        model: linearised (``g^T cov g``, ``g`` central differences of the prediction) and by
        sampling the fitted normal distribution through the random road at once. The draws
        are the Sobol machinery's (:func:`regensus.design.sensitivity.sobol.sobol_sample`,
        a scrambled Sobol' sequence, seeded); where the fitted parameters are nearly
        uncorrelated the shares of the prediction's variance (first-order and total Sobol
        indices) are given too.

        Parameters
        ----------
        road_class : str
            ISO 8608 class.
        speed : float
            Vehicle speed [m/s], required.
        output : str
            A random road's figure, e.g. ``p_load`` [W], ``body_acc_wk_rms`` [m/s^2].
        samples : int
            Draws of the parameters, at least (rounded up to Saltelli's ``N (p + 2)`` with
            ``N`` a power of two).
        seed : int

        Returns
        -------
        dict
            ``value``, ``unit``, ``linearised`` (stderr, ci95) and ``sampled`` (mean, stderr,
            ci95, samples, seed, method, and ``variance_shares``: per parameter ``S1`` and
            ``ST``, or None with ``variance_shares_note`` where the parameters are
            correlated).
        """
        from ...io.glossary import OUTPUTS
        from ...io.limits import SPEED, check_count, check_scalar, unknown
        from ...response.random_road import random_road
        from ...roads.iso8608 import need_speed

        speed = check_scalar(need_speed(speed, "propagate"), "speed", "m/s", SPEED)
        free = [k for k, e in self.estimates.items() if not e["identified"]]
        if free:
            raise RegensusInputError(f"propagate: {', '.join(free)} not identified; fix them "
                                     "or give data that separate them first")
        if output not in OUTPUTS:
            raise unknown("output", output, sorted(OUTPUTS))
        samples = check_count(samples, "samples", 2, 100_000)
        names = list(self.fitted)
        est = np.array([self.estimates[k]["value"] for k in names])

        def at(values):  # values (B, p) -> the output (B,)
            m = self.model.replace(**{k: values[:, j] for j, k in enumerate(names)})
            return np.asarray(getattr(random_road(m, road_class, speed=speed), output), float)

        value = float(at(est[None])[0])
        h = 1e-6 * est
        X = np.repeat(est[None], 2 * len(names), axis=0)
        for j in range(len(names)):
            X[2 * j, j] += h[j]
            X[2 * j + 1, j] -= h[j]
        P = at(X)
        g = (P[0::2] - P[1::2]) / (2 * h)
        sd = float(np.sqrt(max(g @ self.covariance @ g, 0.0)))
        # the sampled interval: the fitted normal drawn by the Sobol machinery (SALib's
        # scrambled Sobol' sequence in Saltelli's scheme, standard normal marginals), made
        # correlated by the covariance's square root
        from ..sensitivity.sobol import sobol_analyze, sobol_sample

        p = len(names)
        base = 1 << max(2, int(np.ceil(np.log2(samples / (p + 2)))))
        problem = {"num_vars": p, "names": names, "bounds": [[0.0, 1.0]] * p,
                   "dists": ["norm"] * p}
        z = sobol_sample(problem, base, seed)
        w, V = np.linalg.eigh(self.covariance)
        root = V * np.sqrt(np.maximum(w, 0.0))  # root @ root.T = covariance
        draws = np.maximum(est + z @ root.T, 1e-12 * est)  # the parameters stay > 0
        ys = at(draws)
        unit = OUTPUTS[output][0]
        z95 = 1.959963984540054
        corr = self.covariance / np.sqrt(np.outer(np.diag(self.covariance),
                                                   np.diag(self.covariance)))
        worst = float(np.max(np.abs(corr - np.eye(p)))) if p > 1 else 0.0
        sampled = {"mean": float(ys.mean()), "stderr": float(ys.std(ddof=1)),
                   "ci95": [float(np.percentile(ys, 2.5)), float(np.percentile(ys, 97.5))],
                   "samples": int(ys.size), "seed": seed,
                   "method": "scrambled Sobol' sequence (SALib, Saltelli's scheme) of the "
                             "fitted normal"}
        if worst <= SHARE_CORRELATION:
            # the shares of the prediction's variance, on independent inputs: with the
            # covariance's eigenvectors nearly the parameters, each z is one parameter's
            base_draws = est + z * np.sqrt(np.diag(self.covariance))
            S1, _, ST, _ = sobol_analyze(problem, at(np.maximum(base_draws, 1e-12 * est)),
                                         seed)
            sampled["variance_shares"] = {k: {"S1": float(S1[0, j]), "ST": float(ST[0, j])}
                                          for j, k in enumerate(names)}
        else:
            sampled["variance_shares"] = None
            sampled["variance_shares_note"] = (
                f"not given: the fitted parameters are correlated (|rho| up to {worst:.2f} > "
                f"{SHARE_CORRELATION:g}), and Sobol indices need independent inputs")
        return {"output": output, "unit": unit, "road_class": road_class, "speed": speed,
                "value": value,
                "linearised": {"stderr": sd, "ci95": [value - z95 * sd, value + z95 * sd]},
                "sampled": sampled}

    def to_xarray(self):
        """The estimates along ``parameter``, with their errors and intervals.

        Returns
        -------
        xarray.Dataset
        """
        from ...io.labelled import dataset, var

        names = list(self.fitted)
        e = self.estimates
        d = ("parameter",)
        return dataset({
            "value": var(d, [e[k]["value"] for k in names], "SI", "estimate"),
            "stderr": var(d, [e[k]["stderr"] for k in names], "SI", "standard error"),
            "ci95_low": var(d, [e[k]["ci95"][0] for k in names], "SI", "95 % interval, low"),
            "ci95_high": var(d, [e[k]["ci95"][1] for k in names], "SI",
                             "95 % interval, high"),
            "correlation": var(d + ("parameter_2",), self.correlation, "1", "correlation")},
            {"parameter": var(d, names), "parameter_2": var(("parameter_2",), names)},
            {"title": "regensus identification", "source": self.points.source})

    def vehicle_file(self) -> str:
        """The identified model as a vehicle file (``--params``), each fitted value's source
        ``identified from FILE``."""
        import dataclasses

        from ...model.catalogue import vehicle_file_text

        src = f"identified from {self.points.source}"
        m = dataclasses.replace(self.model, sources={**self.model.sources,
                                                     **{k: src for k in self.fitted}})
        text = vehicle_file_text(m)
        lines = []
        for line in text.splitlines():
            key = line.split(" = ", 1)[0]
            if key in self.fitted:
                e = self.estimates[key]
                how = (f"stderr {e['stderr']:.3g} {e['unit']}" if e["identified"] else
                       "not separated by these data")
                line = f"{key} = {{ value = {e['value']!r}, source = \"{src} ({how})\" }}"
            lines.append(line)
        return "\n".join(lines) + "\n"
