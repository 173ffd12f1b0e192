"""The floor below everything else: input, output and their limits.

- :mod:`~regensus.io.errors`: the one error type of bad input, and the tire-law warning;
- :mod:`~regensus.io.limits`: each input's allowed range and the work budgets;
- :mod:`~regensus.io.fileio`: atomic writes, output path checks, CSV with sidecars;
- :mod:`~regensus.io.reading`: bounded, checked reads of the user's files (text, TOML, CSV);
- :mod:`~regensus.io.labelled`: the labelled result base (``to_xarray``, ``to_dataframe``);
- :mod:`~regensus.io.glossary`: one glossary of output names, units and long names;
- :mod:`~regensus.io.threads`: one BLAS thread while an analysis runs.
"""
