"""One BLAS thread while an analysis runs (``regensus.io.threads``): set when the outermost
analysis of the main thread starts, the caller's counts given back when it ends; an analysis
in another thread leaves them alone."""

import threading

import numpy as np
import pytest
import scipy.linalg  # noqa: F401 - SciPy's own BLAS, loaded as the analyses load it
from threadpoolctl import threadpool_info, threadpool_limits

import regensus
from regensus.io.threads import one_blas_thread

#: the analyses (verbs) that run under the limit
ANALYSES = ("harmonic", "sweep", "random_road", "route", "simulate", "drive", "bench", "compare",
            "control", "optimize", "schedule", "pareto_front", "one_at_a_time", "elasticities",
            "sobol", "identify")


#: the code of every function one_blas_thread returns
LIMITED = one_blas_thread(lambda: None).__code__


def _blas_threads():
    return [i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"]


def test_every_analysis_is_limited():
    from regensus.response.control import controlled
    from regensus.response.control.spectral import closed_loop_spectral

    for name, verb in [(n, getattr(regensus, n)) for n in ANALYSES] + [
            ("controlled", controlled), ("closed_loop_spectral", closed_loop_spectral)]:
        assert verb.__code__ is LIMITED, name  # one_blas_thread's wrapper, not another's
        assert verb.__name__ == name and verb.__doc__ == verb.__wrapped__.__doc__


def test_an_analysis_runs_on_one_blas_thread_and_gives_the_callers_back(monkeypatch):
    """Inside ``simulate`` (its exact kernel, patched to look) every BLAS has one thread;
    after it, the two the caller set."""
    from regensus.response.timedomain import exact

    seen = []
    kernel = exact.free_response

    def looking(*args, **kwargs):
        seen.append(_blas_threads())
        return kernel(*args, **kwargs)

    monkeypatch.setattr(exact, "free_response", looking)
    with threadpool_limits(limits=2, user_api="blas"):
        assert _blas_threads() and set(_blas_threads()) == {2}
        sim = regensus.simulate("quarter", "sine:2:0.01:1")
        assert set(_blas_threads()) == {2}
    assert seen and all(set(s) == {1} for s in seen)
    assert np.all(np.isfinite(sim.body_acc))


def test_an_error_gives_the_callers_threads_back():
    with threadpool_limits(limits=2, user_api="blas"):
        with pytest.raises(regensus.RegensusInputError):
            regensus.harmonic("quarter", -1.0)
        assert set(_blas_threads()) == {2}


def test_a_nested_analysis_leaves_the_limit_to_the_outer_one():
    seen = {}

    @one_blas_thread
    def inner():
        return _blas_threads()

    @one_blas_thread
    def outer():
        seen["nested"] = inner()
        seen["after nested"] = _blas_threads()

    with threadpool_limits(limits=2, user_api="blas"):
        outer()
        assert set(_blas_threads()) == {2}
    assert set(seen["nested"]) == {1} and set(seen["after nested"]) == {1}


def test_an_analysis_in_another_thread_leaves_the_counts_alone():
    """OpenBLAS takes thread counts from the main thread only: an analysis in another thread
    (a server's, a worker's) runs as it is, and one running in the main thread meanwhile keeps
    its limit."""
    started, done = threading.Event(), threading.Event()
    seen = {}

    def other():
        assert started.wait(10)
        seen["other"] = regensus.harmonic("quarter", 2.0).eta
        done.set()

    @one_blas_thread
    def main_analysis():
        started.set()
        assert done.wait(30)
        seen["main"] = _blas_threads()

    with threadpool_limits(limits=2, user_api="blas"):
        t = threading.Thread(target=other)
        t.start()
        main_analysis()
        t.join(30)
        assert not t.is_alive()
        assert set(_blas_threads()) == {2}
    assert set(seen["main"]) == {1}
    assert np.isfinite(seen["other"])
