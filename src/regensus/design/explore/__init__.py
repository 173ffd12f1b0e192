"""Design-space exploration on Dask, resumable, into a Zarr store (``regensus explore``).

A spec (:func:`load_spec`) names the model and its base set, the design space, the sampling
(a full grid, a seeded Latin hypercube or a seeded Sobol sequence, from ``scipy.stats.qmc``),
the analysis and the outputs to keep. :func:`explore` runs it on a ``dask.distributed`` cluster
(local processes by default) into a Zarr store, resumably; :func:`summarise` reads the store:
the best designs under constraints, the Pareto set, main effects and, for Sobol sampling, the
Sobol indices (SALib).
"""

from .runner import ExplorationRun, evaluate_points, explore, run_chunk
from .spec import Spec, load_spec, spec_from_dict
from .summary import Summary, summarise

__all__ = ["ExplorationRun", "Spec", "Summary", "evaluate_points", "explore", "load_spec",
           "run_chunk", "spec_from_dict", "summarise"]
