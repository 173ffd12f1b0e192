"""Where a model chooses its fast path: the quarter car's closed form.

Every analysis asks the model layer for its solution and the model layer answers here: the
paper's 2-DOF quarter car has a closed form (:mod:`regensus.model.closed_form`, Eq. 3.2-3.6)
that is exact, real-analytic in every parameter (so complex-step derivatives pass through it)
and, compiled, fast on large grids; every other model goes through the general solve
(:mod:`regensus.model.solve`). ``solver="general"`` sends the quarter car down the general path
too: the tests compare the two on random parameter sets.

No caller chooses a path by the model's name or type: this module is the one place.
"""

from __future__ import annotations

import numpy as np

from ..io.errors import RegensusInputError, short
from .closed_form import KERNEL_KEYS, closed_form, complex_amplitudes
from .motor import c_eq
from .solve import HarmonicSolution, general_harmonic
from .tire import tire_damping
from .vehicles import VehicleModel

__all__ = ["SOLVERS", "check_solver", "fast", "harmonic", "evaluate", "kernel_args",
           "kernel"]

#: ``auto``: the model's fast path where it has one; ``general``: the general solve always
SOLVERS = ("auto", "general")


def check_solver(solver: str) -> str:
    """``solver`` after checking it is one of :data:`SOLVERS`.

    Parameters
    ----------
    solver : str

    Returns
    -------
    str
        ``solver``.

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Eq. (3.2)-(3.6): the closed form ``auto`` chooses.
    """
    if not isinstance(solver, str) or solver not in SOLVERS:
        raise RegensusInputError(f"solver {short(solver, 40)}: use 'auto' (the model's fast path "
                                 "where it has one) or 'general'")
    return solver


def fast(model: VehicleModel, solver: str = "auto") -> bool:
    """True where the closed form serves: the quarter car, unless ``solver="general"``.

    Parameters
    ----------
    model : VehicleModel
    solver : {"auto", "general"}

    Returns
    -------
    bool

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Eq. (3.2)-(3.6) (the 2-DOF quarter car's closed form).
    """
    return check_solver(solver) == "auto" and model.name == "quarter"


def kernel_args(values: dict, frequency, amplitude, policy: str = "warn"):
    """The closed form's arguments ``(m_s, m_t, k_s, k_t, c_s, c_eq, c_t, omega, Z)`` from a
    quarter car's parameter values [SI] (raw: complex values pass, for the complex step).

    Parameters
    ----------
    values : dict
        The quarter car's parameters (``VehicleModel.values``).
    frequency, amplitude : numeric
        [Hz], [m].
    policy : {"warn", "error", "clamp"}
        Tire-law policy.

    Returns
    -------
    tuple

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Eq. (2.1) (the tire law) and Table 1 (``c_eq``).
    """
    v = values
    f = np.asarray(frequency)
    ct = tire_damping(f, v["alpha"], v["beta"], v["f_min"], v["f_max"], policy=policy)
    ceq = c_eq(v["k_e"], v["k_f"], v["R_m"], v["R_L"])
    return (v["m_s"], v["m_t"], v["k_s"], v["k_t"], v["c_s"], ceq, ct, 2 * np.pi * f,
            amplitude)


def kernel(values: dict, frequency, amplitude, policy: str = "warn") -> dict:
    """The closed form's outputs (:data:`~regensus.model.closed_form.KERNEL_KEYS`) on raw
    parameter values, in NumPy (complex values allowed): for the complex-step derivatives and
    the spectral integrands.

    Parameters
    ----------
    values : dict
        The quarter car's parameters [SI] (real or complex).
    frequency, amplitude : numeric
        [Hz], [m].
    policy : {"warn", "error", "clamp"}
        Tire-law policy.

    Returns
    -------
    dict
        Output name -> array.

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Eq. (3.2)-(3.6).
    """
    with np.errstate(divide="ignore", invalid="ignore"):
        return dict(zip(KERNEL_KEYS, closed_form(*kernel_args(values, frequency, amplitude,
                                                               policy))))


def harmonic(model: VehicleModel, frequency, amplitude, delays, policy: str = "warn",
             solver: str = "auto") -> HarmonicSolution:
    """The harmonic solution of any model: the closed form on the quarter car, the general
    solve otherwise (or with ``solver="general"``).

    Parameters
    ----------
    model : VehicleModel
        The vehicle; parameters may be arrays.
    frequency, amplitude : numeric
        Checked frequency [Hz] and amplitude [m], broadcasting with the parameters.
    delays : array_like
        Each road input's delay [s].
    policy : {"warn", "error", "clamp"}
        Tire-law policy.
    solver : {"auto", "general"}
        The model's fast path where it has one, or the general solve.

    Returns
    -------
    HarmonicSolution

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Eq. (3.2)-(3.6).
    """
    from .nonlinear import warn_linearised

    warn_linearised(model)
    if not fast(model, solver):
        return general_harmonic(model, frequency, amplitude, delays, policy)
    f = np.asarray(frequency, dtype=float)
    Z = np.asarray(amplitude, dtype=float)
    args = kernel_args(model.values, f, Z, policy)
    out = evaluate(args)
    U = Z[..., None] * np.ones(1)
    known = {("tire_load", "tire"): out["tire_load_peak"],
             ("tire_force", "tire"): out["tire_force_peak"], ("stroke", ""): out["stroke_peak"],
             ("acceleration", model.comfort_dof): out["body_acc_peak"]}

    def dofs():  # Eq. (3.3) by Cramer's rule: z_s, z_t relative to the road Z e^{j w t}
        zs, zt = complex_amplitudes(*args)
        return np.stack(np.broadcast_arrays(zs, zt), axis=-1)

    return HarmonicSolution(
        model=model, frequency=f, amplitude=Z, U=U,
        power={"damper": out["p_cs"], "motor": out["p_out"], "tire": out["p_ct"]},
        road_power={"road": out["p_in"]}, c_t={"tire": np.asarray(args[6])},
        method="closed form", solve_dofs=dofs, known=known, eta=out["eta"])


