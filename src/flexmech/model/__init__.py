"""Validated parameters, natural frequencies and validity limits: numpy only, no numba."""

from .mechanism import FIELD_DESCRIPTIONS, THESIS_EXAMPLE_SOURCE, Mechanism

__all__ = ["FIELD_DESCRIPTIONS", "THESIS_EXAMPLE_SOURCE", "Mechanism"]
