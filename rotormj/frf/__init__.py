"""Frequency response functions: the immutable container and its file formats."""

from rotormj.frf.core import FRF

__all__ = ["FRF"]
