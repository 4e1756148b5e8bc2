"""The foreshortening model (``flexmech.verification.foreshortening``, the dense reference):
its thesis limit, its kinematics against finite differences of positions, and its distance
to the finite-element beam (``flexmech.verification.fe``)."""

import numpy as np
import pytest

from flexmech.model.mechanism import Mechanism
from flexmech.verification import fe, reference
from flexmech.verification import foreshortening as fs


@pytest.mark.parametrize("n", [1, 2, 5, 17])
def test_without_foreshortening_it_is_the_thesis_reference(n):
    # The same free body with u = delta = 0 must be the thesis model, which the dense
    # reference implements by its own route (and the fast kernel equals, test_lumped).
    rng = np.random.default_rng(n)
    mech = Mechanism(n_masses=n, omega2=80.0, length_ratio=0.4, mass_ratio=0.3)
    for theta2 in (0.3, 2.0, 4.5):
        v, vd = 3e-3 * rng.normal(size=n), 0.5 * rng.normal(size=n)
        thesis, _ = reference.accelerations(mech, theta2, v, vd)
        ours = fs.accelerations(mech, theta2, v, vd, foreshortening=False)
        assert np.abs(ours - thesis).max() <= 1e-12 * np.abs(thesis).max()


def prescribed(mech, t):
    """A smooth deflection history near the coupler's first modes: v, dv, ddv at time t."""
    n, L = mech.n_masses, mech.L3
    x = (2.0 * np.arange(1, n + 1) - 1.0) * L / (2 * n)
    shapes = np.stack([np.sin(np.pi * x / L), np.sin(2 * np.pi * x / L)])
    amp, freq, phase = np.array([4e-3, -1e-3]), np.array([600.0, 1500.0]), np.array([0.3, 1.1])
    arg = freq[:, None] * t + phase[:, None]
    v = (amp[:, None] * np.sin(arg) * shapes).sum(0)
    vd = (amp[:, None] * freq[:, None] * np.cos(arg) * shapes).sum(0)
    vdd = -(amp[:, None] * freq[:, None] ** 2 * np.sin(arg) * shapes).sum(0)
    return v, vd, vdd


def global_accelerations(mech, t, foreshortening):
    """Accelerations of the masses and of B in the fixed frame, from ``kinematics``."""
    v, vd, vdd = prescribed(mech, t)
    kin = fs.kinematics(
        mech, mech.omega2 * t, v[:, None], vd[:, None], vdd[:, None], foreshortening
    )
    ei = np.array([kin["cos3"][0], kin["sin3"][0]])
    ej = np.array([-ei[1], ei[0]])
    masses = kin["ax"][:, :1] * ei + kin["ay"][:, :1] * ej
    return masses, kin["aBx"][0] * ei + kin["aBy"][0] * ej


def test_accelerations_are_the_second_derivatives_of_the_positions():
    # Positions come from the loop closure alone (no rates); the accelerations of the
    # model (alpha3 with d2c/dt2, the Coriolis term of du/dt, the axial d2u/dt2, the
    # slider's) must be their second time derivatives along any motion. Fourth-order
    # central differences with h = 2e-6 s: truncation ~ (1500 h)^4 / 90 ~ 1e-13 and
    # rounding ~ 1e-16 * 0.35 m / h^2 ~ 1e-5 m/s^2, against accelerations of ~2000 m/s^2.
    mech = Mechanism(n_masses=9, omega2=60.0)
    h = 2e-6
    for t0 in (0.004, 0.031, 0.077):
        frames = [
            fs.positions(mech, mech.omega2 * t, prescribed(mech, t)[0])
            for t in t0 + h * np.arange(-2, 3)
        ]
        fd = [
            (-p[4] + 16 * p[3] - 30 * p[2] + 16 * p[1] - p[0]) / (12 * h * h) for p in zip(*frames)
        ]
        masses, B = global_accelerations(mech, t0, foreshortening=True)
        scale = np.abs(masses).max()
        assert np.abs(masses - fd[0]).max() <= 1e-7 * scale
        assert np.abs(B - fd[1]).max() <= 1e-7 * scale
        assert abs(B[1]) <= 1e-9 * scale  # the slider stays on its line
        # The thesis kinematics misses the foreshortening terms by far more than that.
        thesis, _ = global_accelerations(mech, t0, foreshortening=False)
        assert np.abs(thesis - fd[0]).max() >= 1e-3 * scale


