# The commands of the README and docs/. Each does its own set-up on a machine that has only python3 and make.
# PYTHON: the interpreter the virtual environment is made with (3.11 or newer), a name on PATH or a
# path: make test PYTHON=/path/to/python3.12
PYTHON  ?= python3
VENV    ?= .venv
BIN     := $(VENV)/bin
STAMP   := $(VENV)/.icaro-installed
MADE    := $(VENV)/.icaro-made-by-make
OUT     ?= reports/latest
ENGINES := pinocchio,mujoco,drake

.PHONY: test validate bench control identify install clean browser readme robots identify-mc identify-robots \
	docs simulate workspace workspace-bench

$(BIN)/python:
	@command -v $(PYTHON) >/dev/null 2>&1 || { echo "make: the interpreter '$(PYTHON)' is not found; name one (3.11 or newer): make $(MAKECMDGOALS) PYTHON=/path/to/python3.12" >&2; exit 2; }
	@$(PYTHON) -c 'import sys; sys.exit(sys.version_info < (3, 11))' || { echo "make: $(PYTHON) is Python $$($(PYTHON) -c 'import platform; print(platform.python_version())'); icaro needs 3.11 or newer: make $(MAKECMDGOALS) PYTHON=/path/to/python3.12" >&2; exit 2; }
	@echo "make: creating the virtual environment $(VENV) with $(PYTHON) (first run only)"
	$(PYTHON) -m venv $(VENV)
	@touch $(MADE)

# Everything: the validation suite, the tests, and the optional engines MuJoCo and Drake.
$(STAMP): pyproject.toml setup.py | $(BIN)/python
	@echo "make: installing icaro with Pinocchio, MuJoCo, Drake and the test tools into $(VENV) (first run only:"
	@echo "      the engines make it some 2 GB on disk; it takes minutes, mostly the download)"
	$(BIN)/python -m pip install --quiet -e '.[test,engines]'
	touch $(STAMP)

install: $(STAMP)

## make test: the gates on every validation case (eq. 48 under 1 %, forward dynamics of the exact
## pair) with all three engines, the documentation site (make docs: a warning fails it), then the
## test suite (whose summary closes the output).
test: $(STAMP) browser
	$(BIN)/icaro validate --no-reports --engines $(ENGINES) --out reports/gate
	$(MAKE) --no-print-directory docs
	$(BIN)/python -m pytest -q

## make docs: the documentation site in build/docs (open build/docs/index.html): the pages of docs/
## (Markdown, myst-parser) and the API reference from the docstrings (Sphinx autodoc); a fresh build
## (-E: no warning hidden by a cached page; the API stubs regenerated, none left of a module gone) where a
## warning is an error (-W, all of them listed).
docs: $(STAMP)
	rm -rf docs/api/generated
	$(BIN)/python -m sphinx -b html -E -W --keep-going -q docs build/docs
	@echo "make docs: build/docs/index.html"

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

## make robots: icaro check on every test robot of robots/, robots/cad/ (the CAD exports, default motion
## probed), robots/formats/ (the same robots in every format icaro reads) and robots/benchmarks/, and on
## I.Ca.Ro. (its gravity, the paper's model as --model), all three engines; reports in reports/robots/<robot>.
ROBOTS := five_bar_3d five_bar_6d four_bar delta leg
FORMAT_ROBOTS := five_bar_3d_bodies.xml five_bar_3d_sites.xml five_bar_drake.urdf five_bar_point.urdf \
	five_bars_joint_frames.urdf leg_bodies.xml leg_sites.xml rssr_explicit.urdf rssr_spherical.urdf
CAD_ROBOTS := rssr_spherical weld_massless_cup five_bar_onshape four_bar_off_middle rocker_drive digit_leg \
	leg_and_waist biped
