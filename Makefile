# wpgen: set-up, tests and the demo. Everything runs inside .venv (created on demand).
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
WPGEN := $(VENV)/bin/wpgen
STAMP := $(VENV)/.installed

.PHONY: install assets test demo clean models bench wheel

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e ".[test]"
	touch $(STAMP)

install: $(STAMP) assets

ROBOTS = icub talos g1

# models/<robot>/assets/: links to the installed meshes (icub-models, example-robot-data), so that plain MuJoCo
# loads models/<robot>/scene.xml (python -m mujoco.viewer --mjcf models/icub/scene.xml); git ignores the folder.
assets: $(STAMP)
	for robot in $(ROBOTS); do $(WPGEN) models assets --robot $$robot > /dev/null || exit 1; done

test: $(STAMP)
	$(PY) -m pytest -q

lint: $(STAMP)
	$(VENV)/bin/ruff check wpgen tests setup.py
	$(VENV)/bin/mypy

demo: install
	$(WPGEN) validate scenarios/*.yaml
	$(WPGEN) plan scenarios/turn_right.yaml
	MUJOCO_GL=$${MUJOCO_GL:-egl} $(WPGEN) simulate runs/turn_right --mode position
	MUJOCO_GL=$${MUJOCO_GL:-egl} $(WPGEN) simulate runs/turn_right --mode torque
	MUJOCO_GL=$${MUJOCO_GL:-egl} $(WPGEN) report runs/turn_right --modes position,torque

models: $(STAMP)
	for robot in $(ROBOTS); do $(WPGEN) models build --robot $$robot || exit 1; done

# the wheel `pip install .` builds (robot descriptions included as package data: setup.py)
wheel: $(STAMP)
	rm -rf build  # setuptools would ship stale modules left in build/lib
	$(PY) -m pip wheel --no-deps -w dist .

bench: $(STAMP)
	$(WPGEN) bench all

clean:
	rm -rf $(VENV) runs .pytest_cache dist build models/*/assets
