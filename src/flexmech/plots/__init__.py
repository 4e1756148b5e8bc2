"""Figures, each a function of a dataset: Chapter 3, design maps, stability, validation.

Every figure module draws with matplotlib's Agg backend, set here once, before any
of them imports pyplot: figures are files, never windows.
"""

import matplotlib

matplotlib.use("Agg")