robots: $(STAMP)
	for r in $(ROBOTS); do $(BIN)/icaro check robots/$$r.urdf --out reports/robots/$$r || exit $$?; done
	for r in $(CAD_ROBOTS); do $(BIN)/icaro check robots/cad/$$r.urdf --out reports/robots/cad/$$r || exit $$?; done
	for f in $(FORMAT_ROBOTS); do $(BIN)/icaro check robots/formats/$$f --out reports/robots/formats/$${f%.*}_$${f##*.} \
		|| exit $$?; done
	$(BIN)/icaro check robots/formats/five_bar_3d.sdf --motors m1,m2 --out reports/robots/formats/five_bar_3d_sdf
	for r in pendulum bricard four_bar_chain; do $(BIN)/icaro check robots/benchmarks/$$r.urdf \
		--out reports/robots/benchmarks/$$r || exit $$?; done
	$(BIN)/icaro check urdf/icaro.urdf --gravity=-5.663806141,-5.663806141,-5.663806141 \
		--model icaro.icaro_robot.paper_model:forces --out reports/robots/icaro
	$(BIN)/python robots/check_robots.py --json reports/robot_facts.json

## make simulate: icaro simulate (passive motion under gravity, all three engines, their native paths) on the
## community's benchmark problems of robots/benchmarks/ with their published settings (10 s; the N-four-bar
## from its published crank speed) and on the test robots four_bar, five_bar_3d and leg (1 s); reports in
## reports/simulate/<robot>. A run that stops at an event (a joint limit, a singular passage) still reports.
## four_bar, leg and five_bar_3d again with --no-limits (their joint limits stop them at 0.16 s): the
## whole second, the five-bar's singular passage; docs/simulate.md's figures, reports/simulate/no-limits/<robot>.
SIMULATE_ROBOTS := four_bar five_bar_3d leg
SIMULATE_NO_LIMITS := four_bar five_bar_3d leg
simulate: $(STAMP)
	$(BIN)/icaro simulate robots/benchmarks/pendulum.urdf --duration 10 --rtol 1e-10 --out reports/simulate/pendulum
	$(BIN)/icaro simulate robots/benchmarks/bricard.urdf --duration 10 --rtol 1e-10 --out reports/simulate/bricard
	$(BIN)/icaro simulate robots/benchmarks/four_bar_chain.urdf --duration 10 --rtol 1e-10 --initial v_crank0=-1 \
		--out reports/simulate/four_bar_chain
	for r in $(SIMULATE_ROBOTS); do $(BIN)/icaro simulate robots/$$r.urdf --out reports/simulate/$$r || exit $$?; done
	for r in $(SIMULATE_NO_LIMITS); do $(BIN)/icaro simulate robots/$$r.urdf --no-limits --out reports/simulate/no-limits/$$r \
		|| exit $$?; done

## make workspace: icaro workspace on every test robot of robots/ and on I.Ca.Ro. (its gravity, the paper's
## 0.6 m/s and 1.4 m/s^2), all three engines; reports in reports/workspace/<robot>.
WS_ROBOTS := five_bar_sym five_bar_3d five_bar_6d four_bar delta
workspace: $(STAMP)
	for r in $(WS_ROBOTS); do $(BIN)/icaro workspace robots/$$r.urdf --out reports/workspace/$$r || exit $$?; done
	$(BIN)/icaro workspace robots/leg.urdf --end sole --out reports/workspace/leg
	$(BIN)/icaro workspace urdf/icaro.urdf --gravity=-5.663806141,-5.663806141,-5.663806141 --end platform \
		--velocity 0.6 --acceleration 1.4 --out reports/workspace/icaro

## make workspace-bench: icaro workspace's speed and scale (samples/s per worker, the 1 -> 2 worker speed-up,
## 1e6 five-bar samples on this machine, the scheduler's overhead per task, the projection to 6.4e7); some
## minutes; figures in reports/workspace-bench.json.
workspace-bench: $(STAMP)
	$(BIN)/python tools/workspace_bench.py --json reports/workspace-bench.json

## make identify: the inertial parameters identified from the engine's simulated measurements; reports in reports/identify.
identify: $(STAMP)
	$(BIN)/icaro identify --out reports/identify

## make identify-mc: the identification's Monte-Carlo study at 100 noise draws (docs/identification.md's Monte-Carlo
## table; some minutes on 2 cores); summary in reports/identify-mc.
identify-mc: $(STAMP)
	$(BIN)/icaro identify --trials 100 --no-reports --out reports/identify-mc

## make identify-robots: icaro identify --robot on two test robots and on example-robot-data's UR5 (a tree);
## docs/identification.md's "Any closed chain" table; summaries in reports/identify-robots/<robot>.
UR5 = $$($(BIN)/python -c 'import example_robot_data as e; print(e.getModelPath("ur_description/urdf/ur5_robot.urdf") + "/ur_description/urdf/ur5_robot.urdf")')
identify-robots: $(STAMP)
	for r in four_bar five_bar_3d; do $(BIN)/icaro identify --robot robots/$$r.urdf --no-reports --out reports/identify-robots/$$r || exit $$?; done
	$(BIN)/icaro identify --robot "$(UR5)" --no-reports --out reports/identify-robots/ur5

## make readme: the measured figures of README.md, docs/*.md and robots/README.md rendered from the latest
## summaries (make validate, identify, identify-mc, identify-robots, control, bench and robots write them),
## each copied to docs/figures/ to be committed with the documents; tests/test_readme_figures.py fails when a
## document and its committed summary disagree, or the summary and a fresh run of its command.
readme: $(STAMP)
	$(BIN)/python tools/readme.py

## make browser: headless Chromium and poppler for the tests that open the reports (installed with
## apt-get when running as root and missing; otherwise those tests are skipped, saying why).
browser:
	@if command -v chromium >/dev/null 2>&1 && command -v pdftoppm >/dev/null 2>&1; then :; \
	elif [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then \
	  echo "make: installing chromium and poppler-utils with apt-get (for the report tests; first run only)"; \
	  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium poppler-utils >/dev/null \
	  || echo "make: apt-get could not install chromium; the browser tests will be skipped"; \
	else echo "make: no chromium (apt-get install chromium poppler-utils as root); the browser tests will be skipped"; fi

## make fuzz: the property-based fuzz suite's long profile (ICARO_FUZZ_EXAMPLES, default 10000, examples in all,
## a quarter each for parameter files, case files, URDFs + sidecars, command lines); the counts close the output.
.PHONY: fuzz
fuzz: $(STAMP)
	ICARO_FUZZ=long $(BIN)/python -m pytest -q -s -p no:cacheprovider tests/test_fuzz.py

## make clean: the outputs under reports/ that icaro wrote (tools/clean.py: a folder only with icaro's marker and
## nothing else in it, a file only with its writer's signature; anything else is kept and named), then the venv
## when make created it (a VENV=... of the user's is kept).
clean:
	@if [ -f $(STAMP) ]; then $(BIN)/python tools/clean.py; \
	else echo "make clean: icaro is not installed in $(VENV); the outputs under reports/ are left as they are"; fi
	@if [ -f $(MADE) ]; then echo "rm -rf $(VENV)"; rm -rf $(VENV); \
	elif [ -e $(VENV) ]; then echo "make clean: kept $(VENV): make did not create it (no $(MADE))"; fi
