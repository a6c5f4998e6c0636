"""Shared fixtures. Numba's on-disk cache makes the kernels compile once per machine."""
