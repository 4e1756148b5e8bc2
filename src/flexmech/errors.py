"""The exceptions and the warning category of flexmech, for every layer above ``core``."""

from __future__ import annotations


class ParameterError(ValueError):
    """An input value outside what the model allows; the message names field and range."""


class SolverError(RuntimeError):
    """The integration could not be carried to the end (the state or Newton failed, a dask
    cluster did not start or its worker died).

    Parameters
    ----------
    message : str
        What failed, and where.
    status : int or None
        The status code (``flexmech.core.layout``); None (default) where no case failed
        (a dask cluster that did not start, a worker that died).
    crank_angle_deg : float
        Crank angle at which the case was stopped [degree] (NaN, the default, if unknown).
    """

    def __init__(
        self, message: str, status: int | None = None, crank_angle_deg: float = float("nan")
    ):
        super().__init__(message)
        self.status = status
        self.crank_angle_deg = crank_angle_deg


class DatasetError(ValueError):
    """A file that is missing, unreadable or not a flexmech dataset."""


class FlexmechWarning(UserWarning):
    """Input that is computable but outside what the model was made for."""
