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
	touch $(STAMP)

setup: $(STAMP)

# Debian packages for the real-component tests: headless Chromium (dashboard, via Playwright)
# and ROS 1 (roscore, rospy and the message packages the nodes speak).
DEBS := chromium fonts-dejavu-core ros-core python3-rospy python3-sensor-msgs python3-nav-msgs python3-geometry-msgs

system-deps:
	@missing=$$(for p in $(DEBS); do dpkg -s $$p >/dev/null 2>&1 || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  SUDO=$$( [ "$$(id -u)" = 0 ] || echo sudo ); \
	  echo "installing Debian packages:" $$missing; \
	  $$SUDO apt-get update -q && $$SUDO DEBIAN_FRONTEND=noninteractive apt-get install -y -q $$missing; \
	fi

run: setup
	$(BIN)/mazebot run $(ARGS)

lint: setup
	$(BIN)/ruff check src tests benchmarks
	$(BIN)/ruff format --check src tests benchmarks

test: setup system-deps lint
	$(BIN)/python -m pytest -q -p no:cacheprovider

format: setup
	$(BIN)/ruff format src tests benchmarks
	$(BIN)/ruff check --fix src tests benchmarks

clean:
	rm -rf $(VENV) runs .pytest_cache .ruff_cache
