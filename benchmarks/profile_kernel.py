"""Where a kernel's time goes: a sampling profile of its machine code, loop by loop.

Run with `.venv/bin/python benchmarks/profile_kernel.py [LINKAGE] [MODEL] [B] [n]`
(defaults: slider-crank, foreshortening, a block of 64, n = 9; LINKAGE is `slider-crank`
or `four-bar`, MODEL a model code of ``flexmech.core.layout``). Needs Linux `perf` and
binutils' `objdump` on the PATH.

The kernel's ``response`` is called in a loop for a few seconds under `perf record`; the
samples' addresses are set against `objdump -D` of the compiled function's machine code
(copied from the address that numba's ``library.get_pointer_to_function`` gives), and
each innermost loop (a backward jump closes it) is printed with its share of the
function's samples, its instruction count, its divisions and square roots, the
instructions on 256-bit registers (a loop that has none runs scalar) and its stores. So
``docs/model.md`` (Section 10, cost) found the loops over the cases that stayed scalar.
"""

from __future__ import annotations

import collections
import ctypes
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from numba import njit

from flexmech.core import eom
from flexmech.core.layout import FOUR_BAR, MODEL_FORESHORTENING, SLIDER_CRANK
from flexmech.core.slider_crank import coupler, foreshortening
from flexmech.model import FourBar, Mechanism
from flexmech.solve.drivers import case_constants, rigid_tables

LINKAGES = {"slider-crank": (Mechanism, SLIDER_CRANK), "four-bar": (FourBar, FOUR_BAR)}
#: Bytes of machine code read from the function's address (its end is its first `ret`).
CODE_BYTES = 200_000
INSTRUCTION = re.compile(r"\s+([0-9a-f]+):\t(?:[0-9a-f ]+)\t(.*)")
STORE = re.compile(r"v?mov\w*\s+(%\w+|\$0x0),.*\(")
JUMP = re.compile(r"j\w+\s+0x([0-9a-f]+)")


@njit(error_model="numpy")
def _foreshortening_calls(reps, code, tables, tab, v, vd, p, vdd, work, acc, forces):
    for _ in range(reps):
        foreshortening.response(code, tables, tab, 3, v, vd, p, vdd, work, acc, forces)


@njit(error_model="numpy")
def _thesis_calls(reps, tables, tab, v, vd, p, model, vdd, work, acc, forces):
    for _ in range(reps):
        coupler.coupler_response(tables, tab, 3, v, vd, p, model, vdd, work, acc, forces)


def state(n, B):
    """A bent, moving coupler: a half sine of 1 mm and its rate, the same in every case."""
    x = np.linspace(0.3, 3.0, n)[:, None]
    return np.repeat(1e-3 * np.sin(x), B, axis=1), np.repeat(0.1 * np.cos(x), B, axis=1)


def run(linkage, model, B, n, seconds):
    """Call the kernel in a loop for ``seconds``; returns ns per case an evaluation and the
    compiled function's address."""
    make, code = LINKAGES[linkage]
    mech = make(n_masses=n)
    p = np.repeat(case_constants(mech), B, axis=0)
    v, vd = state(n, B)
    tables, tab = rigid_tables(mech, 360), np.zeros(B, np.int64)
    vdd = np.empty((n, B))
    work, acc, forces = eom.scratch(code, n, B)
    if model == MODEL_FORESHORTENING:
        response = foreshortening.response

        def calls(reps):
            _foreshortening_calls(reps, code, tables, tab, v, vd, p, vdd, work, acc, forces)
    else:
        response = coupler.coupler_response

        def calls(reps):
            _thesis_calls(reps, tables, tab, v, vd, p, model, vdd, work, acc, forces)

    reps = max(1, 200_000 // B)
    calls(1)
    t0, k = time.perf_counter(), 0
    while time.perf_counter() - t0 < seconds:
        calls(reps)
        k += 1
    ns = 1e9 * (time.perf_counter() - t0) / (k * reps * B)
    cres = next(iter(response.overloads.values()))
    return ns, cres.library.get_pointer_to_function(cres.fndesc.llvm_func_name)


def loops(instructions, samples):
    """(share, first, last, body) of each innermost loop with 0.5 % of the samples."""
    spans = []
    for address, text in instructions:
        jump = JUMP.match(text)
        # Backward and short: a loop's closing jump (not a jump back from an error path).
        if jump and 0 <= address - int(jump.group(1), 16) < 4096:
            spans.append((int(jump.group(1), 16), address))
    inner = {s for s in spans if not any(o != s and s[0] <= o[0] and o[1] <= s[1] for o in spans)}
    total = sum(samples.values())
    rows = []
    for lo, hi in sorted(inner):
        share = sum(v for a, v in samples.items() if lo <= a <= hi) / total
        if share >= 0.005:
            rows.append((share, lo, hi, [t for a, t in instructions if lo <= a <= hi]))
    return rows


def main(linkage="slider-crank", model=MODEL_FORESHORTENING, B=64, n=9):
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        data = folder / "perf.data"
        out = subprocess.run(
            ["perf", "record", "-q", "-o", str(data), sys.executable, __file__, "--record"]
            + [linkage, str(model), str(B), str(n), str(folder / "code.bin")],
            capture_output=True, text=True, check=True,
        ).stdout.split()  # fmt: skip
        ns, base = float(out[-2]), int(out[-1])
        ips = subprocess.run(
            ["perf", "script", "-i", str(data), "-F", "ip"], capture_output=True, text=True
        ).stdout.split()
        asm = subprocess.run(
            ["objdump", "-D", "-b", "binary", "-m", "i386:x86-64", str(folder / "code.bin")],
            capture_output=True, text=True, check=True,
        ).stdout  # fmt: skip
    instructions = []
    for line in asm.splitlines():
        m = INSTRUCTION.match(line)
        if m:
            instructions.append((int(m.group(1), 16), m.group(2)))
            if m.group(2).strip() == "ret":
                break
    end = instructions[-1][0]
    samples = collections.Counter(
        int(ip, 16) - base for ip in ips if 0 <= int(ip, 16) - base <= end
    )
    print(f"{linkage}, model {model}, B = {B}, n = {n}: {ns:.1f} ns a case an evaluation")
    print(" share   offsets        instr  div  sqrt  ymm  stores")
    covered = 0.0
    for share, lo, hi, body in loops(instructions, samples):
        covered += share
        counts = (
            len(body),
            sum("div" in t for t in body),
            sum("sqrt" in t for t in body),
            sum("ymm" in t or "zmm" in t for t in body),
            sum(bool(STORE.match(t)) for t in body),
        )
        print(f"{100 * share:5.1f} %  {lo:5x}-{hi:5x}  " + "  ".join(f"{c:4d}" for c in counts))
    print(f"{100 * covered:5.1f} % of the function's samples in these loops")


def record(linkage, model, B, n, code_file):
    """The profiled process: the calls, then the function's machine code into
    ``code_file``, and its ns a case an evaluation and address on standard output."""
    ns, address = run(linkage, int(model), int(B), int(n), 4.0)
    Path(code_file).write_bytes(ctypes.string_at(address, CODE_BYTES))
    print(ns, address)


if __name__ == "__main__":
    args = sys.argv[1:]
    if args[:1] == ["--record"]:
        record(*args[1:])
    else:
        main(*(args[:1] or ["slider-crank"]), *(int(a) for a in args[1:4]))
