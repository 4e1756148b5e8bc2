"""Engine benchmarks: cost per step per mass, speed-up over scipy, implicit vs explicit.

Run with `make bench` (or `.venv/bin/python benchmarks/run.py`). Every table prints the
baseline beside the measurement, from the same run on the same machine.
"""

from __future__ import annotations

import math
import sys
import time
from functools import partial
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

sys.path.insert(0, str(Path(__file__).resolve().parent))

from flexmech import Mechanism, Settings  # noqa: E402
from flexmech.core import eom  # noqa: E402
from flexmech.core.layout import (  # noqa: E402
    MODEL_FORESHORTENING,
    MODEL_NONLINEAR,
    N_SUMMARY,
    SLIDER_CRANK,
)
from flexmech.core.rk4 import rk4  # noqa: E402
from flexmech.model import FourBar  # noqa: E402
from flexmech.solve.drivers import case_constants, midpoint, response, rigid_tables, run_case  # noqa: E402
from flexmech.solve.linkages import linkage_of  # noqa: E402
from flexmech.solve.settings import resolve_steps, rk4_step_limit  # noqa: E402
from flexmech.studies.sweep import Sweep, run_summary  # noqa: E402
from numpy_baseline import make_rhs  # noqa: E402
from plain_kernel import check as check_plain  # noqa: E402
from plain_kernel import plain_rk4  # noqa: E402
from plain_kernel import setup as plain_setup  # noqa: E402


def best_of(fn, repeat=5):
    """Smallest wall time of ``repeat`` calls [s] (after one warm-up call)."""
    fn()
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def in_turn(runs, repeat=9):
    """Best wall time of each call [s], the calls timed in turn after one warm-up each, so
    that a shared machine's drift (its speed moves by tens of per cent within minutes)
    falls on all of them alike."""
    for run in runs:
        run()
    best = [float("inf")] * len(runs)
    for _ in range(repeat):
        for k, run in enumerate(runs):
            t0 = time.perf_counter()
            run()
            best[k] = min(best[k], time.perf_counter() - t0)
    return best


def table(title, header, rows):
    print(f"\n{title}")
    widths = [max(len(str(h)), *(len(str(r[i])) for r in rows)) for i, h in enumerate(header)]
    print("  ".join(str(h).rjust(w) for h, w in zip(header, widths)))
    for r in rows:
        print("  ".join(str(c).rjust(w) for c, w in zip(r, widths)))


def per_mass_cost():
    rows = []
    for n in (5, 9, 15, 31, 63, 127):
        mech = Mechanism(n_masses=n)
        p = case_constants(mech)
        period = math.ceil(mech.cycle_time / (0.8 * rk4_step_limit(mech)))
        steps = 20000
        zero = np.zeros((n, 1))
        none = np.empty((0, n, 1))
        status, stop = np.empty(1, np.int64), np.empty(1, np.int64)
        summary = np.empty((1, N_SUMMARY))
        tables = rigid_tables(mech, period)
        tab = np.zeros(1, np.int64)
        t_rk4 = best_of(
            lambda: rk4(
                SLIDER_CRANK,
                p,
                tables,
                tab,
                MODEL_NONLINEAR,
                zero,
                zero,
                period,
                steps,
                1,
                none,
                none,
                status,
                stop,
                summary,
            )
        )
        v = 1e-3 * np.sin(np.linspace(0.3, 3.0, n))[:, None]
        table = np.empty((1, 1, eom.table_width(SLIDER_CRANK)))
        eom.rigid_table(SLIDER_CRANK, 0.7, 0.0, np.array([0.5, 0.0]), table[0])
        vdd = np.empty((n, 1))
        work, acc, forces = eom.scratch(SLIDER_CRANK, n, 1)
        reps = 20000

        def many_rhs():
            for _ in range(reps):
                eom.response(
                    SLIDER_CRANK, table, tab, 0, v, v, p, MODEL_NONLINEAR, vdd, work, acc, forces
                )

        t_rhs = best_of(many_rhs, 3) / reps
        rows.append(
            (
                n,
                f"{t_rk4 / steps * 1e9:.0f}",
                f"{t_rk4 / steps / n * 1e9:.1f}",
                f"{t_rhs * 1e9:.0f}",
            )
        )
    return rows


def elastic_four_bar(n_masses: int) -> FourBar:
    """The default four-bar with its rocker elastic too, n masses in each link."""
    return FourBar(n_masses=n_masses, rocker_n_masses=n_masses)


