"""Two versions of the kernels in one process: RK4 ns/step of each, in turn.

Run with `.venv/bin/python benchmarks/versions.py OLD NEW [MODEL]` (two git revisions of
this repository, a model code of ``flexmech.core.layout``, default 1, the thesis model).
On a shared 2-core machine the same kernel's time moves by up to 30 % from one process to
the next, so a change is judged here: ``src/flexmech/core`` of each revision is copied
(``git archive``) into a temporary folder as a package of its own, both are imported into
this process and timed in turn, best of 9, beside the plain one-case kernel of
``plain_kernel.py``. Five tables: the slider-crank's one case storing its history (as
``run.py``'s "One case") and per case in a summary-only block of 64; the four-bar's one
case with both links elastic, and per case in blocks of 64 with a rigid rocker and with
both links elastic.
"""

from __future__ import annotations

import importlib
import io
import math
import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(Path(__file__).resolve().parent))

from flexmech.core.layout import N_SUMMARY, SLIDER_CRANK  # noqa: E402
from flexmech.model import FourBar, Mechanism  # noqa: E402
from flexmech.solve.drivers import case_constants, rigid_tables  # noqa: E402
from flexmech.solve.linkages import linkage_of  # noqa: E402
from flexmech.solve.settings import rk4_step_limit  # noqa: E402
from plain_kernel import plain_rk4, setup  # noqa: E402
from run import in_turn, table  # noqa: E402


def checkout(rev: str, into: Path, name: str) -> None:
    """Copy core/ of revision ``rev`` into ``into`` as the package ``name``."""
    data = subprocess.run(
        ["git", "archive", rev, "src/flexmech/core"], cwd=REPO, capture_output=True, check=True
    ).stdout
    with tarfile.open(fileobj=io.BytesIO(data)) as tar:
        tar.extractall(into / "tmp", filter="data")
    (into / "tmp" / "src" / "flexmech" / "core").rename(into / name)


def one_case(kernels, model, steps=20000):
    rows = []
    for n in (5, 9, 31, 127):
        mech, p, tables, period, _, stride = setup(n)
        samples = steps // stride + 1
        zero = np.zeros(n)
        V, VD = np.zeros((samples, n)), np.zeros((samples, n))
        Vb, VDb = np.zeros((samples, n, 1)), np.zeros((samples, n, 1))
        status, stop = np.empty(1, np.int64), np.empty(1, np.int64)
        summary, tab = np.zeros((1, N_SUMMARY)), np.zeros(1, np.int64)
        args = (zero[:, None], zero[:, None], period, steps, stride, Vb, VDb, status, stop)
        runs = [lambda: plain_rk4(tables[0], p[0], zero, zero, period, steps, stride, V, VD)]
        runs += [
            lambda k=k: k.rk4(SLIDER_CRANK, p, tables, tab, model, *args, summary) for k in kernels
        ]
        best = [b / steps * 1e9 for b in in_turn(runs)]
        rows.append((n, *(f"{b:.0f}" for b in best), *(f"{b / best[0]:.2f}" for b in best[1:])))
    return rows


def summary_cost(kernels, model, make, B=1, steps=20000, ns=(5, 9, 31, 127)):
    """Summary only, the linkage ``make(n_masses=n)`` in blocks of B cases: each revision's
    ``rk4`` in turn, ns per step per case."""
    rows = []
    for n in ns:
        mech = make(n_masses=n)
        period = math.ceil(mech.cycle_time / (0.8 * rk4_step_limit(mech)))
        m = mech.n_coordinates
        p, tables = np.repeat(case_constants(mech), B, axis=0), rigid_tables(mech, period)
        zero, none = np.zeros((m, B)), np.empty((0, m, B))
        status, stop = np.empty(B, np.int64), np.empty(B, np.int64)
        summary, tab = np.zeros((B, N_SUMMARY)), np.zeros(B, np.int64)
        args = (zero, zero, period, steps, 1, none, none, status, stop, summary)
        code = linkage_of(mech).code
        runs = [lambda k=k: k.rk4(code, p, tables, tab, model, *args) for k in kernels]
        best = [b / (steps * B) * 1e9 for b in in_turn(runs)]
        rows.append((n, *(f"{b:.0f}" for b in best), f"{best[1] / best[0]:.2f}"))
    return rows


def _both_elastic(n_masses):
    return FourBar(n_masses=n_masses, rocker_n_masses=n_masses)


def main(old: str, new: str, model: int = 1) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        names = ("core_old", "core_new")
        for rev, name in zip((old, new), names, strict=True):
            checkout(rev, folder, name)
        sys.path.insert(0, str(folder))
        kernels = [importlib.import_module(f"{name}.rk4") for name in names]
        table(
            f"One case, RK4 ns/step storing its history (slider-crank, model {model}): "
            f"the plain kernel, {old}, {new} (one process, in turn, best of 9)",
            ["n", "plain", old, new, f"{old}/plain", f"{new}/plain"],
            one_case(kernels, model),
        )
        table(
            f"Per case in a summary-only block of 64, RK4 ns/step: {old}, {new}",
            ["n", old, new, f"{new}/{old}"],
            summary_cost(kernels, model, Mechanism, B=64, steps=1000, ns=(9, 31, 127)),
        )
        table(
            f"One case, summary only, RK4 ns/step of the four-bar with both links elastic (n "
            f"masses each, model {model}): {old}, {new}",
            ["n per link", old, new, f"{new}/{old}"],
            summary_cost(kernels, model, _both_elastic),
        )
        for make, what in ((FourBar, "a rigid rocker"), (_both_elastic, "both links elastic")):
            table(
                f"Per case in a summary-only block of 64, RK4 ns/step of the four-bar with "
                f"{what} (model {model}): {old}, {new}",
                ["n per link", old, new, f"{new}/{old}"],
                summary_cost(kernels, model, make, B=64, steps=1000, ns=(9, 31, 127)),
            )


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2], *(int(a) for a in sys.argv[3:4]))
