"""Shared fixtures. Numbers in tests cite where a reader can check them."""

import os

import pytest

# Compiled numba kernels are cached next to the sources (cache=True) and reused by every
# test process and subprocess; nothing here needs to recompile them.
os.environ.setdefault("MPLBACKEND", "Agg")


@pytest.fixture
def thesis():
    from flexmech import Mechanism

    return Mechanism()
