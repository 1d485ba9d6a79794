# linkforge: two commands for a newcomer: `make demo` and `make test`.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
export MUJOCO_GL ?= osmesa
export PYOPENGL_PLATFORM ?= osmesa

.PHONY: help install system-deps demo test bench lint clean

help:  ## list the targets
	@grep -E '^[a-z-]+:.*##' $(MAKEFILE_LIST) | awk -F':.*## ' '{printf "  make %-12s %s\n", $$1, $$2}'

$(BIN)/python:
	$(PY) -m venv $(VENV)
	$(BIN)/pip install -q --upgrade pip

# torch first, pinned to the CPU build on this machine's disk, so rsl-rl-lib does not pull a CUDA build.
$(STAMP): pyproject.toml | $(BIN)/python
	$(BIN)/pip install -q "torch==2.13.0" || $(BIN)/pip install -q "torch>=2.2,<=2.14.1" --index-url https://download.pytorch.org/whl/cpu
	$(BIN)/pip install -q -e ".[train,warp,dev]"
	touch $(STAMP)

install: $(STAMP) system-deps  ## make .venv and install linkforge with the train, warp and dev extras

# check_urdf (liburdfdom-tools), OSMesa for offscreen MuJoCo rendering, ffmpeg for videos.
system-deps:  ## Debian packages the tests use (check_urdf, OSMesa, ffmpeg); skipped when present
	@missing=""; \
	command -v check_urdf >/dev/null || missing="$$missing liburdfdom-tools"; \
	ldconfig -p 2>/dev/null | grep -q libOSMesa || missing="$$missing libosmesa6"; \
	command -v ffmpeg >/dev/null || missing="$$missing ffmpeg"; \
	if [ -n "$$missing" ]; then \
	  echo "installing Debian packages:$$missing"; \
	  SUDO=$$( [ "$$(id -u)" = 0 ] || echo sudo ); \
	  $$SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq $$missing >/dev/null; \
	fi

demo: install  ## build the paper's Bennett robot (alpha 30 deg) into build/
	$(BIN)/linkforge build --type bennett --alpha 30 --out build --force

test: install  ## run the whole test suite
	$(BIN)/python -m pytest -q

bench: install  ## run every benchmark in benchmarks/
	@for f in benchmarks/*.py; do echo "== $$f"; $(BIN)/python $$f || exit 1; done

lint: install  ## ruff
	$(BIN)/ruff check linkforge tests benchmarks docs

clean:  ## remove build outputs (keeps .venv)
	rm -rf build .pytest_cache
