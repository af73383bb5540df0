# Sub-particle DEM toolkit: top-level targets.
#   make test      build what is missing, lint, run the whole suite (README command 2)
#   make lint      ruff check and ruff format --check (ruff.toml; make test runs it first); make format: ruff format
#   make test-fast the suite without the tests marked slow (each over ~10 s); make test-slow: only those
#   make demo      the reduced-scale reproduction of the paper (README command 1)
#   make liggghts  build/bin/liggghts: LIGGGHTS 3.8.0 (Open MPI) with plugin/ compiled in
#   make venv      .venv with the pinned Python packages and postprocess/ installed
#   make decks     re-render decks/ from templates/
#   make validate  long validation runs -> results/validate/summary.md (docs/accuracy.md, docs/reproduction.md; not part of the suite)
#   make bench     benchmarks -> docs/performance.md (not part of the suite)
#   make mutate    the mutation check of the contact model (tests/mutation/mutants.toml; about 2 h, not in make test)
#   make structure the structure study: agglomerate recipes x seeds as specimens -> docs/structure/ (docs/structure.md)
#   make calibrate the fitted parameter sets sets/reduced5, reduced5_visco, reduced7, paper_fitted, paper_fitted_gas (hours; resumable)
SHELL := /bin/bash
PY    := .venv/bin/python
LMP   := build/bin/liggghts
PLUGIN_FILES := $(wildcard plugin/*.h plugin/*.cpp)
BUILD_INPUTS := $(PLUGIN_FILES) $(wildcard patches/*.patch) build-config/Makefile.subparticle \
                build-config/style_contact_model.whitelist scripts/build-liggghts.sh

.PHONY: all liggghts venv lint format test test-fast test-slow test-packages demo decks validate bench calibrate mutate structure coarse-worth clean

all: liggghts venv

liggghts: $(LMP)
$(LMP): $(BUILD_INPUTS)
	bash scripts/build-liggghts.sh

venv: .venv/.installed
.venv/.installed: postprocess/requirements.txt postprocess/pyproject.toml scripts/make-venv.sh
	bash scripts/make-venv.sh
	touch $@

lint: venv
	$(PY) -m ruff check .
	$(PY) -m ruff format --check .

format: venv
	$(PY) -m ruff format .

# pytest's configuration and markers: pytest.ini
test: liggghts venv lint test-packages
	$(PY) -m pytest

test-fast: liggghts venv lint test-packages
	$(PY) -m pytest -m "not slow"

test-slow: liggghts venv test-packages
	$(PY) -m pytest -m slow

# Debian packages only the suite needs: Slurm and munge for the single-node cluster of
# tests/scenes/test_slurm.py (which skips, saying why, where they cannot be installed)
test-packages:
	@bash scripts/ensure-debian-packages.sh slurm-wlm munge || \
	  echo "[test] slurm-wlm and munge could not be installed: tests/scenes/test_slurm.py will skip"

# break plugin/ on purpose, one mutant at a time (a build copy of its own), run the tests meant to
# catch each; prints the survivors and fails if there is one (one mutant: scripts/mutate.py --only ID)
mutate: liggghts venv
	$(PY) scripts/mutate.py

decks: venv
	$(PY) -m spdem.scenes.render_defaults

demo: liggghts venv
	bash scripts/demo.sh

validate: liggghts venv
	bash scripts/validate.sh

bench: liggghts venv
	bash scripts/bench.sh

# the structure study (docs/structure.md): recipes x seeds as specimens, at 10 per radius with
# table1 (about 35 min on 2 cores) and at 5 per radius with Table 1 rescaled; resumable
structure: liggghts venv
	$(PY) -m spdem.scenes structure --out results/structure/paper --report docs/structure/paper
	$(PY) -m spdem.scenes structure --out results/structure/reduced5 --recipes smooth gas packed --set none \
	  --set-value scale=reduced --jobs 1 --report docs/structure/reduced5

# the coarse model's worth (docs/accuracy.md): reduced5 over seeds 1-3, specimens, bed and the
# 35 C loads with each run's CPU time (about an hour on one core); resumable
coarse-worth: liggghts venv
	$(PY) benchmarks/coarse_worth.py --seeds 1 2 3

# Each study resumes from results/calibrate/NAME/study.db; the set is written at the end (--force:
# over the shipped sets/NAME.toml, which calibrate refuses to overwrite without it).
calibrate: liggghts venv
	$(PY) -m spdem.scenes calibrate --force --fitted-set reduced5 --resolution 5 --trials 300 --jobs 1 --enqueue sets/calibration/reduced5_start.json
	$(PY) -m spdem.scenes calibrate --force --fitted-set reduced5_visco --resolution 5 --trials 150 --jobs 1 --envelope-of reduced5 --laws creep --enqueue sets/calibration/reduced5_visco_start.json
	$(PY) -m spdem.scenes calibrate --force --fitted-set reduced7 --resolution 7 --trials 150 --jobs 1 --enqueue sets/calibration/reduced7_start.json
	$(PY) -m spdem.scenes calibrate --force --fitted-set paper_fitted --resolution 10 --trials 24 --jobs 1 --enqueue sets/calibration/paper_start.json
	$(PY) -m spdem.scenes calibrate --force --fitted-set paper_fitted_gas --resolution 10 --trials 100 --jobs 2 --recipe gas --enqueue sets/calibration/paper_gas_start.json

clean:
	rm -rf build .venv results
