"""icesph: SPH for sea ice failure and ice loads on ships and offshore structures."""

__version__ = "0.1.0"

__all__ = ["__version__"]