@pytest.mark.slow
def test_the_foreshortening_model_is_within_0p2_percent_of_the_fe_beam():
    # Issue 11's goal, on the thesis example over its second revolution: the n -> infinity
    # limit (Richardson on n = 15, 31, ratio (n - 1/2)/(n' - 1/2), order 2 as in
    # studies/validation) against the Exudyn ANCF beam (16 elements, 8640 steps a
    # revolution: 1.5e-5 of the peak from its converged 32/34560 run, tests/test_fe.py).
    # (Measured 0.186 % of the peak, against 2.94 % for the thesis model in test_fe; the
    # kernel's limit on n = 31, 63 is 0.072 %, tests/test_workflow.py.)
    mech = Mechanism()
    theta, v_fe = fe.fe_midpoint(mech)
    (theta_c, coarse), (theta_f, fine) = (
        fs.midpoint_history(mech.replace(n_masses=n)) for n in (15, 31)
    )
    assert np.allclose(theta_c, theta) and np.allclose(theta_f, theta)
    r2 = ((31 - 0.5) / (15 - 0.5)) ** 2
    limit = fine + (fine - coarse) / (r2 - 1.0)
    last = slice(360, None)
    peak = np.abs(v_fe[last]).max()
    rms = np.sqrt(np.mean((limit[last] - v_fe[last]) ** 2)) / peak
    assert rms <= 2e-3


def test_the_fe_figure_shows_its_dataset():
    # Read back from the figure what it draws (plots.fidelity), against the dataset.
    import matplotlib

    matplotlib.use("Agg")
    import xarray as xr

    from flexmech.plots.fidelity import plot_fidelity

    rng = np.random.default_rng(0)
    theta = np.arange(0, 721, 1.0)
    keys = ("omega2", "mass_ratio", "length_ratio")
    coords = {"omega2": [50.0], "mass_ratio": [0.25, 0.5], "length_ratio": [0.5]}
    shape = (1, 2, 1)
    hist = {
        name: 1e-3 * rng.normal(size=(*shape, theta.size))
        for name in ("fe", "thesis", "foreshortening")
    }
    ds = xr.Dataset(
        {f"{k}_midpoint_deflection": ((*keys, "crank_angle"), v) for k, v in hist.items()}
        | {f"{m}_fe_rms": (keys, rng.uniform(size=shape)) for m in ("thesis", "foreshortening")},
        coords=coords | {"crank_angle": theta},
    )
    fig = plot_fidelity(ds)
    top, middle, bottom = fig.axes
    at = (0, 0, 0)  # the thesis example
    fe, peak = hist["fe"][at], np.abs(hist["fe"][at][360:]).max()
    lines = top.get_lines()
    assert np.allclose(lines[0].get_xdata(), theta)
    assert np.allclose(lines[0].get_ydata(), 1e3 * fe)
    assert top.get_ylabel() == "midpoint deflection v(L3/2) [mm]"
    for k, name in enumerate(("thesis", "foreshortening")):
        assert np.allclose(lines[k + 1].get_ydata(), 1e3 * hist[name][at])
        diff = middle.get_lines()[k].get_ydata()
        assert np.allclose(diff, 100 * (hist[name][at] - fe) / peak)
        bars = bottom.containers[k]
        assert np.allclose(
            [b.get_height() for b in bars], 100 * ds[f"{name}_fe_rms"].values.ravel()
        )
    assert middle.get_ylabel() == "model - FE [% of the FE peak]"
