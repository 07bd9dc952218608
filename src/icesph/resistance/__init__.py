"""Ice resistance of ships: engineering estimates (Lindqvist 1989, Riska et al. 1997) and Froude scaling,
beside the SPH's towed resistance."""

from .estimates import (FROUDE_EXPONENTS, KNOT, IceSheet, LindqvistResistance, ShipForIce, estimates_table,
                        froude_scale, lindqvist, riska, riska_model_scale, ship_from_hull)

__all__ = ["FROUDE_EXPONENTS", "KNOT", "IceSheet", "LindqvistResistance", "ShipForIce", "estimates_table",
           "froude_scale", "lindqvist", "riska", "riska_model_scale", "ship_from_hull"]
