"""Validators of single values: a float or int back, or a one-line ParameterError.

Each names the field, the value and what is allowed, so that the API, the command line
and the config give the same message for the same mistake.
"""

from __future__ import annotations

import math
import numbers

from ..errors import ParameterError


def _check_real(name: str, value, what: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        try:
            value = float(value)
        except (TypeError, ValueError):
            raise ParameterError(
                f"{name} = {value!r} is not allowed: {what} must be a finite number"
            ) from None
    value = float(value)
    if not math.isfinite(value):
        raise ParameterError(f"{name} = {value!r} is not allowed: {what} must be a finite number")
    return value


def positive(name: str, value, what: str) -> float:
    """``value`` as a float, or a ParameterError unless it is finite and > 0.

    Parameters
    ----------
    name : str
        The field, as the user wrote it (e.g. ``"omega2"``), for the message.
    value : object
        The value to check: a number, or anything ``float()`` accepts (e.g. a string of
        the command line).
    what : str
        The field's meaning with its unit, for the message (``FIELD_DESCRIPTIONS``).

    Returns
    -------
    float
        ``value`` as a float, in the units of ``what``.

    Raises
    ------
    ParameterError
        If ``value`` is not a finite number > 0.
    """
    value = _check_real(name, value, what)
    if value <= 0.0:
        raise ParameterError(f"{name} = {value!r} is not allowed: {what} must be > 0")
    return value


def non_negative(name: str, value, what: str) -> float:
    """``value`` as a float, or a ParameterError unless it is finite and >= 0.

    Parameters
    ----------
    name : str
        The field, as the user wrote it (e.g. ``"omega2"``), for the message.
    value : object
        The value to check: a number, or anything ``float()`` accepts (e.g. a string of
        the command line).
    what : str
        The field's meaning with its unit, for the message (``FIELD_DESCRIPTIONS``).

    Returns
    -------
    float
        ``value`` as a float, in the units of ``what``.

    Raises
    ------
    ParameterError
        If ``value`` is not a finite number >= 0.
    """
    value = _check_real(name, value, what)
    if value < 0.0:
        raise ParameterError(f"{name} = {value!r} is not allowed: {what} must be >= 0")
    return value


def in_open_unit_interval(name: str, value, what: str) -> float:
    """``value`` as a float, or a ParameterError unless 0 < value < 1.

    The check of the length ratio L2/L3: below 1 the crank turns fully.

    Parameters
    ----------
    name : str
        The field, as the user wrote it (e.g. ``"omega2"``), for the message.
    value : object
        The value to check: a number, or anything ``float()`` accepts (e.g. a string of
        the command line).
    what : str
        The field's meaning with its unit, for the message (``FIELD_DESCRIPTIONS``).

    Returns
    -------
    float
        ``value`` as a float [1].

    Raises
    ------
    ParameterError
        If ``value`` is not a finite number in the open interval (0, 1).
    """
    value = _check_real(name, value, what)
    if not 0.0 < value < 1.0:
        raise ParameterError(
            f"{name} = {value!r} is not allowed: {what} must lie in (0, 1) so the crank turns fully"
        )
    return value


def positive_int(name: str, value, what: str) -> int:
    """``value`` as an int, or a ParameterError unless it is a whole number >= 1.

    Parameters
    ----------
    name : str
        The field, as the user wrote it (e.g. ``"omega2"``), for the message.
    value : object
        The value to check: a number, or a whole float or a string of an integer (e.g. from the
        command line).
    what : str
        The field's meaning with its unit, for the message (``FIELD_DESCRIPTIONS``).

    Returns
    -------
    int
        ``value`` as an int [1].

    Raises
    ------
    ParameterError
        If ``value`` is a bool, not a whole number, or < 1.
    """
    if isinstance(value, bool):
        raise ParameterError(
            f"{name} = {value!r} is not allowed: {what} must be a whole number >= 1"
        )
    if isinstance(value, numbers.Integral):
        value = int(value)
    if isinstance(value, float) and value.is_integer():
        value = int(value)
    if isinstance(value, str):
        try:
            value = int(value)
        except ValueError:
            pass
    if not isinstance(value, int) or value < 1:
        raise ParameterError(
            f"{name} = {value!r} is not allowed: {what} must be a whole number >= 1"
        )
    return value
