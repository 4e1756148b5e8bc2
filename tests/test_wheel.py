"""The wheel and the sdist: built from a clean copy of the repository, the wheel installed
into a fresh virtual environment outside it, and the installed ``flexmech`` command run.

The build runs in a copy of the files a clone would hold (tracked files and untracked ones
git does not ignore), never in the repository: setuptools would otherwise pick up a stale
``build/lib`` or ``*.egg-info`` there, and leave both behind. ``python -m build`` makes the
sdist, then the wheel from the unpacked sdist, so a file missing from the sdist fails here.

The fresh environment gets the dependencies without a download: a ``.pth`` file holds the
path of this environment's site-packages as a plain line, which puts it on ``sys.path``
without processing the ``.pth`` files inside it, so the editable install of flexmech here
does not leak into the fresh one (checked: ``flexmech.__file__`` lies in the fresh venv).
The installed command compiles its own kernels into a fresh NUMBA_CACHE_DIR.
"""

from __future__ import annotations

import os
import runpy
import shutil
import subprocess
import sys
import sysconfig
import tarfile
import zipfile
from pathlib import Path

import pytest
import xarray as xr
import yaml

REPO = Path(__file__).resolve().parents[1]
_VERSION = runpy.run_path(str(REPO / "src" / "flexmech" / "_version.py"))
VERSION, VERSION_DATE = _VERSION["__version__"], _VERSION["__version_date__"]
# What must never be packaged: bytecode and numba's kernel caches (index, compiled code).
CACHE_SUFFIXES = (".pyc", ".pyo", ".nbi", ".nbc")


def is_cache(path: str) -> bool:
    return "__pycache__" in path.split("/") or path.endswith(CACHE_SUFFIXES)