#: grids of at least this many points are evaluated by the compiled kernel, block by block
COMPILED_MIN_SIZE = 65536
#: spectral grids of at least this many points (designs x lines) are evaluated compiled
SPECTRAL_MIN_SIZE = 2048
#: points per block of the compiled path (a block's inputs and outputs stay in cache)
BLOCK = 8192


def evaluate(args: tuple, min_size: int = None) -> dict:
    """Evaluate the closed form over broadcast ``args``; a dict keyed by KERNEL_KEYS.

    Small or complex inputs go through NumPy; large real grids through the same function compiled
    by Numba (:mod:`regensus.model.closed_form_compiled`), one block of contiguous points at a
    time along the grid's longest axis: the benchmark (``make bench``) shows it several times
    faster than NumPy's full-size broadcasting temporaries.

    Parameters
    ----------
    args : tuple
        The arguments of :func:`~regensus.model.closed_form.closed_form`, ``(m_s, m_t, k_s,
        k_t, c_s, c_eq, c_t, omega, Z)`` [SI], arrays that broadcast.
    min_size : int, optional
        Grids of at least this many points go through the compiled kernel (default
        :data:`COMPILED_MIN_SIZE`).

    Returns
    -------
    dict
        Each of :data:`~regensus.model.closed_form.KERNEL_KEYS` over the broadcast shape.

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Eq. (3.3)-(3.6).
    """
    try:
        shape = np.broadcast_shapes(*(np.shape(v) for v in args))
    except ValueError:
        raise RegensusInputError(
            "frequency, amplitude and the parameter arrays do not broadcast together: "
            + ", ".join(str(np.shape(v)) for v in args)) from None
    size = int(np.prod(shape)) if shape else 1
    if size < (COMPILED_MIN_SIZE if min_size is None else min_size) or \
            any(np.iscomplexobj(v) for v in args):
        # eta = 0/0 where nothing dissipates: NaN, stated as undefined by the result
        with np.errstate(divide="ignore", invalid="ignore"):
            return dict(zip(KERNEL_KEYS, closed_form(*args)))
    from .closed_form_compiled import kernel_block

    # block along the first axis of length > 1: each output's block is then a contiguous slab
    axis = next(i for i, n in enumerate(shape) if n > 1)
    step = max(1, BLOCK * shape[axis] // size)
    inner = size // shape[axis]  # points per index of the blocked axis
    out = np.empty((len(KERNEL_KEYS), size))
    buffers = np.empty((len(args), step * inner))
    for start in range(0, shape[axis], step):
        block_shape = list(shape)
        block_shape[axis] = min(step, shape[axis] - start)
        n = int(np.prod(block_shape))
        for buf, v in zip(buffers, args):
            np.copyto(buf[:n].reshape(block_shape), _block(v, shape, axis, start, step))
        lo = start * inner
        kernel_block(*buffers[:, :n], *out[:, lo:lo + n])
    out = out.reshape((len(KERNEL_KEYS),) + tuple(shape))
    return dict(zip(KERNEL_KEYS, out))


def _block(v, shape, axis, start, step):
    """The part of ``v`` that lines up with ``[start:start+step]`` on ``axis`` of ``shape``."""
    nd = np.ndim(v)
    own = axis - (len(shape) - nd)  # the same axis, counted in v's own dimensions
    if own < 0 or np.shape(v)[own] == 1:
        return v
    index = [slice(None)] * nd
    index[own] = slice(start, start + step)
    return v[tuple(index)]


def unit_spectra(values: dict, frequency, policy: str = "warn") -> dict:
    """The closed form per unit road amplitude on a frequency grid: the integrands of a random
    road before its spectrum (:mod:`regensus.response.random_road`).

    Parameters
    ----------
    values : dict
        The quarter car's parameters [SI]; arrays get a trailing axis for the frequency.
    frequency : numpy.ndarray
        The grid [Hz], 1-D.
    policy : {"warn", "error", "clamp"}
        Tire-law policy.

    Returns
    -------
    dict
        ``p_cs``, ``p_ct``, ``p_out``, ``p_in`` (mean powers per unit amplitude squared [W/m^2])
        and the mean squares ``body_acc_sq``, ``tire_load_sq``, ``tire_force_sq``,
        ``stroke_sq``, frequency on the last axis; ``body_acc_amp``, the body's acceleration
        amplitude per unit road (for weightings).
    """
    v = {k: (np.asarray(x)[..., None] if np.ndim(x) else x) for k, x in values.items()}
    # compiled at any size: a spectral grid is evaluated once per call, for every design
    out = evaluate(kernel_args(v, frequency, 1.0, policy), min_size=SPECTRAL_MIN_SIZE)
    body = out["body_acc_peak"]
    return {"p_cs": out["p_cs"], "p_ct": out["p_ct"], "p_out": out["p_out"],
            "p_in": out["p_in"], "body_acc_sq": body ** 2 / 2, "body_acc_amp": body,
            "tire_load_sq": out["tire_load_peak"] ** 2 / 2,
            "tire_force_sq": out["tire_force_peak"] ** 2 / 2,
            "stroke_sq": out["stroke_peak"] ** 2 / 2}
