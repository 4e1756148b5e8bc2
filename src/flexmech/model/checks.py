"""Validators of single values: a float or int back, or a one-line ParameterError.

Each names the field, the value and what is allowed, so that the API, the command line
and the config give the same message for the same mistake.

One rule for numbers, at every entry point: a number is a real number (int, float, a
numpy scalar; not a bool), or text in plain ASCII decimal or scientific notation
(``NUMBER``: ``50``, ``-0.5``, ``.5``, ``6.9e10``, ``1E-3``); ``5_0``, full-width digits,
``0x10``, ``1/2``, spaces, ``inf`` and ``nan`` are refused. A whole number (a count, such
as ``n_masses``) may be written ``9``, ``9.0`` or ``9e0``: each is taken as 9; ``9.5`` is
refused.
"""

from __future__ import annotations

import math
import numbers
import re

from ..errors import ParameterError

#: The one form of a number given as text: plain ASCII decimal or scientific notation.
NUMBER = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?", re.ASCII)
#: How ``NUMBER`` is told to a user (``--help``, messages).
NUMBER_FORM = "plain decimal or scientific notation, e.g. 50, 0.25 or 6.9e10"
#: How a whole number is told to a user.
WHOLE_FORM = "9, 9.0 and 9e0 are all taken as 9"


def _not_finite(name: str, value, what: str) -> ParameterError:
    return ParameterError(
        f"{name} = {value!r} is not allowed: {what} must be a finite number ({NUMBER_FORM})"
    )


def _check_real(name: str, value, what: str) -> float:
    if isinstance(value, str):
        if not NUMBER.fullmatch(value):
            raise _not_finite(name, value, what)
        number = float(value)
    elif isinstance(value, (bool, bytes, bytearray)) or not hasattr(value, "__float__"):
        raise _not_finite(name, value, what)
    else:
        try:
            number = float(value)
        except (TypeError, ValueError, OverflowError):
            raise _not_finite(name, value, what) from None
    if not math.isfinite(number):  # nan, inf, or text such as 1e999
        raise _not_finite(name, value, what)
    return number


def real(name: str, value, what: str) -> float:
    """``value`` as a float, or a ParameterError unless it is a finite number.

    Parameters
    ----------
    name : str
        The field, as the user wrote it (e.g. ``"omega2"``), for the message.
    value : object
        The value to check: a real number (not a bool), or text of the form ``NUMBER``.
    what : str
        The field's meaning with its unit, for the message (``FIELD_DESCRIPTIONS``).

    Returns
    -------
    float
        ``value`` as a float, in the units of ``what``.

    Raises
    ------
    ParameterError
        If ``value`` is not a finite number, or is text of another form (``5_0``,
        ``0x10``, full-width digits, ``inf``).
    """
    return _check_real(name, value, what)


def positive(name: str, value, what: str) -> float:
    """``value`` as a float, or a ParameterError unless it is finite and > 0.

    Parameters
    ----------
    name : str
        The field, as the user wrote it (e.g. ``"omega2"``), for the message.
    value : object
        The value to check: a real number, or text of the form ``NUMBER`` (e.g. from the
        command line).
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
    value = real(name, value, what)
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
        The value to check: a real number, or text of the form ``NUMBER`` (e.g. from the
        command line).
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
    value = real(name, value, what)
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
        The value to check: a real number, or text of the form ``NUMBER`` (e.g. from the
        command line).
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
    value = real(name, value, what)
    if not 0.0 < value < 1.0:
        raise ParameterError(
            f"{name} = {value!r} is not allowed: {what} must lie in (0, 1) so the crank turns fully"
        )
    return value


def positive_int(name: str, value, what: str) -> int:
    """``value`` as an int, or a ParameterError unless it is a whole number >= 1.

    A whole number written as a float or in scientific notation is taken as the integer
    it is (``9.0``, ``"9.0"`` and ``"9e0"`` are 9), everywhere: the API, the command
    line and the config.

    Parameters
    ----------
    name : str
        The field, as the user wrote it (e.g. ``"omega2"``), for the message.
    value : object
        The value to check: an integer, a whole real number, or text of the form
        ``NUMBER`` (e.g. from the command line).
    what : str
        The field's meaning with its unit, for the message (``FIELD_DESCRIPTIONS``).

    Returns
    -------
    int
        ``value`` as an int [1].

    Raises
    ------
    ParameterError
        If ``value`` is a bool, not a finite whole number, or < 1.
    """

    return _whole(name, value, what, 1)


def non_negative_int(name: str, value, what: str) -> int:
    """``value`` as an int, or a ParameterError unless it is a whole number >= 0, in the
    forms ``positive_int`` takes (e.g. a link's masses, 0 for a rigid link).

    Parameters
    ----------
    name : str
        The field, for the message.
    value : object
        The value to check.
    what : str
        The field's meaning with its unit, for the message.

    Returns
    -------
    int
        ``value`` as an int [1].

    Raises
    ------
    ParameterError
        If ``value`` is a bool, not a finite whole number, or < 0.
    """
    return _whole(name, value, what, 0)


def _whole(name: str, value, what: str, low: int) -> int:
    """``value`` as an int >= ``low``, else the ParameterError of ``positive_int``."""

    def _refused(shown):
        return ParameterError(
            f"{name} = {shown!r} is not allowed: {what} must be a whole number >= {low} "
            f"({WHOLE_FORM})"
        )

    if isinstance(value, bool):
        raise _refused(value)
    if isinstance(value, numbers.Integral):
        count = int(value)
    elif isinstance(value, str) and re.fullmatch(r"[+-]?\d+", value, re.ASCII):
        count = int(value)
    else:
        try:
            number = real(name, value, what)
        except ParameterError:
            raise _refused(value) from None
        if not number.is_integer():
            raise _refused(number if isinstance(value, str) else value)
        count = int(number)
    if count < low:
        raise _refused(count)
    return count
