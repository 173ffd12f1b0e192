"""One BLAS thread while an analysis runs.

The analyses multiply small matrices (a model has at most some twenty states) and tall, thin
ones (samples by states), between compiled loops of their own. A multi-threaded BLAS gains
nothing on such products, and its idle threads spin on the cores that those loops and the other
BLAS need: NumPy's and SciPy's wheels each carry an OpenBLAS with a thread per core, so a
2-core machine runs four BLAS threads beside the interpreter. Measured on one 2-core machine,
the full car's drive over 1 km of class D road at 5 cm spacing took 52 to 187 ms (median 80)
with them, and 36 to 39 ms with one (see ``make bench``). So every analysis called from the
main thread runs with one BLAS thread (threadpoolctl_, the library scikit-learn uses for the
same) and gives the caller's counts back when it returns; an analysis nested in another leaves
the limit to the outer one. OpenBLAS takes a thread count from the main thread only
(threadpoolctl's documented scope), so an analysis run in another thread, a server's or a Dask
worker's (whose nanny starts it with one BLAS thread already), leaves the counts as they are.
Numba's own threads (the general harmonic solve) are not BLAS and are left alone.

.. _threadpoolctl: https://github.com/joblib/threadpoolctl
"""

from __future__ import annotations

import functools
import sys
import threading

__all__ = ["one_blas_thread"]

_depth = 0  # analyses running in the main thread, one inside another
_saved = []  # (library, its thread count) as the outermost found them
_libraries = {}  # by whether SciPy's BLAS is loaded yet (it loads with scipy.linalg)


def _blas() -> list:
    loaded = "scipy.linalg" in sys.modules
    libraries = _libraries.get(loaded)
    if libraries is None:
        from threadpoolctl import ThreadpoolController

        libraries = _libraries[loaded] = ThreadpoolController().select(
            user_api="blas").lib_controllers
    return libraries


def one_blas_thread(analysis):
    """Run ``analysis`` with one BLAS thread when called from the main thread, the caller's
    thread counts restored after.

    An analysis nested in another leaves the limit to the outermost, which sets it when it
    starts and lifts it when it ends. Setting and lifting it take some 6 us (threadpoolctl's
    library controllers, called directly).

    Parameters
    ----------
    analysis : callable
        A public analysis (a verb).

    Returns
    -------
    callable
        ``analysis`` under the limit, with its name, signature and docstring.
    """

    @functools.wraps(analysis)
    def limited(*args, **kwargs):
        global _depth
        if threading.current_thread() is not threading.main_thread():
            return analysis(*args, **kwargs)
        if _depth == 0:
            _saved[:] = [(lib, lib.num_threads) for lib in _blas()]
            for lib, _ in _saved:
                lib.set_num_threads(1)
        _depth += 1
        try:
            return analysis(*args, **kwargs)
        finally:
            _depth -= 1
            if _depth == 0:
                for lib, n in _saved:
                    lib.set_num_threads(n)
                _saved.clear()

    return limited
