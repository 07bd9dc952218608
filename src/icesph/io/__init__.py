"""Output: atomic file writes, the time series, HDF5 snapshots with their XDMF index, plots."""
