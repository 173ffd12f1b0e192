"""The package's version, from its installed metadata: the one home of ``__version__``."""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("regensus")
except PackageNotFoundError:  # pragma: no cover - a source tree that was never installed
    __version__ = "0+unknown"

__all__ = ["__version__"]
