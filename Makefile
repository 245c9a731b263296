# The README's two commands. Each does its own set-up on a machine that has only python3 and make.
PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.icaro-installed
OUT    ?= reports/latest

.PHONY: test validate bench identify install clean

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)

$(STAMP): pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install --quiet -e '.[test,engines]'
	touch $(STAMP)

install: $(STAMP)

## make test: the gates on every validation case (eq. 48 under 1 %, forward dynamics of the exact pair) with
## all three engines (installed here with the `engines` extra), then the test suite (whose summary closes the output).
test: $(STAMP)
	$(BIN)/icaro validate --no-reports --engines pinocchio,mujoco,drake --out reports/gate
	$(BIN)/python -m pytest -q

## make validate: the full validation suite, all three engines, and its reports (HTML, PDF, CSV, JSON) in $(OUT).
validate: $(STAMP)
	$(BIN)/icaro validate --engines pinocchio,mujoco,drake --out $(OUT)

## make bench: speed and memory figures of the paper's model against the three engines.
bench: $(STAMP)
	$(BIN)/icaro bench --engines pinocchio,mujoco,drake --json reports/bench.json

## make identify: identify the inertial parameters from the engine's simulated measurements; reports in reports/identify.
identify: $(STAMP)
	$(BIN)/icaro identify --out reports/identify

clean:
	rm -rf $(VENV) reports/latest reports/gate reports/bench.json reports/identify

## make control: the control study (every case x controller in closed loop: the paper's model in the
## controllers, the Pinocchio model as the robot) and its reports (HTML, PDF, CSV, JSON) in reports/control.
.PHONY: control clean-control
control: $(STAMP)
	$(BIN)/icaro control --out reports/control

clean: clean-control
clean-control:
	rm -rf reports/control
