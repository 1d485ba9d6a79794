# linkforge: two commands for a newcomer: `make demo` and `make test`.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
LOCK := requirements.lock
EXTRAS := train warp drake view sweep deploy dev
# The lock pins torch's CPU build (requirements-overrides.txt); where it is not on disk, pip takes it from PyTorch's index.
TORCH_WHEELS := /opt/wheels
TORCH_INDEX := $(if $(wildcard $(TORCH_WHEELS)/torch-*+cpu-*.whl),--find-links $(TORCH_WHEELS),--extra-index-url https://download.pytorch.org/whl/cpu)
SHELL := /bin/bash
comma := ,
space := $(subst ,, )
export MUJOCO_GL ?= osmesa
export PYOPENGL_PLATFORM ?= osmesa

.PHONY: help install system-deps demo test test-latest lock bench lint clean

help:  ## list the targets
	@grep -E '^[a-z-]+:.*##' $(MAKEFILE_LIST) | awk -F':.*## ' '{printf "  make %-12s %s\n", $$1, $$2}'

$(BIN)/python:
	@$(PY) -c 'import sys; sys.exit(0 if sys.version_info[:2] == (3, 11) else 1)' || \
	  { echo "make: the lock ($(LOCK)) is for CPython 3.11 on x86_64 Linux; run with PY=python3.11"; exit 2; }
	$(PY) -m venv $(VENV)

# Exactly the lock, hash-checked, nothing resolved here; then linkforge itself, editable, without touching the lock's
# packages (no build isolation: setuptools comes from the lock too). torch is the CPU build: this machine keeps it in
# /opt/wheels; elsewhere pip finds it on PyTorch's CPU index.
$(STAMP): $(LOCK) pyproject.toml | $(BIN)/python
	$(BIN)/pip install -q --require-hashes --no-deps $(TORCH_INDEX) -r $(LOCK)
	$(BIN)/pip install -q --no-deps --no-build-isolation -e .
	$(BIN)/pip check
	touch $(STAMP)

install: $(STAMP) system-deps  ## make .venv and install linkforge with the train, warp, drake, view, sweep, deploy and dev extras (the lock)

# check_urdf (liburdfdom-tools), OSMesa for offscreen MuJoCo rendering, ffmpeg for videos, chromium for the viewer's
# browser tests (driven by playwright; playwright's own browser download is never used).
system-deps:  ## Debian packages the tests use (check_urdf, OSMesa, ffmpeg, chromium); skipped when present
	@missing=""; \
	command -v check_urdf >/dev/null || missing="$$missing liburdfdom-tools"; \
	ldconfig -p 2>/dev/null | grep -q libOSMesa || missing="$$missing libosmesa6"; \
	command -v ffmpeg >/dev/null || missing="$$missing ffmpeg"; \
	command -v chromium >/dev/null || missing="$$missing chromium"; \
	if [ -n "$$missing" ]; then \
	  echo "installing Debian packages:$$missing"; \
	  SUDO=$$( [ "$$(id -u)" = 0 ] || echo sudo ); \
	  $$SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq $$missing >/dev/null; \
	fi

demo: install  ## build the paper's Bennett robot (alpha 30 deg) into build/
	$(BIN)/linkforge build --type bennett --alpha 30 --out build --force

test: install  ## run the whole test suite
	$(BIN)/python -m pytest -q -n auto

# Regenerate the lock from pyproject's ranges, hashes included. uv keeps every pin of the committed lock that the ranges
# still allow (a new dependency adds its own pins and moves nothing else); `make lock UPGRADE=1` takes the newest
# versions the ranges allow instead. Then `make install` and `make test`, and commit the lock with the change.
UPGRADE ?=
lock: | $(BIN)/python  ## re-resolve requirements.lock from pyproject.toml (UPGRADE=1: newest versions in range)
	test -x $(BIN)/uv || $(BIN)/pip install -q "uv>=0.9,<1"
	$(BIN)/uv pip compile pyproject.toml $(addprefix --extra ,$(EXTRAS)) $(if $(UPGRADE),--upgrade) --generate-hashes \
	  --python-version 3.11 --python-platform x86_64-manylinux_2_36 --override requirements-overrides.txt \
	  $(TORCH_INDEX) --custom-compile-command "make lock" --output-file $(LOCK)

# The newest versions pyproject's ranges allow, resolved by pip as `pip install linkforge[...]` would, in a venv of its
# own (.venv-latest), then the whole suite: tells early when a new release breaks us. torch is held at the lock's CPU
# build (the newest torch in range is a multi-GB CUDA build); `make test-latest LATEST_TORCH=` lifts that too.
LATEST_TORCH ?= torch==2.13.0+cpu
test-latest: system-deps  ## the whole suite against the newest dependency versions pyproject allows
	rm -rf .venv-latest
	$(PY) -m venv .venv-latest
	echo "$(LATEST_TORCH)" > .venv-latest/constraints.txt
	.venv-latest/bin/pip install -q --upgrade --upgrade-strategy eager $(TORCH_INDEX) -c .venv-latest/constraints.txt \
	  -e ".[$(subst $(space),$(comma),$(EXTRAS))]"
	.venv-latest/bin/pip freeze --all --exclude-editable | grep -v '^pip==' > .venv-latest/versions.txt
	@echo "versions that differ from $(LOCK) (< lock, > latest):"
	@norm='{ n = tolower($$1); gsub(/[_.]/, "-", n); print n "==" $$2 }'; \
	diff <(grep -E '^[A-Za-z0-9_.-]+==' $(LOCK) | sed 's/ .*//' | awk -F'==' "$$norm" | sort) \
	     <(awk -F'==' "$$norm" .venv-latest/versions.txt | sort) | grep -E '^[<>]' || echo "  none"
	.venv-latest/bin/python -m pytest -q

bench: install  ## run every benchmark in benchmarks/
	@for f in benchmarks/*.py; do echo "== $$f"; $(BIN)/python $$f || exit 1; done

lint: install  ## ruff
	$(BIN)/ruff check linkforge tests benchmarks experiments docs

clean:  ## remove build outputs (keeps .venv)
	rm -rf build .pytest_cache .venv-latest
