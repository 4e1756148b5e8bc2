"""Compile (or load from numba's cache) every kernel once, before jobs fan out."""

from __future__ import annotations

import numpy as np

from ..model.mechanism import Mechanism
from .batch import summaries
from .drivers import case_constants, histories, run_case
from .linkages import SLIDER_CRANK
from .settings import INTEGRATORS, Settings, model_code


def warm_up() -> None:
    """Run a tiny case of each integrator, its response histories, and a summary batch.

    Many processes compiling at once race on numba's cache; after this one call they
    all load it.
    """
    mech = Mechanism(n_masses=3)
    for integrator in INTEGRATORS:
        settings = Settings(
            cycles=0.05, integrator=integrator, samples_per_cycle=20, steps_per_cycle=200
        )
        histories(mech, run_case(mech, settings), settings.model)
    steps = np.array([64])
    summaries(
        case_constants(mech),
        np.array([3]),
        SLIDER_CRANK.geometry(mech.as_dict())[None],
        steps,
        model_code("nonlinear"),
        0.05,
    )
