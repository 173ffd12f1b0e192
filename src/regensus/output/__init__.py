"""What people look at: figures, reports and help.

- :mod:`~regensus.output.plots`: every figure, on ``Figure`` objects (no pyplot);
- :mod:`~regensus.output.report`, :mod:`~regensus.output.reproduce`: the paper's study and its
  report (orchestration only), with :mod:`~regensus.output.verify`'s independent checks;
- :mod:`~regensus.output.units`: the glossary of the units of every reported quantity;
- :mod:`~regensus.output.formats`: the input file formats, documented and checked.
"""
