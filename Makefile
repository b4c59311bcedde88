# Two commands do everything on a fresh machine with Python >= 3.11 and Rust:
#   make demo   install into .venv and run the paper's scenario on bundled data
#   make test   cargo test, clippy (warnings are errors), pytest
PYTHON ?= python3
VENV ?= .venv
PY := $(VENV)/bin/python
OUT ?= out/demo

.PHONY: demo test install rust-test lint pytest docs browser bench fuzz stress clean

$(PY):
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip "maturin>=1.16,<2"

# maturin develop is incremental: it rebuilds the extension only when the Rust sources change,
# and installs the package's dependencies and the named extras.
install: $(PY)
	VIRTUAL_ENV=$(abspath $(VENV)) MULTIGOAL_PYTHON=$(abspath $(PY)) $(VENV)/bin/maturin develop --release -q \
		--extras test --pip-path tools/quiet-pip

demo: install
	$(VENV)/bin/multigoal demo --out $(OUT) --animate

# The criterion benches run once each in test mode: their checks of known optima must hold.
rust-test:
	cargo test -q -p multigoal-core
	cargo bench -q -p multigoal-core -- --test

# ruff and mypy come with the `test` extra (make install).
lint: install
	cargo clippy -q --workspace --all-targets -- -D warnings
	cargo fmt --all --check
	RUSTDOCFLAGS="-D warnings" cargo doc -q -p multigoal-core --no-deps
	$(VENV)/bin/ruff check .
	$(VENV)/bin/mypy python/multigoal
	@if cargo tree -p multigoal-core -e normal | grep -qE 'pyo3|numpy'; then \
		echo "multigoal-core must not depend on pyo3 or numpy"; exit 1; fi

# CI (CI set, as .ci/run does) installs the browser of the viewer's tests first; elsewhere those
# tests skip, saying how to install it, when it is missing.
pytest: install $(if $(CI),browser)
	$(PY) -m pytest -q

# Headless Chromium from Debian's packages for tests/test_view_browser.py (MULTIGOAL_CHROMIUM names
# another binary): installed with apt-get when it is missing and this runs as root.
CHROMIUM ?= $(or $(MULTIGOAL_CHROMIUM),/usr/bin/chromium)
browser:
	@if [ -x "$(CHROMIUM)" ]; then echo "browser: $(CHROMIUM)"; \
	elif [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null; then \
		apt-get update -q && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends chromium \
		&& [ -x "$(CHROMIUM)" ] || { echo "browser: no $(CHROMIUM) after installing chromium"; exit 1; }; \
	else echo "browser: $(CHROMIUM) is missing; install it with: sudo apt-get install chromium"; exit 1; fi

test: rust-test lint pytest docs

# The documentation site into out/site (docs/, mkdocs.yml); strict: a broken link, a missing
# reference or any warning fails. Its pictures are drawn by the build (docs/hooks/generate.py).
docs: install
	$(PY) -m mkdocs build --strict -q

# Every suite of `multigoal bench` into benchmarks/results/, and benchmarks/RESULTS.md from them.
bench: install
	$(PY) -m pip install -q -r benchmarks/requirements.txt
	cargo build -q --release --manifest-path benchmarks/astar-peer/Cargo.toml
	$(PY) benchmarks/run_all.py --suites

# Coverage-guided fuzzing of every file parser (atheris), FUZZ_SECONDS per target.
FUZZ_SECONDS ?= 60
fuzz: install
	$(PY) -m pip install -q -r fuzz/requirements.txt
	$(PY) fuzz/run.py --seconds $(FUZZ_SECONDS)

# Random planning at volume, every plan checked by the project's checker and an exact oracle.
STRESS_INSTANCES ?= 100000
stress: install
	$(PY) tests/stress/run.py --instances $(STRESS_INSTANCES)

clean:
	rm -rf $(VENV) target out