def paired_cost(baseline, other, ns=(9, 31, 127), repeat=7, per_mass=False):
    """RK4 ns per step (summary only) of two kernels on the same coupler, one case and per
    case in a lockstep block of 64, the two measured in turn in the same run.

    ``baseline`` and ``other`` are (mechanism factory of n, model code); both run the
    smaller of their steps (80 % of the RK4 limit: with the same links, the same highest
    frequency). ``per_mass``: ns per step per elastic coordinate (every link's masses).
    """
    rows = []
    for n in ns:
        kinds = [(kind(n_masses=n), model) for kind, model in (baseline, other)]
        period = max(math.ceil(mech.cycle_time / (0.8 * rk4_step_limit(mech))) for mech, _ in kinds)
        row = [n]
        for B, steps in ((1, 20000), (64, 1000)):
            status, stop = np.empty(B, np.int64), np.empty(B, np.int64)
            summary = np.empty((B, N_SUMMARY))
            tab = np.zeros(B, np.int64)
            runs = []
            for mech, model in kinds:
                m = mech.n_coordinates
                zero = np.zeros((m, B))
                none = np.empty((0, m, B))
                p = np.repeat(case_constants(mech), B, axis=0)
                tables = rigid_tables(mech, period)
                code = linkage_of(mech).code
                args = (zero, zero, period, steps, 1, none, none, status, stop, summary)
                runs.append(partial(rk4, code, p, tables, tab, model, *args))
            best = [math.inf, math.inf]
            for run in runs:
                run()
            for _ in range(repeat):  # in turn, so that both see the same machine load
                for k, run in enumerate(runs):
                    t0 = time.perf_counter()
                    run()
                    best[k] = min(best[k], time.perf_counter() - t0)
            base, cost = (
                b / (steps * B) * 1e9 / (mech.n_coordinates if per_mass else 1)
                for b, (mech, _) in zip(best, kinds, strict=True)
            )
            digits = 1 if per_mass else 0
            row += [f"{base:.{digits}f}", f"{cost:.{digits}f}", f"{cost / base:.2f}"]
        rows.append(tuple(row))
    return rows


def one_case(ns=(5, 9, 31, 127), steps=20000, repeat=7):
    """RK4 ns per step of one case storing its history (thesis model, undamped): the
    package's ``rk4`` with a block of one against the plain one-case kernel of
    ``plain_kernel`` (the same equations on 1-D arrays, the same crank-angle table rows),
    measured in turn in the same run; the kernel is first checked against ``rk4``."""
    check_plain()
    rows = []
    for n in ns:
        mech, p, tables, period, _, stride = plain_setup(n)
        samples = steps // stride + 1
        zero = np.zeros(n)
        V, VD = np.zeros((samples, n)), np.zeros((samples, n))
        Vb, VDb = np.zeros((samples, n, 1)), np.zeros((samples, n, 1))
        status, stop = np.empty(1, np.int64), np.empty(1, np.int64)
        summary = np.zeros((1, N_SUMMARY))
        tab = np.zeros(1, np.int64)
        runs = [
            partial(plain_rk4, tables[0], p[0], zero, zero, period, steps, stride, V, VD),
            partial(
                rk4,
                SLIDER_CRANK,
                p,
                tables,
                tab,
                MODEL_NONLINEAR,
                zero[:, None],
                zero[:, None],
                period,
                steps,
                stride,
                Vb,
                VDb,
                status,
                stop,
                summary,
            ),
        ]
        best = [math.inf, math.inf]
        for run in runs:
            run()
        for _ in range(repeat):  # in turn, so that both see the same machine load
            for k, run in enumerate(runs):
                t0 = time.perf_counter()
                run()
                best[k] = min(best[k], time.perf_counter() - t0)
        plain, block = (b / steps * 1e9 for b in best)
        rows.append((n, f"{plain:.0f}", f"{block:.0f}", f"{block / plain:.2f}"))
    return rows


def midpoint_error(mid, ref):
    return float(np.max(np.abs(mid - ref)) / np.max(np.abs(ref)))


