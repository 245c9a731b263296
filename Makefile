# The README's commands. Each does its own set-up on a machine that has only python3 and make.
PYTHON  ?= python3
VENV    ?= .venv
BIN     := $(VENV)/bin
STAMP   := $(VENV)/.icaro-installed
OUT     ?= reports/latest
ENGINES := pinocchio,mujoco,drake

.PHONY: test validate bench control identify install clean

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)

# Everything: the validation suite, the tests, and the optional engines MuJoCo and Drake.
$(STAMP): pyproject.toml setup.py | $(BIN)/python
	$(BIN)/python -m pip install --quiet -e '.[test,engines]'
	touch $(STAMP)

install: $(STAMP)

## make test: the gates on every validation case (eq. 48 under 1 %, forward dynamics of the exact
## pair) with all three engines, then the test suite (whose summary closes the output).
test: $(STAMP)
	$(BIN)/icaro validate --no-reports --engines $(ENGINES) --out reports/gate
	$(BIN)/python -m pytest -q

## make validate: the full validation suite, all three engines, and its reports (HTML, PDF, CSV, JSON) in $(OUT).
validate: $(STAMP)
	$(BIN)/icaro validate --engines $(ENGINES) --out $(OUT)

## make bench: speed and memory of the paper's model against the three engines, and the control loop's cost.
bench: $(STAMP)
	$(BIN)/icaro bench --engines $(ENGINES) --json reports/bench.json

## make control: the control study (every case x controller in closed loop: the paper's model in the
## controllers, the Pinocchio model as the robot) and its reports in reports/control.
control: $(STAMP)
	$(BIN)/icaro control --out reports/control

## make identify: the inertial parameters identified from the engine's simulated measurements; reports in reports/identify.
identify: $(STAMP)
	$(BIN)/icaro identify --out reports/identify

## make fuzz: the property-based fuzz suite's long profile (ICARO_FUZZ_EXAMPLES, default 10000, examples in all,
## a quarter each for parameter files, case files, URDFs + sidecars, command lines); the counts close the output.
.PHONY: fuzz
fuzz: $(STAMP)
	ICARO_FUZZ=long $(BIN)/python -m pytest -q -s -p no:cacheprovider tests/test_fuzz.py

clean:
	rm -rf $(VENV) reports/latest reports/gate reports/bench.json reports/control reports/identify
