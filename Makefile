# `make demo` and `make test` each do all the set-up from a fresh clone.
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
OUT ?= out

.PHONY: demo test lint bench docs clean

$(STAMP): pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[dev]'
	# system packages the tests use: Chromium for the browser tests (never a downloaded
	# browser build), ffmpeg for MP4 animations; installed when missing and root
	missing=""; command -v chromium >/dev/null 2>&1 || missing="$$missing chromium"; \
	command -v ffmpeg >/dev/null 2>&1 || missing="$$missing ffmpeg"; \
	if [ -n "$$missing" ] && [ "$$(id -u)" = 0 ]; then \
		apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing; fi
	touch $(STAMP)

demo: $(STAMP)
	$(PY) -m frontview demo --out $(OUT)

lint: $(STAMP)
	$(PY) -m ruff check src tests benchmarks examples
	$(PY) -m mypy

test: lint
	# one worker per core (pytest-xdist; a worker takes the next test when it is free), then
	# the tests that go by the wall clock (team threads and processes, browser playback, the
	# live stream) on an unloaded machine
	MPLBACKEND=Agg $(PY) -m pytest -n auto --dist worksteal -m 'not serial'
	MPLBACKEND=Agg $(PY) -m pytest -m serial

bench: $(STAMP)
	$(PY) -m frontview bench

# the documentation site, warnings as errors (the gallery's scripts run as it builds)
docs: $(STAMP)
	MPLBACKEND=Agg $(PY) -m sphinx -W --keep-going -b html docs docs/_build/html

clean:
	rm -rf $(VENV) $(OUT) .pytest_cache .mypy_cache .ruff_cache .hypothesis docs/_build docs/auto_gallery