def scipy_comparison(n=9, target=1e-6):
    mech = Mechanism(n_masses=n)
    T = mech.cycle_time
    # Converged reference: RK4 at 1/16 of the default step (error ~1e-12 relative).
    base = resolve_steps(mech, Settings())
    ref = midpoint(run_case(mech, Settings(steps_per_cycle=16 * base)).V)
    # flexmech: the fewest RK4 steps per revolution (multiples of 360) meeting the target.
    spc = base
    while midpoint_error(midpoint(run_case(mech, Settings(steps_per_cycle=spc)).V), ref) > target:
        spc += 360
    err_fm = midpoint_error(midpoint(run_case(mech, Settings(steps_per_cycle=spc)).V), ref)
    # The plain one-case kernel (plain_kernel.py, the goal's baseline) at the same steps,
    # with the crank-angle table that it reads built in the run, as run_case builds it.
    p, stride, y0 = case_constants(mech), spc // 360, np.zeros(2 * n)
    V, VD = np.zeros((2 * 360 + 1, n)), np.zeros((2 * 360 + 1, n))

    def plain_run():
        plain_rk4(rigid_tables(mech, spc)[0], p[0], y0[:n], y0[:n], spc, 2 * spc, stride, V, VD)

    plain_run()
    err_plain = midpoint_error(midpoint(V), ref)
    # scipy: DOP853 with the numpy right-hand side; loosest rtol meeting the target.
    rhs = make_rhs(mech)
    check = rhs(0.3, np.r_[1e-3 * np.ones(n), np.zeros(n)])
    kern, _ = response(mech, mech.omega2 * 0.3, 1e-3 * np.ones(n), np.zeros(n))
    assert np.allclose(check[n:], kern, rtol=1e-9), "baseline rhs disagrees with the kernel"
    t_eval = np.linspace(0, 2 * T, 721)

    def scipy_run(rtol):
        return solve_ivp(
            rhs, (0, 2 * T), y0, method="DOP853", t_eval=t_eval, rtol=rtol, atol=rtol * 1e-3
        )

    for rtol in (1e-6, 3e-7, 1e-7, 3e-8, 1e-8, 3e-9, 1e-9, 1e-10):
        sol = scipy_run(rtol)
        err_sp = midpoint_error(midpoint(sol.y[:n].T), ref)
        if err_sp <= target:
            break
    # The same case inside a sweep: 64 cases (slightly different mass ratios) in one
    # lockstep block, one thread, summary only, at the same steps per revolution.
    import numba

    batch = Sweep(
        "b", axes={"mass_ratio": np.linspace(0.2, 0.3, 64), "n_masses": [n]}, steps_per_cycle=spc
    )
    threads = numba.get_num_threads()
    numba.set_num_threads(1)
    t_sp, t_fm, t_plain, t_batch = in_turn(
        [
            lambda: scipy_run(rtol),
            lambda: run_case(mech, Settings(steps_per_cycle=spc)),
            plain_run,
            lambda: run_summary(batch, 0, 64),
        ],
        repeat=3,
    )
    t_batch /= 64
    numba.set_num_threads(threads)
    table(
        f"Time per case, n = {n}, 2 revolutions, midpoint deflection within {target:g} relative "
        "(same run, same machine, the four timed in turn, best of 3)",
        ["method", "setting", "error", "rhs calls", "time [ms]", "speed-up"],
        [
            (
                "scipy DOP853 + numpy rhs",
                f"rtol={rtol:g}",
                f"{err_sp:.1e}",
                sol.nfev,
                f"{t_sp * 1e3:.1f}",
                "1x",
            ),
            (
                "flexmech RK4 (numba), one case",
                f"{spc} steps/rev",
                f"{err_fm:.1e}",
                2 * spc * 4,
                f"{t_fm * 1e3:.2f}",
                f"{t_sp / t_fm:.0f}x",
            ),
            (
                "plain one-case RK4 kernel (the goal's baseline)",
                f"{spc} steps/rev",
                f"{err_plain:.1e}",
                2 * spc * 4,
                f"{t_plain * 1e3:.2f}",
                f"{t_sp / t_plain:.0f}x",
            ),
            (
                "flexmech RK4, per case in a block of 64",
                f"{spc} steps/rev",
                f"{err_fm:.1e}",
                2 * spc * 4,
                f"{t_batch * 1e3:.2f}",
                f"{t_sp / t_batch:.0f}x",
            ),
        ],
    )


