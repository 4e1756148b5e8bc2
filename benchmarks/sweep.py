"""Sweep benchmarks: throughput, lockstep against one case at a time, memory, overheads.

Run with `.venv/bin/python benchmarks/sweep.py`. Every table puts its baseline beside the
measurement, from the same run on the same machine.
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numba
import yaml

from flexmech.solve import batch
from flexmech.solve.drivers import run_case
from flexmech.solve.settings import Settings
from flexmech.studies import distributed, sweep

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(Path(__file__).resolve().parent))
from run import table  # noqa: E402


def design(n_omega=40, n_lambda=25, n_mu=3, cycles=2.0, cases_per_job=4096):
    return sweep.Sweep(
        "bench",
        axes={
            "omega2": {"linspace": [30.0, 70.0, n_omega]},
            "length_ratio": {"linspace": [0.2, 0.6, n_lambda]},
            "mass_ratio": {"linspace": [0.1, 0.5, n_mu]},
            "n_masses": [9],
        },
        cycles=cycles,
        cases_per_job=cases_per_job,
    )


def timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, out


def accuracy():
    """The sweep's default step against a converged run: peak midpoint deflection."""
    sw = design(n_omega=5, n_lambda=3, n_mu=1)
    ds = sweep.run_summary(sw, 0, sw.n_cases)
    worst = 0.0
    for i in range(sw.n_cases):
        c = ds.isel(case=i)
        fine = sweep.Sweep(
            "fine",
            axes={k: [float(c[k])] for k in ("omega2", "length_ratio", "mass_ratio")}
            | {"n_masses": [9]},
            steps_per_cycle=8 * int(c["steps_per_cycle"]),
        )
        ref = float(sweep.run_summary(fine, 0, 1)["peak_midpoint_deflection"][0])
        worst = max(worst, abs(float(c["peak_midpoint_deflection"]) - ref) / ref)
    steps = ds["steps_per_cycle"].values
    return worst, int(steps.min()), int(steps.max())


def throughput():
    sw = design()
    sweep.run_summary(design(n_omega=2, n_lambda=2, n_mu=1), 0, 4)  # compile
    rows = []
    for threads in (1, 2):
        numba.set_num_threads(threads)
        t_lock, _ = timed(lambda: sweep.run_summary(sw, 0, sw.n_cases))
        block, batch.BLOCK = batch.BLOCK, 1
        t_one, _ = timed(lambda: sweep.run_summary(sw, 0, sw.n_cases))
        batch.BLOCK = block
        rows.append(
            (
                threads,
                "one case per block (the one-case kernel, prange over cases)",
                f"{sw.n_cases / t_one:,.0f}",
                "1x",
            )
        )
        rows.append(
            (
                threads,
                f"lockstep blocks of {batch.BLOCK} cases, cases innermost",
                f"{sw.n_cases / t_lock:,.0f}",
                f"{t_one / t_lock:.1f}x",
            )
        )
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    return sw.n_cases, rows


def four_bar_throughput():
    """Cases/s of a four-bar sweep (rigid rocker) beside the slider-crank's of the same shape
    (n = 9, 2 revolutions, summary only, all cores; 40 speeds x 25 lengths x 3 mass ratios,
    the lengths the crank's and the rocker's: as many crank-angle tables), in turn."""
    slider = design()
    four = sweep.Sweep(
        "bench-four-bar",
        axes={
            "omega2": {"linspace": [30.0, 70.0, 40]},
            "rocker_ratio": {"linspace": [0.8, 1.2, 25]},
            "mass_ratio": {"linspace": [0.1, 0.5, 3]},
            "n_masses": [9],
        },
        linkage="four-bar",
    )
    for sw in (slider, four):
        sweep.run_summary(sw, 0, 4)  # compile
    best = {}
    for _ in range(2):
        for sw in (slider, four):
            t, _ = timed(lambda sw=sw: sweep.run_summary(sw, 0, sw.n_cases))
            best[sw.name] = min(best.get(sw.name, t), t)
    return [(sw.name, sw.n_cases, f"{sw.n_cases / best[sw.name]:,.0f}") for sw in (slider, four)]


def one_case_python_loop(count=50):
    """Baseline without batching: flexmech.solve.drivers.run_case per case from Python."""
    sw = design()
    values = sw.case_values(0, count)
    settings = Settings(cycles=2.0, samples_per_cycle=4)
    t, _ = timed(
        lambda: [
            run_case(sw.mechanism_of({k: v[i] for k, v in values.items()}), settings)
            for i in range(count)
        ]
    )
    return count / t


