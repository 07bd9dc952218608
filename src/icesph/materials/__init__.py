"""Constitutive laws as small device functions plus host-side parameter objects.

Sign convention everywhere: tension positive, ``sigma = -p I + s`` with ``p = -tr(sigma)/3``.
"""

from .elastic import LinearElastic

__all__ = ["LinearElastic"]