def implicit_vs_explicit(target=1e-4):
    rows = []
    for n in (31, 63, 127):
        mech = Mechanism(n_masses=n)
        limit_steps = 360 * math.ceil(mech.cycle_time / rk4_step_limit(mech) / 360)
        ref = midpoint(run_case(mech, Settings(steps_per_cycle=2 * limit_steps)).V)
        err_rk = midpoint_error(
            midpoint(run_case(mech, Settings(steps_per_cycle=limit_steps)).V), ref
        )
        t_rk = best_of(lambda: run_case(mech, Settings(steps_per_cycle=limit_steps)), 3)
        spc = 720
        ga = Settings(integrator="generalized-alpha", steps_per_cycle=spc)
        while midpoint_error(midpoint(run_case(mech, ga).V), ref) > target:
            spc *= 2
            ga = Settings(integrator="generalized-alpha", steps_per_cycle=spc)
        err_ga = midpoint_error(midpoint(run_case(mech, ga).V), ref)
        t_ga = best_of(lambda: run_case(mech, ga), 3)
        rows.append(
            (n, f"RK4 at its limit, {limit_steps}/rev", f"{err_rk:.1e}", f"{t_rk * 1e3:.1f}", "1x")
        )
        rows.append(
            (
                n,
                f"generalized-alpha, {spc}/rev",
                f"{err_ga:.1e}",
                f"{t_ga * 1e3:.1f}",
                f"{t_rk / t_ga:.1f}x",
            )
        )
    table(
        f"Implicit against explicit: time to a midpoint deflection within {target:g} relative, "
        "2 revolutions",
        ["n", "method", "error", "time [ms]", "speed-up"],
        rows,
    )


TABLES = {}


def bench(name):
    """Register a table of ``make bench`` under ``name`` (``run.py NAME ...`` runs some)."""

    def register(fn):
        TABLES[name] = fn
        return fn

    return register


@bench("per_mass")
def _per_mass():
    table(
        "RK4 cost per step, one case, summary only (4 right-hand sides, O(n) each, crank-angle "
        "terms "
        "tabulated, summary measures at every step); one right-hand side called from Python "
        "(~100 ns of call overhead)",
        ["n", "ns/step", "ns/step/mass", "ns/rhs (Python call)"],
        per_mass_cost(),
    )


@bench("one_case")
def _one_case():
    table(
        "One case: block of one against a plain one-case kernel (RK4 ns/step storing the "
        "history every stride steps, thesis model; the plain kernel of plain_kernel.py, the "
        "same equations and crank-angle rows on 1-D arrays, checked against rk4 to 1e-12; "
        "same run, in turn, best of 7)",
        ["n", "plain kernel ns/step", "rk4 block of one ns/step", "ratio"],
        one_case(),
    )


@bench("foreshortening")
def _foreshortening():
    for kind, what in (
        (Mechanism, "the slider-crank"),
        (FourBar, "the four-bar with a rigid rocker (its chord on the four-bar's loop)"),
        (
            lambda n_masses: FourBar(n_masses=n_masses, rocker_n_masses=n_masses),
            "the four-bar with both links elastic, n masses each (both chords shorten)",
        ),
    ):
        table(
            f"RK4 cost per step, summary only, {what}: thesis model (nonlinear) against the "
            "foreshortening model (same run, measured in turn): one case, and per case in a "
            "lockstep block of 64",
            [
                "n",
                "thesis ns/step",
                "foreshortening ns/step",
                "ratio",
                "block: thesis ns/step/case",
                "foreshortening",
                "ratio",
            ],
            paired_cost((kind, MODEL_NONLINEAR), (kind, MODEL_FORESHORTENING)),
        )


@bench("four_bar")
def _four_bar():
    table(
        "RK4 cost per step, summary only, thesis model: the slider-crank against the four-bar "
        "with a rigid rocker (the same coupler kernel on its own crank-angle table; same run, "
        "in turn): one case, and per case in a lockstep block of 64",
        [
            "n",
            "slider-crank ns/step",
            "four-bar ns/step",
            "ratio",
            "block: slider-crank ns/step/case",
            "four-bar",
            "ratio",
        ],
        paired_cost((Mechanism, MODEL_NONLINEAR), (FourBar, MODEL_NONLINEAR), ns=(5, 9, 31, 127)),
    )


@bench("elastic_four_bar")
def _elastic_four_bar():
    table(
        "RK4 cost per step per mass, summary only, thesis model: the slider-crank (n masses) "
        "against the four-bar with an elastic coupler and an elastic rocker (n masses each, "
        "the rocker of the coupler's section; same run, in turn, the rocker's step for both): "
        "one case, and per case in a lockstep block of 64",
        [
            "n per link",
            "slider-crank ns/step/mass",
            "elastic four-bar ns/step/mass",
            "ratio",
            "block: slider-crank ns/step/mass/case",
            "elastic four-bar",
            "ratio",
        ],
        paired_cost(
            (Mechanism, MODEL_NONLINEAR),
            (elastic_four_bar, MODEL_NONLINEAR),
            ns=(5, 9, 31, 127),
            per_mass=True,
        ),
    )


@bench("scipy")
def _scipy():
    scipy_comparison()


@bench("implicit")
def _implicit():
    implicit_vs_explicit()


if __name__ == "__main__":
    for name in sys.argv[1:] or TABLES:
        TABLES[name]()
