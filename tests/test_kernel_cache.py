"""The kernels' numba cache follows their sources (numba alone does not see callee edits)."""

import shutil
from pathlib import Path

from flexmech.core import cache


def test_an_edit_of_any_kernel_source_moves_the_cache_folder(tmp_path, monkeypatch):
    for path in cache.kernel_sources():
        target = tmp_path / path.relative_to(cache.HERE)
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(path, target)
    monkeypatch.setattr(cache, "HERE", tmp_path)
    before = cache.digest()
    coupler = tmp_path / "slider_crank" / "coupler.py"
    coupler.write_text(coupler.read_text() + "\n# edited\n")
    assert cache.digest() != before


def test_the_cache_folder_is_under_numba_cache_dir_when_set(tmp_path, monkeypatch):
    import numba

    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))
    before = numba.config.CACHE_DIR
    with cache.kernel_cache_dir():
        assert numba.config.CACHE_DIR == str(tmp_path / f"flexmech-kernels-{cache.digest()}")
    assert numba.config.CACHE_DIR == before


RUN = (
    "import flexmech; ds = flexmech.simulate(n_masses=3, cycles=0.25); "
    "print(repr(float(abs(ds['midpoint_deflection']).max())))"
)


def _peak(tree, cache_dir):
    import os
    import subprocess
    import sys

    env = {**os.environ, "PYTHONPATH": str(tree), "NUMBA_CACHE_DIR": str(cache_dir)}
    proc = subprocess.run(
        [sys.executable, "-c", RUN], env=env, cwd=tree, capture_output=True, text=True, timeout=600
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    return float(proc.stdout.strip()), proc.stderr


def test_an_unusable_cache_folder_compiles_in_process_never_loads_stale_kernels(tmp_path):
    # Issue 12, finding 2: with the cache folder unusable, numba fell back to __pycache__
    # folders the source digest does not reach, and after an edit of the equation of
    # motion ran the old rk4. Here: run, edit the slider force of the equation of motion
    # (x2), run again with the folder still unusable: the result must be the edited
    # physics, as a clean run of the edited sources gives it, and not the first result.
    import flexmech

    tree = tmp_path / "tree"
    shutil.copytree(
        Path(flexmech.__file__).parent,
        tree / "flexmech",
        ignore=shutil.ignore_patterns("__pycache__"),
    )
    unusable = tmp_path / "a-file"
    unusable.write_text("")  # NUMBA_CACHE_DIR under a regular file cannot be created
    before, note = _peak(tree, unusable / "numba")
    assert note.count("compiling the kernels in this process") == 1
    coupler = tree / "flexmech" / "core" / "slider_crank" / "coupler.py"
    text = coupler.read_text()
    old = "FX = lam * c2 + w33 * c3 + al3 * s3"
    assert old in text
    coupler.write_text(text.replace(old, f"FX = 2.0 * ({old[5:]})"))
    after, _ = _peak(tree, unusable / "numba")
    assert abs(after - before) > 1e-3 * before
