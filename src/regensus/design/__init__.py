"""Studies over the responses: what matters, and what is best.

- :mod:`~regensus.design.sensitivity`: one at a time, local elasticities and Sobol indices;
- :mod:`~regensus.design.objective`: the normalised objective and its constraints (Sec. 4);
- :mod:`~regensus.design.optimize`: the exact optimum, the schedule, swarms and NSGA-II;
- :mod:`~regensus.design.pareto`: Pareto fronts;
- :mod:`~regensus.design.explore`: design-space exploration on Dask into a Zarr store.
"""
