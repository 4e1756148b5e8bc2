# flexmech: `make figures` regenerates Chapter 3; `make test` runs the test suite.
# Both create .venv from requirements.lock first (Python 3.11 and pip are all they need).

PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
CORES  ?= all

.PHONY: venv test figures report lint docs browser bench lock clean

$(STAMP): requirements.lock pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -r requirements.lock
	$(BIN)/python -m pip install --quiet --no-deps --no-build-isolation -e .
	touch $(STAMP)

venv: $(STAMP)

test: lint docs browser
	$(BIN)/python -m pytest

figures: venv
	$(BIN)/snakemake --cores $(CORES)

report: figures
	$(BIN)/snakemake --cores $(CORES) --report results/report.html

# ruff (lint and format), the layer contracts of pyproject.toml, and Snakemake's linter
# on the reduced test configuration.
lint: venv
	$(BIN)/ruff check src tests benchmarks examples workflow/scripts
	$(BIN)/ruff format --check src tests benchmarks examples workflow/scripts
	$(BIN)/lint-imports
	$(BIN)/snakemake --lint --configfile .test/config/config.yaml

# The documentation site, build/site/ (open build/site/index.html): the figures of the
# workflow (reduced test configuration) and of the examples are made in build/docs-assets/,
# each only when missing or older than its sources; then mkdocs build --strict, into a new
# folder that replaces build/site/ only when the build passed (tests/test_docs.py reads it).
docs: venv
	$(BIN)/python docs/gen/build_assets.py
	rm -rf build/site.new
	NO_MKDOCS_2_WARNING=1 $(BIN)/mkdocs build --strict --site-dir build/site.new
	rm -rf build/site && mv build/site.new build/site

# Headless Chromium and its driver for tests/test_site_browser.py, from Debian's packages
# (as root), installed only when /usr/bin/chromium or /usr/bin/chromedriver is missing.
browser:
	@[ -x /usr/bin/chromium ] && [ -x /usr/bin/chromedriver ] || { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends chromium chromium-driver >/dev/null; }

bench: venv
	$(BIN)/python benchmarks/run.py

lock: venv
	$(BIN)/python -m pip freeze --all --exclude-editable | grep -v "^pip==" | grep -v '^flexmech' > requirements.lock.new
	sed -i '1i # Pinned environment of flexmech (Python 3.11, Linux x86_64): make venv installs exactly this.\n# Regenerate with: make lock' requirements.lock.new
	mv requirements.lock.new requirements.lock

clean:
	rm -rf results/cases results/datasets results/figures results/report.html .snakemake
