"""Build the generated figures of the documentation site into ``build/docs-assets/``.

Two kinds, each rebuilt only when it is missing or older than what makes it:

- the workflow figures (``figures/*.png``): the Snakemake workflow on the reduced test
  configuration, ``.test/config/config.yaml``, run in ``build/docs-workflow/``; remade when
  any source of the package or the workflow, or the test configuration, is newer;
- the examples (``examples/<name>/``): every ``examples/*.py`` in its quick mode
  (``FLEXMECH_EXAMPLES_QUICK=1``), writing into its own folder (``FLEXMECH_EXAMPLES_OUT``)
  with its standard output in ``stdout.txt`` and a ``.stamp`` when it succeeded; remade when
  the script or a source of the package is newer. The folders of deleted examples go.

Run by ``make docs`` before ``mkdocs build --strict`` (``docs/gen/hooks.py`` puts the
figures on the site). ``--force`` rebuilds everything. Exit status 1 if a run failed.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import time
from collections.abc import Iterable
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
ASSETS = ROOT / "build" / "docs-assets"
WORKDIR = ROOT / "build" / "docs-workflow"
EXAMPLES = ROOT / "examples"
TEST_CONFIG = ROOT / ".test" / "config" / "config.yaml"

#: The workflow figures shown on the site, as results/figures/NAME.png.
FIGURES = (
    "validation",
    "stability_speed",
    "stability_axial_load",
    "steady_state",
    "fig3_02",
    "design_map_design",
)


def package_sources() -> list[Path]:
    """The files of the package whose change can change a figure."""
    src = ROOT / "src" / "flexmech"
    return sorted(p for pattern in ("*.py", "*.yaml") for p in src.rglob(pattern))


def workflow_sources() -> list[Path]:
    """What the workflow figures are made of: the package, the workflow, its test config."""
    workflow = [
        p
        for pattern in ("*.py", "*.smk", "*.yaml", "*.rst")
        for p in (ROOT / "workflow").rglob(pattern)
        if "__pycache__" not in p.parts
    ]
    return package_sources() + sorted(workflow) + [ROOT / "Snakefile", TEST_CONFIG]


def newest(paths: Iterable[Path]) -> float:
    """The latest modification time of the paths that exist (0 if none)."""
    return max((p.stat().st_mtime for p in paths if p.exists()), default=0.0)


def fresh(targets: Iterable[Path], sources: Iterable[Path]) -> bool:
    """Whether every target exists and is newer than every source."""
    targets = list(targets)
    if not all(t.is_file() for t in targets):
        return False
    return min(t.stat().st_mtime for t in targets) > newest(sources)


def workflow_figures(force: bool = False) -> None:
    """Run the workflow on the reduced test configuration and copy its figures."""
    figures = ASSETS / "figures"
    targets = [figures / f"{name}.png" for name in FIGURES]
    if not force and fresh(targets, workflow_sources()):
        print("docs assets: workflow figures up to date")
        return
    print("docs assets: running the workflow on .test/config/config.yaml ...", flush=True)
    start = time.perf_counter()
    shutil.rmtree(WORKDIR / "results", ignore_errors=True)  # rerun all: the package changed
    WORKDIR.mkdir(parents=True, exist_ok=True)
    snakemake = Path(sys.executable).with_name("snakemake")
    cmd = [
        str(snakemake),
        "-s",
        str(ROOT / "Snakefile"),
        "--cores",
        "2",
        "--configfile",
        str(TEST_CONFIG),
        "--directory",
        str(WORKDIR),
        "-q",
    ]
    proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    if proc.returncode != 0:
        sys.exit(
            f"docs assets: the workflow failed ({proc.returncode}):\n"
            f"{proc.stdout[-3000:]}{proc.stderr[-3000:]}"
        )
    figures.mkdir(parents=True, exist_ok=True)
    for name, target in zip(FIGURES, targets):
        shutil.copyfile(WORKDIR / "results" / "figures" / f"{name}.png", target)  # mtime: now
    print(f"docs assets: workflow figures made in {time.perf_counter() - start:.0f} s")


def examples(force: bool = False) -> None:
    """Run every example in its quick mode into its own folder (what it prints too)."""
    root = ASSETS / "examples"
    scripts = sorted(EXAMPLES.glob("*.py")) if EXAMPLES.is_dir() else []
    for stale in root.glob("*") if root.is_dir() else []:
        if stale.is_dir() and not (EXAMPLES / f"{stale.name}.py").is_file():
            shutil.rmtree(stale)
    sources = package_sources()
    for script in scripts:
        out = root / script.stem
        stamp = out / ".stamp"
        if not force and fresh([stamp], [script, *sources]):
            print(f"docs assets: examples/{script.name} up to date")
            continue
        print(f"docs assets: running examples/{script.name} ...", flush=True)
        start = time.perf_counter()
        shutil.rmtree(out, ignore_errors=True)
        out.mkdir(parents=True)
        env = dict(
            os.environ,
            FLEXMECH_EXAMPLES_QUICK="1",
            FLEXMECH_EXAMPLES_OUT=str(out),
            MPLBACKEND="Agg",
        )
        proc = subprocess.run(
            [sys.executable, str(script)], cwd=ROOT, env=env, capture_output=True, text=True
        )
        if proc.returncode != 0:
            sys.exit(
                f"docs assets: examples/{script.name} failed ({proc.returncode}):\n"
                f"{proc.stdout[-3000:]}{proc.stderr[-3000:]}"
            )
        (out / "stdout.txt").write_text(proc.stdout)
        stamp.touch()
        print(f"docs assets: examples/{script.name} ran in {time.perf_counter() - start:.1f} s")


def main(argv: list[str] | None = None) -> None:
    """Build what is missing or stale (everything with ``--force``)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--force", action="store_true", help="rebuild everything")
    args = parser.parse_args(argv)
    examples(args.force)
    workflow_figures(args.force)


if __name__ == "__main__":
    main()
