"""Walls and rigid bodies as dummy particles (Adami et al. 2012 style) and the ice force on them."""
