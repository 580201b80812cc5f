# mazebot — the two commands of the README:
#   make run    set up and run `mazebot run` on a random contest maze
#   make test   set up (Python packages; Debian's Chromium and ROS 1) and run lint + all tests
# Everything the tests need is installed here; .ci/run calls `make test`.

PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: setup system-deps run test lint format clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install -q --upgrade pip
	$(BIN)/pip install -q -e '.[dev]'
	NUMBA_NUM_THREADS=1 $(BIN)/python -m mazebot.cli.kernels
	touch $(STAMP)

setup: $(STAMP)

# Debian packages for the real-component tests: headless Chromium (dashboard, via Playwright)
# and ROS 1 (roscore, rospy and the message packages the nodes speak). One list: add packages here.
DEBS := chromium fonts-dejavu-core ros-core python3-rospy python3-sensor-msgs python3-nav-msgs python3-geometry-msgs python3-tf2-ros python3-tf2-msgs python3-visualization-msgs python3-std-srvs rviz xvfb

# Installed on EVERY `make test`, not only when something is missing: apt-get install is
# idempotent, so the real install branch runs each time (as root directly, through sudo
# otherwise). apt-get's output goes to APT_LOG; tests/system/test_system_deps.py checks that it
# names every package of DEBS, so a CI that passes only on a hand-prepared machine fails.
# `apt-get update` may fail while another apt holds the lists lock: the install then uses the
# current lists (and waits up to 10 min for the dpkg lock).
APT_LOG ?= .system-deps.log
APT_OPTS := -q -o DPkg::Lock::Timeout=600

system-deps:
	@if [ "$$(id -u)" = 0 ]; then SUDO=; \
	elif command -v sudo >/dev/null 2>&1; then SUDO=sudo; \
	else echo "make: system-deps: installing Debian packages needs root; run as root or install sudo (packages: $(DEBS))" >&2; exit 2; fi; \
	if ! command -v apt-get >/dev/null 2>&1; then \
	  echo "make: system-deps: apt-get not found; the tests need Debian 12 or these packages: $(DEBS)" >&2; exit 2; fi; \
	rm -f $(APT_LOG); \
	echo "apt-get install (every run, idempotent):" $(DEBS); \
	$$SUDO env DEBIAN_FRONTEND=noninteractive apt-get $(APT_OPTS) update >$(APT_LOG).tmp 2>&1 \
	  || echo "make: system-deps: apt-get update failed (see $(APT_LOG).tmp); using the current package lists" >&2; \
	if ! $$SUDO env DEBIAN_FRONTEND=noninteractive apt-get $(APT_OPTS) install -y $(DEBS) >>$(APT_LOG).tmp 2>&1; then \
	  cat $(APT_LOG).tmp >&2; echo "make: system-deps: apt-get install failed (log above)" >&2; exit 1; fi; \
	mv $(APT_LOG).tmp $(APT_LOG); \
	grep -E "^[0-9]+ upgraded" $(APT_LOG) || true

run: setup
	$(BIN)/mazebot run $(ARGS)

lint: setup
	$(BIN)/ruff check src tests benchmarks
	$(BIN)/ruff format --check src tests benchmarks
	$(BIN)/lint-imports

test: setup system-deps lint
	MAZEBOT_APT_LOG=$(abspath $(APT_LOG)) $(BIN)/python -m pytest -q -p no:cacheprovider

format: setup
	$(BIN)/ruff format src tests benchmarks
	$(BIN)/ruff check --fix src tests benchmarks

clean:
	rm -rf $(VENV) runs .pytest_cache .ruff_cache $(APT_LOG) $(APT_LOG).tmp
