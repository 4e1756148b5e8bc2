"""The figures of Chapter 3 as the cases they draw: what the grid of a config must hold.

A table shared by the config check (``config.validate_config``: every listed figure's
cases must be in the grid, so a config without them fails before any case runs) and the
figures themselves (``flexmech.plots.chapter3``, which draws them).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ..errors import ParameterError


@dataclass(frozen=True)
class FigureSpec:
    """One thesis figure: its caption, the case values held fixed, and the one varied.

    Parameters
    ----------
    number : str
        The figure's number in the thesis, e.g. ``"3.4"``.
    caption : str
        Its caption, as printed.
    fixed : dict
        Case coordinates held fixed, by name (``omega2`` [rad/s], ``mass_ratio`` [1],
        ``length_ratio`` [1]).
    vary : str or None
        The case coordinate that varies from curve to curve; None for one curve.
    """

    number: str
    caption: str
    fixed: dict = field(default_factory=dict)
    vary: str | None = None


def _chapter3() -> dict[str, FigureSpec]:
    figs = {
        "fig3_01": FigureSpec("3.1", "Mechanism with significant properties"),
        "fig3_02": FigureSpec(
            "3.2",
            "Elastic deflections of the midpoint of coupler",
            dict(omega2=50.0, mass_ratio=0.25, length_ratio=0.5),
        ),
        "fig3_03": FigureSpec(
            "3.3",
            "Elastic deflections for various mass properties",
            dict(omega2=50.0, length_ratio=0.5),
            "mass_ratio",
        ),
    }
    for k, mu in enumerate((0.10, 0.25, 0.50)):
        figs[f"fig3_{4 + k:02d}"] = FigureSpec(
            f"3.{4 + k}",
            f"Effect of the operation speed on elastic behavior for mass ratio {mu:.2f}",
            dict(mass_ratio=mu, length_ratio=0.5),
            "omega2",
        )
    for k, (mu, w) in enumerate((mu, w) for mu in (0.10, 0.25, 0.50) for w in (40.0, 50.0, 60.0)):
        figs[f"fig3_{7 + k:02d}"] = FigureSpec(
            f"3.{7 + k}",
            f"Effect of crank length for ω2 = {w:g} rad/s and mass ratio {mu:.2f}",
            dict(omega2=w, mass_ratio=mu),
            "length_ratio",
        )
    return figs


#: Every figure of Chapter 3, by file stem (drawn by ``flexmech.plots.chapter3``).
CHAPTER3 = _chapter3()


def check_figures(config: dict) -> None:
    """Check that the grid holds every case the config's figures draw.

    Each figure of ``config["figures"]`` draws the cases of ``CHAPTER3[figure].fixed``
    (every value of its varied parameter) at ``figure_n_masses``.

    Parameters
    ----------
    config : dict
        A workflow config, its defaults filled in (``figures``, ``grid``,
        ``figure_n_masses``).

    Raises
    ------
    ParameterError
        If ``figure_n_masses`` is not in ``grid.n_masses``, or a fixed value of a figure
        is not in the grid (the message names the figure, the key and the value).
    """
    grid = config["grid"]
    figure_n = config["figure_n_masses"]
    if figure_n not in grid["n_masses"]:
        raise ParameterError(
            f"config key figure_n_masses: {figure_n} is not in grid.n_masses {grid['n_masses']}"
        )
    for figure in config["figures"]:
        spec = CHAPTER3[figure]
        for key, value in spec.fixed.items():
            if value not in grid[key]:  # the figures select cases by exact value
                raise ParameterError(
                    f"config key grid.{key}: {grid[key]} lacks {value:g}, which Figure "
                    f"{spec.number} ({figure}) draws: add it to grid.{key}, or leave "
                    f"{figure} out of figures"
                )