def clone_files() -> list[str]:
    """The files a clone of the working tree holds, relative to REPO (posix)."""
    try:
        listed = subprocess.run(
            ["git", "-C", REPO, "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
            capture_output=True,
            check=True,
        ).stdout.decode()
        names = sorted({n for n in listed.split("\0") if n})
    except (OSError, subprocess.CalledProcessError):  # no git: the tree less what it ignores
        skip = {".git", ".venv", "build", "dist", "results", ".snakemake", ".pytest_cache"}
        names = sorted(
            p.relative_to(REPO).as_posix()
            for p in REPO.rglob("*")
            if not p.is_dir()
            and not skip.intersection(p.relative_to(REPO).parts)
            and not any(part.endswith(".egg-info") for part in p.parts)
            and not is_cache(p.relative_to(REPO).as_posix())
        )
    return [n for n in names if os.path.lexists(REPO / n)]  # less tracked files deleted here


def run(args, cwd, env=None, timeout=300):
    proc = subprocess.run(
        [str(a) for a in args], cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout
    )
    assert proc.returncode == 0, (
        f"{' '.join(map(str, args))} exited {proc.returncode}\n"
        f"stdout:\n{proc.stdout}\nstderr:\n{proc.stderr}"
    )
    return proc


def outside_repo(path: Path) -> Path:
    path = path.resolve()
    assert not path.is_relative_to(REPO), f"{path} lies inside the repository"
    return path


@pytest.fixture(scope="module")
def dists(tmp_path_factory):
    """(sdist, wheel, the clone's files) built by ``python -m build`` from a clean copy."""
    copy = outside_repo(tmp_path_factory.mktemp("clone"))
    files = clone_files()
    for name in files:
        (copy / name).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(REPO / name, copy / name, follow_symlinks=False)
    out = outside_repo(tmp_path_factory.mktemp("dist"))
    # --no-isolation: the build requirements come from this environment (and are checked
    # against [build-system] requires), nothing is downloaded.
    run([sys.executable, "-m", "build", "--no-isolation", "--outdir", out, copy], cwd=copy)
    (sdist,) = out.glob("flexmech-*.tar.gz")
    (wheel,) = out.glob("flexmech-*.whl")
    return sdist, wheel, files


def test_sdist_holds_what_builds_the_wheel_and_no_caches(dists):
    sdist, _, _ = dists
    assert sdist.name == f"flexmech-{VERSION}.tar.gz"
    top = f"flexmech-{VERSION}/"
    with tarfile.open(sdist) as tar:
        names = [m.name for m in tar.getmembers()]
    assert all(n.startswith(top) or n + "/" == top for n in names)
    inside = {n.removeprefix(top) for n in names}
    for needed in ("pyproject.toml", "README.md", "src/flexmech/config.schema.yaml"):
        assert needed in inside
    assert "src/flexmech/_version.py" in inside
    assert not [n for n in inside if is_cache(n)]


def test_wheel_holds_every_module_and_data_file_and_no_caches(dists):
    _, wheel, files = dists
    assert wheel.name == f"flexmech-{VERSION}-py3-none-any.whl"
    with zipfile.ZipFile(wheel) as zf:
        names = zf.namelist()
        meta = zf.read(f"flexmech-{VERSION}.dist-info/METADATA").decode()
        entry_points = zf.read(f"flexmech-{VERSION}.dist-info/entry_points.txt").decode()
    assert not [n for n in names if is_cache(n)]
    # Every file of the package in a clone (modules of every subpackage, the config schema
    # and any other data file), and nothing else but the dist-info.
    package = {
        n.removeprefix("src/") for n in files if n.startswith("src/flexmech/") and not is_cache(n)
    }
    assert "flexmech/config.schema.yaml" in package
    assert "flexmech/core/slider_crank/coupler.py" in package
    assert set(names) - {n for n in names if n.startswith(f"flexmech-{VERSION}.dist-info/")} == (
        package
    )
    assert f"\nVersion: {VERSION}\n" in meta
    assert "flexmech = flexmech.cli:main" in entry_points


def small_config(path: Path) -> Path:
    """The reduced test config with its sweep ``design`` shrunk to two short cases."""
    config = yaml.safe_load((REPO / ".test" / "config" / "config.yaml").read_text())
    config["sweeps"] = {
        "design": {
            "parameters": {
                "omega2": [40.0, 60.0],
                "length_ratio": [0.4],
                "mass_ratio": [0.25],
                "n_masses": [5],
            },
            "integration": {"cycles": 0.5},
            "cases_per_job": 5,
            "histories": {"omega2": [40.0], "length_ratio": [0.4], "mass_ratio": [0.25]},
            "map": True,
        }
    }
    path.write_text(yaml.safe_dump(config, sort_keys=False))
    return path


@pytest.mark.slow  # about a minute: the fresh install compiles its kernels
def test_installed_wheel_runs_simulate_sweep_and_info(dists, tmp_path):
    _, wheel, _ = dists
    venv = outside_repo(tmp_path / "venv")
    run([sys.executable, "-m", "venv", "--without-pip", venv], cwd=tmp_path)
    python = venv / "bin" / "python"
    # Our pip, run by the fresh interpreter (--python), installs into the fresh venv (and
    # saves the seconds of ensurepip). Before the .pth is written: pip sees no flexmech there.
    pip = [sys.executable, "-m", "pip", "--python", python, "install", "--no-deps", "--no-index"]
    run([*pip, "--no-cache-dir", wheel], cwd=tmp_path)
    purelib = "import sysconfig; print(sysconfig.get_path('purelib'))"
    site = Path(run([python, "-c", purelib], tmp_path).stdout.strip())
    assert site.is_relative_to(venv)
    ours = dict.fromkeys([sysconfig.get_path("purelib"), sysconfig.get_path("platlib")])
    (site / "_flexmech_test_dependencies.pth").write_text("".join(f"{p}\n" for p in ours))

    work = outside_repo(tmp_path / "work")
    work.mkdir()
    env = {k: v for k, v in os.environ.items() if not k.startswith("PYTHON")}
    env.pop("VIRTUAL_ENV", None)
    env.update(
        NUMBA_CACHE_DIR=str(tmp_path / "numba-cache"),
        PYTHONNOUSERSITE="1",
        MPLBACKEND="Agg",
        PATH=f"{venv / 'bin'}{os.pathsep}{env.get('PATH', '')}",
    )

    # The package and its schema come from the fresh venv, the dependencies from ours (the
    # one path of the .pth: not the repository's src/ that our editable install adds).
    where = run(
        [
            python,
            "-c",
            "import sys, numpy, flexmech, flexmech.studies.config as c; "
            "print(flexmech.__file__); print(c.SCHEMA); print(numpy.__file__); "
            "print('\\n'.join(sys.path))",
        ],
        cwd=work,
        env=env,
    ).stdout.splitlines()
    package, schema, numpy_file, *path = map(Path, filter(None, where))
    assert package.resolve().is_relative_to(venv.resolve())
    assert schema.resolve().is_relative_to(venv.resolve()) and schema.is_file()
    assert not numpy_file.resolve().is_relative_to(venv.resolve())
    extra = {p.resolve() for p in path} - {Path(p).resolve() for p in ours}
    assert not [p for p in extra if p.is_relative_to(REPO)]

    flexmech = venv / "bin" / "flexmech"
    assert run([flexmech, "--version"], work, env).stdout.strip() == f"flexmech {VERSION}"
    run([flexmech, "simulate", "--n-masses", "5", "--cycles", "0.5", "-o", "case.nc"], work, env)
    sweep = ["--n-masses", "5", "--cycles", "0.5", "--workers", "1", "-o", "sweep.nc"]
    run([flexmech, "sweep", "--omega2", "40,60", "--length-ratio", "0.4", *sweep], work, env)
    config = small_config(work / "config.yaml")
    design = ["--config", config, "--name", "design", "--workers", "1", "-o", "design.nc"]
    run([flexmech, "sweep", *design], work, env)
    info = run([flexmech, "info", "case.nc"], work, env).stdout
    assert f"made by flexmech {VERSION} " in info
    # Outside a git checkout: no commit, and date_created is the date of the version.
    assert f"made by flexmech {VERSION} (unknown)" in info
    assert f"date_created: {VERSION_DATE} " in info

    for name in ("case.nc", "sweep.nc", "design.nc"):
        assert (work / name).is_file(), name
        with xr.open_dataset(work / name) as ds:
            assert ds.attrs["flexmech_version"] == VERSION, name
    # The fresh install compiled its own kernels, into the cache it was given.
    assert any((tmp_path / "numba-cache").rglob("*.nbi"))
