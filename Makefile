# wpgen: set-up, tests and the demo. Everything runs inside .venv (created on demand).
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
WPGEN := $(VENV)/bin/wpgen
STAMP := $(VENV)/.installed

.PHONY: install test demo clean models bench

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e ".[test]"
	touch $(STAMP)

install: $(STAMP)

test: $(STAMP)
	$(PY) -m pytest -q

demo: $(STAMP)
	$(WPGEN) validate scenarios/*.yaml
	$(WPGEN) plan scenarios/turn_right.yaml
	MUJOCO_GL=$${MUJOCO_GL:-egl} $(WPGEN) simulate runs/turn_right --mode position
	MUJOCO_GL=$${MUJOCO_GL:-egl} $(WPGEN) simulate runs/turn_right --mode torque
	MUJOCO_GL=$${MUJOCO_GL:-egl} $(WPGEN) report runs/turn_right --modes position,torque

models: $(STAMP)
	$(WPGEN) models build

bench: $(STAMP)
	$(WPGEN) bench all

clean:
	rm -rf $(VENV) runs .pytest_cache