def memory():
    """Peak resident memory of a chunked sweep for growing numbers of cases (fresh processes)."""
    code = (
        "import resource, sys, numpy as np; sys.path.insert(0, 'benchmarks'); from sweep import "
        "design; from flexmech.studies import sweep;"
        "n = int(sys.argv[1]); sw = design(n_omega=n, n_lambda=25, n_mu=4, cycles=2.0, "
        "cases_per_job=2000);"
        "[sweep.chunk_summary(sw, k) for k in range(sw.n_chunks)];"
        "print(sw.n_cases, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)"
    )
    rows = []
    for n in (20, 200):
        out = subprocess.run(
            [sys.executable, "-c", code, str(n)],
            cwd=REPO,
            capture_output=True,
            text=True,
            check=True,
        )
        cases, kb = out.stdout.split()
        rows.append((cases, f"{int(kb) / 1024:.0f}"))
    return rows


def overheads():
    """The same sweep as one batch in this process, through dask, and through Snakemake."""
    sw = design(n_omega=40, n_lambda=25, n_mu=3, cases_per_job=1000)
    t_batch, _ = timed(lambda: sweep.run_summary(sw, 0, sw.n_cases))
    with tempfile.TemporaryDirectory() as tmp:
        t_dask, _ = timed(
            lambda: distributed.run(sw, Path(tmp) / "s.nc", workers=2, progress=False)
        )
        config = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
        config["sweeps"] = {
            "bench": {
                "parameters": {
                    k: (v.tolist() if k != "n_masses" else [9]) for k, v in sw.axes.items()
                },
                "cases_per_job": 1000,
                "integration": {"cycles": 2.0},
            }
        }
        (Path(tmp) / "c.yaml").write_text(yaml.safe_dump(config))
        cmd = [
            str(Path(sys.executable).with_name("snakemake")),
            "results/sweeps/bench/summary.nc",
            "-s",
            str(REPO / "Snakefile"),
            "--directory",
            tmp,
            "--configfile",
            str(Path(tmp) / "c.yaml"),
            "--cores",
            "2",
        ]
        t_smk, proc = timed(lambda: subprocess.run(cmd, capture_output=True, text=True))
        if proc.returncode != 0:
            print(proc.stderr[-2000:])
    return sw.n_cases, [
        (
            "one numba batch, this process (2 threads)",
            f"{t_batch:.2f}",
            f"{sw.n_cases / t_batch:,.0f}",
        ),
        (
            "dask LocalCluster, 2 processes, chunks of 1000",
            f"{t_dask:.2f}",
            f"{sw.n_cases / t_dask:,.0f}",
        ),
        (
            "Snakemake --cores 2, chunks of 1000 (incl. start-up, cache load)",
            f"{t_smk:.2f}",
            f"{sw.n_cases / t_smk:,.0f}",
        ),
    ]


if __name__ == "__main__":
    worst, lo, hi = accuracy()
    print(
        f"\nDefault sweep step (RK4 at {sweep.STEP_FRACTION:.0%} of its limit, on the 2^(1/4) "
        f"ladder): {lo}-{hi} steps per "
        f"revolution; peak midpoint deflection within {worst:.1e} of a run at 8x the steps."
    )
    n_cases, rows = throughput()
    table(
        f"Throughput, n = 9, 2 revolutions, summary only, {n_cases} cases (cases/s)",
        ["cores", "kernel layout", "cases/s", "gain"],
        rows,
    )
    table(
        "Throughput of the four-bar (rigid rocker, L4/L3 swept) beside the slider-crank "
        "(L2/L3 swept), n = 9, 2 revolutions, summary only, all cores (cases/s)",
        ["sweep", "cases", "cases/s"],
        four_bar_throughput(),
    )
    print(
        "\nBaseline without batching: run_case from Python, one case at a time: "
        f"{one_case_python_loop():,.0f} cases/s (1 core)"
    )
    table(
        "Peak resident memory of a chunked sweep (fresh process, chunks of 2000 cases)",
        ["cases", "max RSS [MiB]"],
        memory(),
    )
    n_cases, rows = overheads()
    table(
        f"Cost of the orchestration: the same {n_cases}-case sweep three ways",
        ["how", "wall [s]", "cases/s"],
        rows,
    )
